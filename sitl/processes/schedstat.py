"""This process's CPU time and time spent runnable but waiting for a CPU (Linux schedstat).

The benchmark reports both, as on a shared machine the wait, not the work, is what makes a
two-process lockstep slow.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

__all__ = ["SchedSample", "sched_sample"]

_SCHEDSTAT = Path("/proc/self/schedstat")


@dataclass(frozen=True)
class SchedSample:
    """Cumulative seconds on a CPU and waiting in the run queue."""

    cpu_s: float
    runqueue_s: float

    def __sub__(self, other: SchedSample) -> SchedSample:
        return SchedSample(self.cpu_s - other.cpu_s, self.runqueue_s - other.runqueue_s)


def sched_sample() -> SchedSample | None:
    """Now; None where the kernel does not provide it."""
    try:
        on_cpu_ns, waiting_ns, _ = _SCHEDSTAT.read_text().split()
    except (OSError, ValueError):
        return None
    return SchedSample(int(on_cpu_ns) / 1e9, int(waiting_ns) / 1e9)
