"""`octo scenario --mavlink --log`: octogcs flies and records it; the log analyses like the run."""

from __future__ import annotations

import json
import subprocess
import sys

from mcap.reader import make_reader

from tests.octogcs.test_recorder import (
    test_every_message_validates_against_its_channel_schema as check_schemas,
)
from tests.octogcs.test_recorder import (
    test_foxglove_channels_validate_against_foxglove_schemas as check_foxglove,
)


def test_logged_mavlink_scenario_analyses_like_its_own_scores(tmp_path):
    log = tmp_path / "pitch45-mmx.mcap"
    done = subprocess.run(
        [sys.executable, "-m", "sitl", "scenario", "pitch45", "--mavlink", "--allocator", "mmx",
         "--log", str(log), "--json"],
        capture_output=True, text=True, timeout=240,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    scores = json.loads(done.stdout)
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
