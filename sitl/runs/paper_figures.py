"""The paper's Figures 3, 4 and 6 from the sweep: FD beside MN, position, attitude, unit thrust
and tilt over time, from the median seed (PNG, matplotlib as `octogcs analyze --plot`)."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from firmware_model import KGF_N, UNIT_COUNT

from .seeded import SeededFlight

__all__ = ["median_seed", "plot_median_seeds"]

COMPARED = ("fd", "mn")


def median_seed(flights: Sequence[SeededFlight]) -> int:
    """The seed whose flight has the median attitude RMSE (the lower median of an even count)."""
    by_error = {f.key.seed: float(np.linalg.norm(f.scores["att_rmse_deg"])) for f in flights}
    middle = statistics.median_low(by_error.values())
    return min(seed for seed, error in by_error.items() if error == middle)


def plot_median_seeds(flights: Sequence[SeededFlight], out_dir: Path) -> list[Path]:
    """One figure per world, control and scenario flown with both FD and MN; MN's median seed
    picks the seed of both columns. Returns the files written (none without matplotlib)."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return []
    groups: dict[tuple[str, str, str], dict[str, list[SeededFlight]]] = {}
    for flight in flights:
        key = flight.key
        if key.allocator in COMPARED:
            group = groups.setdefault((key.world, key.control, key.scenario), {})
            group.setdefault(key.allocator, []).append(flight)
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for (world, control, scenario), by_allocator in sorted(groups.items()):
        if set(by_allocator) != set(COMPARED):
            continue
        seed = median_seed(by_allocator["mn"])
        fig, axes = plt.subplots(4, 2, figsize=(13, 11), sharex=True, sharey="row")
        for column, allocator in enumerate(COMPARED):
            flight = next(f for f in by_allocator[allocator] if f.key.seed == seed)
            _panels(axes[:, column], flight)
        fig.suptitle(f"{scenario}, world {world}, control {control}, median seed {seed}")
        fig.tight_layout()
        path = out_dir / f"{world}-{control}-{scenario}.png"
        fig.savefig(path, dpi=80)
        plt.close(fig)
        written.append(path)
    return written


def _panels(axes: Sequence[Any], flight: SeededFlight) -> None:
    """One column: position, attitude (dashed: setpoints), tilt and unit thrust (dotted: the
    unit limit), as the FC saw them."""
    trace, key = flight.trace, flight.key
    t = trace.time_s
    pos, att, tilt, thrust = axes
    for k, name in enumerate("xyz"):
        (line,) = pos.plot(t, trace.pos_ned_m[:, k], label=name)
        pos.plot(t, trace.pos_sp_ned_m[:, k], "--", color=line.get_color())
    for k, name in enumerate(("roll", "pitch", "yaw")):
        (line,) = att.plot(t, np.degrees(trace.att_rpy_rad[:, k]), label=name)
        att.plot(t, np.degrees(trace.att_sp_rpy_rad[:, k]), "--", color=line.get_color())
    for unit in range(UNIT_COUNT):
        tilt.plot(t, np.degrees(trace.tilt_rad[:, unit]), label=f"unit {unit + 1}")
        thrust.plot(t, trace.unit_thrust_n[:, unit] / KGF_N, label=f"unit {unit + 1}")
    limit_kgf = 2 * flight.scores["motor_limit_kgf"]
    thrust.axhline(limit_kgf, color="red", linestyle=":", label="unit limit")
    pos.set_title(f"{key.allocator.upper()}" + (" (diverged)" if flight.scores["diverged"] else ""))
    labels = ("position NED (m)", "attitude (deg)", "tilt (deg)", "unit thrust (kgf)")
    for ax, label in zip(axes, labels, strict=True):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize="small")
    thrust.set_xlabel("time into the flight (s)")
