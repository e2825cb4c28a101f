"""Motor-out flights: does the vehicle keep hovering at a 20° pitch with one rotor stopped?

Each flight starts in trimmed hover, pitches to 20° (ramp 1.5 s), and at `FAIL_AT_S` one rotor
stops in the physics while the FC shuts its unit down and allocates over the three others (the
command itself is the health flag). It is scored over `WINDOW_S` after the failure by the
project's divergence limits (position 1 m, attitude 30°). The same flight runs in-process and
through `octo physics` + `octo fc`, where MAV_CMD_INJECT_FAILURE goes to the FC over MAVLink.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from firmware_model import (
    KGF_N,
    UNIT_COUNT,
    AllocationFlags,
    FlightCore,
    Setpoint,
    TrapezoidProfile,
    Vehicle,
)
from firmware_model.rotation import quat_to_rot
from octogcs.dialect import EVERY_STEP_US

from ..fc.control.params import default_control
from ..link import MavClient, expect, is_control_step, mavlink
from ..physics import OctoPhysics
from ..processes.launcher import SitlProcesses
from .inprocess import INITIAL_ATT_SIGMA_RAD, INITIAL_POS_SIGMA_M, ideal_estimate
from .lockstep import airborne_args
from .metrics import DIVERGED_ATT_DEG, DIVERGED_POS_M
from .step import StepSample

__all__ = [
    "FAIL_AT_S",
    "PITCH_DEG",
    "WINDOW_S",
    "MotorOutResult",
    "fly_inprocess",
    "fly_processes",
    "with_rotors",
]

M = mavlink
PITCH_DEG = 20.0
FAIL_AT_S = 3.0  # 1 s into the 20° hold
WINDOW_S = 1.0  # scored this long after the failure
HOLD_POS_NED_M = (0.0, 0.0, -10.0)  # high enough that no run meets the ground in the window
_PROFILE = TrapezoidProfile("pitch", math.radians(PITCH_DEG), 1.5, 60.0, 1.0, start_s=0.5)
_SETUP_TIMEOUT_S = 20.0
_SETPOINT_PERIOD_S = 0.1


@dataclass(frozen=True)
class MotorOutResult:
    """One motor-out flight, scored from the failure to `WINDOW_S` after it."""

    allocator: str
    motor: int | None  # 1-based; None: the reference flight with every rotor turning
    cap_kgf: float
    altitude_loss_m: float  # largest drop below the altitude setpoint
    max_att_err_deg: float  # largest total attitude error
    asked_unit_kgf: float  # largest unit thrust the allocation asked for at the failure
    peak_unit_kgf: float  # largest unit thrust the rotors gave
    unit_limit_kgf: float
    lost_after_s: float | None  # when the divergence limits were first crossed; None: held
    unit_out_flagged: bool  # the allocator reported UNIT_OUT

    @property
    def held(self) -> bool:
        """Held the hover and the 20° attitude within the divergence limits."""
        return self.lost_after_s is None


class _Score:
    """Accumulates a flight's samples from the failure on."""

    def __init__(self, fail_at_s: float) -> None:
        self.fail_at_s = fail_at_s
        self.altitude_loss_m = 0.0
        self.att_err_deg = 0.0
        self.asked_n: float | None = None
        self.peak_n = 0.0
        self.lost_after_s: float | None = None
        self.unit_out = False

    def add(self, time_s: float, sample: StepSample) -> bool:
        """One control step at `time_s` of the flight; False once the window is over."""
        since = time_s - self.fail_at_s
        if since < 0.0:
            return True
        if since > WINDOW_S:
            return False
        R, R_sp = quat_to_rot(sample.q_wb), sample.R_sp_wb
        cos_angle = (float(np.trace(R_sp.T @ R)) - 1.0) / 2.0
        att_err = math.degrees(math.acos(max(-1.0, min(1.0, cos_angle))))
        pos, pos_sp = sample.pos_ned_m, sample.pos_sp_ned_m
        pos_err = float(np.linalg.norm(pos - pos_sp))
        self.altitude_loss_m = max(self.altitude_loss_m, float(pos[2] - pos_sp[2]))
        self.att_err_deg = max(self.att_err_deg, att_err)
        if self.asked_n is None:  # later demands are the controller's reaction to the fall
            self.asked_n = float(np.max(sample.thrust_sp_n))
        self.peak_n = max(self.peak_n, float(np.max(sample.unit_thrust_n)))
        self.unit_out |= bool(sample.flags & AllocationFlags.UNIT_OUT)
        lost = pos_err > DIVERGED_POS_M or att_err > DIVERGED_ATT_DEG
        if lost and self.lost_after_s is None:
            self.lost_after_s = since
        return True

    def result(self, allocator: str, motor: int | None, vehicle: Vehicle) -> MotorOutResult:
        return MotorOutResult(
            allocator=allocator,
            motor=motor,
            cap_kgf=vehicle.motor_limit_n / KGF_N,
            altitude_loss_m=self.altitude_loss_m,
            max_att_err_deg=self.att_err_deg,
            asked_unit_kgf=(self.asked_n or 0.0) / KGF_N,
            peak_unit_kgf=self.peak_n / KGF_N,
            unit_limit_kgf=vehicle.unit_limit_n / KGF_N,
            lost_after_s=self.lost_after_s,
            unit_out_flagged=self.unit_out,
        )


def _health_without(motor: int | None) -> tuple[bool, ...]:
    unit = None if motor is None else (motor - 1) // 2
    return tuple(i != unit for i in range(UNIT_COUNT))


def fly_inprocess(
    vehicle: Vehicle, allocator: str, motor: int | None, seed: int = 0
) -> MotorOutResult:
    """The flight with physics and FlightCore in this process; `motor` 1..8 fails at FAIL_AT_S."""
    core = FlightCore(vehicle, allocator, default_control())  # as the FC process flies
    physics = OctoPhysics(vehicle, seed)
    hold = np.array(HOLD_POS_NED_M)
    physics.reset_hover(hold, INITIAL_POS_SIGMA_M, INITIAL_ATT_SIGMA_RAD)
    substeps = round(vehicle.rates.physics_hz / vehicle.rates.control_hz)
    fail_step = round(FAIL_AT_S * vehicle.rates.control_hz)
    score = _Score(fail_step * core.dt_s)
    for k in range(round((FAIL_AT_S + WINDOW_S) * vehicle.rates.control_hz) + 1):
        time_s = k * core.dt_s
        if k == fail_step and motor is not None:
            physics.fail_rotor(motor - 1)
            core.set_unit_health(_health_without(motor))
        truth = physics.truth()
        setpoint = Setpoint(hold, _PROFILE.attitude(time_s), _PROFILE.body_rates(time_s))
        estimate = ideal_estimate(truth)
        output = core.step(time_s, estimate, setpoint)
        phase = _PROFILE.phase(time_s)
        score.add(
            time_s,
            StepSample.of_step(truth, estimate, setpoint, output, core.allocator.name, phase),
        )
        physics.advance(output.motors.throttle, substeps)
    return score.result(allocator, motor, vehicle)


def fly_processes(
    vehicle: Vehicle, allocator: str, motor: int, seed: int = 0, log_dir: Path | None = None
) -> MotorOutResult:
    """The flight through the physics and FC processes; the failure is a MAVLink command.

    The command reaches the physics a few frames after it is sent (UDP, then the next
    lockstep frame), so the window starts at the first control step the FC flags UNIT_OUT.
    """
    client = MavClient()
    physics_args, fc_args = airborne_args(vehicle, allocator, seed, HOLD_POS_NED_M, client.port)
    try:
        with SitlProcesses(physics_args, fc_args, log_dir=log_dir):  # the ideal world
            _prepare(client, vehicle)
            return _fly(client, vehicle, allocator, motor)
    finally:
        client.close()


def _prepare(client: MavClient, vehicle: Vehicle) -> None:
    """Offboard at the hold point, the pitch profile queued, armed."""
    client.wait_heartbeat(_SETUP_TIMEOUT_S)
    client.wait(lambda m: m.get_msgId() == M.MAVLINK_MSG_ID_HOME_POSITION, _SETUP_TIMEOUT_S, "home")
    cap = vehicle.limits.motor_thrust_cap_kgf
    echo = client.set_param("MOT_CAP_KGF", cap, M.MAV_PARAM_TYPE_REAL32)
    if abs(echo.param_value - cap) > 1e-6:
        raise RuntimeError(f"FC refused MOT_CAP_KGF {cap:g}")
    client.stream(M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP, EVERY_STEP_US)  # no truth: not scored on it
    for _ in range(3):
        client.send_position_target(HOLD_POS_NED_M)
        time.sleep(_SETPOINT_PERIOD_S)
    expect(client.command(M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 6, 0))
    p = _PROFILE
    ack = client.command(
        M.MAV_CMD_USER_1, 1, PITCH_DEG, p.ramp_up_s, p.hold_s, p.ramp_down_s, p.start_s
    )
    expect(ack, M.MAV_RESULT_IN_PROGRESS)
    client.send_position_target(HOLD_POS_NED_M)
    expect(client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1, keep=is_control_step))


def _fly(client: MavClient, vehicle: Vehicle, allocator: str, motor: int) -> MotorOutResult:
    t0_us: int | None = None
    score: _Score | None = None
    injected = False
    next_setpoint = time.monotonic()
    while True:
        if time.monotonic() >= next_setpoint:
            client.send_position_target(HOLD_POS_NED_M)
            next_setpoint = time.monotonic() + _SETPOINT_PERIOD_S
        msg = client.wait(is_control_step, 5.0, "OCTO_CONTROL_STEP")
        t0_us = msg.time_usec if t0_us is None else t0_us
        time_s = (msg.time_usec - t0_us) * 1e-6
        if not injected and time_s >= FAIL_AT_S:
            injected = True
            expect(
                client.command(
                    M.MAV_CMD_INJECT_FAILURE, M.FAILURE_UNIT_SYSTEM_MOTOR, M.FAILURE_TYPE_OFF,
                    motor, keep=is_control_step,
                )
            )  # fmt: skip
        if score is None and msg.flags & AllocationFlags.UNIT_OUT:
            score = _Score(time_s)
        if score is None:
            continue
        if not score.add(time_s, StepSample.from_message(msg)):
            return score.result(allocator, motor, vehicle)


def with_rotors(vehicle: Vehicle, max_thrust_kgf: float) -> Vehicle:
    """A hypothetical vehicle: the same but for rotors (and cap) of `max_thrust_kgf` each —
    to tell a thrust limit from a control limit, not a vehicle anyone flies."""
    rotor = dataclasses.replace(vehicle.rotor, max_thrust_kgf=max_thrust_kgf)
    limits = dataclasses.replace(vehicle.limits, motor_thrust_cap_kgf=max_thrust_kgf)
    return dataclasses.replace(vehicle, rotor=rotor, limits=limits)
