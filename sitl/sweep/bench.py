"""`octo bench sweep`: the shipped bench spec flown on one local worker, then on two, round
after round in one run (the fastest of each counts); the speed-up is what a second core buys
a campaign. The load average and the CPU share the flights got (their CPU time over workers ×
wall time) are reported with it: on a shared host they bound the speed-up."""

from __future__ import annotations

import io
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from .executors import campaign_executor
from .progress import Progress
from .runner import run_sweep
from .spec import load_spec
from .store import ResultStore

__all__ = ["BENCH_SPEC", "TARGET_SPEEDUP", "bench_sweep", "format_sweep_bench"]

BENCH_SPEC = "bench"
TARGET_SPEEDUP = 1.8
"""Two workers must fly the spec at least this much faster than one (issue 18)."""


def _quiet(total: int, skipped: int) -> Progress:
    return Progress(total, skipped, io.StringIO())


def bench_sweep(rounds: int = 2, worker_counts: tuple[int, ...] = (1, 2)) -> dict[str, Any]:
    """Fastest wall time of the whole bench sweep per worker count, pool start-up included."""
    spec = load_spec(BENCH_SPEC)
    wall_s: dict[int, float] = {}
    cpu_share: dict[int, float] = {}
    tasks = 0
    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="octo-bench-sweep-") as scratch:
        for round_index in range(rounds):
            for workers in worker_counts:
                out_dir = Path(scratch) / f"{round_index}-{workers}"
                started = time.perf_counter()
                with campaign_executor(workers=workers) as executor:
                    outcome = run_sweep(spec, out_dir, executor, progress=_quiet)
                elapsed_s = time.perf_counter() - started
                if elapsed_s <= wall_s.get(workers, elapsed_s):
                    wall_s[workers] = elapsed_s
                    cpu_s = sum(ResultStore(out_dir).table(columns=["cpu_s"])["cpu_s"].to_pylist())
                    cpu_share[workers] = cpu_s / (workers * elapsed_s)
                tasks = outcome.flown
                if outcome.errors:
                    raise RuntimeError(f"{outcome.errors} bench flights failed to run")
    first, last = worker_counts[0], worker_counts[-1]
    return {
        "spec": spec.source,
        "tasks": tasks,
        "rounds": rounds,
        "cpu_count": os.cpu_count(),
        "load_average_1min": [round(load_before, 2), round(os.getloadavg()[0], 2)],
        "wall_s": {str(n): round(t, 3) for n, t in wall_s.items()},
        "tasks_per_s": {str(n): round(tasks / t, 4) for n, t in wall_s.items()},
        "cpu_share": {str(n): round(share, 3) for n, share in cpu_share.items()},
        "speedup": round(wall_s[first] / wall_s[last], 3),
        "target_speedup": TARGET_SPEEDUP,
    }


def format_sweep_bench(result: dict[str, Any]) -> str:
    """A few lines for a terminal."""
    before, after = result["load_average_1min"]
    lines = [
        f"{result['tasks']} tasks of {result['spec']}, fastest of {result['rounds']} rounds; "
        f"load average {before:.2f} → {after:.2f} on {result['cpu_count']} CPUs"
    ]
    for workers, wall_s in result["wall_s"].items():
        rate = result["tasks_per_s"][workers]
        share = result["cpu_share"][workers]
        lines.append(
            f"  {workers} worker(s): {wall_s:8.2f} s  {rate:.3f} task/s  "
            f"{share:.0%} of their cores flying"
        )
    verdict = "meets" if result["speedup"] >= result["target_speedup"] else "misses"
    lines.append(f"  speed-up {result['speedup']:.2f}x ({verdict} the {TARGET_SPEEDUP}x target)")
    return "\n".join(lines)
