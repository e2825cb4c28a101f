"""One control step as OCTO_CONTROL_STEP carries it: what every run observes and scores."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from firmware_model import (
    ROTOR_COUNT,
    AllocationFlags,
    FlightOutput,
    ProfilePhase,
    Setpoint,
    VehicleEstimate,
)
from firmware_model.rotation import Vec, quat_to_rot

from ..fc.control.allocators import ALLOCATOR_NAMES
from ..link import mavlink
from ..physics import PhysicsTruth

__all__ = ["StepSample", "TruthSample"]


@dataclass(frozen=True)
class StepSample:
    """The FC's estimate, setpoint, wrench, allocation and measured units at one control step.

    Built in-process from the FC's own values or decoded from the message, so the in-process
    and MAVLink runs score the same record."""

    time_s: float  # time_usec: simulation time of the step (the physics' clock)
    q_wb: Vec  # estimated attitude [w, x, y, z], body FRD → NED
    pos_ned_m: Vec  # estimated position
    R_sp_wb: Vec  # 3×3 attitude setpoint R_d, as the FC holds it (q_sp on the wire)
    pos_sp_ned_m: Vec
    u_d: Vec  # body force (N) and moment (N·m), eq. 8
    Z_n: Vec  # nullspace coordinates Z
    thrust_sp_n: Vec  # allocated T_i
    tilt_sp_rad: Vec  # allocated α_i
    tilt_rad: Vec  # measured α_i
    motor_thrust_n: Vec  # measured rotor thrusts, unit-major
    alloc_time_us: float
    flags: AllocationFlags
    motor_saturated: NDArray[np.bool_]  # rotor m's demanded thrust reached the cap
    allocator: str  # CA_METHOD name, e.g. "mn"
    profile_phase: ProfilePhase | None  # None: no profile running

    @property
    def unit_thrust_n(self) -> Vec:
        """Measured T_i = t_i1 + t_i2."""
        thrust: Vec = self.motor_thrust_n[0::2] + self.motor_thrust_n[1::2]
        return thrust

    @property
    def finite(self) -> bool:
        """False once the flight has blown up (position or attitude not finite)."""
        return bool(np.all(np.isfinite(self.pos_ned_m)) and np.all(np.isfinite(self.q_wb)))

    @classmethod
    def of_step(
        cls,
        truth: PhysicsTruth,
        estimate: VehicleEstimate,
        setpoint: Setpoint,
        output: FlightOutput,
        allocator: str,
        phase: ProfilePhase | None,
    ) -> StepSample:
        """One in-process FlightCore step, from the values the FC would send: its estimate,
        setpoint and output, and the simulation time and rotor thrusts the physics gives it."""
        alloc = output.allocation
        return cls(
            time_s=truth.time_s,
            q_wb=estimate.q_wb,
            pos_ned_m=estimate.pos_ned_m,
            R_sp_wb=setpoint.R_wb,
            pos_sp_ned_m=setpoint.pos_ned_m,
            u_d=output.wrench.u_d,
            Z_n=alloc.Z,
            thrust_sp_n=alloc.thrust_n,
            tilt_sp_rad=alloc.tilt_rad,
            tilt_rad=estimate.unit_tilt_rad,
            motor_thrust_n=truth.motor_thrust_n,
            alloc_time_us=output.alloc_time_us,
            flags=alloc.flags,
            motor_saturated=output.motors.saturated,
            allocator=allocator,
            profile_phase=phase,
        )

    @classmethod
    def from_message(cls, msg: Any) -> StepSample:
        """Decode one OCTO_CONTROL_STEP."""
        phase = msg.profile_phase
        return cls(
            time_s=msg.time_usec * 1e-6,
            q_wb=np.array(msg.q),
            pos_ned_m=np.array(msg.pos_ned),
            R_sp_wb=quat_to_rot(np.array(msg.q_sp)),
            pos_sp_ned_m=np.array(msg.pos_sp_ned),
            u_d=np.array(msg.u_d),
            Z_n=np.array(msg.z),
            thrust_sp_n=np.array(msg.thrust_sp),
            tilt_sp_rad=np.array(msg.tilt_sp),
            tilt_rad=np.array(msg.tilt),
            motor_thrust_n=np.array(msg.motor_thrust),
            alloc_time_us=float(msg.alloc_time),
            flags=AllocationFlags(msg.flags),
            motor_saturated=np.array(
                [bool(msg.motor_saturated >> m & 1) for m in range(ROTOR_COUNT)]
            ),
            allocator=ALLOCATOR_NAMES.get(msg.allocator, str(msg.allocator)),  # unknown: its id
            profile_phase=None if phase == mavlink.OCTO_PROFILE_NONE else ProfilePhase(phase),
        )


@dataclass(frozen=True)
class TruthSample:
    """The simulator's true state at one control step, scored beside the FC's StepSample."""

    time_s: float
    q_wb: Vec  # [w, x, y, z], body FRD → NED
    pos_ned_m: Vec
    tilt_rad: Vec

    @classmethod
    def of_truth(cls, truth: PhysicsTruth) -> TruthSample:
        """From the in-process physics."""
        return cls(truth.time_s, truth.q_wb, truth.pos_ned_m, truth.tilt_rad)

    @classmethod
    def from_message(cls, msg: Any) -> TruthSample:
        """Decode one OCTO_GROUND_TRUTH."""
        return cls(
            time_s=msg.time_usec * 1e-6,
            q_wb=np.array(msg.q),
            pos_ned_m=np.array(msg.pos_ned),
            tilt_rad=np.array(msg.tilt),
        )
