"""Battery state of charge from a power module's voltage and current, as PX4's lib/battery
estimates it: load-compensated cell voltage mapped linearly between empty and charged,
fused with coulomb counting when the capacity is known; warning levels from thresholds."""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

__all__ = ["BatteryConfig", "BatteryEstimate", "BatteryEstimator", "BatteryWarning", "warning_for"]

_S_PER_H = 3600.0
_FILTER_TAU_S = 1.0  # PX4 filters voltage and current over about a second
_VOLTAGE_WEIGHT_PER_S = 3e-2  # PX4: 3e-4 per 10 ms update, scaled by (1 − voltage SoC)


class BatteryWarning(enum.IntEnum):
    """PX4's battery_status warning levels (MAV_BATTERY_CHARGE_STATE = level + 1)."""

    NONE = 0
    LOW = 1
    CRITICAL = 2
    EMERGENCY = 3


@dataclass(frozen=True)
class BatteryConfig:
    """BAT1_N_CELLS, BAT1_V_EMPTY, BAT1_V_CHARGED, BAT1_CAPACITY, BAT1_R_INTERNAL."""

    cells: int
    empty_cell_v: float
    charged_cell_v: float
    capacity_mah: float  # <= 0: unknown, the estimate is the voltage's alone
    internal_resistance_ohm: float  # per cell, compensates the sag under load


@dataclass(frozen=True)
class BatteryEstimate:
    """What the FC reports of its battery (BATTERY_STATUS, SYS_STATUS)."""

    voltage_v: float  # filtered
    current_a: float  # filtered
    discharged_mah: float
    consumed_j: float
    remaining_frac: float  # state of charge, 0..1
    time_remaining_s: float  # at the present current; NaN while it draws next to nothing


def warning_for(
    remaining_frac: float, low: float, critical: float, emergency: float
) -> BatteryWarning:
    """The level of a state of charge against BAT_LOW_THR, BAT_CRIT_THR, BAT_EMERGEN_THR."""
    if remaining_frac < emergency:
        return BatteryWarning.EMERGENCY
    if remaining_frac < critical:
        return BatteryWarning.CRITICAL
    if remaining_frac < low:
        return BatteryWarning.LOW
    return BatteryWarning.NONE


class BatteryEstimator:
    """Fed one (voltage, current) sample at a time with the seconds since the last one."""

    def __init__(self, config: BatteryConfig) -> None:
        self.config = config
        self.estimate: BatteryEstimate | None = None

    def voltage_soc(self, voltage_v: float, current_a: float) -> float:
        """SoC from the load-compensated cell voltage, linear between empty and charged."""
        c = self.config
        cell_v = voltage_v / c.cells + c.internal_resistance_ohm * current_a
        span = c.charged_cell_v - c.empty_cell_v
        return min(1.0, max(0.0, (cell_v - c.empty_cell_v) / span))

    def update(self, voltage_v: float, current_a: float, dt_s: float) -> BatteryEstimate:
        """Filter, count the charge drawn over `dt_s`, and fuse it with the voltage's SoC."""
        last, c = self.estimate, self.config
        if last is None:
            soc = self.voltage_soc(voltage_v, current_a)
            self.estimate = BatteryEstimate(voltage_v, current_a, 0.0, 0.0, soc, math.nan)
            return self.estimate
        alpha = min(1.0, dt_s / _FILTER_TAU_S)
        volts = last.voltage_v + alpha * (voltage_v - last.voltage_v)
        amps = last.current_a + alpha * (current_a - last.current_a)
        step_mah = max(0.0, current_a) * dt_s / _S_PER_H * 1000.0
        discharged = last.discharged_mah + step_mah
        consumed = last.consumed_j + max(0.0, voltage_v * current_a) * dt_s
        soc_v = self.voltage_soc(volts, amps)
        if c.capacity_mah > 0.0:
            weight = min(1.0, _VOLTAGE_WEIGHT_PER_S * dt_s * (1.0 - soc_v))
            soc = (1.0 - weight) * last.remaining_frac + weight * soc_v - step_mah / c.capacity_mah
            soc = min(max(0.0, soc), max(0.0, 1.0 - discharged / c.capacity_mah))
        else:
            soc = soc_v
        left_s = math.nan
        if c.capacity_mah > 0.0 and amps > 0.1:
            left_s = soc * c.capacity_mah / 1000.0 / amps * _S_PER_H
        self.estimate = BatteryEstimate(volts, amps, discharged, consumed, soc, left_s)
        return self.estimate
