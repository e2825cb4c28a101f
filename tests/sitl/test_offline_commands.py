"""`octo bench alloc|estimator` and `octo train-nn` through the real CLI (structure, not
speed)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from firmware_model.allocators.mn import WEIGHTS_FORMAT

from .octo_cli import octo

pytestmark = pytest.mark.processes


def test_bench_alloc_reports_every_allocator_against_fd_and_mmx():
    done = octo("bench", "alloc", "--rounds", "1", "--json")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    rows = result["allocators"]
    assert set(rows) >= {"fd", "ns", "mm", "mmx", "mn"}
    assert result["wrenches"] > 5000
    assert rows["fd"]["ratio_to_fd"] == 1.0
    assert rows["mmx"]["peak_vs_mmx_mean"] == 1.0
    assert rows["fd"]["peak_vs_mmx_mean"] > 1.0
    for row in rows.values():
        assert 0 < row["p50_us"] <= row["p99_us"]
        assert row["peak_vs_mmx_worst"] >= row["peak_vs_mmx_mean"] >= 1.0 - 1e-9


def test_bench_estimator_times_the_estimator_against_fd_on_one_hover():
    done = octo("bench", "estimator", "--rounds", "1", "--json")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["world"] == "outdoor" and result["frames"] == result["fd_calls"] == 2500
    # A mean may pass p99 (a few preempted calls on a loaded host); a median may not.
    for timed in ("fd", "estimator"):
        assert result[f"{timed}_mean_us"] > 0
        assert 0 < result[f"{timed}_p50_us"] <= result[f"{timed}_p99_us"]
    ratio = result["estimator_mean_us"] / result["fd_mean_us"]
    assert abs(result["ratio_to_fd"] - ratio) < 0.01
    assert result["meets_target"] == (result["ratio_to_fd"] <= 5.0)


def test_bench_estimator_refuses_a_world_without_sensors():
    done = octo("bench", "estimator", "--world", "ideal")
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "flies on the truth" in done.stderr


def test_train_nn_writes_weights_report_and_dataset(tmp_path, eff):
    out = tmp_path / "mn"
    done = octo(
        "train-nn",
        "--flights",
        "2",
        "--envelope",
        "300",
        "--epochs",
        "5",
        "--jobs",
        "2",
        "--world",
        "calm",
        "--out",
        str(out),
    )
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert report["training"]["best_epoch"] >= 1 and report["training"]["world"] == "calm"
    assert report["held_out_flights"]["samples"] > 0
    weights = json.loads((out / "mn_weights.json").read_text())
    assert weights["format"] == WEIGHTS_FORMAT and weights["metadata"]["flights"] == 2
    np.testing.assert_allclose(weights["nullspace_basis"], eff.N_W, atol=1e-12)
    assert weights["metadata"]["vehicle"] == "default.toml"  # a name, not this host's path
    assert weights["metadata"]["world"] == "calm" and len(weights["metadata"]["world_sha256"]) == 64
    assert (out / "validation.json").exists() and (out / "dataset.npz").exists()


def test_train_nn_refuses_bad_requests_in_one_line(tmp_path):
    other = tmp_path / "other.toml"
    from firmware_model import default_vehicle_path

    other.write_text(default_vehicle_path().read_text())
    for args, message in (
        (["--flights", "0"], "must be a whole number"),
        (["--default", "--vehicle", str(other)], "shipped vehicle"),
        (["--world", "nowhere"], "nowhere"),
    ):
        done = octo("train-nn", *args)
        assert done.returncode == 2 and message in done.stderr
        assert "Traceback" not in done.stderr


def test_bench_recorder_reports_messages_per_second():
    done = octo("bench", "recorder", "--seconds", "2", "--json")
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    assert result["mavlink_msgs_per_s"] > 0 and result["errors"] == 0
