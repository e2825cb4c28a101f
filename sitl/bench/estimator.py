"""`octo bench estimator`: the FC's estimator per control step against FD allocator calls,
timed side by side on the sensor frames and wrenches of one flight in a world with sensors
(a hover: in `outdoor` the paper's pitch45 loses control, see the README's "Worlds")."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from firmware_model import Effectiveness, Estimator, Vehicle, make_allocator
from firmware_model.sensing import SensorFrame

from ..fc.estimation.estimator import estimator_params
from ..physics.world import World
from ..runs import inprocess
from ..runs.scenarios import get_scenario
from ..runs.step import StepSample
from .alloc import RecordedCall, recorded_call

__all__ = ["TARGET_FD_CALLS", "bench_estimator", "format_estimator", "record_flight"]

TARGET_FD_CALLS = 5.0
"""The estimator may cost at most this many FD allocator calls per control step (issue 15)."""
_RECORD_ALLOCATOR = "mmx"  # the recording flight must not diverge, so it cannot be FD's
_SCENARIO = "hover"


def record_flight(
    vehicle: Vehicle, world: World, seed: int = 0
) -> tuple[list[SensorFrame], list[RecordedCall]]:
    """Every sensor frame and allocator call of one in-process hover, in order."""
    frames: list[SensorFrame] = []
    calls: list[RecordedCall] = []
    unit_limit_n = vehicle.unit_limit_n

    def keep(sample: StepSample) -> None:
        calls.append(recorded_call(sample, unit_limit_n))

    scenario = get_scenario(_SCENARIO)
    inprocess.run(scenario, vehicle, _RECORD_ALLOCATOR, seed, keep, world, frames.append)
    if not frames:
        raise ValueError(f"world {world.name!r} flies on the truth: no sensor frames to time")
    return frames, calls


def bench_estimator(
    vehicle: Vehicle,
    world: World,
    frames: list[SensorFrame],
    calls: list[RecordedCall],
    rounds: int = 3,
) -> dict[str, Any]:
    """Time a fresh estimator over every frame and FD over every call, round by round."""
    params = estimator_params(world.fc_params)
    eff = Effectiveness.from_geometry(vehicle.geometry)
    clock = time.perf_counter_ns
    estimator_us: list[float] = []
    fd_us: list[float] = []
    for _ in range(rounds):
        estimator = Estimator(params, vehicle)
        for frame in frames:
            start = clock()
            estimator.update(frame)
            estimator_us.append((clock() - start) / 1000.0)
        fd = make_allocator("fd", eff, vehicle)
        for call in calls:
            start = clock()
            fd.allocate(call.u_d, call.inp)
            fd_us.append((clock() - start) / 1000.0)
    est, alloc = np.array(estimator_us), np.array(fd_us)
    ratio = float(est.mean() / alloc.mean())
    return {
        "world": world.name,
        "scenario": _SCENARIO,
        "frames": len(frames),
        "fd_calls": len(calls),
        "rounds": rounds,
        "estimator_mean_us": round(float(est.mean()), 2),
        "estimator_p50_us": round(float(np.percentile(est, 50)), 2),
        "estimator_p99_us": round(float(np.percentile(est, 99)), 2),
        "fd_mean_us": round(float(alloc.mean()), 2),
        "fd_p50_us": round(float(np.percentile(alloc, 50)), 2),
        "fd_p99_us": round(float(np.percentile(alloc, 99)), 2),
        "ratio_to_fd": round(ratio, 2),
        "target_ratio": TARGET_FD_CALLS,
        "meets_target": ratio <= TARGET_FD_CALLS,
    }


def format_estimator(result: dict[str, Any]) -> str:
    """`bench_estimator`'s result for a person."""
    return (
        f"{result['frames']} sensor frames and {result['fd_calls']} FD calls of a hover in the "
        f"{result['world']} world, {result['rounds']} interleaved rounds\n"
        f"estimator  mean {result['estimator_mean_us']:.1f} µs  p99 "
        f"{result['estimator_p99_us']:.1f} µs per control step\n"
        f"fd         mean {result['fd_mean_us']:.1f} µs  p99 "
        f"{result['fd_p99_us']:.1f} µs per call\n"
        f"estimator = {result['ratio_to_fd']:.2f} FD calls (target ≤ {result['target_ratio']:g}): "
        f"{'yes' if result['meets_target'] else 'NO'}"
    )
