"""MANUAL_CONTROL in POSCTL as PX4 reads the sticks: pitch and roll are horizontal velocity
in the heading's frame (MPC_VEL_MANUAL), throttle about its centre is climb or descent
(MPC_Z_VEL_MAX_UP/DN), yaw is a yaw rate (MPC_MAN_Y_MAX); within MPC_HOLD_DZ of centre, hold."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..params import ParamStore

__all__ = ["ManualSticks", "StickCommand"]

_FULL = 1000.0  # MANUAL_CONTROL x, y, r span −1000..1000; z 0..1000, centre 500
_Z_CENTRE = 500.0


@dataclass(frozen=True)
class StickCommand:
    """What the sticks ask for: velocity in NED and a yaw rate."""

    vel_ned_mps: np.ndarray
    yaw_rate_rps: float


def _deadzone(stick: float, zone: float) -> float:
    """PX4's deadzone: 0 within `zone` of centre, rescaled to reach ±1 at full deflection."""
    stick = max(-1.0, min(1.0, stick))
    if abs(stick) <= zone:
        return 0.0
    return math.copysign((abs(stick) - zone) / (1.0 - zone), stick)


class ManualSticks:
    """The last MANUAL_CONTROL and when it came (wall time); `active` while it is fresh."""

    def __init__(self, params: ParamStore) -> None:
        self.params = params
        self.active = False
        self.heard_wall: float | None = None
        self._sticks = (0.0, 0.0, _Z_CENTRE, 0.0)

    def on_input(self, x: float, y: float, z: float, r: float, wall: float) -> None:
        """One MANUAL_CONTROL (x pitch, y roll, z throttle, r yaw)."""
        self._sticks = (x, y, z, r)
        self.heard_wall = wall
        self.active = True

    def lost(self, wall_now: float) -> bool:
        """Sticks were flying and are older than COM_RC_LOSS_T: they count as centred now."""
        if not self.active or self.heard_wall is None:
            return False
        if wall_now - self.heard_wall <= self.params["COM_RC_LOSS_T"]:
            return False
        self.active = False
        return True

    def command(self, yaw_rad: float) -> StickCommand | None:
        """The sticks as velocity and yaw rate (None: not active, hold)."""
        if not self.active:
            return None
        p = self.params
        zone = p["MPC_HOLD_DZ"]
        x, y, z, r = self._sticks
        forward = _deadzone(x / _FULL, zone) * p["MPC_VEL_MANUAL"]
        right = _deadzone(y / _FULL, zone) * p["MPC_VEL_MANUAL"]
        up = _deadzone((z - _Z_CENTRE) / _Z_CENTRE, zone)
        up *= p["MPC_Z_VEL_MAX_UP"] if up > 0.0 else p["MPC_Z_VEL_MAX_DN"]
        cos_yaw, sin_yaw = math.cos(yaw_rad), math.sin(yaw_rad)
        vel = np.array(
            [forward * cos_yaw - right * sin_yaw, forward * sin_yaw + right * cos_yaw, -up]
        )
        yaw_rate = _deadzone(r / _FULL, zone) * math.radians(p["MPC_MAN_Y_MAX"])
        return StickCommand(vel, yaw_rate)
