"""`octo bench physics` on a short replay, and `octo bench sitl`'s reading of the FC's stages."""

from __future__ import annotations

import numpy as np
import pytest

from sitl.bench.lockstep import (
    FC_STAGES,
    _critical_path,
    _fc_stages,
    overhead_allowed_us,
    ratio_at_target_rtf,
)
from sitl.bench.physics import bench_physics
from sitl.physics import OctoPhysics, load_world
from sitl.vehicle_file import load_vehicle


@pytest.mark.timeout(600)  # the first run of a fresh clone compiles the kernels
def test_bench_physics_replays_both_cores_to_the_same_state() -> None:
    vehicle, world = load_vehicle(), load_world("outdoor")
    hover = OctoPhysics(vehicle, 0, world, core="reference")
    hover.reset_hover(np.zeros(3))
    rng = np.random.default_rng(2)
    throttles = [hover.hover_throttle() * rng.uniform(0.97, 1.03, 8) for _ in range(60)]
    report = bench_physics(vehicle, world, throttles, rounds=2)
    assert (report["frames"], report["rounds"], report["world"]) == (60, 2, "outdoor")
    assert report["same_final_state"] is True
    for core in ("reference", "compiled"):
        stages = report[f"{core}_stage_us"]
        assert set(stages) == {"sample", "advance"}
        assert sum(stages.values()) == pytest.approx(report[f"{core}_frame_us"], abs=0.05)
        assert report[f"{core}_frame_us"] <= report[f"{core}_median_frame_us"]
    assert report["speedup"] == pytest.approx(
        report["reference_frame_us"] / report["compiled_frame_us"], rel=0.01
    )
    assert report["meets_targets"] == (report["speedup"] >= report["target_speedup"])


def test_bench_physics_refuses_zero_rounds() -> None:
    with pytest.raises(ValueError, match="--rounds must be at least 1"):
        bench_physics(load_vehicle(), load_world("outdoor"), [], rounds=0)


def test_fc_stage_line_is_read_and_its_absence_is_none() -> None:
    log = (
        "octo physics: run ended\n"
        "octo fc: stages per armed frame (us): decode 12, estimator 95, controller 40, "
        "allocator 30, mixer 8, encode 10, telemetry 25\n"
    )
    assert _fc_stages(log) == dict(zip(FC_STAGES, (12, 95, 40, 30, 8, 10, 25), strict=True))
    assert _fc_stages("octo fc: run ended\n") == dict.fromkeys(FC_STAGES)


def test_the_critical_path_splits_the_frame_at_the_fcs_reply() -> None:
    """Frame 500 us, 400 of them waiting for the reply, 300 of the FC's stages before it."""
    stages = dict(zip(FC_STAGES, (40, 100, 80, 50, 15, 15, 60), strict=True))
    assert _critical_path(500.0, 400.0, stages) == {
        "physics_turnaround": 100.0,
        "fc_before_reply": 300.0,
        "handover": 100.0,
    }
    assert set(_critical_path(None, 400.0, stages).values()) == {None}
    assert set(_critical_path(500.0, 400.0, dict.fromkeys(FC_STAGES)).values()) == {None}


def test_both_lockstep_targets_leave_the_lockstep_40_us_a_frame_at_250_hz() -> None:
    """20x real time is 200 us a 4 ms frame; 0.8 of in-process leaves a fifth of it."""
    assert overhead_allowed_us(250.0) == pytest.approx(40.0)
    assert ratio_at_target_rtf(40.0, 250.0) == pytest.approx(0.8)
    assert ratio_at_target_rtf(85.0, 250.0) == pytest.approx(0.575)
    assert ratio_at_target_rtf(250.0, 250.0) == 0.0  # an overhead beyond the frame: none left
