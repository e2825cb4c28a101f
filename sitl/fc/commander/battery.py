"""The FC's battery: the simulator's power-module readings (BATTERY_STATUS on the HIL link)
through PX4's estimator, and the low-battery failsafe (BAT_*_THR, COM_LOW_BAT_ACT)."""

from __future__ import annotations

from typing import Any

from firmware_model.battery import BatteryEstimate, BatteryEstimator, BatteryWarning, warning_for

from ..params import ParamStore
from ..topics.modes import FlightMode
from ..topics.reporter import SEV_EMERGENCY, SEV_WARNING, Reporter
from .battery_params import LOW_BAT_LAND, LOW_BAT_RETURN, battery_config
from .failsafes import Pilot

__all__ = ["FcBattery"]

_UNKNOWN_MV = 65535


class FcBattery:
    """Estimate from each reading; raise the warning level (only up while armed, as PX4) and
    act on it once per level."""

    def __init__(self, params: ParamStore, report: Reporter) -> None:
        self.params = params
        self.report = report
        self.warning = BatteryWarning.NONE
        self._estimator = BatteryEstimator(battery_config(params))
        self._last_time_s: float | None = None

    @property
    def estimate(self) -> BatteryEstimate | None:
        """The last estimate (None before the first reading of a run)."""
        return self._estimator.estimate

    def reset(self) -> None:
        """A new simulator run: a new pack."""
        self._estimator = BatteryEstimator(battery_config(self.params))
        self._last_time_s = None
        self.warning = BatteryWarning.NONE

    def on_reading(self, msg: Any, time_s: float, pilot: Pilot) -> None:
        """One BATTERY_STATUS from the simulator at sim time `time_s`: voltage in cell 0."""
        millivolts = int(msg.voltages[0])
        if millivolts == _UNKNOWN_MV or msg.current_battery == -1:
            return
        dt_s = 0.0 if self._last_time_s is None else max(0.0, time_s - self._last_time_s)
        self._last_time_s = time_s
        self._estimator.config = battery_config(self.params)
        est = self._estimator.update(millivolts / 1000.0, msg.current_battery / 100.0, dt_s)
        level = warning_for(
            est.remaining_frac,
            self.params["BAT_LOW_THR"],
            self.params["BAT_CRIT_THR"],
            self.params["BAT_EMERGEN_THR"],
        )
        if not pilot.armed:
            self.warning = level
        elif level > self.warning:
            self.warning = level
            self._act(level, pilot)

    def _act(self, level: BatteryWarning, pilot: Pilot) -> None:
        """PX4's words first; then at critical, COM_LOW_BAT_ACT 2 lands and 3 returns (and
        lands at emergency); RTL that cannot fly (no home) lands instead."""
        self.report.say(SEV_EMERGENCY, "Low battery level")
        action = int(self.params["COM_LOW_BAT_ACT"])
        if level < BatteryWarning.CRITICAL or action not in (LOW_BAT_LAND, LOW_BAT_RETURN):
            return
        if pilot.landed:
            return
        name = level.name.lower()
        if pilot.mode is FlightMode.LAND:
            self.report.say(SEV_WARNING, f"Failsafe: battery {name}: already landing")
            return
        if action == LOW_BAT_RETURN and level is BatteryWarning.CRITICAL:
            if pilot.mode is FlightMode.RTL:
                return
            self.report.say(SEV_WARNING, f"Failsafe: battery {name}: returning")
            if pilot.return_to_launch() is None:
                return
        self.report.say(SEV_WARNING, f"Failsafe: battery {name}: landing")
        pilot.land()
