"""The FC's flight logic: arming, modes and the control step around one FlightCore.

Pure of I/O: the process feeds it estimates and GCS requests; it reports through `Reporter`,
queues what the simulator must hear (`take_sim_messages`) and leaves each sensor frame's
result as a frozen `ControlSnapshot` for telemetry. Setpoints, the profile run, the link-loss
failsafes, motor failures and the parameters' FlightCore each live in a module of their own.
Control runs in sim time; link-loss timeouts and the failsafe hold-then-act delay in wall time.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from firmware_model import (
    ROTOR_COUNT,
    FlightCore,
    FlightOutput,
    Setpoint,
    StageLap,
    TrapezoidProfile,
    Vehicle,
    VehicleEstimate,
)
from firmware_model.rotation import quat_to_rot

from ..geo import GeoOrigin
from ..link import mavlink
from .clock import FlightClock
from .core_params import CoreParams
from .failsafes import LinkFailsafes
from .injection import FailureInjection
from .manual import ManualSticks
from .mission import MissionEnd, MissionRun
from .mission_items import MissionItem
from .modes import FlightMode, current_mode
from .offboard import OffboardTargets
from .params import ParamStore
from .profile_run import ProfileRun
from .reporter import SEV_CRITICAL, SEV_INFO, SEV_WARNING, Reporter
from .rtl import ReturnToLaunch
from .setpoints import Setpoints
from .snapshot import ControlSnapshot

__all__ = ["IDLE_THROTTLE", "Commander"]

IDLE_THROTTLE = 0.15  # armed on the ground: rotors turn, no lift (1.7 kgf × 0.15² ≈ 0.04 kgf)
_TOUCHDOWN_SPEED_MPS = 0.05
_TOUCHDOWN_HOLD_S = 0.5
_MAX_ARMING_TILT_RAD = math.radians(30.0)


class Commander:
    """Arming, modes and the control step; the parts it composes do the rest."""

    def __init__(self, vehicle: Vehicle, params: ParamStore, reporter: Reporter) -> None:
        self.params = params
        self.report = reporter
        self.core_params = CoreParams(vehicle, params, reporter)
        self.clock = FlightClock()
        self.offboard = OffboardTargets(params)
        self.manual = ManualSticks(params)
        self.setpoints = Setpoints(params, self.offboard, self.manual)
        self.rtl = ReturnToLaunch(params, self.setpoints)
        self.profile = ProfileRun(reporter)
        self.mission = MissionRun(params, self.setpoints, self.profile)
        self.failsafes = LinkFailsafes(params, self.offboard, self.manual, reporter)
        self.failures = FailureInjection(reporter)
        self._armed = False
        self._landed = True
        self._mode = FlightMode.POSCTL
        self._intended = FlightMode.POSCTL  # the mode a user last asked for (CURRENT_MODE)
        self._reported: tuple[FlightMode, FlightMode] | None = None  # in the last CURRENT_MODE
        self._failsafe: str | None = None  # why the simulator is lost
        self._home_set = False
        self._home_ned_m = np.zeros(3)  # home in the local frame
        self._home_origin: GeoOrigin | None = None  # home's geodetic frame, for mission items
        self._estimator_fit = True  # the estimate is fit to fly on (EKF2_REQ_GPS_H met)
        self._estimate: VehicleEstimate | None = None  # the last finite one
        self._bad_estimates = 0  # non-finite estimates in a row, held over
        self._setpoint: Setpoint | None = None
        self._output: FlightOutput | None = None
        self._throttle = np.zeros(ROTOR_COUNT)
        self._touchdown_s = 0.0
        self.lap: StageLap | None = None  # told the end of each FlightCore stage (timing)
        self.snapshot = self._snapshot(stepped=False)

    # -- what others read -----------------------------------------------------------------
    @property
    def armed(self) -> bool:
        """Motors armed."""
        return self._armed

    @property
    def landed(self) -> bool:
        """On the ground (armed or not)."""
        return self._landed

    @property
    def mode(self) -> FlightMode:
        """The flight mode."""
        return self._mode

    @property
    def failsafe(self) -> str | None:
        """Why the simulator is lost (None: it is not)."""
        return self._failsafe

    @property
    def core(self) -> FlightCore:
        """The FlightCore flying now (rebuilt on arming when a parameter asks for it)."""
        return self.core_params.core

    # -- parameters -------------------------------------------------------------------------
    def param_changed(self, name: str) -> None:
        """Apply a parameter: the allocator switches live, the rest on the next arming."""
        self.core_params.changed(name)

    def refuse_param(self, name: str) -> str | None:
        """Why a parameter cannot change now (None: it can)."""
        return self.core_params.refusal(name, self._armed)

    # -- control, once per sensor frame -----------------------------------------------------
    def on_estimate(self, time_s: float, est: VehicleEstimate) -> np.ndarray:
        """Run the control step due at `time_s`; returns the rotor throttles to send.

        A non-finite estimate is a lost sample: the last throttles hold (as a sample hold
        would) and the controller never sees it, so one bad frame cannot poison its state.
        """
        self.clock.tick(time_s)
        stepped = False
        if self._accept(est) and self.clock.control_due(self.params["CTRL_RATE_HZ"]):
            stepped = self._control_step(est)
        self.snapshot = self._snapshot(stepped)
        return self._throttle

    def _accept(self, est: VehicleEstimate) -> bool:
        """Keep a finite estimate; count non-finite ones in a row, saying when they start, end."""
        if not est.finite:
            self._bad_estimates += 1
            if self._bad_estimates == 1:
                self.report.say(SEV_WARNING, "Simulator state not finite: holding the motors")
            return False
        if self._bad_estimates:
            self.report.say(
                SEV_INFO, f"Simulator state finite again after {self._bad_estimates} samples"
            )
            self._bad_estimates = 0
        self._estimate = est
        return True

    def _control_step(self, est: VehicleEstimate) -> bool:
        """One control step; True when FlightCore ran (not while disarmed or on the ground)."""
        if not self._armed:
            self._idle(np.zeros(ROTOR_COUNT))
            return False
        if self._landed and self._mode not in (FlightMode.TAKEOFF, FlightMode.MISSION):
            # A unit that is out stays still on the ground too: its lone rotor would turn it.
            self._idle(IDLE_THROTTLE * self.failures.rotors_running())
            return False
        if self.clock.start_flight():
            self.profile.start(self.clock.flight_s())
        flight_s = self.clock.flight_s()
        flies_as = self._mode
        if flies_as is FlightMode.MISSION:
            self._fly_mission(est, flight_s)
            if self._mode is FlightMode.MISSION:
                flies_as = FlightMode.TAKEOFF if self.mission.taking_off else FlightMode.LOITER
            else:
                flies_as = self._mode
        self._setpoint = self.setpoints.next(flies_as, est, self.profile, flight_s)
        self._output = self.core.step(flight_s, est, self._setpoint, self.lap)
        self._throttle = self._output.motors.throttle
        self._after_step(est)
        return True

    def _idle(self, throttle: np.ndarray) -> None:
        self._throttle = throttle
        self._setpoint, self._output = None, None

    def _fly_mission(self, est: VehicleEstimate, flight_s: float) -> None:
        """The mission's step before the control step: where it stands, and how it ends."""
        end = self.mission.step(est, flight_s, self._landed)
        if end is MissionEnd.HOLD:
            self.report.say(SEV_INFO, "Mission finished: holding")
            self.hold()
        elif end is MissionEnd.LAND:
            self.report.say(SEV_INFO, "Mission: landing")
            self.land()
        elif end is MissionEnd.RETURN:
            self.return_to_launch()

    def _after_step(self, est: VehicleEstimate) -> None:
        """Mode transitions the step's estimate brings: lift-off, takeoff height, touchdown."""
        if self._mode is FlightMode.MISSION:
            climbing = self.mission.taking_off
            if self._landed and (not climbing or self.setpoints.lifting_off(est)):
                self._landed = False
        elif self._mode is FlightMode.TAKEOFF:
            if self.setpoints.takeoff_reached(est):
                self._mode = FlightMode.LOITER
                self.report.say(SEV_INFO, "Takeoff complete: holding")
            elif self.setpoints.lifting_off(est):
                self._landed = False
        elif self._mode is FlightMode.RTL and self.rtl.over_home(est):
            self.report.say(SEV_INFO, "RTL: landing at home")
            self.land(self._home_ned_m)
        elif self._mode is FlightMode.LAND:
            if abs(float(est.vel_ned_mps[2])) < _TOUCHDOWN_SPEED_MPS:
                if self.clock.time_s - self._touchdown_s >= _TOUCHDOWN_HOLD_S:
                    self._landed = True
                    self.report.say(SEV_INFO, "Landed: disarming")
                    self.disarm(force=True)
                    return
            else:
                self._touchdown_s = self.clock.time_s
        self.profile.track(self.clock.flight_s())

    def _snapshot(self, stepped: bool) -> ControlSnapshot:
        return ControlSnapshot(
            time_s=self.clock.time_s,
            estimate=self._estimate,
            setpoint=self._setpoint,
            output=self._output,
            throttle=self._throttle,
            stepped=stepped,
            allocator_id=self.core_params.allocator_id,
            profile_phase=self.profile.phase_id(self.clock.flight_s()),
            motor_limit_n=self.core.vehicle.motor_limit_n,
        )

    # -- arming and modes -------------------------------------------------------------------
    def prearm_failure(self) -> str | None:
        """The first failing pre-arm check (None: ready to arm)."""
        est = self._estimate
        if est is None:
            return "no simulator data"
        if not self._home_set:
            return "no GPS fix / home position yet"
        if not self._estimator_fit:
            return "estimator not ready (needs EKF2_REQ_GPS_H s of unbroken GPS aiding)"
        if self._failsafe is not None:
            return f"failsafe active: {self._failsafe}"
        tilt = math.acos(max(-1.0, min(1.0, float(quat_to_rot(est.q_wb)[2, 2]))))
        if tilt > _MAX_ARMING_TILT_RAD:
            return f"vehicle tilted {math.degrees(tilt):.0f} deg (max 30)"
        if self._mode in (FlightMode.TAKEOFF, FlightMode.LAND):
            return f"cannot arm in {self._mode.name}"
        if self._mode is FlightMode.OFFBOARD and not self.offboard.fresh(None, entering=True):
            return "offboard setpoints not streaming"
        return None

    def arm(self) -> str | None:
        """Arm after the pre-arm checks; returns why not, or None."""
        if self._armed:
            return None
        reason = self.prearm_failure()
        if reason is not None:
            return reason
        if self._mode is FlightMode.MISSION:
            reason = self.mission.start(self._home_origin, self._home_ned_m, landed=True)
            if reason is not None:
                return f"mission: {reason}"
        self.core_params.for_flight(self.failures.unit_health())
        self._armed = True
        self.clock.arm()
        self.setpoints.hold_here(self._estimate)
        if self._mode is FlightMode.OFFBOARD:
            self._landed = False  # offboard flies from the first step; the client is in charge
        self.report.say(SEV_INFO, f"Armed in {self._mode.name} ({self.core_params.allocator_name})")
        self.core_params.say_notice()
        return None

    def disarm(self, force: bool = False) -> str | None:
        """Disarm; in the air only when forced."""
        if not self._armed:
            return None
        if not self._landed and not force:
            return "in the air: land first, or force-disarm (param2 = 21196)"
        self._armed = False
        self._throttle = np.zeros(ROTOR_COUNT)
        self.failsafes.cancel_landing()
        self.profile.end(mavlink.MAV_RESULT_FAILED, "disarmed")
        self._mode = FlightMode.POSCTL
        self._intended = FlightMode.POSCTL
        self.report.say(SEV_INFO, "Disarmed")
        self.snapshot = self._snapshot(stepped=False)
        return None

    def set_mode(self, mode: FlightMode, wall_now: float) -> str | None:
        """Switch flight mode; returns why not, or None. A pilot's mode change ends a
        failsafe's pending landing (the pilot has taken over)."""
        reason = self._switch(mode, wall_now)
        if reason is None:
            self._intended = mode
        return reason

    def _switch(self, mode: FlightMode, wall_now: float) -> str | None:
        if mode is self._mode:
            return None
        self.failsafes.cancel_landing()
        if mode is FlightMode.OFFBOARD and not self.offboard.fresh(wall_now, entering=True):
            return "offboard needs setpoints streaming at >= 2 Hz first"
        if mode is FlightMode.TAKEOFF:
            return self.takeoff(None)
        if mode is FlightMode.LAND:
            return self.land()
        if mode is FlightMode.RTL:
            return self.return_to_launch()
        if mode is FlightMode.MISSION:
            return self.start_mission()
        self.setpoints.hold_here(self._estimate)
        self._mode = mode
        return None

    def takeoff(self, height_m: float | None) -> str | None:
        """Climb to `height_m` above home (None: MIS_TAKEOFF_ALT)."""
        if not self._armed:
            return "arm first"
        if not self._landed:
            return "already flying"
        if self._estimate is None:
            return "no simulator data"
        height = self.params["MIS_TAKEOFF_ALT"] if height_m is None else height_m
        if not 0.5 <= height <= 100.0:
            return f"takeoff height {height:g} m outside [0.5, 100] m"
        self.setpoints.start_takeoff(self._estimate, height)
        self._mode = FlightMode.TAKEOFF
        self.core.reset()
        self.report.say(SEV_INFO, f"Taking off to {height:.1f} m")
        return None

    def land(self, above_ned_m: np.ndarray | None = None) -> str | None:
        """Descend where the vehicle is (or onto `above_ned_m`) and disarm on touchdown."""
        if not self._armed or self._landed:
            return "not flying"
        self.setpoints.start_landing(self._estimate, above_ned_m)
        self._touchdown_s = self.clock.time_s
        self._mode = FlightMode.LAND
        self.report.say(SEV_INFO, "Landing")
        return None

    def hold(self) -> None:
        """Hold where the vehicle is, in LOITER (a failsafe's first action)."""
        self.setpoints.hold_here(self._estimate)
        self._mode = FlightMode.LOITER

    def _flying(self) -> str | None:
        """Why guided commands cannot fly now (None: they can)."""
        if not self._armed or self._landed or self._estimate is None:
            return "not flying"
        if self._mode in (FlightMode.TAKEOFF, FlightMode.LAND):
            return f"not while in {self._mode.name}"
        return None

    def return_to_launch(self) -> str | None:
        """AUTO.RTL: climb to RTL_RETURN_ALT above home, return above it, land."""
        reason = self._flying()
        if reason is not None or self._estimate is None:
            return reason
        if not self._home_set:
            return "no home position"
        self.failsafes.cancel_landing()
        height_m = self.rtl.start(self._estimate, self._home_ned_m)
        self._mode = FlightMode.RTL
        self.report.say(SEV_INFO, f"RTL: return at {height_m:.1f} m above home")
        return None

    def start_mission(self) -> str | None:
        """AUTO.MISSION: fly the uploaded mission from its current item (disarmed: from arming)."""
        if not self.mission.items:
            return "no mission uploaded"
        if self._armed:
            if self._mode in (FlightMode.TAKEOFF, FlightMode.LAND):
                return f"not while in {self._mode.name}"
            reason = self.mission.start(self._home_origin, self._home_ned_m, self._landed)
            if reason is not None:
                return reason
            self.failsafes.cancel_landing()
            self.setpoints.hold_here(self._estimate)
            self.report.say(SEV_INFO, f"Mission started at item {self.mission.current}")
        self._mode = FlightMode.MISSION
        return None

    def mission_upload_refusal(self) -> str | None:
        """Why the stored mission cannot be replaced now (None: it can)."""
        if self._armed and self._mode is FlightMode.MISSION:
            return "the mission is being flown: switch to HOLD first"
        return None

    def replace_mission(self, items: tuple[MissionItem, ...]) -> None:
        """A new (or cleared) mission, flown from its first item."""
        self.mission.replace(items)

    def current_mode(self) -> Any:
        """CURRENT_MODE: the mode flown and the one the user last asked for."""
        self._reported = (self._mode, self._intended)
        return current_mode(self._mode, self._intended)

    def take_gcs_messages(self) -> list[Any]:
        """For every GCS link, as they happen: MISSION_ITEM_REACHED, and MISSION_CURRENT and
        CURRENT_MODE when they changed."""
        mission = self.mission
        msgs: list[Any] = [mavlink.MAVLink_mission_item_reached_message(s) for s in mission.reached]
        mission.reached.clear()
        if mission.changed:
            mission.changed = False
            msgs.append(mission.current_message(self._mode is FlightMode.MISSION))
        if self._reported != (self._mode, self._intended):
            msgs.append(self.current_mode())
        return msgs

    def reposition(self, target_ned_m: np.ndarray, speed_mps: float | None) -> str | None:
        """DO_REPOSITION: glide to the target in LOITER and hold there (PX4's "go to")."""
        reason = self._flying()
        if reason is not None or self._estimate is None:
            return reason
        self.failsafes.cancel_landing()
        self.setpoints.hold_here(self._estimate)
        self.setpoints.glide_to(target_ned_m, speed_mps or self.setpoints.cruise_mps)
        self._mode = FlightMode.LOITER
        return None

    def change_speed(self, speed_mps: float | None) -> None:
        """DO_CHANGE_SPEED: the speed of guided moves from now on (None: MPC_XY_CRUISE)."""
        self.setpoints.speed_mps = speed_mps
        self.setpoints.set_glide_speed(self.setpoints.cruise_mps)

    def face(self, yaw_rad: float) -> str | None:
        """CONDITION_YAW: turn to a heading (not in OFFBOARD, where the client sets it)."""
        reason = self._flying()
        if reason is None and self._mode is FlightMode.OFFBOARD:
            reason = "the offboard client sets the heading"
        if reason is None:
            self.setpoints.hold_yaw_rad = yaw_rad
        return reason

    # -- offboard, profile, failsafes, failures ------------------------------------------------
    def offboard_position(self, pos_ned_m: np.ndarray, yaw_rad: float | None, wall: float) -> None:
        """SET_POSITION_TARGET_LOCAL_NED: the offboard position (and heading) target."""
        self.offboard.set_position(pos_ned_m, yaw_rad, wall)

    def manual_control(self, x: float, y: float, z: float, r: float, wall: float) -> None:
        """MANUAL_CONTROL: the sticks POSCTL flies by (see `manual`)."""
        self.manual.on_input(x, y, z, r, wall)

    def offboard_attitude(self, q_wb: np.ndarray, wall: float) -> None:
        """SET_ATTITUDE_TARGET: the attitude setpoint; position keeps holding."""
        self.offboard.set_attitude(q_wb, wall)

    def queue_profile(self, profile: TrapezoidProfile, delay_s: float) -> str | None:
        """MAV_CMD_USER_1: run now (flying), or queue it for arming into OFFBOARD (scripts)."""
        if not self._armed and self._mode is not FlightMode.OFFBOARD:
            return "arm and take off first (or queue it in OFFBOARD before arming)"
        if self._armed and self._mode in (FlightMode.TAKEOFF, FlightMode.LAND):
            return f"not while in {self._mode.name}"
        if self._armed and self._landed:
            return "take off first"
        self.profile.queue(profile, delay_s, self.clock.flight_s() if self._armed else None)
        return None

    def wall_tick(self, wall_now: float, gcs_heard_wall: float | None) -> None:
        """Link-loss checks in wall time, and a failsafe's landing when its hold is over."""
        self.failsafes.tick(wall_now, gcs_heard_wall, self)

    def inject_motor_failure(self, motors: list[int], failed: bool) -> None:
        """MAV_CMD_INJECT_FAILURE for motors (0-based): forwarded to the simulator, where the
        rotor stops, and taken as the health flag (a unit with a failed rotor is shut down)."""
        self.core.set_unit_health(self.failures.inject_motors(motors, failed))

    def inject_gps_failure(self, failed: bool) -> None:
        """MAV_CMD_INJECT_FAILURE for the GPS: forwarded to the simulator, which stops (or
        resumes) its fixes; the estimator dead-reckons on the IMU in between."""
        self.failures.inject_gps(failed)

    def take_sim_messages(self) -> list[Any]:
        """MAVLink messages for the simulator, to send ahead of this frame's reply."""
        return self.failures.take_outbox()

    # -- the simulator's lifecycle --------------------------------------------------------------
    def estimator_fit(self, fit: bool) -> None:
        """Whether the estimate may be armed on, re-checked every frame as PX4's pre-arm checks
        do: a rebuilt estimator (new EKF2_* parameters) or a GPS outage fails it until aided."""
        self._estimator_fit = fit

    def home_found(
        self,
        home_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0),
        origin: GeoOrigin | None = None,
    ) -> None:
        """Home is set (at `home_ned_m` in the local frame, `origin` its geodetic frame): a
        pre-arm check passes."""
        self._home_set = True
        self._home_ned_m = np.array(home_ned_m, dtype=float)
        self._home_origin = origin

    def simulator_lost(self, why: str) -> None:
        """The physics link is gone: nothing left to fly; disarm and wait for a new run."""
        self._failsafe = f"simulator lost ({why})"
        self.report.say(SEV_CRITICAL, f"Failsafe: simulator lost ({why}); waiting for a new run")
        if self._armed:
            self._landed = True
            self.disarm(force=True)
        self._estimate = None
        self._home_set = False
        self.snapshot = self._snapshot(stepped=False)

    def simulator_resumed(self, home_known: bool) -> None:
        """Frames again after a silence, in the same run: the failsafe ends; home stays."""
        self._failsafe = None
        self._home_set = home_known

    def simulator_connected(self) -> None:
        """A new physics run: start from a clean, landed, disarmed state."""
        self._failsafe = None
        self._armed = False
        self._landed = True
        self._mode = FlightMode.POSCTL
        self._intended = FlightMode.POSCTL
        self.failures.clear()
        self.core.set_unit_health(self.failures.unit_health())
        self.failsafes.restart()
        self.clock.restart()
        self.core.reset()
