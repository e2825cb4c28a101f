"""Flight modes on the wire: PX4's custom-mode encoding (main << 16 | sub << 24) as MAVSDK
decodes it, the standard modes, AVAILABLE_MODES and HEARTBEAT's base mode."""

from __future__ import annotations

from ...link import mavlink
from ..topics.modes import FlightMode

__all__ = [
    "available_modes",
    "base_mode_flags",
    "mode_from_custom",
    "mode_from_standard",
]

_NAMES = {  # the names QGC's PX4 plugin shows
    FlightMode.POSCTL: "Position",
    FlightMode.TAKEOFF: "Takeoff",
    FlightMode.LOITER: "Hold",
    FlightMode.MISSION: "Mission",
    FlightMode.RTL: "Return",
    FlightMode.LAND: "Land",
    FlightMode.OFFBOARD: "Offboard",
}


def mode_from_standard(standard_mode: int) -> FlightMode | None:
    """The mode MAV_CMD_DO_SET_STANDARD_MODE asks for (None: not flown here)."""
    if standard_mode == mavlink.MAV_STANDARD_MODE_NON_STANDARD:
        return None
    return next((mode for mode in FlightMode if mode.standard_mode == standard_mode), None)


def available_modes(index: int) -> list[object]:
    """AVAILABLE_MODES of mode `index` (from 1; 0: every mode), as REQUEST_MESSAGE asks;
    empty for an index past the last."""
    modes = list(FlightMode)
    chosen = range(1, len(modes) + 1) if index == 0 else [index] if 1 <= index <= len(modes) else []
    return [
        mavlink.MAVLink_available_modes_message(
            len(modes),
            i,
            modes[i - 1].standard_mode,
            modes[i - 1].custom_mode,
            0,
            _NAMES[modes[i - 1]].encode(),
        )
        for i in chosen
    ]


def mode_from_custom(main: int, sub: int) -> FlightMode | None:
    """The mode DO_SET_MODE asks for (sub 0 of AUTO means LOITER, as in PX4)."""
    if main == 4 and sub == 0:
        sub = 3
    for mode in FlightMode:
        if mode.value == (main, sub):
            return mode
    return None


def base_mode_flags(mode: FlightMode, armed: bool) -> int:
    """HEARTBEAT.base_mode as PX4 fills it."""
    flags = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mavlink.MAV_MODE_FLAG_STABILIZE_ENABLED
    flags |= mavlink.MAV_MODE_FLAG_GUIDED_ENABLED
    if mode.is_auto:
        flags |= mavlink.MAV_MODE_FLAG_AUTO_ENABLED
    if mode is FlightMode.POSCTL:
        flags |= mavlink.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
    if armed:
        flags |= mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    return flags
