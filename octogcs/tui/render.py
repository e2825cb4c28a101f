"""Pure renderers: a VehicleSnapshot and LinkStats in, Rich Text out (no I/O, no widgets)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from rich.text import Text

from ..dialect import mavlink
from ..link import LinkState, LinkStats
from ..vehicle import KGF_N, LogLine, VehicleSnapshot

__all__ = [
    "bar",
    "render_attitude",
    "render_log_line",
    "render_motors",
    "render_position",
    "render_profile",
    "render_status",
    "render_units",
    "sparkline",
]

_BLOCKS = "▁▂▃▄▅▆▇█"
_ATT_SPAN_DEG = 2.0  # sparkline scales are never finer than this
_POS_SPAN_M = 0.2
_LINK_STYLE = {
    LinkState.CONNECTED: "bold green",
    LinkState.WAITING: "yellow",
    LinkState.CONNECTING: "yellow",
    LinkState.LOST: "bold red",
}
_LINK_LABEL = {LinkState.LOST: "LINK LOST"}
_SEVERITY_STYLE = ("bold red", "bold red", "bold red", "red", "yellow", "cyan", "white", "dim")


def sparkline(
    values: Sequence[float],
    width: int,
    min_span: float,
    scale: tuple[float, float] | None = None,
) -> str:
    """All of `values` (oldest first) averaged into `width` cells of block characters.

    The scale is the values' own range but never narrower than `min_span`, so sensor noise
    stays flat instead of filling the cells; or the fixed (low, high) `scale` (a limit).
    """
    finite = [v for v in values if math.isfinite(v)]
    if not finite:
        return " " * width
    cells = min(width, len(finite))
    size = len(finite) / cells
    means = [
        sum(chunk) / len(chunk)
        for chunk in (finite[round(i * size) : round((i + 1) * size)] for i in range(cells))
        if chunk
    ]
    if scale is None:
        low, high = min(means), max(means)
        middle, span = (low + high) / 2.0, max(high - low, min_span)
        low = middle - span / 2.0
    else:
        low, span = scale[0], scale[1] - scale[0]
    chars = [_BLOCKS[max(0, min(7, int((v - low) / span * 7.999)))] for v in means]
    return "".join(chars).rjust(width)


def bar(value: float, full: float, width: int, mark: float | None = None) -> str:
    """A horizontal bar of `width` cells for value/full, with '│' at `mark` when given."""
    filled = 0 if full <= 0 else max(0, min(width, round(value / full * width)))
    cells = ["█"] * filled + ["░"] * (width - filled)
    if mark is not None and full > 0:
        cells[max(0, min(width - 1, round(mark / full * width) - 1))] = "│"
    return "".join(cells)


def _deg(value: float | None) -> str:
    return "    -" if value is None else f"{math.degrees(value):6.1f}"


def render_status(link: LinkStats, snap: VehicleSnapshot, recording: str | None) -> Text:
    """Two lines: the link, then the vehicle's mode, arming, state and allocator."""
    text = Text()
    state = link.state
    label = _LINK_LABEL.get(state, state.value.upper())
    text.append(f"● {label:<10}", style=_LINK_STYLE[state])
    age = "-" if link.heartbeat_age_s is None else f"{link.heartbeat_age_s:.1f}s"
    text.append(f" hb {age:>5}  {link.rate_hz:5.0f} msg/s  drops {link.dropped}")
    if link.rejected:
        text.append(f"  unsigned/bad {link.rejected}", style="bold red")
    if recording:
        text.append(f"  REC {recording}", style="bold red")
    text.append("\n")
    status = snap.status
    text.append(f"{status.mode:<9}", style="bold")
    text.append(
        " ARMED " if status.armed else " disarmed ", style="bold red" if status.armed else "green"
    )
    text.append(f"{status.system_status:<9} {status.landed:<10}")
    alloc = snap.allocation
    if alloc.allocator:
        time_us = "" if alloc.alloc_time_us is None else f" {alloc.alloc_time_us:5.0f} µs"
        text.append(f" alloc {alloc.allocator}", style="bold cyan")
        if alloc.fallback_active:
            text.append(" FALLBACK", style="bold black on yellow")
        text.append(time_us, style="bold cyan")
    return text


def render_attitude(snap: VehicleSnapshot, spark_width: int = 14) -> Text:
    """Roll, pitch, yaw: actual, setpoint, error (degrees), sparkline of the actual."""
    att = snap.attitude
    text = Text("axis    act     sp    err\n", style="bold")
    rows = (
        ("roll", att.roll_rad, att.roll_sp_rad),
        ("pitch", att.pitch_rad, att.pitch_sp_rad),
        ("yaw", att.yaw_rad, att.yaw_sp_rad),
    )
    for name, actual, setpoint in rows:
        error = (
            None
            if setpoint is None
            else math.atan2(math.sin(setpoint - actual), math.cos(setpoint - actual))
        )
        big = error is not None and abs(math.degrees(error)) > 5.0
        text.append(f"{name:<5}{_deg(actual)} {_deg(setpoint)} ")
        text.append(_deg(error), style="bold red" if big else "")
        history = snap.history.get(name, ())
        text.append(f" {sparkline(history, spark_width, _ATT_SPAN_DEG)}\n", style="cyan")
    return text


def render_position(snap: VehicleSnapshot, spark_width: int = 14) -> Text:
    """North, east, down: actual, setpoint, error (metres), sparkline of the actual."""
    pos = snap.position
    text = Text("NED m   act     sp    err\n", style="bold")
    for i, (name, key) in enumerate((("north", "x"), ("east", "y"), ("down", "z"))):
        actual = pos.pos_ned_m[i]
        setpoint = None if pos.pos_sp_ned_m is None else pos.pos_sp_ned_m[i]
        sp_text = "    -" if setpoint is None else f"{setpoint:6.2f}"
        err_text = "    -" if setpoint is None else f"{setpoint - actual:6.2f}"
        text.append(f"{name:<5}{actual:6.2f} {sp_text} {err_text}")
        history = snap.history.get(key, ())
        text.append(f" {sparkline(history, spark_width, _POS_SPAN_M)}\n", style="cyan")
    return text


def render_motors(snap: VehicleSnapshot, width: int = 16) -> Text:
    """Eight thrust bars in kgf, the limit marked '│', saturated motors in red."""
    alloc = snap.allocation
    limit_n = snap.motor_limit_n
    text = Text()
    limit_text = "?" if limit_n is None else f"{limit_n / KGF_N:.2f}"
    text.append(f"motors kgf (limit {limit_text})\n", style="bold")
    if alloc.motor_thrust_n:
        values_n = list(alloc.motor_thrust_n)
        full = (limit_n or max(values_n) or 1.0) * 1.15
        for motor, thrust in enumerate(values_n):
            saturated = motor < len(alloc.motor_saturated) and alloc.motor_saturated[motor]
            style = "bold red" if saturated else "green"
            text.append(f"M{motor + 1} ")
            text.append(bar(thrust, full, width, limit_n), style=style)
            text.append(f" {thrust / KGF_N:4.2f}\n", style=style)
    elif alloc.throttle:
        for motor, throttle in enumerate(alloc.throttle):
            text.append(f"M{motor + 1} {bar(throttle, 1.0, width)} {throttle:4.2f}\n")
    else:
        text.append("no motor data yet\n", style="dim")
    return text


def render_units(snap: VehicleSnapshot) -> Text:
    """The four unit tilts: desired and measured (degrees)."""
    alloc = snap.allocation
    text = Text("unit tilt  desired measured\n", style="bold")
    if not alloc.tilt_rad:
        return text.append("no unit data yet\n", style="dim")
    for unit, measured in enumerate(alloc.tilt_rad):
        desired = alloc.tilt_sp_rad[unit] if unit < len(alloc.tilt_sp_rad) else None
        text.append(f"U{unit + 1}        {_deg(desired)}   {_deg(measured)}\n")
    if alloc.flags & mavlink.OCTO_ALLOCATION_UNIT_OUT:
        text.append("UNIT OUT: flying on three\n", style="bold red")
    return text


def render_profile(snap: VehicleSnapshot, width: int = 16) -> Text:
    """The profile's phase and progress."""
    prof = snap.profile
    phase = snap.allocation.profile_phase or prof.result
    text = Text("profile ", style="bold")
    text.append(f"{phase:<10} {bar(prof.progress_pct, 100.0, width)} {prof.progress_pct:3d}%")
    return text


def render_log_line(line: LogLine) -> Text:
    """One STATUSTEXT line, coloured by severity."""
    return Text(line.text, style=_SEVERITY_STYLE[min(max(line.severity, 0), 7)])
