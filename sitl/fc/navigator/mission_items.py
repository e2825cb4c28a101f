"""Mission items as this FC stores and flies them, and what an item must hold to be flown.

An item that cannot be flown is refused with the MAV_MISSION_RESULT that names what is wrong
and a reason (sent as STATUSTEXT), so a planner learns at upload, not in the air. Positions are
global (latitude, longitude, altitude above home or AMSL); DO and condition items carry none.
The wire forms (MISSION_ITEM_INT in and out) are fc/mavlink/mission_items.py's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from firmware_model import AXES, TrapezoidProfile

from ...errors import SitlError
from ...link import mavlink

__all__ = [
    "AMSL_FRAMES",
    "MAX_ALT_M",
    "NAV_COMMANDS",
    "POSITIONED",
    "PROFILE_COMMAND",
    "RELATIVE_FRAMES",
    "SUPPORTED",
    "MissionItem",
    "MissionItemError",
    "check_params",
    "profile_item",
]

M = mavlink
PROFILE_COMMAND = M.MAV_CMD_USER_1
"""The dialect's trapezoid attitude profile (the USER_1 command) as a mission item."""
NAV_COMMANDS = frozenset(
    {
        M.MAV_CMD_NAV_WAYPOINT,
        M.MAV_CMD_NAV_LOITER_TIME,
        M.MAV_CMD_NAV_RETURN_TO_LAUNCH,
        M.MAV_CMD_NAV_LAND,
        M.MAV_CMD_NAV_TAKEOFF,
    }
)
"""The commands that move the vehicle to (or at) a place."""
POSITIONED = frozenset(
    {M.MAV_CMD_NAV_WAYPOINT, M.MAV_CMD_NAV_LOITER_TIME, M.MAV_CMD_NAV_LAND, M.MAV_CMD_NAV_TAKEOFF}
)
SUPPORTED = NAV_COMMANDS | {M.MAV_CMD_NAV_DELAY, M.MAV_CMD_DO_CHANGE_SPEED, PROFILE_COMMAND}
RELATIVE_FRAMES = frozenset({M.MAV_FRAME_GLOBAL_RELATIVE_ALT, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT})
AMSL_FRAMES = frozenset({M.MAV_FRAME_GLOBAL, M.MAV_FRAME_GLOBAL_INT})
_MAX_HOLD_S = 3600.0
_MAX_SPEED_MPS = 5.0  # MPC_XY_CRUISE's maximum
MAX_ALT_M = 10_000.0


class MissionItemError(SitlError):
    """An item this FC cannot fly: MISSION_ACK `result` and the reason."""

    def __init__(self, result: int, reason: str) -> None:
        super().__init__(reason)
        self.result = result


@dataclass(frozen=True)
class MissionItem:
    """One stored item, as uploaded: the command, its frame and params, the position in degrees
    and metres (latitude and longitude NaN for none; `relative_alt` is above home)."""

    seq: int
    command: int
    frame: int
    params: tuple[float, float, float, float]
    lat_deg: float
    lon_deg: float
    alt_m: float
    autocontinue: bool = True

    @property
    def relative_alt(self) -> bool:
        """The altitude is above home (else AMSL)."""
        return self.frame in RELATIVE_FRAMES

    @property
    def has_position(self) -> bool:
        """Latitude and longitude given (0, 0 or NaN means here, as PX4 reads them)."""
        return math.isfinite(self.lat_deg) and not (self.lat_deg == 0.0 and self.lon_deg == 0.0)


def check_params(command: int, p: tuple[float, float, float, float], z: float, where: str) -> None:
    """The params each command reads are in range (NaN where a default is allowed), else
    MissionItemError; `where` names the item in the reason."""
    if command in (M.MAV_CMD_NAV_WAYPOINT, M.MAV_CMD_NAV_LOITER_TIME, M.MAV_CMD_NAV_DELAY):
        hold = p[0]
        if math.isfinite(hold) and not 0.0 <= hold <= _MAX_HOLD_S:
            raise MissionItemError(
                M.MAV_MISSION_INVALID_PARAM1, f"{where}: hold {hold:g} s not in 0..{_MAX_HOLD_S:g}"
            )
        if command == M.MAV_CMD_NAV_DELAY and not (math.isfinite(hold) and hold >= 0.0):
            raise MissionItemError(
                M.MAV_MISSION_INVALID_PARAM1, f"{where}: NAV_DELAY needs a delay in s (param1)"
            )
    if command == M.MAV_CMD_NAV_WAYPOINT and math.isfinite(p[1]) and p[1] < 0.0:
        raise MissionItemError(M.MAV_MISSION_INVALID_PARAM2, f"{where}: acceptance radius < 0")
    if command in POSITIONED and command != M.MAV_CMD_NAV_LAND and math.isinf(p[3]):
        raise MissionItemError(M.MAV_MISSION_INVALID_PARAM4, f"{where}: yaw must be finite or NaN")
    if command == M.MAV_CMD_DO_CHANGE_SPEED:
        speed = p[1]
        if not (speed in (-1.0, -2.0) or (math.isfinite(speed) and 0.0 < speed <= _MAX_SPEED_MPS)):
            raise MissionItemError(
                M.MAV_MISSION_INVALID_PARAM2,
                f"{where}: speed {speed:g} m/s not in (0, {_MAX_SPEED_MPS:g}], -1 or -2",
            )
    if command == PROFILE_COMMAND:
        _check_profile(p, z, where)


def _check_profile(p: tuple[float, float, float, float], z: float, where: str) -> None:
    """USER_1 as an item: p1 axis, p2 amplitude (deg), p3 ramp up, p4 hold, param7 ramp down (s)."""
    if p[0] not in (0.0, 1.0, 2.0):
        raise MissionItemError(M.MAV_MISSION_INVALID_PARAM1, f"{where}: profile axis {p[0]:g}")
    if not (math.isfinite(p[1]) and abs(p[1]) <= 360.0):
        raise MissionItemError(M.MAV_MISSION_INVALID_PARAM2, f"{where}: amplitude {p[1]:g} deg")
    for index, value in ((2, p[2]), (3, p[3])):
        if not (math.isfinite(value) and 0.0 <= value <= 600.0):
            raise MissionItemError(
                M.MAV_MISSION_INVALID_PARAM1 + index, f"{where}: profile phase {value:g} s"
            )
    if not (math.isfinite(z) and 0.0 <= z <= 600.0):
        raise MissionItemError(M.MAV_MISSION_INVALID_PARAM7, f"{where}: ramp down {z:g} s")
    try:
        profile_item(p, z)
    except ValueError as exc:  # what the profile itself refuses (a tilt beyond 90 deg)
        raise MissionItemError(M.MAV_MISSION_INVALID_PARAM2, f"{where}: {exc}") from exc


def profile_item(p: tuple[float, float, float, float], z: float) -> TrapezoidProfile:
    """The trapezoid a USER_1 item asks for (params as `_check_profile` reads them)."""
    return TrapezoidProfile(AXES[int(p[0])], math.radians(p[1]), p[2], p[3], z)
