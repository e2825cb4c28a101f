"""What telemetry reports of the FC's control: one frozen record, replaced every sensor frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from firmware_model import FlightOutput, Setpoint, VehicleEstimate

__all__ = ["ControlSnapshot"]


@dataclass(frozen=True)
class ControlSnapshot:
    """The FC's control as the last sensor frame left it: the last finite estimate, and the
    setpoint and FlightCore output of the last control step (None while the controller idles,
    disarmed or on the ground)."""

    time_s: float  # sim time of the frame
    estimate: VehicleEstimate | None
    setpoint: Setpoint | None
    output: FlightOutput | None
    throttle: np.ndarray  # the ROTOR_COUNT throttles sent (0..1), unit-major
    stepped: bool  # FlightCore ran in this frame
    allocator_id: int  # OCTO_ALLOCATOR of CA_METHOD
    profile_phase: int  # OCTO_PROFILE_PHASE after the frame (255: no profile)
    motor_limit_n: float  # per-motor thrust limit of the FlightCore that flew
