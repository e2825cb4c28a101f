"""Flight modes, valued as PX4's (main mode, sub mode): compared as members, never by name."""

from __future__ import annotations

import enum

from ...link import mavlink

__all__ = ["FlightMode"]


class FlightMode(enum.Enum):
    """The modes this FC flies, valued (main mode, sub mode) as in PX4."""

    POSCTL = (3, 0)  # hold the position where the mode was entered
    TAKEOFF = (4, 2)  # AUTO.TAKEOFF: climb to MIS_TAKEOFF_ALT, then LOITER
    LOITER = (4, 3)  # AUTO.LOITER: hold
    MISSION = (4, 4)  # AUTO.MISSION: fly the uploaded mission (navigator/mission.py)
    RTL = (4, 5)  # AUTO.RTL: climb to RTL_RETURN_ALT, return above home, land
    LAND = (4, 6)  # AUTO.LAND: descend at MPC_LAND_SPEED, disarm on touchdown
    OFFBOARD = (6, 0)  # follow SET_POSITION_TARGET_LOCAL_NED / SET_ATTITUDE_TARGET

    @property
    def is_auto(self) -> bool:
        """One of PX4's AUTO modes (main mode 4)."""
        return self.value[0] == 4

    @property
    def custom_mode(self) -> int:
        """HEARTBEAT.custom_mode."""
        main, sub = self.value
        return main << 16 | sub << 24

    @property
    def standard_mode(self) -> int:
        """The MAV_STANDARD_MODE PX4 maps this mode to (NON_STANDARD for the rest)."""
        return _STANDARD.get(self, mavlink.MAV_STANDARD_MODE_NON_STANDARD)


_STANDARD = {  # as PX4 maps its modes
    FlightMode.POSCTL: mavlink.MAV_STANDARD_MODE_POSITION_HOLD,
    FlightMode.TAKEOFF: mavlink.MAV_STANDARD_MODE_TAKEOFF,
    FlightMode.MISSION: mavlink.MAV_STANDARD_MODE_MISSION,
    FlightMode.RTL: mavlink.MAV_STANDARD_MODE_SAFE_RECOVERY,
    FlightMode.LAND: mavlink.MAV_STANDARD_MODE_LAND,
}
