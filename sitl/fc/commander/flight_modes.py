"""The commander's flight modes: which one flies, and the moves between them (takeoff, land,
hold, RTL, mission, guided moves, profiles), each refused with a reason when it cannot fly.

`Commander` builds on this with arming and the control step that flies the mode; what each
mode flies to is the navigator's (setpoints, RTL, mission, offboard, sticks, profile run).
"""

from __future__ import annotations

import numpy as np

from firmware_model import FlightCore, TrapezoidProfile, Vehicle

from ..control.core_params import CoreParams
from ..navigator.manual import ManualSticks
from ..navigator.mission import MissionProgress, MissionRun
from ..navigator.mission_items import MissionItem
from ..navigator.offboard import OffboardTargets
from ..navigator.profile_run import ProfileRun
from ..navigator.rtl import ReturnToLaunch
from ..navigator.setpoints import Setpoints
from ..params import ParamStore
from ..topics.modes import FlightMode
from ..topics.reporter import SEV_INFO, Reporter
from .clock import FlightClock
from .estimates import EstimateGate
from .failsafes import LinkFailsafes
from .home import Home

__all__ = ["FlightModes"]


class FlightModes:
    """The mode, arming and landed state, and every move between modes."""

    def __init__(self, vehicle: Vehicle, params: ParamStore, reporter: Reporter) -> None:
        self._params = params
        self._report = reporter
        self._core_params = CoreParams(vehicle, params, reporter)
        self._clock = FlightClock()
        self._offboard = OffboardTargets(params)
        self._manual = ManualSticks(params)
        self._setpoints = Setpoints(params, self._offboard, self._manual)
        self._rtl = ReturnToLaunch(params, self._setpoints)
        self._profile = ProfileRun(reporter)
        self._mission = MissionRun(params, self._setpoints, self._profile)
        self._failsafes = LinkFailsafes(params, self._offboard, self._manual, reporter)
        self._armed = False
        self._landed = True
        self._mode = FlightMode.POSCTL
        self._intended = FlightMode.POSCTL  # the mode a user last asked for (CURRENT_MODE)
        self._home = Home()
        self._estimates = EstimateGate(reporter)
        self._touchdown_s = 0.0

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
    def _core(self) -> FlightCore:
        """The FlightCore flying now (rebuilt on arming when a parameter asks for it)."""
        return self._core_params.core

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
        self._failsafes.cancel_landing()
        if mode is FlightMode.OFFBOARD and not self._offboard.fresh(wall_now, entering=True):
            return "offboard needs setpoints streaming at >= 2 Hz first"
        if mode is FlightMode.TAKEOFF:
            return self.takeoff(None)
        if mode is FlightMode.LAND:
            return self.land()
        if mode is FlightMode.RTL:
            return self.return_to_launch()
        if mode is FlightMode.MISSION:
            return self.start_mission()
        self._setpoints.hold_here(self._estimates.last)
        self._mode = mode
        return None

    def takeoff(self, height_m: float | None) -> str | None:
        """Climb to `height_m` above home (None: MIS_TAKEOFF_ALT)."""
        if not self._armed:
            return "arm first"
        if not self._landed:
            return "already flying"
        if self._estimates.last is None:
            return "no simulator data"
        height = self._params["MIS_TAKEOFF_ALT"] if height_m is None else height_m
        if not 0.5 <= height <= 100.0:
            return f"takeoff height {height:g} m outside [0.5, 100] m"
        self._setpoints.start_takeoff(self._estimates.last, height)
        self._mode = FlightMode.TAKEOFF
        self._core.reset()
        self._report.say(SEV_INFO, f"Taking off to {height:.1f} m")
        return None

    def land(self, above_ned_m: np.ndarray | None = None) -> str | None:
        """Descend where the vehicle is (or onto `above_ned_m`) and disarm on touchdown."""
        if not self._armed or self._landed:
            return "not flying"
        self._setpoints.start_landing(self._estimates.last, above_ned_m)
        self._touchdown_s = self._clock.time_s
        self._mode = FlightMode.LAND
        self._report.say(SEV_INFO, "Landing")
        return None

    def hold(self) -> None:
        """Hold where the vehicle is, in LOITER (a failsafe's first action)."""
        self._setpoints.hold_here(self._estimates.last)
        self._mode = FlightMode.LOITER

    def _flying(self) -> str | None:
        """Why guided commands cannot fly now (None: they can)."""
        if not self._armed or self._landed or self._estimates.last is None:
            return "not flying"
        if self._mode in (FlightMode.TAKEOFF, FlightMode.LAND):
            return f"not while in {self._mode.name}"
        return None

    def return_to_launch(self) -> str | None:
        """AUTO.RTL: climb to RTL_RETURN_ALT above home, return above it, land."""
        reason = self._flying()
        if reason is not None or self._estimates.last is None:
            return reason
        if not self._home.known:
            return "no home position"
        self._failsafes.cancel_landing()
        height_m = self._rtl.start(self._estimates.last, self._home.ned_m)
        self._mode = FlightMode.RTL
        self._report.say(SEV_INFO, f"RTL: return at {height_m:.1f} m above home")
        return None

    def start_mission(self) -> str | None:
        """AUTO.MISSION: fly the uploaded mission from its current item (disarmed: from arming)."""
        if not self._mission.items:
            return "no mission uploaded"
        if self._armed:
            if self._mode in (FlightMode.TAKEOFF, FlightMode.LAND):
                return f"not while in {self._mode.name}"
            reason = self._mission.start(self._home.origin, self._home.ned_m, self._landed)
            if reason is not None:
                return reason
            self._failsafes.cancel_landing()
            self._setpoints.hold_here(self._estimates.last)
            self._report.say(SEV_INFO, f"Mission started at item {self._mission.current}")
        self._mode = FlightMode.MISSION
        return None

    def mission_upload_refusal(self) -> str | None:
        """Why the stored mission cannot be replaced now (None: it can)."""
        if self._armed and self._mode is FlightMode.MISSION:
            return "the mission is being flown: switch to HOLD first"
        return None

    def replace_mission(self, items: tuple[MissionItem, ...]) -> None:
        """A new (or cleared) mission, flown from its first item."""
        self._mission.replace(items)

    def mission_items(self) -> tuple[MissionItem, ...]:
        """The stored mission."""
        return self._mission.items

    def mission_seq(self) -> int:
        """The item flown next (or now)."""
        return self._mission.current

    def set_mission_current(self, seq: int) -> str | None:
        """Fly from item `seq` next; why not, or None."""
        return self._mission.set_current(seq)

    def mission_progress(self) -> MissionProgress:
        """Where the mission stands, and whether AUTO.MISSION flies it."""
        return self._mission.progress(self._mode is FlightMode.MISSION)

    def reposition(self, target_ned_m: np.ndarray, speed_mps: float | None) -> str | None:
        """DO_REPOSITION: glide to the target in LOITER and hold there (PX4's "go to")."""
        reason = self._flying()
        if reason is not None or self._estimates.last is None:
            return reason
        self._failsafes.cancel_landing()
        self._setpoints.hold_here(self._estimates.last)
        self._setpoints.glide_to(target_ned_m, speed_mps or self._setpoints.cruise_mps)
        self._mode = FlightMode.LOITER
        return None

    def change_speed(self, speed_mps: float | None) -> None:
        """DO_CHANGE_SPEED: the speed of guided moves from now on (None: MPC_XY_CRUISE)."""
        self._setpoints.speed_mps = speed_mps
        self._setpoints.set_glide_speed(self._setpoints.cruise_mps)

    def face(self, yaw_rad: float) -> str | None:
        """CONDITION_YAW: turn to a heading (not in OFFBOARD, where the client sets it)."""
        reason = self._flying()
        if reason is None and self._mode is FlightMode.OFFBOARD:
            reason = "the offboard client sets the heading"
        if reason is None:
            self._setpoints.hold_yaw_rad = yaw_rad
        return reason

    def queue_profile(self, profile: TrapezoidProfile, delay_s: float) -> str | None:
        """MAV_CMD_USER_1: run now (flying), or queue it for arming into OFFBOARD (scripts)."""
        if not self._armed and self._mode is not FlightMode.OFFBOARD:
            return "arm and take off first (or queue it in OFFBOARD before arming)"
        if self._armed and self._mode in (FlightMode.TAKEOFF, FlightMode.LAND):
            return f"not while in {self._mode.name}"
        if self._armed and self._landed:
            return "take off first"
        self._profile.queue(profile, delay_s, self._clock.flight_s() if self._armed else None)
        return None
