"""The FlightCore the parameter table describes: CA_METHOD switches at once, the parameters that
apply only disarmed rebuild it at the next arming, the live ones leave it alone."""

from __future__ import annotations

from firmware_model import FlightCore, Vehicle

from ..params import Applies, ParamStore
from ..topics.reporter import SEV_WARNING, Reporter
from .allocators import ALLOCATOR_NAMES
from .params import control_from, vehicle_from

__all__ = ["CoreParams"]


class CoreParams:
    """Keeps `core` as the parameters say: the allocator switches at once; gains, the motor cap,
    the control rate, feed-forward and mixer policy rebuild the controller at the next arming."""

    def __init__(self, vehicle: Vehicle, params: ParamStore, report: Reporter) -> None:
        self.base_vehicle = vehicle
        self.params = params
        self.report = report
        self.core = self._build()
        self._stale = False

    @property
    def allocator_id(self) -> int:
        """CA_METHOD (OCTO_ALLOCATOR)."""
        return int(self.params["CA_METHOD"])

    @property
    def allocator_name(self) -> str:
        """The allocator CA_METHOD selects."""
        return ALLOCATOR_NAMES[self.allocator_id]

    def changed(self, name: str) -> None:
        """Apply a parameter that was set: the allocator now, the rest on the next arming."""
        spec = self.params.spec(name)
        if spec is None:
            return
        if spec.applies is Applies.AT_ONCE:
            self.core.set_allocator(self.allocator_name)
            self.say_notice()
        elif spec.applies is Applies.DISARMED:
            self._stale = True

    def refusal(self, name: str, armed: bool) -> str | None:
        """Why a parameter cannot change now (None: it can)."""
        spec = self.params.spec(name)
        if armed and spec is not None and spec.applies is Applies.DISARMED:
            return f"{name} changes only while disarmed (the controller is rebuilt on arming)"
        return None

    def for_flight(self, unit_healthy: tuple[bool, ...]) -> None:
        """Before a flight: rebuild the controller if a parameter changed, else reset it."""
        if self._stale:
            self.core = self._build()
            self.core.set_unit_health(unit_healthy)
            self._stale = False
        else:
            self.core.reset()

    def _build(self) -> FlightCore:
        """The FlightCore of the current parameters."""
        return FlightCore(
            vehicle_from(self.base_vehicle, self.params),
            self.allocator_name,
            control_from(self.params),
        )

    def say_notice(self) -> None:
        """Say once why the allocator cannot run as designed (MN weights of another vehicle or
        nullspace), as it is chosen or armed with: every step it falls back, counted."""
        notice = self.core.allocator.notice
        if notice is not None:
            self.report.say(SEV_WARNING, notice)
