"""The FC's flight logic: arming, modes, setpoints, the trapezoid profile, failsafes.

Pure of I/O: the process feeds it estimates and GCS requests and sends what it returns or
reports through `Reporter` (and `sim_outbox`, for the simulator). Control runs in sim time;
link-loss timeouts and the failsafe hold-then-act delay in wall time.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from firmware_model import (
    FlightCore,
    FlightOutput,
    ProfilePhase,
    Setpoint,
    TrapezoidProfile,
    Vehicle,
    VehicleEstimate,
)
from firmware_model.rotation import euler_to_rot, quat_to_rot, rot_to_euler

from ..link import mavlink
from .modes import FlightMode
from .params import ALLOCATOR_NAMES, ParamStore, vehicle_from

__all__ = ["Commander", "Reporter"]

IDLE_THROTTLE = 0.15  # armed on the ground: rotors turn, no lift (1.7 kgf × 0.15² ≈ 0.04 kgf)
_ARRIVED_M = 0.1
_TOUCHDOWN_SPEED_MPS = 0.05
_TOUCHDOWN_HOLD_S = 0.5
_MAX_ARMING_TILT_RAD = math.radians(30.0)
_MIN_SETPOINT_RATE_HZ = 2.0
_SEV_INFO = mavlink.MAV_SEVERITY_INFO
_SEV_WARNING = mavlink.MAV_SEVERITY_WARNING
_SEV_CRITICAL = mavlink.MAV_SEVERITY_CRITICAL
_PROFILE_CMD = mavlink.MAV_CMD_USER_1
_UNITS = 4
_DLL_NONE, _DLL_HOLD, _DLL_LAND = 0, 1, 2  # NAV_DLL_ACT


class Reporter(Protocol):
    """Where the commander's messages go (STATUSTEXT and long-running command ACKs)."""

    def say(self, severity: int, text: str) -> None:
        """Send a STATUSTEXT."""

    def ack(self, command: int, result: int, progress: int = 0) -> None:
        """Send a COMMAND_ACK (IN_PROGRESS with progress, or the final result)."""


@dataclass
class _ProfileRun:
    """A trapezoid profile: queued until armed, then timed in flight time."""

    profile: TrapezoidProfile
    delay_s: float
    started: bool = False
    phase: ProfilePhase | None = None
    progress_pct: int = -1


def _yaw_of(R: np.ndarray) -> float:
    return float(rot_to_euler(R)[2])


class Commander:
    """Arming, modes, offboard, profile and failsafes around one FlightCore."""

    def __init__(self, vehicle: Vehicle, params: ParamStore, reporter: Reporter) -> None:
        self.base_vehicle = vehicle
        self.params = params
        self.report = reporter
        self.core = FlightCore(vehicle_from(vehicle, params), self.allocator_name)
        self._core_stale = False
        self.armed = False
        self.landed = True
        self.mode = FlightMode.POSCTL
        self.estimate: VehicleEstimate | None = None  # the last finite one (on_estimate)
        self.bad_estimates = 0  # non-finite estimates in a row, held over
        self.setpoint: Setpoint | None = None
        self.output: FlightOutput | None = None
        self.throttle = np.zeros(8)
        self.stepped = False  # the last on_estimate ran FlightCore
        self.time_s = 0.0
        self.arm_time_s = 0.0
        self._flight_start_pending = False
        self.hold_pos = np.zeros(3)
        self.hold_yaw_rad = 0.0
        self.takeoff_z_m = 0.0
        self._pos_sp = np.zeros(3)
        self._next_control_s = 0.0
        self._touchdown_s = 0.0
        self.offboard_pos: np.ndarray | None = None
        self.offboard_yaw_rad: float | None = None
        self.offboard_R: np.ndarray | None = None
        self._setpoint_wall: float | None = None  # monotonic time of the last setpoint
        self.profile: _ProfileRun | None = None
        self.motors_off: set[int] = set()
        self.sim_outbox: list[Any] = []  # MAVLink messages for the simulator, sent next frame
        self.failsafe: str | None = None
        self.home_set = False
        self.gcs_lost = False
        self._land_at_wall: float | None = None  # failsafe: holding, landing at this time

    # -- parameters -------------------------------------------------------------------
    @property
    def allocator_name(self) -> str:
        """The allocator CA_METHOD selects."""
        return ALLOCATOR_NAMES[int(self.params["CA_METHOD"])]

    def param_changed(self, name: str) -> None:
        """Apply a parameter: the allocator switches live, the rest on the next arming."""
        if name == "CA_METHOD":
            self.core.set_allocator(self.allocator_name)
            self._say_allocator_notice()
        elif self.params.spec(name) is not None and name not in _LINK_PARAMS:
            self._core_stale = True

    def refuse_param(self, name: str) -> str | None:
        """Why a parameter cannot change now (None: it can)."""
        if self.armed and name not in _LINK_PARAMS and name != "CA_METHOD":
            return f"{name} changes only while disarmed (the controller is rebuilt on arming)"
        return None

    # -- control, once per sensor frame ---------------------------------------------------
    def on_estimate(self, time_s: float, est: VehicleEstimate) -> np.ndarray:
        """Run the control step due at `time_s`; returns the eight throttles to send.

        A non-finite estimate is a lost sample: the last throttles hold (as a sample hold
        would) and the controller never sees it, so one bad frame cannot poison its state.
        """
        self.time_s = time_s
        self.stepped = False
        if not est.finite:
            self.bad_estimates += 1
            if self.bad_estimates == 1:
                self.report.say(_SEV_WARNING, "Simulator state not finite: holding the motors")
            return self.throttle
        if self.bad_estimates:
            self.report.say(
                _SEV_INFO, f"Simulator state finite again after {self.bad_estimates} samples"
            )
            self.bad_estimates = 0
        self.estimate = est
        if time_s + 1e-9 < self._next_control_s:
            return self.throttle
        self._next_control_s = time_s + 1.0 / self.params["CTRL_RATE_HZ"] - 1e-7
        if not self.armed:
            self.throttle = np.zeros(8)
            self.setpoint, self.output = None, None
            return self.throttle
        if self.landed and self.mode is not FlightMode.TAKEOFF:
            # A unit that is out stays still on the ground too: its lone rotor would turn it.
            self.throttle = IDLE_THROTTLE * np.repeat(np.array(self.core.unit_healthy, float), 2)
            self.setpoint, self.output = None, None
            return self.throttle
        if self._flight_start_pending:
            # Flight time starts at the first armed step, as an in-process run starts at 0.
            self._flight_start_pending = False
            self.arm_time_s = time_s
            if self.profile is not None and not self.profile.started:
                self._start_profile(self.profile)
        setpoint = self._setpoint(time_s, est)
        self.stepped = True
        self.setpoint = setpoint
        self.output = self.core.step(self._since_arm_s(time_s), est, setpoint)
        self.throttle = self.output.motors.throttle
        self._after_step(time_s, est)
        return self.throttle

    def _setpoint(self, time_s: float, est: VehicleEstimate) -> Setpoint:
        dt = 1.0 / self.params["CTRL_RATE_HZ"]
        yaw = self.hold_yaw_rad
        if self.mode is FlightMode.TAKEOFF:
            step = self.params["MPC_TKO_SPEED"] * dt
            self._pos_sp[2] = max(self.takeoff_z_m, self._pos_sp[2] - step)
            pos = self._pos_sp
        elif self.mode is FlightMode.LAND:
            step = self.params["MPC_LAND_SPEED"] * dt
            self._pos_sp[2] = min(self._pos_sp[2] + step, float(est.pos_ned_m[2]) + 1.0)
            pos = self._pos_sp
        elif self.mode is FlightMode.OFFBOARD:
            pos = self.offboard_pos if self.offboard_pos is not None else self.hold_pos
            if self.offboard_yaw_rad is not None:
                yaw = self.offboard_yaw_rad
        else:
            pos = self.hold_pos
        if self.mode is FlightMode.OFFBOARD and self.offboard_R is not None:
            R = self.offboard_R
        elif self.profile is not None and self.profile.started:
            R = self.profile.profile.attitude(self._since_arm_s(time_s), yaw)
        else:
            R = euler_to_rot(0.0, 0.0, yaw)
        return Setpoint(np.array(pos, dtype=float), R)

    def _after_step(self, time_s: float, est: VehicleEstimate) -> None:
        if self.mode is FlightMode.TAKEOFF:
            if abs(float(est.pos_ned_m[2]) - self.takeoff_z_m) < _ARRIVED_M:
                self.hold_pos = np.array([self._pos_sp[0], self._pos_sp[1], self.takeoff_z_m])
                self.mode = FlightMode.LOITER
                self.report.say(_SEV_INFO, "Takeoff complete: holding")
            elif self._pos_sp[2] < float(est.pos_ned_m[2]) - 0.05:
                self.landed = False
        elif self.mode is FlightMode.LAND:
            if abs(float(est.vel_ned_mps[2])) < _TOUCHDOWN_SPEED_MPS:
                if time_s - self._touchdown_s >= _TOUCHDOWN_HOLD_S:
                    self.landed = True
                    self.report.say(_SEV_INFO, "Landed: disarming")
                    self.disarm(force=True)
                    return
            else:
                self._touchdown_s = time_s
        if self.profile is not None and self.profile.started:
            self._profile_progress(self._since_arm_s(time_s))

    # -- arming and modes -------------------------------------------------------------------
    def prearm_failure(self) -> str | None:
        """The first failing pre-arm check (None: ready to arm)."""
        est = self.estimate
        if est is None:
            return "no simulator data"
        if not self.home_set:
            return "no GPS fix / home position yet"
        if self.failsafe is not None:
            return f"failsafe active: {self.failsafe}"
        tilt = math.acos(max(-1.0, min(1.0, float(quat_to_rot(est.q_wb)[2, 2]))))
        if tilt > _MAX_ARMING_TILT_RAD:
            return f"vehicle tilted {math.degrees(tilt):.0f} deg (max 30)"
        if self.mode in (FlightMode.TAKEOFF, FlightMode.LAND):
            return f"cannot arm in {self.mode.name}"
        if self.mode is FlightMode.OFFBOARD and not self.offboard_fresh(None, entering=True):
            return "offboard setpoints not streaming"
        return None

    def arm(self) -> str | None:
        """Arm after the pre-arm checks; returns why not, or None."""
        if self.armed:
            return None
        reason = self.prearm_failure()
        if reason is not None:
            return reason
        if self._core_stale:
            self.core = FlightCore(
                vehicle_from(self.base_vehicle, self.params), self.allocator_name
            )
            self.core.set_unit_health(self._unit_health())
            self._core_stale = False
        else:
            self.core.reset()
        self.armed = True
        self.arm_time_s = self.time_s
        self._flight_start_pending = True
        self._next_control_s = 0.0
        self._hold_here()
        if self.mode is FlightMode.OFFBOARD:
            self.landed = False  # offboard flies from the first step; the client is in charge
        self.report.say(_SEV_INFO, f"Armed in {self.mode.name} ({self.allocator_name})")
        self._say_allocator_notice()
        return None

    def _say_allocator_notice(self) -> None:
        """Say once why the allocator cannot run as designed (MN weights of another vehicle or
        nullspace), as it is chosen or armed with: every step it falls back, counted."""
        notice = self.core.allocator.notice
        if notice is not None:
            self.report.say(_SEV_WARNING, notice)

    def disarm(self, force: bool = False) -> str | None:
        """Disarm; in the air only when forced."""
        if not self.armed:
            return None
        if not self.landed and not force:
            return "in the air: land first, or force-disarm (param2 = 21196)"
        self.armed = False
        self.throttle = np.zeros(8)
        self._land_at_wall = None
        self._end_profile(mavlink.MAV_RESULT_FAILED, "disarmed")
        self.mode = FlightMode.POSCTL
        self.report.say(_SEV_INFO, "Disarmed")
        return None

    def set_mode(self, mode: FlightMode, wall_now: float) -> str | None:
        """Switch flight mode; returns why not, or None. A pilot's mode change ends a
        failsafe's pending landing (the pilot has taken over)."""
        if mode is self.mode:
            return None
        self._land_at_wall = None
        if mode is FlightMode.OFFBOARD and not self.offboard_fresh(wall_now, entering=True):
            return "offboard needs setpoints streaming at >= 2 Hz first"
        if mode is FlightMode.TAKEOFF:
            return self.takeoff(None)
        if mode is FlightMode.LAND:
            return self.land()
        self._hold_here()
        self.mode = mode
        return None

    def takeoff(self, height_m: float | None) -> str | None:
        """Climb to `height_m` above home (None: MIS_TAKEOFF_ALT)."""
        if not self.armed:
            return "arm first"
        if not self.landed:
            return "already flying"
        if self.estimate is None:
            return "no simulator data"
        height = self.params["MIS_TAKEOFF_ALT"] if height_m is None else height_m
        if not 0.5 <= height <= 100.0:
            return f"takeoff height {height:g} m outside [0.5, 100] m"
        self._hold_here()
        self._pos_sp = self.hold_pos.copy()
        self.takeoff_z_m = float(self.estimate.pos_ned_m[2]) - height
        self.mode = FlightMode.TAKEOFF
        self.core.reset()
        self.report.say(_SEV_INFO, f"Taking off to {height:.1f} m")
        return None

    def land(self) -> str | None:
        """Descend where the vehicle is and disarm on touchdown."""
        if not self.armed or self.landed:
            return "not flying"
        self._hold_here()
        self._pos_sp = self.hold_pos.copy()
        self._touchdown_s = self.time_s
        self.mode = FlightMode.LAND
        self.report.say(_SEV_INFO, "Landing")
        return None

    def _hold_here(self) -> None:
        if self.estimate is not None:
            self.hold_pos = np.array(self.estimate.pos_ned_m, dtype=float)
            self.hold_yaw_rad = _yaw_of(self.estimate.R_wb)

    # -- offboard -------------------------------------------------------------------------
    def offboard_fresh(self, wall_now: float | None, entering: bool = False) -> bool:
        """Setpoints streaming: to enter, one in the last 0.5 s (2 Hz); then within the timeout.

        One recent setpoint is enough to enter, as in PX4: MAVSDK sends one, then switches,
        then streams at 20 Hz.
        """
        if self._setpoint_wall is None:
            return False
        if wall_now is None:
            wall_now = time.monotonic()
        limit = 1.0 / _MIN_SETPOINT_RATE_HZ if entering else self.params["COM_OF_LOSS_T"]
        return wall_now - self._setpoint_wall <= limit

    def offboard_position(self, pos_ned_m: np.ndarray, yaw_rad: float | None, wall: float) -> None:
        """SET_POSITION_TARGET_LOCAL_NED: the offboard position (and heading) target."""
        self.offboard_pos = pos_ned_m
        self.offboard_yaw_rad = yaw_rad
        self.offboard_R = None
        self._setpoint_wall = wall

    def offboard_attitude(self, q_wb: np.ndarray, wall: float) -> None:
        """SET_ATTITUDE_TARGET: the attitude setpoint; position keeps holding."""
        self.offboard_R = quat_to_rot(q_wb / np.linalg.norm(q_wb))
        self._setpoint_wall = wall

    # -- profile ------------------------------------------------------------------------
    def queue_profile(self, profile: TrapezoidProfile, delay_s: float) -> str | None:
        """MAV_CMD_USER_1: run now (flying), or queue it for arming into OFFBOARD (scripts)."""
        if not self.armed and self.mode is not FlightMode.OFFBOARD:
            return "arm and take off first (or queue it in OFFBOARD before arming)"
        if self.armed and self.mode in (FlightMode.TAKEOFF, FlightMode.LAND):
            return f"not while in {self.mode.name}"
        if self.armed and self.landed:
            return "take off first"
        if self.profile is not None:
            self._end_profile(mavlink.MAV_RESULT_FAILED, "replaced")
        run = _ProfileRun(profile, delay_s)
        self.profile = run
        if self.armed:
            self._start_profile(run)
        else:
            self.report.say(_SEV_INFO, f"Profile queued: starts {delay_s:g} s after arming")
        return None

    def _start_profile(self, run: _ProfileRun) -> None:
        start = self._since_arm_s(self.time_s) + run.delay_s
        p = run.profile
        run.profile = TrapezoidProfile(
            p.axis, p.amplitude_rad, p.ramp_up_s, p.hold_s, p.ramp_down_s, start
        )
        run.started = True

    def _profile_progress(self, flight_s: float) -> None:
        run = self.profile
        assert run is not None
        p = run.profile
        phase = p.phase(flight_s)
        span = max(p.end_s - p.start_s, 1e-9)
        pct = int(max(0.0, min(1.0, (flight_s - p.start_s) / span)) * 100.0) // 10 * 10
        if phase is not run.phase:
            run.phase = phase
            self.report.say(_SEV_INFO, f"Profile {p.axis}: {phase.name.lower().replace('_', ' ')}")
        if phase is ProfilePhase.DONE:
            self._end_profile(mavlink.MAV_RESULT_ACCEPTED, None)
        elif pct != run.progress_pct:
            run.progress_pct = pct
            self.report.ack(_PROFILE_CMD, mavlink.MAV_RESULT_IN_PROGRESS, pct)

    def _end_profile(self, result: int, why: str | None) -> None:
        if self.profile is None:
            return
        self.profile = None
        if why is not None:
            self.report.say(_SEV_WARNING, f"Profile aborted: {why}")
        self.report.ack(_PROFILE_CMD, result, 100 if result == mavlink.MAV_RESULT_ACCEPTED else 0)

    def _since_arm_s(self, time_s: float) -> float:
        """Flight time, exact to the microsecond of the sim clock, whatever the arming time
        (a raw float difference rounds differently for different offsets and would move a
        profile corner by a control step from one run to the next)."""
        return round((time_s - self.arm_time_s) * 1e6) / 1e6

    @property
    def profile_phase(self) -> int:
        """OCTO_PROFILE_PHASE of the running profile (255: none)."""
        run = self.profile
        if run is None or not run.started:
            return mavlink.OCTO_PROFILE_NONE
        return int(run.profile.phase(self._since_arm_s(self.time_s)))

    # -- failsafes --------------------------------------------------------------------------
    def wall_tick(self, wall_now: float, gcs_heard_wall: float | None) -> None:
        """Link-loss checks in wall time: offboard setpoints and the GCS heartbeat; then a
        failsafe's hold-then-land, COM_FAIL_ACT_T after it began (as PX4's failsafe delay)."""
        if self.armed and self.mode is FlightMode.OFFBOARD and not self.offboard_fresh(wall_now):
            land = int(self.params["COM_OBL_ACT"]) == 1
            self.offboard_R = None
            self._failsafe_hold("offboard setpoints lost", land, wall_now)
        self._check_gcs(wall_now, gcs_heard_wall)
        if self._land_at_wall is not None and wall_now >= self._land_at_wall:
            self._land_at_wall = None
            if self.armed and not self.landed and self.mode is FlightMode.LOITER:
                self.land()

    def _check_gcs(self, wall_now: float, gcs_heard_wall: float | None) -> None:
        """GCS heartbeat older than COM_DL_LOSS_T: NAV_DLL_ACT once; say when it is back."""
        if gcs_heard_wall is None:
            return  # no GCS yet: nothing to lose
        lost = wall_now - gcs_heard_wall > self.params["COM_DL_LOSS_T"]
        if lost == self.gcs_lost:
            return
        self.gcs_lost = lost
        if not lost:
            pending = self._land_at_wall is not None
            self._land_at_wall = None  # the link is back before the landing began: keep holding
            self.report.say(
                _SEV_INFO,
                "GCS link regained" + (": holding, landing cancelled" if pending else ""),
            )
            return
        action = int(self.params["NAV_DLL_ACT"])
        if action == _DLL_NONE or not self.armed or self.landed:
            self.report.say(_SEV_WARNING, "GCS link lost (no action: NAV_DLL_ACT 0 or landed)")
        elif self.mode is FlightMode.LAND:
            self.report.say(_SEV_WARNING, "Failsafe: GCS link lost: already landing")
        else:
            self._failsafe_hold("GCS link lost", action == _DLL_LAND, wall_now)

    def _failsafe_hold(self, why: str, land: bool, wall_now: float) -> None:
        """Hold position now; with `land`, land COM_FAIL_ACT_T (wall seconds) later."""
        delay_s = float(self.params["COM_FAIL_ACT_T"])
        if land and delay_s <= 0.0:
            self.report.say(_SEV_WARNING, f"Failsafe: {why}: landing")
            self.land()
            return
        self._hold_here()
        self.mode = FlightMode.LOITER
        self._land_at_wall = wall_now + delay_s if land else None
        then = f", landing in {delay_s:g} s" if land else ""
        self.report.say(_SEV_WARNING, f"Failsafe: {why}: holding{then}")

    # -- failures -----------------------------------------------------------------------------
    def inject_motor_failure(self, motors: list[int], failed: bool) -> None:
        """MAV_CMD_INJECT_FAILURE for motors (0-based): forwarded to the simulator, where the
        rotor stops, and taken as the health flag (a unit with a failed rotor is shut down)."""
        for motor in motors:
            if failed:
                self.motors_off.add(motor)
            else:
                self.motors_off.discard(motor)
        instance = 0 if len(motors) > 1 else motors[0] + 1
        self.sim_outbox.append(
            mavlink.MAVLink_command_long_message(
                0, 0, mavlink.MAV_CMD_INJECT_FAILURE, 0,
                mavlink.FAILURE_UNIT_SYSTEM_MOTOR,
                mavlink.FAILURE_TYPE_OFF if failed else mavlink.FAILURE_TYPE_OK,
                instance, 0, 0, 0, 0,
            )
        )  # fmt: skip
        health = self._unit_health()
        self.core.set_unit_health(health)
        out = [i + 1 for i, ok in enumerate(health) if not ok]
        which = "every motor" if instance == 0 else f"motor {instance}"
        self.report.say(
            _SEV_CRITICAL if failed else _SEV_INFO,
            f"{which} {'failed' if failed else 'restored'}: "
            + (f"unit {', '.join(map(str, out))} shut down" if out else "all units flying"),
        )

    def _unit_health(self) -> tuple[bool, ...]:
        """A unit is healthy while neither of its two rotors has failed."""
        return tuple(
            2 * i not in self.motors_off and 2 * i + 1 not in self.motors_off for i in range(_UNITS)
        )

    def simulator_lost(self, why: str) -> None:
        """The physics link is gone: nothing left to fly; disarm and wait for a new run."""
        self.failsafe = f"simulator lost ({why})"
        self.report.say(_SEV_CRITICAL, f"Failsafe: simulator lost ({why}); waiting for a new run")
        if self.armed:
            self.landed = True
            self.disarm(force=True)
        self.estimate = None
        self.home_set = False

    def simulator_connected(self) -> None:
        """A new physics run: start from a clean, landed, disarmed state."""
        self.failsafe = None
        self.armed = False
        self.landed = True
        self.mode = FlightMode.POSCTL
        self.motors_off.clear()
        self.sim_outbox.clear()  # a new physics run starts with every rotor turning
        self.core.set_unit_health(self._unit_health())
        self.gcs_lost = False
        self._land_at_wall = None
        self._next_control_s = 0.0
        self.core.reset()


_LINK_PARAMS = frozenset(
    {
        "MIS_TAKEOFF_ALT",
        "MPC_TKO_SPEED",
        "MPC_LAND_SPEED",
        "COM_OF_LOSS_T",
        "COM_OBL_ACT",
        "COM_DL_LOSS_T",
        "NAV_DLL_ACT",
        "COM_SIM_LOSS_T",
        "COM_FAIL_ACT_T",
    }
)
"""Parameters the commander reads live, which never need the controller rebuilt."""
