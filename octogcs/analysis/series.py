"""Time series of one recorded flight, read from its MCAP log (finished or not)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..dialect import mavlink
from ..errors import OctoGcsError
from ..recorder.reader import LogFileError, iter_log
from ..recorder.writer import EVENT_TOPIC, LINK_TOPIC
from ..vehicle._rotation import quat_to_euler

__all__ = ["FlightSeries", "LogError", "Track", "load_series"]

Array = NDArray[np.float64]
_STEP = "/mavlink/OCTO_CONTROL_STEP"
_TRUTH = "/mavlink/OCTO_GROUND_TRUTH"
_FALLBACK = mavlink.OCTO_ALLOCATION_FALLBACK
_ALLOCATOR_NAMES = {
    value: entry.name.removeprefix("OCTO_ALLOCATOR_").lower()
    for value, entry in mavlink.enums["OCTO_ALLOCATOR"].items()
    if entry.name.startswith("OCTO_ALLOCATOR_") and entry.name != "OCTO_ALLOCATOR_ENUM_END"
}


class LogError(OctoGcsError, ValueError):
    """A log the analyser cannot use, with a reason a user can act on."""


@dataclass(frozen=True)
class Track:
    """Attitude, position and unit tilts over the control steps, as estimated or as true."""

    att_rpy_rad: Array  # n×3
    att_error_angle_deg: Array  # angle of the rotation from setpoint to attitude
    pos_ned_m: Array  # n×3
    tilt_rad: Array  # n×4


@dataclass
class FlightSeries:
    """Per-control-step arrays (sim time) plus what the log says about the flight."""

    file: str
    time_s: Array  # control step times
    estimate: Track  # the FC's view (OCTO_CONTROL_STEP)
    truth: Track | None  # the simulator's (OCTO_GROUND_TRUTH at the same steps), if logged
    att_sp_rpy_rad: Array  # n×3
    pos_sp_ned_m: Array  # n×3
    motor_thrust_n: Array  # n×8
    motor_saturated: NDArray[np.bool_]  # n×8
    fallback: NDArray[np.bool_]  # the step's allocator fell back (MN's guard, or a unit out)
    alloc_time_us: Array
    profile_phase: NDArray[np.int64]
    allocator: str
    scenario: str
    dropped_messages: int | None
    events: list[dict[str, Any]] = field(default_factory=list)


def load_series(path: Path | str, strict: bool = False) -> FlightSeries:
    """Collect a log's OCTO_CONTROL_STEP stream, its ground truth, profile events and link
    statistics.

    An unfinished log is read up to its damage, or refused there when `strict`; a log whose
    records are not what octogcs writes is refused (LogError, one line saying why).
    """
    steps: list[dict[str, Any]] = []
    truths: dict[int, dict[str, Any]] = {}
    events: list[dict[str, Any]] = []
    dropped: int | None = None
    try:
        for record in iter_log(path, {_STEP, _TRUTH, EVENT_TOPIC, LINK_TOPIC}, strict):
            if record.topic == _STEP:
                steps.append(record.data)
            elif record.topic == _TRUTH:
                truths[int(record.data["time_usec"])] = record.data
            elif record.topic == EVENT_TOPIC:
                events.append(record.data)
            else:
                dropped = int(record.data.get("dropped", 0))
    except (OSError, LogFileError) as exc:
        raise LogError(str(exc)) from exc
    except (TypeError, ValueError) as exc:
        raise LogError(f"{path}: {LINK_TOPIC} is not as octogcs writes it ({exc})") from exc
    if not steps:
        raise LogError(f"{path}: no OCTO_CONTROL_STEP messages: not an octogcs flight log")
    try:
        return _series(str(path), steps, truths, events, dropped)
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise LogError(
            f"{path}: OCTO_CONTROL_STEP or OCTO_GROUND_TRUTH messages are not as octogcs "
            f"writes them ({type(exc).__name__}: {exc}): a foreign log?"
        ) from exc


def _series(
    path: str,
    steps: list[dict[str, Any]],
    truths: dict[int, dict[str, Any]],
    events: list[dict[str, Any]],
    dropped: int | None,
) -> FlightSeries:
    """The steps in time order; with ground truth in the log, only the steps it covers (the FC
    sends both at every step, so the rest are the few a lossy link lost)."""
    if truths:
        steps = [s for s in steps if s["time_usec"] in truths]
        if not steps:
            raise ValueError("no OCTO_GROUND_TRUTH at the times of the steps")
    steps.sort(key=lambda s: s["time_usec"])
    time_s = np.array([s["time_usec"] for s in steps], dtype=float) / 1e6

    def rows(key: str) -> Array:
        return np.array([s[key] for s in steps], dtype=float)

    saturated = np.array([[bool(s["motor_saturated"] >> m & 1) for m in range(8)] for s in steps])
    allocators = [s["allocator"] for s in steps]
    allocator = _ALLOCATOR_NAMES.get(max(set(allocators), key=allocators.count), "unknown")
    return FlightSeries(
        file=path,
        time_s=time_s,
        estimate=_track(steps, steps),
        truth=_track([truths[s["time_usec"]] for s in steps], steps) if truths else None,
        att_sp_rpy_rad=np.array([quat_to_euler(s["q_sp"]) for s in steps]),
        pos_sp_ned_m=rows("pos_sp_ned"),
        motor_thrust_n=rows("motor_thrust"),
        motor_saturated=saturated,
        fallback=np.array([bool(s["flags"] & _FALLBACK) for s in steps]),
        alloc_time_us=rows("alloc_time"),
        profile_phase=np.array([s["profile_phase"] for s in steps], dtype=np.int64),
        allocator=allocator,
        scenario=_scenario_name(events),
        dropped_messages=dropped,
        events=events,
    )


def _track(states: list[dict[str, Any]], steps: list[dict[str, Any]]) -> Track:
    """A track from messages with q, pos_ned and tilt (steps or truths), errors to the steps'
    setpoints."""
    return Track(
        att_rpy_rad=np.array([quat_to_euler(s["q"]) for s in states]),
        att_error_angle_deg=np.array(
            [
                _angle_between_deg(s["q"], step["q_sp"])
                for s, step in zip(states, steps, strict=True)
            ]
        ),
        pos_ned_m=np.array([s["pos_ned"] for s in states], dtype=float),
        tilt_rad=np.array([s["tilt"] for s in states], dtype=float),
    )


def _angle_between_deg(q: list[float], q_sp: list[float]) -> float:
    """Rotation angle between two attitudes (|⟨q, q_sp⟩| = cos(angle / 2))."""
    dot = abs(sum(a * b for a, b in zip(q, q_sp, strict=True)))
    dot /= math.sqrt(sum(a * a for a in q) * sum(b * b for b in q_sp)) or 1.0
    return math.degrees(2.0 * math.acos(min(1.0, dot)))


def _scenario_name(events: list[dict[str, Any]]) -> str:
    """`<axis><amplitude>` from the last profile start event (pitch45, roll35, …)."""
    for event in reversed(events):
        if event.get("kind") == "profile" and event.get("name") == "start":
            fields = event.get("fields", {})
            amplitude = fields.get("amplitude_deg")
            if "axis" in fields and amplitude is not None:
                return f"{fields['axis']}{abs(float(amplitude)):g}"
    return "unknown"
