"""`octo bench sitl`: pitch45 in-process and through MAVLink lockstep, timed in one run.

The per-frame numbers are the fastest MAVLink run's own end-of-run lines (physics and FC).
"""

from __future__ import annotations

import re
import statistics
import tempfile
from pathlib import Path
from typing import Any

from ..runs import inprocess
from ..runs.lockstep import run_mavlink
from ..runs.scenarios import get_scenario
from ..vehicle_file import load_vehicle

__all__ = ["DEFAULT_ROUNDS", "MIN_MAVLINK_RTF", "MIN_SPEED_RATIO", "bench_sitl", "format_bench"]

MIN_MAVLINK_RTF = 10.0
"""Target: sim seconds per wall second through MAVLink lockstep."""
MIN_SPEED_RATIO = 0.6
"""Target: the MAVLink run's speed as a fraction of the in-process run's."""


DEFAULT_ROUNDS = 5
"""Each run is repeated this often, alternating; the fastest counts (as timeit's repeat=5)."""


def bench_sitl(
    allocator: str = "fd", scenario_name: str = "pitch45", rounds: int = DEFAULT_ROUNDS
) -> dict[str, Any]:
    """Both runs of the scenario with the same seed, alternated `rounds` times; the fastest
    of each counts (as timeit's minimum: the least disturbed by other load), the median is shown."""
    if rounds < 1:
        raise ValueError(f"--rounds must be at least 1, got {rounds}")
    scenario, vehicle = get_scenario(scenario_name), load_vehicle()
    local_walls: list[float] = []
    remote: list[tuple[float, str]] = []  # wall time and the processes' log, per run
    for _ in range(rounds):
        local = inprocess.run(scenario, vehicle, allocator, seed=0)
        local_walls.append(local["wall_time_s"])
        with tempfile.TemporaryDirectory() as logs:
            flown = run_mavlink(scenario, vehicle, allocator, seed=0, log_dir=Path(logs))
            remote.append((flown["wall_time_s"], (Path(logs) / "sitl.log").read_text()))
    sim_time_s = local["sim_time_s"]
    remote_wall, log = min(remote, key=lambda run: run[0])
    local_rtf = sim_time_s / min(local_walls)
    remote_rtf = flown["sim_time_s"] / remote_wall
    ratio = remote_rtf / local_rtf
    steps = round(sim_time_s * vehicle.rates.control_hz)
    return {
        "scenario": scenario_name,
        "allocator": allocator,
        "rounds": rounds,
        "sim_time_s": sim_time_s,
        "inprocess_wall_s": min(local_walls),
        "mavlink_wall_s": remote_wall,
        "inprocess_median_wall_s": statistics.median(local_walls),
        "mavlink_median_wall_s": statistics.median(wall for wall, _ in remote),
        "mavlink_sim_time_s": flown["sim_time_s"],
        "inprocess_rtf": round(local_rtf, 2),
        "mavlink_rtf": round(remote_rtf, 2),
        "speed_ratio": round(ratio, 3),
        "inprocess_step_us": round(1e6 * min(local_walls) / steps, 1),
        "mavlink_frame_us": _number(_FRAME, log, 1),
        "mavlink_fc_reply_us": _number(_FRAME, log, 2),
        "physics_cpu_us": _number(_PHYSICS_CPU, log, 1),
        "physics_cpu_wait_us": _number(_PHYSICS_CPU, log, 2),
        "fc_cpu_us": _number(_FC_CPU, log, 1),
        "fc_cpu_wait_us": _number(_FC_CPU, log, 2),
        "target_mavlink_rtf": MIN_MAVLINK_RTF,
        "target_speed_ratio": MIN_SPEED_RATIO,
        "meets_targets": remote_rtf >= MIN_MAVLINK_RTF and ratio >= MIN_SPEED_RATIO,
    }


_FRAME = re.compile(r"armed: (\d+) us a frame, of which (\d+) us waiting")
_PHYSICS_CPU = re.compile(r"physics on a CPU (\d+) us, waiting for one (\d+) us")
_FC_CPU = re.compile(r"FC on a CPU (\d+) us, waiting for one (\d+) us")


def _number(pattern: re.Pattern[str], log: str, group: int) -> float | None:
    """A number from the processes' end-of-run lines (None if absent, e.g. no schedstat)."""
    match = pattern.search(log)
    return float(match.group(group)) if match else None


def format_bench(report: dict[str, Any]) -> str:
    """The human-readable lines of a bench report."""
    verdict = "meets" if report["meets_targets"] else "MISSES"
    return "\n".join(
        [
            f"{report['scenario']} / {report['allocator']}: {report['sim_time_s']} s simulated, "
            f"fastest of {report['rounds']} alternated runs (median in brackets)",
            f"  in-process  {report['inprocess_wall_s']:8.3f} s wall "
            f"({report['inprocess_median_wall_s']:.3f})  {report['inprocess_rtf']:6.2f}x real time",
            f"  MAVLink     {report['mavlink_wall_s']:8.3f} s wall "
            f"({report['mavlink_median_wall_s']:.3f})  {report['mavlink_rtf']:6.2f}x real time  "
            f"({report['speed_ratio']:.2f} of in-process)",
            f"  per control step: in-process {report['inprocess_step_us']} us; MAVLink frame "
            f"{report['mavlink_frame_us']} us, of which {report['mavlink_fc_reply_us']} us "
            "from sending the frame to the FC's reply",
            f"  per frame on a CPU / waiting for a CPU: physics {report['physics_cpu_us']} / "
            f"{report['physics_cpu_wait_us']} us, FC {report['fc_cpu_us']} / "
            f"{report['fc_cpu_wait_us']} us (both poll while the other computes)",
            f"  {verdict} the targets: >= {report['target_mavlink_rtf']:g}x through MAVLink, "
            f">= {report['target_speed_ratio']:g} of in-process",
        ]
    )
