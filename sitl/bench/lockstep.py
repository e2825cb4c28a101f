"""`octo bench sitl`: pitch45 in-process and through MAVLink lockstep, with the compiled and
the reference physics core, timed in one run.

The per-frame numbers are the fastest compiled MAVLink run's own end-of-run lines (physics and
FC, the FC's per-stage times among them). The lockstep's floor (floor.py: the physics answered
by an FC that does no work) shows what of a frame is the FC's.
"""

from __future__ import annotations

import re
import statistics
import tempfile
from pathlib import Path
from typing import Any

from ..physics.core import PHYSICS_CORES, resolve_core
from ..physics.world import World, load_world
from ..runs import inprocess
from ..runs.lockstep import run_mavlink
from ..runs.scenarios import get_scenario
from ..vehicle_file import load_vehicle
from .floor import FLOOR_CONTENT, lockstep_floor
from .physics import record_throttles, replay

__all__ = [
    "DEFAULT_ROUNDS",
    "FC_STAGES",
    "MIN_CORE_SPEEDUP",
    "MIN_MAVLINK_RTF",
    "MIN_SPEED_RATIO",
    "bench_sitl",
    "format_bench",
    "overhead_allowed_us",
    "ratio_at_target_rtf",
]

MIN_MAVLINK_RTF = 20.0
"""Target (issue 17): sim seconds per wall second through MAVLink lockstep, median of the runs."""
MIN_SPEED_RATIO = 0.8
"""Target: the MAVLink run's speed as a fraction of the in-process run's (compiled core)."""
MIN_CORE_SPEEDUP = 2.0
"""Target: the in-process run with the compiled core this many times faster than the reference."""
FC_STAGES = ("decode", "estimator", "controller", "allocator", "mixer", "encode", "telemetry")
"""The FC's end-of-run stage line, in its order: `octo fc: stages per armed frame (us): …`."""

DEFAULT_ROUNDS = 5
"""Each run is repeated this often, alternating; the fastest counts (as timeit's repeat=5)."""


def bench_sitl(
    allocator: str = "mn",
    scenario_name: str = "pitch45",
    rounds: int = DEFAULT_ROUNDS,
    world: World | None = None,
) -> dict[str, Any]:
    """The scenario in `world` (None: outdoor) with the same seed, in-process and through
    MAVLink, with each physics core, alternated `rounds` times; the fastest of each counts (as
    timeit's minimum: the least disturbed by other load), the median is shown (and is what the
    MAVLink real-time target reads, as the issue asks)."""
    if rounds < 1:
        raise ValueError(f"--rounds must be at least 1, got {rounds}")
    if resolve_core("compiled") != "compiled":
        raise RuntimeError("octo bench sitl compares both physics cores: numba must import")
    world = world or load_world("outdoor")
    scenario, vehicle = get_scenario(scenario_name), load_vehicle()
    local: dict[str, list[float]] = {core: [] for core in PHYSICS_CORES}
    remote: dict[str, list[tuple[float, str]]] = {core: [] for core in PHYSICS_CORES}
    throttles = record_throttles(vehicle, world, scenario_name, allocator)  # the floor's
    floor: list[float] = []
    physics_s: list[float] = []  # the compiled core alone, replaying the floor's throttles
    for round_index in range(rounds):
        for core in PHYSICS_CORES if round_index % 2 == 0 else PHYSICS_CORES[::-1]:
            flown = inprocess.run(scenario, vehicle, allocator, 0, world=world, physics_core=core)
            local[core].append(flown["wall_time_s"])
            with tempfile.TemporaryDirectory() as logs:
                over_link = run_mavlink(
                    scenario, vehicle, allocator, 0, log_dir=Path(logs), world=world,
                    physics_core=core,
                )  # fmt: skip
                remote[core].append(
                    (over_link["wall_time_s"], (Path(logs) / "sitl.log").read_text())
                )
        floor.append(lockstep_floor(vehicle, world, throttles, scenario.hold_pos_ned_m))
        physics_s.append(
            sum(replay(vehicle, world, "compiled", throttles, scenario_name)[0].values())
        )
    sim_time_s, mavlink_sim_time_s = flown["sim_time_s"], over_link["sim_time_s"]
    runs = {
        core: _core_runs(sim_time_s, mavlink_sim_time_s, local[core], remote[core])
        for core in PHYSICS_CORES
    }
    compiled, reference = runs["compiled"], runs["reference"]
    log = min(remote["compiled"], key=lambda run: run[0])[1]
    frame_us, reply_us, stages = _number(_FRAME, log, 1), _number(_FRAME, log, 2), _fc_stages(log)
    hz = vehicle.rates.control_hz
    steps = round(sim_time_s * hz)
    core_speedup = reference["inprocess_wall_s"] / compiled["inprocess_wall_s"]
    floor_frame_us = 1e6 * min(floor) / len(throttles)
    physics_frame_us = 1e6 * min(physics_s) / len(throttles)
    flown_frame_us = 1e6 * compiled["mavlink_wall_s"] / (mavlink_sim_time_s * hz)
    step_us = 1e6 * compiled["inprocess_wall_s"] / steps
    overhead_us = flown_frame_us - step_us  # what the lockstep adds to the in-process step
    ratio = compiled["speed_ratio"]
    median_rtf = compiled["mavlink_median_rtf"]
    return {
        "scenario": scenario_name,
        "allocator": allocator,
        "world": world.name,
        "rounds": rounds,
        "sim_time_s": sim_time_s,
        "mavlink_sim_time_s": mavlink_sim_time_s,
        "physics_core": "compiled",  # the top-level run keys; the reference's under `reference`
        **compiled,
        "inprocess_step_us": round(step_us, 1),
        "mavlink_frame_us": frame_us,
        "mavlink_fc_reply_us": reply_us,
        "critical_path_us": _critical_path(frame_us, reply_us, stages),
        "floor_frame_us": round(floor_frame_us, 1),
        "floor_rtf": round(1e6 / (hz * floor_frame_us), 2),
        "fc_beyond_floor_us": round(flown_frame_us - floor_frame_us, 1),
        "physics_frame_us": round(physics_frame_us, 1),
        "floor_overhead_us": round(floor_frame_us - physics_frame_us, 1),
        "mavlink_overhead_us": round(overhead_us, 1),
        "ratio_at_target_rtf": round(ratio_at_target_rtf(overhead_us, hz), 3),
        "overhead_allowed_us": round(overhead_allowed_us(hz), 1),
        "physics_cpu_us": _number(_PHYSICS_CPU, log, 1),
        "physics_cpu_wait_us": _number(_PHYSICS_CPU, log, 2),
        "fc_cpu_us": _number(_FC_CPU, log, 1),
        "fc_cpu_wait_us": _number(_FC_CPU, log, 2),
        "fc_stages_us": stages,
        "reference": reference,
        "core_speedup": round(core_speedup, 3),
        "target_mavlink_rtf": MIN_MAVLINK_RTF,
        "target_speed_ratio": MIN_SPEED_RATIO,
        "target_core_speedup": MIN_CORE_SPEEDUP,
        "meets_targets": median_rtf >= MIN_MAVLINK_RTF
        and ratio >= MIN_SPEED_RATIO
        and core_speedup >= MIN_CORE_SPEEDUP,
    }


def overhead_allowed_us(hz: float) -> float:
    """The most the lockstep may add to the in-process step when both targets hold: a frame
    at the target real-time factor, less the target ratio of it."""
    return (1.0 - MIN_SPEED_RATIO) * 1e6 / (hz * MIN_MAVLINK_RTF)


def ratio_at_target_rtf(overhead_us: float, hz: float) -> float:
    """The speed ratio a lockstep at the target real-time factor would have if the FC got
    faster and the lockstep kept adding `overhead_us` a frame (as it does to an FC that does
    no work: the floor's overhead over the physics alone)."""
    frame_us = 1e6 / (hz * MIN_MAVLINK_RTF)
    return max(0.0, 1.0 - overhead_us / frame_us)


def _core_runs(
    sim_time_s: float,
    mavlink_sim_time_s: float,
    local: list[float],
    remote: list[tuple[float, str]],
) -> dict[str, float]:
    """One core's walls and real-time factors: fastest, and median."""
    remote_walls = [wall for wall, _ in remote]
    local_rtf = sim_time_s / min(local)
    remote_rtf = mavlink_sim_time_s / min(remote_walls)
    return {
        "inprocess_wall_s": min(local),
        "mavlink_wall_s": min(remote_walls),
        "inprocess_median_wall_s": statistics.median(local),
        "mavlink_median_wall_s": statistics.median(remote_walls),
        "inprocess_rtf": round(local_rtf, 2),
        "mavlink_rtf": round(remote_rtf, 2),
        "mavlink_median_rtf": round(mavlink_sim_time_s / statistics.median(remote_walls), 2),
        "speed_ratio": round(remote_rtf / local_rtf, 3),
    }


_FRAME = re.compile(r"armed: (\d+) us a frame, of which (\d+) us waiting")
_PHYSICS_CPU = re.compile(r"physics on a CPU (\d+) us, waiting for one (\d+) us")
_FC_CPU = re.compile(r"FC on a CPU (\d+) us, waiting for one (\d+) us")


_FC_STAGE_LINE = re.compile(
    r"octo fc: stages per armed frame \(us\): " + ", ".join(rf"{name} (\d+)" for name in FC_STAGES)
)


def _critical_path(
    frame_us: float | None, reply_us: float | None, stages: dict[str, int | None]
) -> dict[str, float | None]:
    """A lockstep frame in series: the physics' turnaround (from the FC's reply to the next
    frame sent), the FC's work before its reply, and the rest of the wait for the reply (the
    two hand-overs through the sockets, the FC's loop, waiting for a CPU). The FC's later work
    overlaps the physics' turnaround."""
    before = [stages[name] for name in FC_STAGES[: FC_STAGES.index("encode") + 1]]
    if frame_us is None or reply_us is None or None in before:
        return dict.fromkeys(("physics_turnaround", "fc_before_reply", "handover"))
    fc_before_reply = float(sum(before))  # ints: None was ruled out above
    return {
        "physics_turnaround": frame_us - reply_us,
        "fc_before_reply": fc_before_reply,
        "handover": reply_us - fc_before_reply,
    }


def _fc_stages(log: str) -> dict[str, int | None]:
    """The FC's µs per armed frame by stage, from its end-of-run line (None where absent)."""
    match = _FC_STAGE_LINE.search(log)
    return {name: int(match.group(i + 1)) if match else None for i, name in enumerate(FC_STAGES)}


def _number(pattern: re.Pattern[str], log: str, group: int) -> float | None:
    """A number from the processes' end-of-run lines (None if absent, e.g. no schedstat)."""
    match = pattern.search(log)
    return float(match.group(group)) if match else None


def format_bench(report: dict[str, Any]) -> str:
    """The human-readable lines of a bench report."""
    verdict = "meets" if report["meets_targets"] else "MISSES"
    reference = report["reference"]
    stages, path = report["fc_stages_us"], report["critical_path_us"]
    stage_text = (
        ", ".join(f"{name} {value}" for name, value in stages.items())
        if all(value is not None for value in stages.values())
        else "not reported"
    )
    return "\n".join(
        [
            f"{report['scenario']} / {report['allocator']} / {report['world']}: "
            f"{report['sim_time_s']} s simulated, fastest of {report['rounds']} alternated runs "
            "(median in brackets)",
            *(
                f"  {name:<9} in-process {core['inprocess_wall_s']:7.3f} s wall "
                f"({core['inprocess_median_wall_s']:.3f}) {core['inprocess_rtf']:6.2f}x; MAVLink "
                f"{core['mavlink_wall_s']:7.3f} s ({core['mavlink_median_wall_s']:.3f}) "
                f"{core['mavlink_rtf']:6.2f}x, median {core['mavlink_median_rtf']:.2f}x "
                f"({core['speed_ratio']:.2f} of in-process)"
                for name, core in (("compiled", report), ("reference", reference))
            ),
            f"  compiled core in-process {report['core_speedup']:.2f}x the reference",
            f"  per control step (compiled): in-process {report['inprocess_step_us']} us; MAVLink "
            f"frame {report['mavlink_frame_us']} us, of which {report['mavlink_fc_reply_us']} us "
            "from sending the frame to the FC's reply",
            f"  in series (us): physics turnaround {path['physics_turnaround']}, FC before "
            f"its reply {path['fc_before_reply']}, hand-overs and the FC's loop "
            f"{path['handover']} (the FC's telemetry overlaps the physics' turnaround)",
            f"  per frame on a CPU / waiting for a CPU: physics {report['physics_cpu_us']} / "
            f"{report['physics_cpu_wait_us']} us, FC {report['fc_cpu_us']} / "
            f"{report['fc_cpu_wait_us']} us (both poll while the other computes)",
            f"  FC stages per armed frame (us): {stage_text}",
            f"  lockstep floor ({FLOOR_CONTENT}): {report['floor_frame_us']} us a frame, "
            f"{report['floor_rtf']:.1f}x real time; the FC adds {report['fc_beyond_floor_us']} "
            "us a frame to it",
            f"  the lockstep adds {report['mavlink_overhead_us']} us a frame to the in-process "
            f"step (to the physics alone, {report['physics_frame_us']} us, the floor adds "
            f"{report['floor_overhead_us']} us); at {report['target_mavlink_rtf']:g}x real "
            f"time that alone would leave {report['ratio_at_target_rtf']:.2f} of in-process "
            f"(both targets need it <= {report['overhead_allowed_us']} us)",
            f"  {verdict} the targets: median >= {report['target_mavlink_rtf']:g}x through "
            f"MAVLink, >= {report['target_speed_ratio']:g} of in-process, compiled >= "
            f"{report['target_core_speedup']:g}x the reference in-process",
        ]
    )
