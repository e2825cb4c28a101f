"""The sweep report's PNGs: success rate with Wilson 95 % bars per allocator along one axis,
and the distributions of peak unit thrust and attitude error (matplotlib, Agg)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import SitlError

if TYPE_CHECKING:
    from .report import AxisRates

__all__ = ["plot_distributions", "plot_rates"]


def _pyplot() -> Any:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise SitlError(
            "octo sweep report draws with matplotlib: pip install 'octogcs[plot]'"
        ) from None
    return plt


def plot_rates(table: AxisRates, axis_title: str, labels: Sequence[str], out_dir: Path) -> Path:
    """Success rate against the axis's values (evenly spaced, labelled), one line per
    allocator, its Wilson interval as error bars."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    count = max(len(table.rates), 1)
    for index, (allocator, by_value) in enumerate(table.rates.items()):
        shift = 0.3 * (index - (count - 1) / 2) / count  # bars of allocators side by side
        xs, ys, lows, highs = [], [], [], []
        for position, value in enumerate(table.values):
            if value in by_value:
                rate = by_value[value]
                low, high = rate.interval
                xs.append(position + shift)
                ys.append(rate.value)
                lows.append(rate.value - low)
                highs.append(high - rate.value)
        ax.errorbar(xs, ys, yerr=[lows, highs], marker="o", capsize=3, label=allocator)
    ax.axhline(0.95, color="grey", linestyle=":", linewidth=1)
    ax.set_xticks(range(len(labels)), labels)
    ax.set_ylim(-0.05, 1.05)
    ax.set_xlabel(axis_title)
    ax.set_ylabel("success rate (Wilson 95 %)")
    ax.set_title(f"{table.scenario}: success by {axis_title}")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path = out_dir / f"{table.scenario}-success-{table.axis}.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def plot_distributions(rows: Sequence[dict[str, Any]], scenario: str, out_dir: Path) -> Path:
    """Box plots per allocator of the peak unit thrust and the largest attitude error."""
    plt = _pyplot()
    ours = [row for row in rows if row["scenario"] == scenario]
    allocators = sorted({row["allocator"] for row in ours})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, column, title in (
        (axes[0], "peak_unit_thrust_kgf", "peak unit thrust (kgf)"),
        (axes[1], "att_max_err_deg", "max attitude error (°)"),
    ):
        data = [[r[column] for r in ours if r["allocator"] == a] for a in allocators]
        ax.boxplot(data, tick_labels=allocators)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
    fig.suptitle(f"{scenario}: distributions over every flight")
    fig.tight_layout()
    path = out_dir / f"{scenario}-distributions.png"
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path
