"""Where each flight mode flies to: the held point, the takeoff and landing ramps, offboard."""

from __future__ import annotations

import numpy as np

from firmware_model import Setpoint, VehicleEstimate
from firmware_model.rotation import euler_to_rot, rot_to_euler

from .modes import FlightMode
from .offboard import OffboardTargets
from .params import ParamStore
from .profile_run import ProfileRun

__all__ = ["Setpoints"]

_ARRIVED_M = 0.1
_LIFTOFF_M = 0.05  # the climb setpoint this far above the vehicle: it is lifting off


class Setpoints:
    """The position and heading held, and the takeoff climb and landing descent, whose
    setpoint moves at MPC_TKO_SPEED or MPC_LAND_SPEED each control step."""

    def __init__(self, params: ParamStore, offboard: OffboardTargets) -> None:
        self.params = params
        self.offboard = offboard
        self.hold_pos_m = np.zeros(3)
        self.hold_yaw_rad = 0.0
        self.takeoff_z_m = 0.0
        self._ramp_m = np.zeros(3)  # the takeoff or landing setpoint

    def hold_here(self, est: VehicleEstimate | None) -> None:
        """Hold the estimate's position and heading (none yet: keep the last)."""
        if est is not None:
            self.hold_pos_m = np.array(est.pos_ned_m, dtype=float)
            self.hold_yaw_rad = float(rot_to_euler(est.R_wb)[2])

    def start_takeoff(self, est: VehicleEstimate, height_m: float) -> None:
        """Climb from here to `height_m` above it."""
        self.hold_here(est)
        self._ramp_m = self.hold_pos_m.copy()
        self.takeoff_z_m = float(est.pos_ned_m[2]) - height_m

    def start_landing(self, est: VehicleEstimate | None) -> None:
        """Descend from here."""
        self.hold_here(est)
        self._ramp_m = self.hold_pos_m.copy()

    def lifting_off(self, est: VehicleEstimate) -> bool:
        """The climb setpoint is above the vehicle: it has left the ground."""
        return bool(self._ramp_m[2] < float(est.pos_ned_m[2]) - _LIFTOFF_M)

    def takeoff_reached(self, est: VehicleEstimate) -> bool:
        """At the takeoff height: from now on, hold there."""
        if not abs(float(est.pos_ned_m[2]) - self.takeoff_z_m) < _ARRIVED_M:
            return False
        self.hold_pos_m = np.array([self._ramp_m[0], self._ramp_m[1], self.takeoff_z_m])
        return True

    def next(
        self, mode: FlightMode, est: VehicleEstimate, profile: ProfileRun, flight_s: float
    ) -> Setpoint:
        """The setpoint of one control step in `mode`; a running profile sets the attitude and
        its rate (unless an offboard attitude target does)."""
        dt_s = 1.0 / self.params["CTRL_RATE_HZ"]
        yaw = self.hold_yaw_rad
        offboard = self.offboard
        if mode is FlightMode.TAKEOFF:
            step = self.params["MPC_TKO_SPEED"] * dt_s
            self._ramp_m[2] = max(self.takeoff_z_m, self._ramp_m[2] - step)
            pos = self._ramp_m
        elif mode is FlightMode.LAND:
            step = self.params["MPC_LAND_SPEED"] * dt_s
            self._ramp_m[2] = min(self._ramp_m[2] + step, float(est.pos_ned_m[2]) + 1.0)
            pos = self._ramp_m
        elif mode is FlightMode.OFFBOARD:
            pos = offboard.pos_ned_m if offboard.pos_ned_m is not None else self.hold_pos_m
            if offboard.yaw_rad is not None:
                yaw = offboard.yaw_rad
        else:
            pos = self.hold_pos_m
        R = offboard.R_wb if mode is FlightMode.OFFBOARD else None
        rates = np.zeros(3)
        if R is None:
            target = profile.target(flight_s, yaw)
            if target is not None:
                R, rates = target
        if R is None:
            R = euler_to_rot(0.0, 0.0, yaw)
        return Setpoint(np.array(pos, dtype=float), R, rates)
