"""`octo bench physics`: the physics side's time per 4 ms frame, reference against compiled.

One pitch45 flight (MN) records the throttles the FC commanded; both cores then replay them
open loop from the same hover start, in interleaved rounds, each frame doing what the
lockstep's physics process does: the truth and the sensors' measurement of it as one frame's
values (SensorModel.sample), and the advance (four RK4 steps with the world's wind and drag).
"""

from __future__ import annotations

import statistics
import time
from typing import Any

import numpy as np

from firmware_model import Vehicle
from firmware_model.rotation import Vec

from ..physics import OctoPhysics, SensorModel, World
from ..physics.core import resolve_core
from ..runs import inprocess
from ..runs.inprocess import INITIAL_ATT_SIGMA_RAD, INITIAL_POS_SIGMA_M
from ..runs.scenarios import get_scenario

__all__ = [
    "FRAME_CONTENT",
    "MIN_SPEEDUP",
    "bench_physics",
    "format_physics",
    "record_throttles",
    "replay",
]

MIN_SPEEDUP = 20.0
"""Target (issue 17): the compiled frame at least this many times faster than the reference."""
FRAME_CONTENT = "SensorModel.sample() (truth and measurements) + advance(throttle, 4 physics steps)"
_SCENARIO = "pitch45"
_ALLOCATOR = "mn"
_SEED = 0
_STAGES = ("sample", "advance")


def record_throttles(
    vehicle: Vehicle, world: World, scenario_name: str = _SCENARIO, allocator: str = _ALLOCATOR
) -> list[Vec]:
    """The throttles of one closed-loop flight in-process (pitch45 with MN unless told), one
    per control step."""
    throttles: list[Vec] = []
    inprocess.run(
        get_scenario(scenario_name),
        vehicle,
        allocator,
        _SEED,
        world=world,
        commanded=lambda throttle: throttles.append(np.array(throttle)),
    )
    return throttles


def replay(
    vehicle: Vehicle, world: World, core: str, throttles: list[Vec], scenario_name: str = _SCENARIO
) -> tuple[dict[str, float], np.ndarray]:
    """The throttles replayed open loop on `core` from the scenario's hover start: seconds per
    stage over the whole replay, and the final state."""
    physics = OctoPhysics(vehicle, _SEED, world, core)
    scenario = get_scenario(scenario_name)
    physics.reset_hover(
        np.array(scenario.hold_pos_ned_m), INITIAL_POS_SIGMA_M, INITIAL_ATT_SIGMA_RAD
    )
    frame_dt_s = 1.0 / vehicle.rates.control_hz
    sensors = SensorModel(world, vehicle, _SEED, frame_dt_s, core=core)
    substeps = round(vehicle.rates.physics_hz / vehicle.rates.control_hz)
    spent = dict.fromkeys(_STAGES, 0.0)
    clock = time.perf_counter
    for throttle in throttles:
        start = clock()
        sensors.sample(physics)
        sampled = clock()
        physics.advance(throttle, substeps)
        end = clock()
        spent["sample"] += sampled - start
        spent["advance"] += end - sampled
    return spent, physics.state.copy()


def bench_physics(
    vehicle: Vehicle, world: World, throttles: list[Vec], rounds: int
) -> dict[str, Any]:
    """Per-frame µs of both cores, replayed in `rounds` interleaved rounds (the order
    alternating); the fastest round of each counts, the median is shown too."""
    if rounds < 1:
        raise ValueError(f"--rounds must be at least 1, got {rounds}")
    if resolve_core("compiled") != "compiled":
        raise RuntimeError("octo bench physics times the compiled core: numba must import")
    cores = ("reference", "compiled")
    frames = len(throttles)
    totals: dict[str, list[float]] = {core: [] for core in cores}
    stages: dict[str, dict[str, float]] = {}
    finals: dict[str, np.ndarray] = {}
    for round_index in range(rounds):
        for core in cores if round_index % 2 == 0 else cores[::-1]:
            spent, finals[core] = replay(vehicle, world, core, throttles)
            total = sum(spent.values())
            if not totals[core] or total < min(totals[core]):
                stages[core] = spent
            totals[core].append(total)

    def per_frame_us(seconds: float) -> float:
        return round(1e6 * seconds / frames, 2)

    reference_us = per_frame_us(min(totals["reference"]))
    compiled_us = per_frame_us(min(totals["compiled"]))
    ratio = reference_us / compiled_us
    return {
        "scenario": _SCENARIO,
        "allocator": _ALLOCATOR,
        "world": world.name,
        "frames": frames,
        "rounds": rounds,
        "frame": FRAME_CONTENT,
        "reference_frame_us": reference_us,
        "compiled_frame_us": compiled_us,
        "reference_median_frame_us": per_frame_us(statistics.median(totals["reference"])),
        "compiled_median_frame_us": per_frame_us(statistics.median(totals["compiled"])),
        "reference_stage_us": {k: per_frame_us(v) for k, v in stages["reference"].items()},
        "compiled_stage_us": {k: per_frame_us(v) for k, v in stages["compiled"].items()},
        "speedup": round(ratio, 2),
        "same_final_state": bool(np.array_equal(finals["reference"], finals["compiled"])),
        "target_speedup": MIN_SPEEDUP,
        "meets_targets": ratio >= MIN_SPEEDUP,
    }


def format_physics(report: dict[str, Any]) -> str:
    """The human-readable lines of a physics bench report."""
    verdict = "meets" if report["meets_targets"] else "MISSES"

    def stages(core: str) -> str:
        return ", ".join(f"{k} {v:.1f}" for k, v in report[f"{core}_stage_us"].items())

    return "\n".join(
        [
            f"{report['scenario']} / {report['allocator']} throttles replayed in the "
            f"{report['world']} world: {report['frames']} frames, fastest of "
            f"{report['rounds']} interleaved rounds (median in brackets)",
            f"  a frame: {report['frame']}",
            f"  reference {report['reference_frame_us']:9.1f} us "
            f"({report['reference_median_frame_us']:.1f})  [{stages('reference')}]",
            f"  compiled  {report['compiled_frame_us']:9.1f} us "
            f"({report['compiled_median_frame_us']:.1f})  [{stages('compiled')}]",
            f"  speedup {report['speedup']:.1f}x; same final state: {report['same_final_state']}",
            f"  {verdict} the target: compiled >= {report['target_speedup']:g}x faster",
        ]
    )
