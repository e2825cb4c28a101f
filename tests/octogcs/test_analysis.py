"""`octogcs analyze` against numbers computed independently, straight from the MCAP records."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from mcap.reader import make_reader

from octogcs.analysis import load_series, score_log
from octogcs.analysis.report import render
from octogcs.analysis.series import LogError
from octogcs.dialect import mavlink
from octogcs.recorder.writer import Recorder
from octogcs.services.events import GcsEvent

M = mavlink
RATE_HZ = 250.0


def _quat(roll, pitch, yaw):
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return [
        cr * cp * cy + sr * sp * sy,
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
    ]


def _record(path, steps=1500, seed=0, allocator=M.OCTO_ALLOCATOR_MMX, truth_offset=None):
    """A 6 s flight: 1 s before, 1 s ramp, 3 s hold, 1 s ramp down; noise on every state.

    With `truth_offset` (pitch rad, x m, tilt rad), OCTO_GROUND_TRUTH is logged at every step
    that far from the estimate, every tenth step's truth missing (a lossy link)."""
    rng = np.random.default_rng(seed)
    recorder = Recorder(path, metadata={"command": "test"})
    recorder.on_event(
        GcsEvent(
            "profile",
            "start",
            {
                "axis": "pitch",
                "amplitude_deg": 30.0,
                "ramp_up_s": 1.0,
                "hold_s": 3.0,
                "ramp_down_s": 1.0,
            },
        )
    )
    for k in range(steps):
        t = k / RATE_HZ
        phase = 0 if t < 1 else 1 if t < 2 else 2 if t < 5 else 3 if t < 6 else 4
        pitch_sp = math.radians(30) * min(1.0, max(0.0, min(t - 1, 6 - t)))
        pitch = pitch_sp + rng.normal(0, 0.01)
        roll = rng.normal(0, 0.005)
        thrust = 16.0 + rng.normal(0, 0.5, 8)
        saturated = int(rng.integers(0, 256)) if phase == 2 and k % 7 == 0 else 0
        flags = M.OCTO_ALLOCATION_FALLBACK if phase == 2 and k % 11 == 0 else 0
        msg = M.MAVLink_octo_control_step_message(
            int(t * 1e6),
            _quat(roll, pitch, 0.0),
            [0.01 * rng.normal(), 0.0, -2.0],
            _quat(0.0, pitch_sp, 0.0),
            [0.0, 0.0, -2.0],
            [0.0] * 6,
            [0.0, 0.0],
            [30.0] * 4,
            [0.5] * 4,
            [0.4, 0.0, -0.4, 0.0],
            thrust.tolist(),
            float(20 + k % 5),
            flags,
            saturated,
            allocator,
            phase,
        )
        recorder.on_message(msg, 1_700_000_000_000_000_000 + int(t * 1e9))
        if truth_offset is not None and k % 10:
            d_pitch, d_x, d_tilt = truth_offset
            truth = M.MAVLink_octo_ground_truth_message(
                int(t * 1e6),
                _quat(roll, pitch + d_pitch, 0.0),
                [msg.pos_ned[0] + d_x, 0.0, -2.0],
                [0.0] * 3,
                [0.0] * 3,
                [v + d_tilt for v in msg.tilt],
                [3.0, 0.0, 0.0],
            )
            recorder.on_message(truth, 1_700_000_000_000_000_000 + int(t * 1e9))
    recorder.stop()


def _independent(path):
    """RMSE and saturation time over the profile phases, and the share of fallback steps over
    the whole flight, from the raw MCAP records."""
    rows = []
    with open(path, "rb") as stream:
        for _, channel, message in make_reader(stream).iter_messages():
            if channel.topic == "/mavlink/OCTO_CONTROL_STEP":
                rows.append(json.loads(message.data))
    fallback_share = sum(r["flags"] == 8 for r in rows) / len(rows)
    rows = [r for r in rows if r["profile_phase"] in (1, 2, 3)]
    pitch = [math.asin(2 * (q[0] * q[2] - q[3] * q[1])) for q in (r["q"] for r in rows)]
    pitch_sp = [math.asin(2 * (q[0] * q[2] - q[3] * q[1])) for q in (r["q_sp"] for r in rows)]
    err = np.degrees(np.array(pitch) - np.array(pitch_sp))
    x_err = np.array([r["pos_ned"][0] - r["pos_sp_ned"][0] for r in rows])
    saturated = [sum(r["motor_saturated"] >> m & 1 for r in rows) / RATE_HZ for m in range(8)]
    rmse = float(np.sqrt(np.mean(err**2))), float(np.sqrt(np.mean(x_err**2)))
    return *rmse, saturated, fallback_share


def test_analyser_matches_an_independent_computation(tmp_path):
    path = tmp_path / "flight.mcap"
    _record(path)
    scores = score_log(load_series(path))
    pitch_rmse, x_rmse, saturated, fallback_share = _independent(path)
    assert scores.att_rmse_deg[1] == pytest.approx(pitch_rmse, abs=1e-4)
    assert scores.pos_rmse_m[0] == pytest.approx(x_rmse, abs=1e-5)
    np.testing.assert_allclose(scores.motor_saturated_s, saturated, atol=1e-3)
    assert scores.fallback_share == pytest.approx(fallback_share, abs=1e-4) and fallback_share > 0
    assert scores.window_s == pytest.approx(5.0, abs=0.01)
    assert scores.allocator == "mmx" and scores.scenario == "pitch30"
    assert not scores.diverged
    assert 1.0 < scores.balance_hold < 1.2


def test_a_log_with_ground_truth_is_scored_on_the_truth(tmp_path):
    plain, with_truth = tmp_path / "plain.mcap", tmp_path / "truth.mcap"
    _record(plain)
    _record(with_truth, truth_offset=(math.radians(1.0), 0.05, math.radians(2.0)))
    estimate, truth = score_log(load_series(plain)), score_log(load_series(with_truth))
    assert estimate.scored_on == "estimate" and estimate.est_att_rmse_deg is None
    assert truth.scored_on == "truth"
    # A constant offset between truth and estimate is the estimator's error, exactly.
    assert truth.est_att_rmse_deg[1] == pytest.approx(1.0, abs=1e-3)
    assert truth.est_pos_rmse_m[0] == pytest.approx(0.05, abs=1e-5)
    assert truth.est_tilt_rmse_deg == pytest.approx([2.0] * 4, abs=1e-3)
    assert truth.est_att_rmse_deg[0] < 1e-3
    # The flown error is the truth's: the estimate's error plus the offset.
    assert truth.att_rmse_deg[1] > estimate.att_rmse_deg[1] + 0.5
    assert truth.pos_rmse_m[0] > 0.04 and estimate.pos_rmse_m[0] < 0.02
    assert "estimate att RMSE" in render([estimate, truth], "table")


def test_formats_put_logs_side_by_side(tmp_path):
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    _record(a, seed=1, allocator=M.OCTO_ALLOCATOR_FD)
    _record(b, seed=2, allocator=M.OCTO_ALLOCATOR_MN)
    logs = [score_log(load_series(p)) for p in (a, b)]
    table = render(logs, "table")
    assert "fd / pitch30" in table and "mn / pitch30" in table
    assert render(logs, "md").startswith("| ")
    assert render(logs, "csv").count("\n") == table.count("\n")
    data = json.loads(render(logs, "json"))
    keys = {
        "file",
        "allocator",
        "scenario",
        "pos_rmse_m",
        "att_rmse_deg",
        "att_max_err_deg",
        "max_unit_thrust_kgf",
        "motor_saturated_s",
        "balance_hold",
        "alloc_us",
        "fallback_steps",
        "fallback_share",
        "dropped_messages",
        "scored_on",
        "est_att_rmse_deg",
    }
    assert all(keys <= set(entry) for entry in data)


def test_unfinished_log_is_still_analysed(tmp_path):
    path = tmp_path / "whole.mcap"
    _record(path)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(path.read_bytes()[: len(path.read_bytes()) * 2 // 3])
    series = load_series(cut)
    assert 0 < len(series.time_s) < 1500


def test_foreign_or_missing_files_get_a_reason(tmp_path):
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file at all")
    with pytest.raises(LogError, match="is not an MCAP file"):
        load_series(junk)
    with pytest.raises(LogError, match="cannot read"):
        load_series(tmp_path / "absent.mcap")


def test_analyze_command_prints_and_plots(tmp_path, capsys):
    from octogcs.analysis.command import analyze

    path = tmp_path / "flight.mcap"
    _record(path)
    assert analyze([str(path)], "json", str(tmp_path / "plots")) == 0
    assert json.loads(capsys.readouterr().out)[0]["scenario"] == "pitch30"
    assert (tmp_path / "plots" / "flight.png").stat().st_size > 10_000
    assert analyze([str(tmp_path / "absent.mcap")]) == 1
    assert "cannot read" in capsys.readouterr().err
