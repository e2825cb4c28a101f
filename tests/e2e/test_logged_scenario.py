"""`octo scenario --mavlink --log`: octogcs flies and records it; the log analyses like the run
and exports to a tlog that pymavlink's mavlogdump.py reads."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from mcap.reader import make_reader

from octogcs.dialect import mavlink
from tests.octogcs.test_recorder import (
    test_every_message_validates_against_its_channel_schema as check_schemas,
)
from tests.octogcs.test_recorder import (
    test_foxglove_channels_validate_against_foxglove_schemas as check_foxglove,
)


@pytest.fixture(scope="module")
def pitch45(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    """A pitch45 flight through the processes, recorded by octogcs: (the log, its scores)."""
    log = tmp_path_factory.mktemp("pitch45") / "pitch45-mmx.mcap"
    done = subprocess.run(
        [sys.executable, "-m", "sitl", "scenario", "pitch45", "--mavlink", "--allocator", "mmx",
         "--log", str(log), "--json"],
        capture_output=True, text=True, timeout=240,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    return log, json.loads(done.stdout)


def test_logged_mavlink_scenario_analyses_like_its_own_scores(pitch45):
    log, scores = pitch45
    analysed = subprocess.run(
        [sys.executable, "-m", "octogcs", "analyze", str(log), "--format", "json"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert analysed.returncode == 0, analysed.stderr
    (entry,) = json.loads(analysed.stdout)
    assert entry["allocator"] == "mmx" and entry["scenario"] == "pitch45"
    assert not entry["diverged"] and not scores["diverged"]
    assert entry["dropped_messages"] == 0
    assert max(entry["motor_saturated_s"]) == 0 == max(scores["motor_saturated_s"])
    for unit in range(4):
        assert abs(entry["max_unit_thrust_kgf"][unit] - scores["max_unit_thrust_kgf"][unit]) < 0.02
        assert abs(entry["max_tilt_deg"][unit] - scores["max_tilt_deg"][unit]) < 0.5
    # The live pitch45 log is a complete MCAP file whose every message meets its schema.
    with log.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_count > 6000
    check_schemas(log)
    check_foxglove(log)


def test_exported_tlog_replays_in_mavlogdump_with_the_flight(pitch45, tmp_path):
    log, _ = pitch45
    tlog = tmp_path / "pitch45.tlog"
    done = subprocess.run(
        [sys.executable, "-m", "octogcs", "export", str(log), "--tlog", str(tlog)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    dump = subprocess.run(
        [sys.executable, str(Path(sys.executable).with_name("mavlogdump.py")), "--format", "json",
         "--types", "HEARTBEAT,ATTITUDE", str(tlog)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert dump.returncode == 0, dump.stderr[-2000:]
    lines = [json.loads(line) for line in dump.stdout.splitlines() if line.startswith("{")]
    heartbeats = [m["data"] for m in lines if m["meta"]["type"] == "HEARTBEAT"]
    attitude = [m["data"] for m in lines if m["meta"]["type"] == "ATTITUDE"]
    assert {h["type"] for h in heartbeats} == {mavlink.MAV_TYPE_OCTOROTOR}
    # 1 Hz of wall time, so a fast host logs few of them; they must still see the flight.
    assert any(h["base_mode"] & mavlink.MAV_MODE_FLAG_SAFETY_ARMED for h in heartbeats)
    assert len(attitude) > 20  # streamed at wall-clock rates: at --speed max a fast host logs ~100
    peak_pitch_deg = max(math.degrees(a["pitch"]) for a in attitude)
    assert 43.0 < peak_pitch_deg < 47.0  # the 45° hold
