"""Where each flight mode flies to: the held point, the takeoff and landing ramps, offboard."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from firmware_model import Setpoint, VehicleEstimate
from firmware_model.rotation import euler_to_rot, rot_to_euler

from ..params import ParamStore
from ..topics.modes import FlightMode
from .manual import ManualSticks
from .offboard import OffboardTargets
from .profile_run import ProfileRun

__all__ = ["Guidance", "Setpoints"]

_ARRIVED_M = 0.1  # takeoff height reached
_LIFTOFF_M = 0.05  # the climb setpoint this far above the vehicle: it is lifting off


@dataclass(frozen=True)
class Guidance:
    """What guided moves fly to now: the glide's target, the heading held, the cruise speed."""

    glide_to_m: np.ndarray | None  # where the held point is gliding (None: no glide yet)
    hold_yaw_rad: float
    cruise_mps: float


class Setpoints:
    """The position and heading held, and the takeoff climb and landing descent, whose
    setpoint moves at MPC_TKO_SPEED or MPC_LAND_SPEED each control step; in LOITER and RTL
    the held point glides in a straight line to a guided target (DO_REPOSITION, RTL)."""

    def __init__(self, params: ParamStore, offboard: OffboardTargets, manual: ManualSticks) -> None:
        self.params = params
        self.offboard = offboard
        self.manual = manual
        self._sticks_moving = False
        self.hold_pos_m = np.zeros(3)
        self.hold_yaw_rad = 0.0
        self.takeoff_z_m = 0.0
        self._ramp_m = np.zeros(3)  # the takeoff or landing setpoint
        self._glide_to_m: np.ndarray | None = None  # where the held point is gliding
        self._glide_mps = 0.0
        self.speed_mps: float | None = None  # DO_CHANGE_SPEED's (None: MPC_XY_CRUISE)

    @property
    def cruise_mps(self) -> float:
        """The speed of guided moves: DO_CHANGE_SPEED's, else MPC_XY_CRUISE."""
        return self.params["MPC_XY_CRUISE"] if self.speed_mps is None else self.speed_mps

    def guidance(self) -> Guidance:
        """The glide's target, the heading held and the cruise speed, as of now."""
        target = None if self._glide_to_m is None else self._glide_to_m.copy()
        return Guidance(target, self.hold_yaw_rad, self.cruise_mps)

    def glide_to(self, target_ned_m: np.ndarray, speed_mps: float) -> None:
        """Move the held point to `target_ned_m` in a straight line at `speed_mps`."""
        self._glide_to_m = np.array(target_ned_m, dtype=float)
        self._glide_mps = speed_mps

    def set_glide_speed(self, speed_mps: float) -> None:
        """A new speed for the glide under way (DO_CHANGE_SPEED)."""
        self._glide_mps = speed_mps

    def glide_done(self, est: VehicleEstimate, radius_m: float = math.nan) -> bool:
        """The held point is at its target and the vehicle within `radius_m` of it (NaN: of
        NAV_ACC_RAD)."""
        target = self._glide_to_m
        if target is None:
            return True
        at_target = np.array_equal(self.hold_pos_m, target)
        distance_m = float(np.linalg.norm(np.asarray(est.pos_ned_m) - target))
        radius_m = self.params["NAV_ACC_RAD"] if math.isnan(radius_m) else radius_m
        return bool(at_target and distance_m < radius_m)

    def _fly_sticks(self, est: VehicleEstimate, dt_s: float) -> None:
        """POSCTL: the held point and heading move at the sticks' velocity and yaw rate; when
        they return to centre the vehicle holds where it is then (PX4 brakes there)."""
        command = self.manual.command(self.hold_yaw_rad)
        moving = command is not None and (
            bool(np.any(command.vel_ned_mps)) or command.yaw_rate_rps != 0.0
        )
        if moving and command is not None:
            self.hold_pos_m = self.hold_pos_m + command.vel_ned_mps * dt_s
            self.hold_yaw_rad += command.yaw_rate_rps * dt_s
        elif self._sticks_moving:
            self.hold_here(est)
        self._sticks_moving = moving

    def _glide(self, dt_s: float) -> None:
        target = self._glide_to_m
        if target is None:
            return
        offset = target - self.hold_pos_m
        distance_m = float(np.linalg.norm(offset))
        step_m = self._glide_mps * dt_s
        if distance_m <= step_m:
            self.hold_pos_m = target.copy()
        else:
            self.hold_pos_m = self.hold_pos_m + offset * (step_m / distance_m)

    def hold_here(self, est: VehicleEstimate | None) -> None:
        """Hold the estimate's position and heading (none yet: keep the last)."""
        self._glide_to_m = None
        if est is not None:
            self.hold_pos_m = np.array(est.pos_ned_m, dtype=float)
            self.hold_yaw_rad = float(rot_to_euler(est.R_wb)[2])

    def start_takeoff(self, est: VehicleEstimate, height_m: float) -> None:
        """Climb from here to `height_m` above it."""
        self.hold_here(est)
        self._ramp_m = self.hold_pos_m.copy()
        self.takeoff_z_m = float(est.pos_ned_m[2]) - height_m

    def start_landing(
        self, est: VehicleEstimate | None, above_ned_m: np.ndarray | None = None
    ) -> None:
        """Descend from here, or from here's height onto the point `above_ned_m` (RTL's home)."""
        self.hold_here(est)
        if above_ned_m is not None:
            self.hold_pos_m[:2] = above_ned_m[:2]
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
            if mode in (FlightMode.LOITER, FlightMode.RTL):
                self._glide(dt_s)
            elif mode is FlightMode.POSCTL:
                self._fly_sticks(est, dt_s)
            yaw = self.hold_yaw_rad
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
