"""Flight modes in PX4's custom-mode encoding (main << 16 | sub << 24), as MAVSDK decodes them."""

from __future__ import annotations

import enum

from ..link import mavlink

__all__ = ["FlightMode", "base_mode_flags", "mode_from_custom"]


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
