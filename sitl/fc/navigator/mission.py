"""AUTO.MISSION: the stored mission, and flying it item by item as PX4 flies a multicopter's.

Waypoints are flown as straight glides at the cruise speed (MPC_XY_CRUISE or a DO_CHANGE_SPEED)
to the item's point, reached within its acceptance radius (param2, else NAV_ACC_RAD), then held
for its hold time; the heading is the item's yaw (param4) or kept. Started on the ground, the
mission first climbs to MIS_TAKEOFF_ALT, as PX4 does when its first item is no takeoff. A land
or return item ends the mission in LAND or RTL; after any other last item the vehicle holds.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from firmware_model import VehicleEstimate

from ...geo import GeoOrigin
from ...link import mavlink
from ..params import ParamStore
from .mission_items import PROFILE_COMMAND, MissionItem, profile_item
from .profile_run import ProfileRun
from .setpoints import Setpoints

__all__ = ["MissionEnd", "MissionProgress", "MissionRun", "MissionState", "mission_targets"]

M = mavlink
_MAX_RANGE_M = 1000.0  # no item farther from home: a typo in a coordinate, not a plan
_MIN_HEIGHT_M = 0.5  # above home, for any item but a landing


class MissionState(enum.IntEnum):
    """MISSION_CURRENT.mission_state."""

    NO_MISSION = M.MISSION_STATE_NO_MISSION
    NOT_STARTED = M.MISSION_STATE_NOT_STARTED
    ACTIVE = M.MISSION_STATE_ACTIVE
    PAUSED = M.MISSION_STATE_PAUSED
    COMPLETE = M.MISSION_STATE_COMPLETE


class MissionEnd(enum.Enum):
    """What the commander does when the mission hands the vehicle back."""

    HOLD = "hold"
    LAND = "land"
    RETURN = "return"


@dataclass(frozen=True)
class MissionProgress:
    """MISSION_CURRENT's facts: the item flown next (or now), the count, the state, and
    whether AUTO.MISSION flies it."""

    seq: int
    count: int
    state: MissionState
    flown: bool  # in AUTO.MISSION now


@dataclass
class _Leg:
    """The item being flown: its target, whether it climbs from the ground, and the flight time
    its hold ends (None: not there yet)."""

    target_ned_m: np.ndarray | None
    climb: bool = False
    hold_until_s: float | None = None
    reached: bool = False


def mission_targets(
    items: tuple[MissionItem, ...], origin: GeoOrigin, home_ned_m: np.ndarray
) -> list[np.ndarray | None]:
    """Each item's point in the local frame (None: it has no position, or flies from where the
    vehicle is); ValueError naming the first item out of reach."""
    home_alt_m = origin.to_global(*(float(v) for v in home_ned_m))[2]
    targets: list[np.ndarray | None] = []
    for item in items:
        if item.command not in (
            M.MAV_CMD_NAV_WAYPOINT,
            M.MAV_CMD_NAV_LOITER_TIME,
            M.MAV_CMD_NAV_LAND,
            M.MAV_CMD_NAV_TAKEOFF,
        ):
            targets.append(None)
            continue
        alt = item.alt_m + home_alt_m if item.relative_alt else item.alt_m
        if not item.has_position:  # PX4 flies from where the vehicle is, at the item's altitude
            targets.append(np.array([math.nan, math.nan, float(home_ned_m[2]) - alt + home_alt_m]))
            continue
        north, east, down = origin.to_local(item.lat_deg, item.lon_deg, alt)
        if math.hypot(north - home_ned_m[0], east - home_ned_m[1]) > _MAX_RANGE_M:
            raise ValueError(f"mission item {item.seq} is more than {_MAX_RANGE_M:g} m from home")
        height = float(home_ned_m[2]) - down
        if item.command != M.MAV_CMD_NAV_LAND and height < _MIN_HEIGHT_M:
            raise ValueError(f"mission item {item.seq} is {height:.1f} m above home (min 0.5)")
        targets.append(np.array([north, east, down]))
    return targets


class MissionRun:
    """The stored items, the current one and the mission's state; flies them in AUTO.MISSION."""

    def __init__(self, params: ParamStore, setpoints: Setpoints, profile: ProfileRun) -> None:
        self.params = params
        self.setpoints = setpoints
        self.profile = profile
        self.items: tuple[MissionItem, ...] = ()
        self.current = 0
        self.state = MissionState.NO_MISSION
        self._targets: list[np.ndarray | None] = []
        self._leg: _Leg | None = None
        self._climbing = False  # the climb to MIS_TAKEOFF_ALT before a mission started landed
        self._reached: list[int] = []  # items reached since the last take
        self._changed = False  # the current item or the state changed since the last take

    # -- the store ------------------------------------------------------------------------
    def replace(self, items: tuple[MissionItem, ...]) -> None:
        """A new mission (empty: cleared), started from its first item."""
        self.items = items
        self.state = MissionState.NOT_STARTED if items else MissionState.NO_MISSION
        self._leg = None
        self.set_current(0)

    def set_current(self, seq: int) -> str | None:
        """Fly from item `seq` next (MISSION_SET_CURRENT); why not, or None."""
        if self.items and not 0 <= seq < len(self.items):
            return f"mission item {seq} does not exist ({len(self.items)} items)"
        self.current = seq
        self._leg = None
        if self.state is MissionState.COMPLETE:
            self.state = MissionState.NOT_STARTED
        self._changed = True
        return None

    def progress(self, in_mission_mode: bool) -> MissionProgress:
        """Where the mission stands; ACTIVE reads PAUSED while another mode flies."""
        state = self.state
        if state is MissionState.ACTIVE and not in_mission_mode:
            state = MissionState.PAUSED  # another mode took over; AUTO.MISSION resumes the item
        return MissionProgress(self.current, len(self.items), state, in_mission_mode)

    def take_reached(self) -> tuple[int, ...]:
        """The items reached since the last take, in order."""
        reached = tuple(self._reached)
        self._reached.clear()
        return reached

    def take_changed(self) -> bool:
        """Whether the current item or the state changed since the last take."""
        changed, self._changed = self._changed, False
        return changed

    # -- flying -----------------------------------------------------------------------------
    def start(self, origin: GeoOrigin | None, home_ned_m: np.ndarray, landed: bool) -> str | None:
        """Begin (or resume) at the current item; why not, or None."""
        if not self.items:
            return "no mission uploaded"
        if origin is None:
            return "no home position"
        try:
            self._targets = mission_targets(self.items, origin, home_ned_m)
        except ValueError as exc:
            return str(exc)
        if self.state is MissionState.COMPLETE:
            self.current = 0
        self.state = MissionState.ACTIVE
        self._leg = None
        self._climbing = landed and self.items[self.current].command != M.MAV_CMD_NAV_TAKEOFF
        self._changed = True
        return None

    @property
    def taking_off(self) -> bool:
        """The setpoint is a takeoff climb (the commander's takeoff ramp flies it)."""
        leg = self._leg
        return self._climbing or (leg is not None and leg.climb and not leg.reached)

    def step(self, est: VehicleEstimate, flight_s: float, landed: bool) -> MissionEnd | None:
        """After a control step: start, arrive at, hold and leave items; what ends it, or None."""
        if self._climbing:
            if self._leg is None:
                self.setpoints.start_takeoff(est, self.params["MIS_TAKEOFF_ALT"])
                self._leg = _Leg(None, climb=True)
            elif self.setpoints.takeoff_reached(est):
                self._climbing = False
                self._leg = None
            return None
        while self.state is MissionState.ACTIVE:
            if self._leg is None:
                end = self._begin(est, landed, flight_s)
                if end is not None:
                    return end
            if not self._arrived(est, flight_s):
                return None
            self._leg = None
            self._changed = True
            if self._command() == M.MAV_CMD_NAV_LAND:
                self.state = MissionState.COMPLETE
                return MissionEnd.LAND
            if self.current + 1 == len(self.items):
                self.state = MissionState.COMPLETE
                return MissionEnd.HOLD
            self.current += 1
        return None

    def _command(self) -> int:
        return self.items[self.current].command

    def _begin(self, est: VehicleEstimate, landed: bool, flight_s: float) -> MissionEnd | None:
        """Set the setpoints up for the current item; a land or return item ends the mission."""
        item = self.items[self.current]
        here = np.asarray(est.pos_ned_m, dtype=float)
        target = self._targets[self.current]
        if target is not None:
            if np.isnan(target[2]):  # no altitude: a takeoff's is MIS_TAKEOFF_ALT, others keep
                down = here[2] - self.params["MIS_TAKEOFF_ALT"]
                target = np.array([target[0], target[1], down if landed else here[2]])
            target = np.where(np.isnan(target), here, target)
        command, cruise = item.command, self.setpoints.cruise_mps
        self._leg = _Leg(target, climb=landed and command == M.MAV_CMD_NAV_TAKEOFF)
        if command == M.MAV_CMD_NAV_TAKEOFF:
            assert target is not None
            if landed:
                self.setpoints.start_takeoff(est, max(float(here[2] - target[2]), _MIN_HEIGHT_M))
            else:
                self.setpoints.glide_to(np.array([here[0], here[1], target[2]]), cruise)
        elif command in (M.MAV_CMD_NAV_WAYPOINT, M.MAV_CMD_NAV_LOITER_TIME):
            assert target is not None
            self.setpoints.glide_to(target, cruise)
            if math.isfinite(item.params[3]):
                self.setpoints.hold_yaw_rad = math.radians(item.params[3])
        elif command == M.MAV_CMD_NAV_LAND:  # over the point first, then down (PX4's order)
            if target is not None and item.has_position:
                self.setpoints.glide_to(np.array([target[0], target[1], here[2]]), cruise)
        elif command == M.MAV_CMD_NAV_RETURN_TO_LAUNCH:
            self._reach()
            self.state = MissionState.COMPLETE
            self._changed = True
            return MissionEnd.RETURN
        elif command == M.MAV_CMD_DO_CHANGE_SPEED:
            speed = item.params[1]
            if speed != -1.0:
                self.setpoints.speed_mps = None if speed == -2.0 else speed
                self.setpoints.set_glide_speed(cruise)
        elif command == PROFILE_COMMAND:
            self.profile.queue(profile_item(item.params, item.alt_m), 0.0, flight_s)
        return None

    def _arrived(self, est: VehicleEstimate, flight_s: float) -> bool:
        """The current item is done: there (and held), or its action over."""
        item, leg = self.items[self.current], self._leg
        assert leg is not None
        command = item.command
        if command == M.MAV_CMD_DO_CHANGE_SPEED:
            return True
        if command == PROFILE_COMMAND:
            return not self.profile.running
        if command == M.MAV_CMD_NAV_TAKEOFF:
            if not leg.reached:
                there = (
                    self.setpoints.takeoff_reached(est)
                    if leg.climb
                    else self.setpoints.glide_done(est, math.nan)
                )
                if not there:
                    return False
                self._reach()
                leg.reached = True
            return True
        if command == M.MAV_CMD_NAV_LAND:
            if self.setpoints.glide_done(est):
                self._reach()
                return True
            return False
        if not leg.reached:
            if command == M.MAV_CMD_NAV_DELAY:
                hold_s = item.params[0]
            else:
                radius = item.params[1] if command == M.MAV_CMD_NAV_WAYPOINT else math.nan
                radius = radius if math.isfinite(radius) and radius > 0.0 else math.nan
                if not self.setpoints.glide_done(est, radius):
                    return False
                hold_s = item.params[0]
            self._reach()
            leg.reached = True
            leg.hold_until_s = flight_s + (hold_s if math.isfinite(hold_s) else 0.0)
        return leg.hold_until_s is None or flight_s >= leg.hold_until_s

    def _reach(self) -> None:
        self._reached.append(self.current)
