"""Link-loss failsafes in wall time: offboard targets and the GCS heartbeat; hold, then land."""

from __future__ import annotations

from typing import Protocol

from ..navigator.manual import ManualSticks
from ..navigator.offboard import OffboardTargets
from ..navigator.params import RCL_HOLD, RCL_LAND
from ..params import ParamStore
from ..topics.modes import FlightMode
from ..topics.reporter import SEV_INFO, SEV_WARNING, Reporter

__all__ = ["LinkFailsafes", "Pilot"]

_DLL_NONE, _DLL_HOLD, _DLL_RETURN, _DLL_LAND = 0, 1, 2, 3  # NAV_DLL_ACT, PX4's values


class Pilot(Protocol):
    """What a failsafe reads of the vehicle and may make it do."""

    @property
    def armed(self) -> bool: ...

    @property
    def landed(self) -> bool: ...

    @property
    def mode(self) -> FlightMode: ...

    def hold(self) -> None:
        """Hold where the vehicle is, in LOITER."""

    def land(self) -> str | None:
        """Descend where the vehicle is (returns why not, or None)."""

    def return_to_launch(self) -> str | None:
        """Fly home and land there, in RTL (returns why not, or None)."""


class LinkFailsafes:
    """Offboard loss (COM_OBL_ACT) and GCS loss (NAV_DLL_ACT): hold now, and with the land
    action land COM_FAIL_ACT_T wall seconds later (as PX4's failsafe delay)."""

    def __init__(
        self,
        params: ParamStore,
        offboard: OffboardTargets,
        manual: ManualSticks,
        report: Reporter,
    ) -> None:
        self.params = params
        self.offboard = offboard
        self.manual = manual
        self.report = report
        self.gcs_lost = False
        self._land_at_wall: float | None = None  # holding, landing at this time

    def tick(self, wall_now: float, gcs_heard_wall: float | None, pilot: Pilot) -> None:
        """Check both links, then land if a failsafe's hold is over."""
        if pilot.armed and pilot.mode is FlightMode.OFFBOARD and not self.offboard.fresh(wall_now):
            land = int(self.params["COM_OBL_ACT"]) == 1
            self.offboard.drop_attitude()
            self._hold("offboard setpoints lost", land, wall_now, pilot)
        if self.manual.lost(wall_now) and pilot.armed and not pilot.landed:
            self._manual_lost(wall_now, pilot)
        self._check_gcs(wall_now, gcs_heard_wall, pilot)
        if self._land_at_wall is not None and wall_now >= self._land_at_wall:
            self._land_at_wall = None
            if pilot.armed and not pilot.landed and pilot.mode is FlightMode.LOITER:
                pilot.land()

    def cancel_landing(self) -> None:
        """The pilot has taken over (or the flight is over): no failsafe landing is pending."""
        self._land_at_wall = None

    def restart(self) -> None:
        """A new simulator run: nothing lost, nothing pending."""
        self.gcs_lost = False
        self._land_at_wall = None

    def _check_gcs(self, wall_now: float, gcs_heard_wall: float | None, pilot: Pilot) -> None:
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
                SEV_INFO,
                "GCS link regained" + (": holding, landing cancelled" if pending else ""),
            )
            return
        action = int(self.params["NAV_DLL_ACT"])
        if action == _DLL_NONE or not pilot.armed or pilot.landed:
            self.report.say(SEV_WARNING, "GCS link lost (no action: NAV_DLL_ACT 0 or landed)")
        elif pilot.mode in (FlightMode.LAND, FlightMode.RTL):
            self.report.say(SEV_WARNING, f"Failsafe: GCS link lost: already in {pilot.mode.name}")
        elif action == _DLL_RETURN:
            self.return_or_land("GCS link lost", wall_now, pilot)
        else:
            self._hold("GCS link lost", action == _DLL_LAND, wall_now, pilot)

    def _manual_lost(self, wall_now: float, pilot: Pilot) -> None:
        """MANUAL_CONTROL silent for COM_RC_LOSS_T: in POSCTL, NAV_RCL_ACT (elsewhere the
        sticks do not fly the vehicle, so there is nothing to lose)."""
        if pilot.mode is not FlightMode.POSCTL:
            return
        why = "manual control lost"
        action = int(self.params["NAV_RCL_ACT"])
        if action == RCL_HOLD:
            self._hold(why, False, wall_now, pilot)
        elif action == RCL_LAND:
            self._hold(why, True, wall_now, pilot)
        else:
            self.return_or_land(why, wall_now, pilot)

    def return_or_land(self, why: str, wall_now: float, pilot: Pilot) -> None:
        """RTL; where it cannot fly (no home), hold and then land, as PX4 falls back."""
        self.report.say(SEV_WARNING, f"Failsafe: {why}: returning")
        refused = pilot.return_to_launch()
        if refused is not None:
            self._hold(f"{why} (RTL: {refused})", True, wall_now, pilot)

    def _hold(self, why: str, land: bool, wall_now: float, pilot: Pilot) -> None:
        """Hold position now; with `land`, land COM_FAIL_ACT_T (wall seconds) later."""
        delay_s = float(self.params["COM_FAIL_ACT_T"])
        if land and delay_s <= 0.0:
            self.report.say(SEV_WARNING, f"Failsafe: {why}: landing")
            pilot.land()
            return
        pilot.hold()
        self._land_at_wall = wall_now + delay_s if land else None
        then = f", landing in {delay_s:g} s" if land else ""
        self.report.say(SEV_WARNING, f"Failsafe: {why}: holding{then}")
