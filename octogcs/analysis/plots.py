"""PNG figures like the paper's Figures 3, 4 and 6: one panel set per log (needs matplotlib)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .scores import KGF_N
from .series import FlightSeries, LogError

__all__ = ["plot_log"]


def plot_log(series: FlightSeries, out_dir: Path, motor_limit_kgf: float | None) -> Path:
    """Position, attitude, unit tilts (true when logged, else estimated) and unit thrusts over
    time; the thrust limit marked."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise LogError(
            "--plot needs matplotlib: pip install 'octogcs[plot]' (or pip install matplotlib)"
        ) from None
    out_dir.mkdir(parents=True, exist_ok=True)
    t = series.time_s
    flown = series.truth if series.truth is not None else series.estimate
    fig, axes = plt.subplots(4, 1, figsize=(9, 11), sharex=True)
    for k, name in enumerate("xyz"):
        axes[0].plot(t, flown.pos_ned_m[:, k], label=name)
        axes[0].plot(t, series.pos_sp_ned_m[:, k], "--", color=axes[0].lines[-1].get_color())
    axes[0].set_ylabel("position NED (m)")
    for k, name in enumerate(("roll", "pitch", "yaw")):
        axes[1].plot(t, np.degrees(flown.att_rpy_rad[:, k]), label=name)
        axes[1].plot(
            t, np.degrees(series.att_sp_rpy_rad[:, k]), "--", color=axes[1].lines[-1].get_color()
        )
    axes[1].set_ylabel("attitude (deg)")
    for unit in range(4):
        axes[2].plot(t, np.degrees(flown.tilt_rad[:, unit]), label=f"unit {unit + 1}")
    axes[2].set_ylabel("tilt (deg)")
    unit_thrust = (series.motor_thrust_n[:, 0::2] + series.motor_thrust_n[:, 1::2]) / KGF_N
    for unit in range(4):
        axes[3].plot(t, unit_thrust[:, unit], label=f"unit {unit + 1}")
    if motor_limit_kgf is not None:
        axes[3].axhline(2 * motor_limit_kgf, color="red", linestyle=":", label="unit limit")
    axes[3].set_ylabel("unit thrust (kgf)")
    axes[3].set_xlabel("sim time (s)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize="small")
    fig.suptitle(f"{Path(series.file).name}: {series.allocator} / {series.scenario}")
    fig.tight_layout()
    path = out_dir / f"{Path(series.file).stem}.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
