"""The FC's flight logic: arming and the control step around one FlightCore, on the modes of
`flight_modes`.

Pure of I/O: the process feeds it estimates and GCS requests; it reports through `Reporter`,
hands on frozen records (the snapshot of each sensor frame, the events for the GCS links, the
failure orders for the simulator) that fc/mavlink and the simulator link turn into messages.
Setpoints, the profile run, the link-loss failsafes, motor failures and the parameters'
FlightCore each live in a module of their own. Control runs in sim time; link-loss timeouts
and the failsafe hold-then-act delay in wall time.
"""

from __future__ import annotations

import math

import numpy as np

from firmware_model import (
    ROTOR_COUNT,
    FlightOutput,
    Setpoint,
    StageLap,
    Vehicle,
    VehicleEstimate,
)
from firmware_model.rotation import quat_to_rot

from ...link import mavlink
from ..navigator.mission import MissionEnd
from ..navigator.offboard import OffboardTarget
from ..navigator.rtl import RtlPhase
from ..navigator.setpoints import Guidance
from ..params import ParamSpec, ParamStore
from ..topics.failures import FailureOrder
from ..topics.home import HomePosition
from ..topics.modes import FlightMode
from ..topics.reporter import SEV_CRITICAL, SEV_INFO, Reporter
from ..topics.snapshot import ControlSnapshot
from .events import CommanderEvents, ModeReport
from .flight_modes import FlightModes
from .injection import FailureInjection

__all__ = ["IDLE_THROTTLE", "Commander"]

IDLE_THROTTLE = 0.15  # armed on the ground: rotors turn, no lift (1.7 kgf × 0.15² ≈ 0.04 kgf)
_TOUCHDOWN_SPEED_MPS = 0.05
_TOUCHDOWN_HOLD_S = 0.5
_MAX_ARMING_TILT_RAD = math.radians(30.0)


class Commander(FlightModes):
    """Arming, the control step and the simulator's lifecycle, on the modes of `FlightModes`."""

    def __init__(self, vehicle: Vehicle, params: ParamStore, reporter: Reporter) -> None:
        super().__init__(vehicle, params, reporter)
        self._failures = FailureInjection(reporter)
        self._reported: ModeReport | None = None  # in the last CURRENT_MODE
        self._failsafe: str | None = None  # why the simulator is lost
        self._estimator_fit = True  # the estimate is fit to fly on (EKF2_REQ_GPS_H met)
        self._setpoint: Setpoint | None = None
        self._output: FlightOutput | None = None
        self._throttle = np.zeros(ROTOR_COUNT)
        self._lap: StageLap | None = None  # told the end of each FlightCore stage (timing)
        self._last = self._snapshot(stepped=False)

    # -- what others read -----------------------------------------------------------------
    @property
    def sim_time_s(self) -> float:
        """Sim time of the last sensor frame."""
        return self._clock.time_s

    @property
    def snapshot(self) -> ControlSnapshot:
        """The last sensor frame's control step, frozen (telemetry reads it)."""
        return self._last

    @property
    def failsafe(self) -> str | None:
        """Why the simulator is lost (None: it is not)."""
        return self._failsafe

    @property
    def gcs_lost(self) -> bool:
        """The GCS link counts as lost: no heartbeat for COM_DL_LOSS_T at the last wall tick."""
        return self._failsafes.gcs_lost

    @property
    def allocator_name(self) -> str:
        """The allocator CA_METHOD names now."""
        return self._core_params.allocator_name

    def guidance(self) -> Guidance:
        """What guided moves fly to now: the glide's target, the heading, the cruise speed."""
        return self._setpoints.guidance()

    def rtl_phase(self) -> RtlPhase:
        """Where RTL is (the last started): climbing, or returning above home."""
        return self._rtl.phase

    def offboard_target(self) -> OffboardTarget:
        """The offboard targets taken."""
        return self._offboard.target()

    def time_stages(self, lap: StageLap) -> None:
        """Tell `lap` the end of each FlightCore stage from now on (the process's stage timer)."""
        self._lap = lap

    # -- parameters -------------------------------------------------------------------------
    def param_specs(self) -> list[ParamSpec]:
        """The parameter table, in PARAM_VALUE order (for the metadata files)."""
        return self._params.specs

    def param_changed(self, name: str) -> None:
        """Apply a parameter: the allocator switches live, the rest on the next arming."""
        self._core_params.changed(name)

    def refuse_param(self, name: str) -> str | None:
        """Why a parameter cannot change now (None: it can)."""
        return self._core_params.refusal(name, self._armed)

    # -- control, once per sensor frame -----------------------------------------------------
    def on_estimate(self, time_s: float, est: VehicleEstimate) -> np.ndarray:
        """Run the control step due at `time_s`; returns the rotor throttles to send.

        A non-finite estimate is a lost sample: the last throttles hold (as a sample hold
        would) and the controller never sees it, so one bad frame cannot poison its state.
        """
        self._clock.tick(time_s)
        stepped = False
        if self._estimates.accept(est) and self._clock.control_due(self._params["CTRL_RATE_HZ"]):
            stepped = self._control_step(est)
        self._last = self._snapshot(stepped)
        return self._throttle

    def _control_step(self, est: VehicleEstimate) -> bool:
        """One control step; True when FlightCore ran (not while disarmed or on the ground)."""
        if not self._armed:
            self._idle(np.zeros(ROTOR_COUNT))
            return False
        if self._landed and self._mode not in (FlightMode.TAKEOFF, FlightMode.MISSION):
            # A unit that is out stays still on the ground too: its lone rotor would turn it.
            self._idle(IDLE_THROTTLE * self._failures.rotors_running())
            return False
        if self._clock.start_flight():
            self._profile.start(self._clock.flight_s())
        flight_s = self._clock.flight_s()
        flies_as = self._mode
        if flies_as is FlightMode.MISSION:
            self._fly_mission(est, flight_s)
            if self._mode is FlightMode.MISSION:
                flies_as = FlightMode.TAKEOFF if self._mission.taking_off else FlightMode.LOITER
            else:
                flies_as = self._mode
        self._setpoint = self._setpoints.next(flies_as, est, self._profile, flight_s)
        self._output = self._core.step(flight_s, est, self._setpoint, self._lap)
        self._throttle = self._output.motors.throttle
        self._after_step(est)
        return True

    def _idle(self, throttle: np.ndarray) -> None:
        self._throttle = throttle
        self._setpoint, self._output = None, None

    def _fly_mission(self, est: VehicleEstimate, flight_s: float) -> None:
        """The mission's step before the control step: where it stands, and how it ends."""
        end = self._mission.step(est, flight_s, self._landed)
        if end is MissionEnd.HOLD:
            self._report.say(SEV_INFO, "Mission finished: holding")
            self.hold()
        elif end is MissionEnd.LAND:
            self._report.say(SEV_INFO, "Mission: landing")
            self.land()
        elif end is MissionEnd.RETURN:
            self.return_to_launch()

    def _after_step(self, est: VehicleEstimate) -> None:
        """Mode transitions the step's estimate brings: lift-off, takeoff height, touchdown."""
        if self._mode is FlightMode.MISSION:
            climbing = self._mission.taking_off
            if self._landed and (not climbing or self._setpoints.lifting_off(est)):
                self._landed = False
        elif self._mode is FlightMode.TAKEOFF:
            if self._setpoints.takeoff_reached(est):
                self._mode = FlightMode.LOITER
                self._report.say(SEV_INFO, "Takeoff complete: holding")
            elif self._setpoints.lifting_off(est):
                self._landed = False
        elif self._mode is FlightMode.RTL and self._rtl.over_home(est):
            self._report.say(SEV_INFO, "RTL: landing at home")
            self.land(self._home.ned_m)
        elif self._mode is FlightMode.LAND:
            if abs(float(est.vel_ned_mps[2])) < _TOUCHDOWN_SPEED_MPS:
                if self._clock.time_s - self._touchdown_s >= _TOUCHDOWN_HOLD_S:
                    self._landed = True
                    self._report.say(SEV_INFO, "Landed: disarming")
                    self.disarm(force=True)
                    return
            else:
                self._touchdown_s = self._clock.time_s
        self._profile.track(self._clock.flight_s())

    def _snapshot(self, stepped: bool) -> ControlSnapshot:
        return ControlSnapshot(
            time_s=self._clock.time_s,
            estimate=self._estimates.last,
            setpoint=self._setpoint,
            output=self._output,
            throttle=self._throttle,
            stepped=stepped,
            allocator_id=self._core_params.allocator_id,
            profile_phase=self._profile.phase_id(self._clock.flight_s()),
            motor_limit_n=self._core.vehicle.motor_limit_n,
        )

    # -- arming and modes -------------------------------------------------------------------
    def prearm_failure(self) -> str | None:
        """The first failing pre-arm check (None: ready to arm)."""
        est = self._estimates.last
        if est is None:
            return "no simulator data"
        if not self._home.known:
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
        if self._mode is FlightMode.OFFBOARD and not self._offboard.fresh(None, entering=True):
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
            reason = self._mission.start(self._home.origin, self._home.ned_m, landed=True)
            if reason is not None:
                return f"mission: {reason}"
        self._core_params.for_flight(self._failures.unit_health())
        self._armed = True
        self._clock.arm()
        self._setpoints.hold_here(self._estimates.last)
        if self._mode is FlightMode.OFFBOARD:
            self._landed = False  # offboard flies from the first step; the client is in charge
        self._report.say(SEV_INFO, f"Armed in {self._mode.name} ({self.allocator_name})")
        self._core_params.say_notice()
        return None

    def disarm(self, force: bool = False) -> str | None:
        """Disarm; in the air only when forced."""
        if not self._armed:
            return None
        if not self._landed and not force:
            return "in the air: land first, or force-disarm (param2 = 21196)"
        self._armed = False
        self._throttle = np.zeros(ROTOR_COUNT)
        self._failsafes.cancel_landing()
        self._profile.end(mavlink.MAV_RESULT_FAILED, "disarmed")
        self._mode = FlightMode.POSCTL
        self._intended = FlightMode.POSCTL
        self._report.say(SEV_INFO, "Disarmed")
        self._last = self._snapshot(stepped=False)
        return None

    def report_mode(self) -> ModeReport:
        """The mode flown and the one the user last asked for, reported now (so no change
        event follows until one of them changes)."""
        self._reported = ModeReport(self._mode, self._intended)
        return self._reported

    def take_events(self) -> CommanderEvents:
        """For every GCS link, as they happen: items reached, and the mission's progress and
        the modes when they changed."""
        reached = self._mission.take_reached()
        progress = self.mission_progress() if self._mission.take_changed() else None
        changed = self._reported != ModeReport(self._mode, self._intended)
        return CommanderEvents(reached, progress, self.report_mode() if changed else None)

    # -- offboard, profile, failsafes, failures ------------------------------------------------
    def offboard_position(self, pos_ned_m: np.ndarray, yaw_rad: float | None, wall: float) -> None:
        """SET_POSITION_TARGET_LOCAL_NED: the offboard position (and heading) target."""
        self._offboard.set_position(pos_ned_m, yaw_rad, wall)

    def manual_control(self, x: float, y: float, z: float, r: float, wall: float) -> None:
        """MANUAL_CONTROL: the sticks POSCTL flies by (see `manual`)."""
        self._manual.on_input(x, y, z, r, wall)

    def offboard_attitude(self, q_wb: np.ndarray, wall: float) -> None:
        """SET_ATTITUDE_TARGET: the attitude setpoint; position keeps holding."""
        self._offboard.set_attitude(q_wb, wall)

    def wall_tick(self, wall_now: float, gcs_heard_wall: float | None) -> None:
        """Link-loss checks in wall time, and a failsafe's landing when its hold is over."""
        self._failsafes.tick(wall_now, gcs_heard_wall, self)

    def inject_motor_failure(self, motors: list[int], failed: bool) -> None:
        """MAV_CMD_INJECT_FAILURE for motors (0-based): forwarded to the simulator, where the
        rotor stops, and taken as the health flag (a unit with a failed rotor is shut down)."""
        self._core.set_unit_health(self._failures.inject_motors(motors, failed))

    def inject_gps_failure(self, failed: bool) -> None:
        """MAV_CMD_INJECT_FAILURE for the GPS: forwarded to the simulator, which stops (or
        resumes) its fixes; the estimator dead-reckons on the IMU in between."""
        self._failures.inject_gps(failed)

    def take_failure_orders(self) -> tuple[FailureOrder, ...]:
        """Injected failures for the simulator, to send ahead of this frame's reply."""
        return self._failures.take_outbox()

    # -- the simulator's lifecycle --------------------------------------------------------------
    def estimator_fit(self, fit: bool) -> None:
        """Whether the estimate may be armed on, re-checked every frame as PX4's pre-arm checks
        do: a rebuilt estimator (new EKF2_* parameters) or a GPS outage fails it until aided."""
        self._estimator_fit = fit

    def home_found(self, position: HomePosition) -> None:
        """Home is found (the process finds it at the first usable fix): a pre-arm check passes."""
        self._home.found(position)

    def home(self) -> HomePosition | None:
        """Where the run's home was found (None: not yet); it stays while the simulator is lost."""
        return self._home.position

    def simulator_lost(self, why: str) -> None:
        """The physics link is gone: nothing left to fly; disarm and wait for a new run."""
        self._failsafe = f"simulator lost ({why})"
        self._report.say(SEV_CRITICAL, f"Failsafe: simulator lost ({why}); waiting for a new run")
        if self._armed:
            self._landed = True
            self.disarm(force=True)
        self._estimates.last = None
        self._home.lost()
        self._last = self._snapshot(stepped=False)

    def simulator_resumed(self) -> None:
        """Frames again after a silence, in the same run: the failsafe ends; home stays."""
        self._failsafe = None
        self._home.resumed()

    def simulator_connected(self, *, keep_home: bool) -> None:
        """A new physics run: start from a clean, landed, disarmed state. Home is found anew
        on a new connection; `keep_home` where the same stream's clock restarted."""
        if not keep_home:
            self._home.forget()
        self._failsafe = None
        self._armed = False
        self._landed = True
        self._mode = FlightMode.POSCTL
        self._intended = FlightMode.POSCTL
        self._failures.clear()
        self._core.set_unit_health(self._failures.unit_health())
        self._failsafes.restart()
        self._clock.restart()
        self._core.reset()
