"""The flight panel: each unit's thrust against its limit and its tilt over the last seconds."""

from __future__ import annotations

import math

from rich.text import Text

from ..vehicle import KGF_N, VehicleSnapshot
from .render import sparkline

__all__ = ["FLIGHT_ROWS", "render_flight"]

FLIGHT_ROWS = 5  # a title and one row per unit: the panel shows nothing in less
_ROW_FIXED = 25  # "U1 ", " 3.31 pk 3.40  ", " -63.0": all but the two sparklines
_TILT_SPAN_DEG = 10.0
_SATURATED = 0.999  # of the limit, as the motor bars count it


def render_flight(snap: VehicleSnapshot, width: int) -> Text:
    """`width` columns: per unit, a thrust sparkline on 0..unit limit (red once the peak
    reaches the limit), the latest and peak thrust in kgf, a tilt sparkline and the tilt."""
    trace = snap.unit_trace
    window_s = len(trace.thrust_n[0]) * trace.period_s if trace.thrust_n else 0.0
    limit_n = None if snap.motor_limit_n is None else 2.0 * snap.motor_limit_n
    limit = "?" if limit_n is None else f"{limit_n / KGF_N:.2f}"
    text = Text(f"last {window_s:4.1f} s: unit thrust kgf (limit {limit}), tilt °\n", style="bold")
    if not trace.thrust_n:
        return text.append("no unit data yet\n", style="dim")
    sparks = max(2, width - _ROW_FIXED)
    thrust_cells, tilt_cells = sparks * 3 // 5, sparks - sparks * 3 // 5
    for unit, (thrust_n, tilt_rad) in enumerate(zip(trace.thrust_n, trace.tilt_rad, strict=True)):
        peak_n = max(thrust_n)
        full_n = limit_n or peak_n or 1.0
        hot = limit_n is not None and peak_n >= _SATURATED * limit_n
        thrust = sparkline(thrust_n, thrust_cells, 0.0, scale=(0.0, full_n))
        tilt = sparkline([math.degrees(a) for a in tilt_rad], tilt_cells, _TILT_SPAN_DEG)
        text.append(f"U{unit + 1} ")
        text.append(thrust, style="bold red" if hot else "green")
        text.append(f" {thrust_n[-1] / KGF_N:4.2f} pk {peak_n / KGF_N:4.2f}  ")
        text.append(tilt, style="cyan")
        text.append(f" {math.degrees(tilt_rad[-1]):6.1f}\n")
    return text
