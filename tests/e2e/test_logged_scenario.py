"""`octo scenario --mavlink --log`: octogcs flies and records it; the log analyses like the run
and exports to a tlog that pymavlink's mavlogdump.py reads."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from mcap.reader import make_reader

from octogcs.dialect import mavlink
from sitl.runs.scenarios import get_scenario
from tests.octogcs.test_recorder import (
    test_every_message_validates_against_its_channel_schema as check_schemas,
)
from tests.octogcs.test_recorder import (
    test_foxglove_channels_validate_against_foxglove_schemas as check_foxglove,
)

pytestmark = pytest.mark.processes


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


def _euler_deg(q: list[float]) -> np.ndarray:
    """Roll, pitch, yaw (ZYX) of a [w, x, y, z] quaternion, by the textbook formulas."""
    w, x, y, z = q
    return np.degrees(
        [
            math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
            math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x)))),
            math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)),
        ]
    )


def _profile_errors(log: Path) -> tuple[np.ndarray, np.ndarray]:
    """The true position (m) and attitude (deg) errors to the setpoints at every logged step of
    the profile (ramp up, hold, ramp down), from the raw MCAP records: each OCTO_CONTROL_STEP
    paired with the OCTO_GROUND_TRUTH of its time."""
    steps: dict[int, dict[str, Any]] = {}
    truth: dict[int, dict[str, Any]] = {}
    topics = ["/mavlink/OCTO_CONTROL_STEP", "/mavlink/OCTO_GROUND_TRUTH"]
    with log.open("rb") as stream:
        for _, channel, message in make_reader(stream).iter_messages(topics=topics):
            record = json.loads(message.data)
            (truth if channel.topic == topics[1] else steps)[record["time_usec"]] = record
    rows = [(steps[t], truth[t]) for t in sorted(steps) if steps[t]["profile_phase"] in (1, 2, 3)]
    pos = np.array([np.subtract(true["pos_ned"], step["pos_sp_ned"]) for step, true in rows])
    att = np.array([_euler_deg(true["q"]) - _euler_deg(step["q_sp"]) for step, true in rows])
    return pos, (att + 180.0) % 360.0 - 180.0


def test_logged_mavlink_scenario_analyses_like_its_own_scores(pitch45, vehicle):
    """The log's analysis gives the position and attitude RMSE its raw records give, and agrees
    with the scores `octo scenario` kept on its own link: those span the profile's start to the
    flight's end, a window holding the log's (the profile), so per axis, with N steps scored and
    n logged, n·rmse_log² ≤ N·rmse² ≤ n·rmse_log² + (N − n)·max_err² (to the scores' rounding)."""
    log, scores = pitch45
    control_hz = vehicle.rates.control_hz  # one OCTO_CONTROL_STEP a control step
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
    assert entry["scored_on"] == "truth"
    pos_err, att_err = _profile_errors(log)
    logged = len(pos_err)
    flown = get_scenario("pitch45")
    assert flown.profile is not None
    profile_s = flown.profile.ramp_up_s + flown.profile.hold_s + flown.profile.ramp_down_s
    assert logged == round(profile_s * control_hz)  # every step of the profile was logged
    np.testing.assert_allclose(entry["pos_rmse_m"], np.sqrt(np.mean(pos_err**2, axis=0)), atol=1e-5)
    np.testing.assert_allclose(
        entry["att_rmse_deg"], np.sqrt(np.mean(att_err**2, axis=0)), atol=1e-4
    )
    np.testing.assert_allclose(entry["att_max_err_deg"], np.abs(att_err).max(axis=0), atol=1e-4)
    scored = round((scores["sim_time_s"] - flown.score_from_s) * control_hz)
    for key, max_key, rounding in [
        ("pos_rmse_m", "pos_max_err_m", 1e-5),
        ("att_rmse_deg", "att_max_err_deg", 1e-4),
    ]:
        for rmse_log, rmse, max_err in zip(entry[key], scores[key], scores[max_key], strict=True):
            low = rmse_log * math.sqrt(logged / scored)
            high = math.sqrt((logged * rmse_log**2 + (scored - logged) * max_err**2) / scored)
            assert low - rounding <= rmse <= high + rounding, (key, rmse_log, rmse, max_err)
    for max_log, max_err in zip(entry["att_max_err_deg"], scores["att_max_err_deg"], strict=True):
        assert max_log <= max_err + 1e-4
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
