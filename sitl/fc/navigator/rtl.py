"""Return to launch as PX4 flies it, without its descent and loiter above home: climb to
RTL_RETURN_ALT above home (or stay, if higher), return above home, then land there."""

from __future__ import annotations

import enum

import numpy as np

from firmware_model import VehicleEstimate

from ..params import ParamStore
from .setpoints import Setpoints

__all__ = ["ReturnToLaunch", "RtlPhase"]


class RtlPhase(enum.Enum):
    """Where RTL is: climbing over the start point, or flying back above home."""

    CLIMB = "climb"
    RETURN = "return"


class ReturnToLaunch:
    """Drives the held point through the phases; the commander lands when it says so."""

    def __init__(self, params: ParamStore, setpoints: Setpoints) -> None:
        self.params = params
        self.setpoints = setpoints
        self.phase = RtlPhase.CLIMB
        self._home_ned_m = np.zeros(3)
        self._return_down_m = 0.0

    def start(self, est: VehicleEstimate, home_ned_m: np.ndarray) -> float:
        """Begin the climb; returns the height above home the return flies at."""
        north, east, down = (float(v) for v in est.pos_ned_m)
        height_m = max(float(home_ned_m[2]) - down, self.params["RTL_RETURN_ALT"])
        self._home_ned_m = np.array(home_ned_m, dtype=float)
        self._return_down_m = float(home_ned_m[2]) - height_m
        self.phase = RtlPhase.CLIMB
        self.setpoints.hold_here(est)
        climb = np.array([north, east, self._return_down_m])
        self.setpoints.glide_to(climb, self.params["MPC_TKO_SPEED"])
        return height_m

    def over_home(self, est: VehicleEstimate) -> bool:
        """Advance a phase when its glide has arrived; True once above home (land now)."""
        if not self.setpoints.glide_done(est):
            return False
        if self.phase is RtlPhase.CLIMB:
            self.phase = RtlPhase.RETURN
            above_home = np.array([*self._home_ned_m[:2], self._return_down_m])
            self.setpoints.glide_to(above_home, self.setpoints.cruise_mps)
            return False
        return True
