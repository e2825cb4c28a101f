"""`octo bench alloc`: the paper's Table 1 here — per-call allocator time and thrust quality."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from firmware_model import ALLOCATORS, AllocationInput, Effectiveness, Vehicle, make_allocator
from firmware_model.rotation import Vec

from ..runs import inprocess
from ..runs.scenarios import get_scenario
from ..runs.step import StepSample

__all__ = [
    "PAPER_MS",
    "TARGETS",
    "RecordedCall",
    "bench_alloc",
    "format_alloc_table",
    "record",
    "recorded_call",
]

PAPER_MS = {"fd": 0.1, "ns": 5.22, "mm": 9.43, "mn": 0.12}
"""Table 1 of the paper (MATLAB, i7 desktop); FD is given as "< 0.1 ms"."""

TARGETS = {"mmx": 10.0, "mm": 25.0, "ns": 25.0, "mn": 3.0}
"""Largest allowed ratio of mean call time to FD's on this machine (issues 3 and 4)."""

ABSOLUTE_TARGET_US = 100.0
_RECORD_ALLOCATOR = "mmx"  # the recording flight must not diverge, so it cannot be FD's


@dataclass(frozen=True)
class RecordedCall:
    """One control step's allocator input, as the FC made it during the recorded flight."""

    u_d: Vec
    inp: AllocationInput


def recorded_call(sample: StepSample, unit_limit_n: float) -> RecordedCall:
    """The allocator call a control step made."""
    inp = AllocationInput(sample.time_s, sample.tilt_rad, sample.thrust_sp_n, unit_limit_n)
    return RecordedCall(sample.u_d, inp)


def record(vehicle: Vehicle, scenario_name: str = "pitch45", seed: int = 0) -> list[RecordedCall]:
    """Every allocator call of one in-process flight of the scenario, in order."""
    calls: list[RecordedCall] = []
    unit_limit_n = vehicle.unit_limit_n

    def keep(sample: StepSample) -> None:
        calls.append(recorded_call(sample, unit_limit_n))

    inprocess.run(get_scenario(scenario_name), vehicle, _RECORD_ALLOCATOR, seed, keep)
    return calls


def bench_alloc(vehicle: Vehicle, calls: list[RecordedCall], rounds: int = 3) -> dict[str, Any]:
    """Time every registered allocator on the same calls, interleaved round by round."""
    eff = Effectiveness.from_geometry(vehicle.geometry)
    names = list(ALLOCATORS)
    times: dict[str, list[float]] = {name: [] for name in names}
    peaks: dict[str, Vec] = {}
    for _ in range(rounds):
        for name in names:
            allocator = make_allocator(name, eff, vehicle)
            peak = np.empty(len(calls))
            clock = time.perf_counter_ns
            for k, call in enumerate(calls):
                start = clock()
                result = allocator.allocate(call.u_d, call.inp)
                times[name].append((clock() - start) / 1000.0)
                peak[k] = result.thrust_n.max()
            peaks[name] = peak
    fd_mean = float(np.mean(times["fd"]))
    rows = {}
    for name in names:
        t = np.array(times[name])
        quality = peaks[name] / peaks["mmx"]
        mean = float(t.mean())
        ratio = mean / fd_mean
        rows[name] = {
            "mean_us": round(mean, 2),
            "p50_us": round(float(np.percentile(t, 50)), 2),
            "p99_us": round(float(np.percentile(t, 99)), 2),
            "ratio_to_fd": round(ratio, 2),
            "paper_ratio_to_fd": (
                round(PAPER_MS[name] / PAPER_MS["fd"], 1) if name in PAPER_MS else None
            ),
            "peak_vs_mmx_mean": round(float(quality.mean()), 4),
            "peak_vs_mmx_worst": round(float(quality.max()), 4),
            "target_ratio": TARGETS.get(name),
            "meets_target": bool(
                mean < ABSOLUTE_TARGET_US and (name not in TARGETS or ratio <= TARGETS[name])
            ),
        }
    return {
        "wrenches": len(calls),
        "rounds": rounds,
        "source": f"pitch45 flown with {_RECORD_ALLOCATOR}, seed 0",
        "absolute_target_us": ABSOLUTE_TARGET_US,
        "allocators": rows,
    }


def format_alloc_table(result: dict[str, Any]) -> str:
    """A plain-text table of `bench_alloc`'s result, paper ratios beside ours."""
    header = (
        f"{'alloc':<6}{'mean µs':>9}{'p50 µs':>9}{'p99 µs':>9}{'×FD':>8}{'paper ×FD':>11}"
        f"{'target':>8}{'peak/MMX mean':>15}{'worst':>8}  ok"
    )
    lines = [
        f"{result['wrenches']} allocator calls from {result['source']}, "
        f"{result['rounds']} interleaved rounds; every allocator < "
        f"{result['absolute_target_us']:.0f} µs mean",
        header,
    ]
    for name, row in result["allocators"].items():
        paper = row["paper_ratio_to_fd"]
        target = row["target_ratio"]
        lines.append(
            f"{name:<6}{row['mean_us']:>9.1f}{row['p50_us']:>9.1f}{row['p99_us']:>9.1f}"
            f"{row['ratio_to_fd']:>8.2f}{'≥' + format(paper, 'g') if paper else '-':>11}"
            f"{'≤' + format(target, 'g') if target else '-':>8}"
            f"{row['peak_vs_mmx_mean']:>15.4f}{row['peak_vs_mmx_worst']:>8.4f}"
            f"  {'yes' if row['meets_target'] else 'NO'}"
        )
    lines.append("paper ×FD: Table 1 over FD's '< 0.1 ms', so each is a lower bound")
    return "\n".join(lines)
