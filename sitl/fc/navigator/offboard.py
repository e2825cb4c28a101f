"""Offboard targets (SET_POSITION_TARGET_LOCAL_NED, SET_ATTITUDE_TARGET) and their freshness."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from firmware_model.rotation import quat_to_rot

from ..params import ParamStore

__all__ = ["OffboardTarget", "OffboardTargets"]

_MIN_SETPOINT_RATE_HZ = 2.0


@dataclass(frozen=True)
class OffboardTarget:
    """The offboard targets taken (None: none, or ended)."""

    pos_ned_m: np.ndarray | None
    yaw_rad: float | None
    R_wb: np.ndarray | None  # the attitude target's rotation, body to world


class OffboardTargets:
    """The last offboard position, heading and attitude targets, and when one came (wall)."""

    def __init__(self, params: ParamStore) -> None:
        self.params = params
        self.pos_ned_m: np.ndarray | None = None
        self.yaw_rad: float | None = None
        self.R_wb: np.ndarray | None = None
        self._wall: float | None = None  # monotonic time of the last target

    def target(self) -> OffboardTarget:
        """The targets taken, as of now."""
        pos, rot = self.pos_ned_m, self.R_wb
        return OffboardTarget(
            None if pos is None else pos.copy(), self.yaw_rad, None if rot is None else rot.copy()
        )

    def fresh(self, wall_now: float | None, entering: bool = False) -> bool:
        """Targets streaming: to enter, one in the last 0.5 s (2 Hz); then within COM_OF_LOSS_T.

        One recent target is enough to enter, as in PX4: MAVSDK sends one, then switches,
        then streams at 20 Hz.
        """
        if self._wall is None:
            return False
        if wall_now is None:
            wall_now = time.monotonic()
        limit = 1.0 / _MIN_SETPOINT_RATE_HZ if entering else self.params["COM_OF_LOSS_T"]
        return wall_now - self._wall <= limit

    def set_position(self, pos_ned_m: np.ndarray, yaw_rad: float | None, wall: float) -> None:
        """A position (and heading) target; it ends an attitude target."""
        self.pos_ned_m = pos_ned_m
        self.yaw_rad = yaw_rad
        self.R_wb = None
        self._wall = wall

    def set_attitude(self, q_wb: np.ndarray, wall: float) -> None:
        """An attitude target; the position target keeps holding."""
        self.R_wb = quat_to_rot(q_wb / np.linalg.norm(q_wb))
        self._wall = wall

    def drop_attitude(self) -> None:
        """Targets lost: fly level again (the position target holds)."""
        self.R_wb = None
