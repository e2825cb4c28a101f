"""The battery parameters, named and ranged as PX4's (lib/battery, commander); the defaults
are the pack of the calm and outdoor worlds (PX4's own defaults where it has one for us)."""

from __future__ import annotations

from firmware_model.battery import BatteryConfig

from ..params import INT32, REAL32, ParamSpec, ParamStore

__all__ = ["LOW_BAT_LAND", "LOW_BAT_RETURN", "LOW_BAT_WARN", "battery_config", "battery_specs"]

LOW_BAT_WARN, LOW_BAT_LAND, LOW_BAT_RETURN = 0, 2, 3  # COM_LOW_BAT_ACT, PX4's values (1 unused)


def battery_specs() -> list[ParamSpec]:
    """BAT1_*, the warning thresholds and the low-battery action."""
    return [
        ParamSpec("BAT1_N_CELLS", INT32, 6, 1, 14, "", "cells in series (the worlds' 6S pack)"),
        ParamSpec("BAT1_V_EMPTY", REAL32, 3.6, 2.5, 4.0, "V", "cell voltage at 0 % (PX4)"),
        ParamSpec("BAT1_V_CHARGED", REAL32, 4.05, 3.8, 4.4, "V", "cell voltage at 100 % (PX4)"),
        ParamSpec(
            "BAT1_CAPACITY",
            REAL32,
            16000.0,
            -1.0,
            100000.0,
            "mAh",
            "pack capacity; -1: unknown, remaining from the voltage alone",
        ),
        ParamSpec(
            "BAT1_R_INTERNAL",
            REAL32,
            0.005,
            0.0,
            0.2,
            "Ohm",
            "internal resistance per cell: compensates the voltage sag under load",
        ),
        ParamSpec("BAT_LOW_THR", REAL32, 0.15, 0.12, 0.5, "", "low battery: warn (PX4)"),
        ParamSpec("BAT_CRIT_THR", REAL32, 0.07, 0.05, 0.25, "", "critical battery (PX4)"),
        ParamSpec("BAT_EMERGEN_THR", REAL32, 0.05, 0.03, 0.1, "", "emergency battery (PX4)"),
        ParamSpec(
            "COM_LOW_BAT_ACT",
            INT32,
            LOW_BAT_WARN,
            0,
            3,
            "",
            "low-battery action: 0 warn, 2 land at critical, 3 RTL at critical, land at emergency",
        ),
    ]


def battery_config(params: ParamStore) -> BatteryConfig:
    """The estimator's configuration from the BAT1_* parameters."""
    return BatteryConfig(
        cells=int(params["BAT1_N_CELLS"]),
        empty_cell_v=params["BAT1_V_EMPTY"],
        charged_cell_v=params["BAT1_V_CHARGED"],
        capacity_mah=params["BAT1_CAPACITY"],
        internal_resistance_ohm=params["BAT1_R_INTERNAL"],
    )
