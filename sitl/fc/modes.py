"""Flight modes in PX4's custom-mode encoding (main << 16 | sub << 24), as MAVSDK decodes them."""

from __future__ import annotations

import enum

from ..link import mavlink

__all__ = [
    "FlightMode",
    "available_modes",
    "base_mode_flags",
    "current_mode",
    "mode_from_custom",
    "mode_from_standard",
]


class FlightMode(enum.Enum):
    """The modes this FC flies, valued (main mode, sub mode) as in PX4."""

    POSCTL = (3, 0)  # hold the position where the mode was entered
    TAKEOFF = (4, 2)  # AUTO.TAKEOFF: climb to MIS_TAKEOFF_ALT, then LOITER
    LOITER = (4, 3)  # AUTO.LOITER: hold
    MISSION = (4, 4)  # AUTO.MISSION: fly the uploaded mission (mission.py)
    RTL = (4, 5)  # AUTO.RTL: climb to RTL_RETURN_ALT, return above home, land
    LAND = (4, 6)  # AUTO.LAND: descend at MPC_LAND_SPEED, disarm on touchdown
    OFFBOARD = (6, 0)  # follow SET_POSITION_TARGET_LOCAL_NED / SET_ATTITUDE_TARGET

    @property
    def custom_mode(self) -> int:
        """HEARTBEAT.custom_mode."""
        main, sub = self.value
        return main << 16 | sub << 24


_STANDARD = {  # as PX4 maps its modes (the rest are NON_STANDARD)
    FlightMode.POSCTL: mavlink.MAV_STANDARD_MODE_POSITION_HOLD,
    FlightMode.TAKEOFF: mavlink.MAV_STANDARD_MODE_TAKEOFF,
    FlightMode.MISSION: mavlink.MAV_STANDARD_MODE_MISSION,
    FlightMode.RTL: mavlink.MAV_STANDARD_MODE_SAFE_RECOVERY,
    FlightMode.LAND: mavlink.MAV_STANDARD_MODE_LAND,
}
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
    return next((mode for mode, std in _STANDARD.items() if std == standard_mode), None)


def available_modes(index: int) -> list[object]:
    """AVAILABLE_MODES of mode `index` (from 1; 0: every mode), as REQUEST_MESSAGE asks;
    empty for an index past the last."""
    modes = list(FlightMode)
    chosen = range(1, len(modes) + 1) if index == 0 else [index] if 1 <= index <= len(modes) else []
    return [
        mavlink.MAVLink_available_modes_message(
            len(modes),
            i,
            _STANDARD.get(modes[i - 1], mavlink.MAV_STANDARD_MODE_NON_STANDARD),
            modes[i - 1].custom_mode,
            0,
            _NAMES[modes[i - 1]].encode(),
        )
        for i in chosen
    ]


def current_mode(mode: FlightMode, intended: FlightMode) -> object:
    """CURRENT_MODE: the mode flown and the one the user last asked for."""
    standard = _STANDARD.get(mode, mavlink.MAV_STANDARD_MODE_NON_STANDARD)
    return mavlink.MAVLink_current_mode_message(standard, mode.custom_mode, intended.custom_mode)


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
    if mode.value[0] == 4:  # the AUTO modes
        flags |= mavlink.MAV_MODE_FLAG_AUTO_ENABLED
    if mode is FlightMode.POSCTL:
        flags |= mavlink.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
    if armed:
        flags |= mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    return flags
