"""BATTERY_STATUS and SYS_STATUS's battery fields from the FC's battery estimate, as PX4
fills them (voltage in cell 0 when the cells are not measured; −1 where nothing is known)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from firmware_model.battery import BatteryEstimate, BatteryWarning

from ...link import mavlink
from ._fields import INT16, INT32, UINT16, clamped

__all__ = ["SysStatusBattery", "battery_status", "sys_status_battery"]

M = mavlink
_CELLS = 10  # BATTERY_STATUS.voltages
_CELLS_EXT = 4  # BATTERY_STATUS.voltages_ext
_HJ = 100.0  # energy_consumed is in hJ
_BIT = M.MAV_SYS_STATUS_SENSOR_BATTERY


@dataclass(frozen=True)
class SysStatusBattery:
    """SYS_STATUS's battery part: the sensor bit (present, healthy) and the readings."""

    present: int
    healthy: int
    voltage_mv: int  # UINT16_MAX: unknown
    current_ca: int  # −1: unknown
    remaining_pct: int  # −1: unknown


def _remaining_pct(est: BatteryEstimate) -> int:
    return round(100.0 * min(1.0, max(0.0, est.remaining_frac)))


def sys_status_battery(est: BatteryEstimate | None, warning: BatteryWarning) -> SysStatusBattery:
    """Unknown until the first reading; unhealthy from the critical level on."""
    if est is None:
        return SysStatusBattery(0, 0, UINT16, -1, -1)
    healthy = _BIT if warning < BatteryWarning.CRITICAL else 0
    return SysStatusBattery(
        _BIT,
        healthy,
        clamped(est.voltage_v * 1000.0, UINT16 - 1),
        clamped(est.current_a * 100.0, INT16),
        _remaining_pct(est),
    )


def battery_status(est: BatteryEstimate | None, warning: BatteryWarning) -> Any | None:
    """BATTERY_STATUS id 0 (None before the first reading): charge state = warning level + 1."""
    if est is None:
        return None
    left_s = est.time_remaining_s
    return M.MAVLink_battery_status_message(
        0,
        M.MAV_BATTERY_FUNCTION_ALL,
        M.MAV_BATTERY_TYPE_LIPO,
        INT16,  # temperature unknown
        [clamped(est.voltage_v * 1000.0, UINT16 - 1)] + [UINT16] * (_CELLS - 1),
        clamped(est.current_a * 100.0, INT16),
        clamped(est.discharged_mah, INT32),
        clamped(est.consumed_j / _HJ, INT32),
        _remaining_pct(est),
        clamped(left_s, INT32) if math.isfinite(left_s) else 0,
        M.MAV_BATTERY_CHARGE_STATE_OK + int(warning),
        [0] * _CELLS_EXT,
        0,
        0,
    )
