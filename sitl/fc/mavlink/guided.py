"""Guided commands: NAV_RETURN_TO_LAUNCH, DO_REPOSITION, DO_CHANGE_SPEED, CONDITION_YAW.

DO_REPOSITION comes as COMMAND_INT (QGC's "go to location" and "change altitude", MAVSDK's
goto_location) in a global frame, or as COMMAND_LONG with degrees and an AMSL altitude; a
coordinate left unset (NaN, or INT32_MAX in COMMAND_INT) keeps the vehicle's own. Its yaw
(param4) is in radians, as PX4 reads it and MAVSDK sends it (the spec says degrees).
"""

from __future__ import annotations

import math

import numpy as np

from firmware_model.rotation import rot_to_euler

from ...errors import SitlError
from ...link import mavlink
from ..navigator.mission_items import AMSL_FRAMES, RELATIVE_FRAMES
from .command_context import CommandContext

__all__ = ["GuidedCommandError", "change_speed", "condition_yaw", "reposition_target"]

M = mavlink
_INT32_MAX = 2**31 - 1
_MAX_SPEED_MPS = 5.0  # MPC_XY_CRUISE's maximum
_MAX_RANGE_M = 1000.0  # farther from home is no flight this test vehicle makes
_MIN_HEIGHT_M = 0.5  # above home: lower would be a landing


class GuidedCommandError(SitlError):
    """A guided command the FC cannot fly: DENIED with this message."""


def _coordinate(value: float, scale: float, what: str, limit: float) -> float | None:
    """A latitude or longitude in degrees (None: unset)."""
    if math.isnan(value) or (scale != 1.0 and value == _INT32_MAX):
        return None
    degrees = value / scale
    if not -limit <= degrees <= limit:
        raise GuidedCommandError(f"DO_REPOSITION {what} {degrees:g} deg is outside +-{limit:g}")
    return degrees


def reposition_target(c: CommandContext) -> tuple[np.ndarray, float | None, float | None]:
    """The local NED target, speed (None: cruise) and heading (None: keep) of DO_REPOSITION."""
    p, frame, found = c.params, c.frame, c.cmd.home()
    est = c.cmd.snapshot.estimate
    if found is None or est is None:
        raise GuidedCommandError("DO_REPOSITION: no home position yet")
    if frame is not None and frame not in AMSL_FRAMES | RELATIVE_FRAMES:
        raise GuidedCommandError(f"DO_REPOSITION: frame {frame} is not a global frame")
    speed = p[0] if math.isfinite(p[0]) and p[0] > 0.0 else None
    if speed is not None and speed > _MAX_SPEED_MPS:
        raise GuidedCommandError(f"DO_REPOSITION speed {speed:g} m/s is above {_MAX_SPEED_MPS:g}")
    if math.isinf(p[3]):
        raise GuidedCommandError("DO_REPOSITION yaw (param4) must be finite or NaN")
    yaw = None if math.isnan(p[3]) else p[3]
    scale = 1.0 if frame is None else 1e7
    lat = _coordinate(p[4], scale, "latitude", 90.0)
    lon = _coordinate(p[5], scale, "longitude", 180.0)
    home = found.origin
    here_lat, here_lon, here_alt = home.to_global(*(float(v) for v in est.pos_ned_m))
    alt = p[6]
    if math.isinf(alt):
        raise GuidedCommandError("DO_REPOSITION altitude (param7) must be finite or NaN")
    if math.isnan(alt):
        alt = here_alt
    elif frame in RELATIVE_FRAMES:  # above home, whose AMSL altitude is home's point
        alt += home.to_global(*found.ned_m)[2]
    north, east, down = home.to_local(
        here_lat if lat is None else lat, here_lon if lon is None else lon, alt
    )
    target = np.array([north, east, down])
    home_ned = np.array(found.ned_m)
    if float(np.linalg.norm(target[:2] - home_ned[:2])) > _MAX_RANGE_M:
        raise GuidedCommandError(f"DO_REPOSITION target is more than {_MAX_RANGE_M:g} m from home")
    height_m = float(home_ned[2]) - down
    if height_m < _MIN_HEIGHT_M:
        raise GuidedCommandError(f"DO_REPOSITION to {height_m:.1f} m above home (min 0.5): land")
    return target, speed, yaw


def change_speed(c: CommandContext) -> None:
    """DO_CHANGE_SPEED: param1 speed type (ground or air: the same here), param2 m/s
    (−1 no change, −2 back to MPC_XY_CRUISE)."""
    kind, speed = c.params[0], c.params[1]
    if kind not in (0.0, 1.0):
        raise GuidedCommandError(f"DO_CHANGE_SPEED type {kind:g}: only 0 air and 1 ground speed")
    if speed == -1.0:
        return
    if speed == -2.0:
        c.cmd.change_speed(None)
        return
    if not (math.isfinite(speed) and 0.0 < speed <= _MAX_SPEED_MPS):
        raise GuidedCommandError(
            f"DO_CHANGE_SPEED speed must be in (0, {_MAX_SPEED_MPS:g}] m/s, -1 or -2"
        )
    c.cmd.change_speed(speed)


def condition_yaw(c: CommandContext) -> str | None:
    """CONDITION_YAW: param1 heading (deg, 0..360), param3 direction (−1 ccw, 1 cw, 0 shortest),
    param4 0 absolute / 1 relative to the current heading. The rate (param2) is the
    controller's own here."""
    angle, direction, relative = c.params[0], c.params[2], c.params[3]
    if not (math.isfinite(angle) and 0.0 <= angle <= 360.0):
        raise GuidedCommandError(f"CONDITION_YAW angle must be 0..360 deg, got {angle:g}")
    if relative not in (0.0, 1.0) or direction not in (-1.0, 0.0, 1.0):
        raise GuidedCommandError("CONDITION_YAW param3 must be -1, 0 or 1 and param4 0 or 1")
    est = c.cmd.snapshot.estimate
    if est is None:
        return "no heading yet"
    heading = float(rot_to_euler(est.R_wb)[2])
    if relative:
        yaw = heading + math.radians(angle) * (-1.0 if direction == -1.0 else 1.0)
    else:
        yaw = math.radians(angle)
    return c.cmd.face(math.atan2(math.sin(yaw), math.cos(yaw)))
