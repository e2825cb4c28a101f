"""The FC's low-battery failsafe: PX4's words at each level, the land action at critical."""

from __future__ import annotations

from types import SimpleNamespace

from firmware_model.battery import BatteryWarning
from sitl.fc.commander.battery import FcBattery
from sitl.fc.topics.modes import FlightMode

from .test_commander_failsafes import flying  # noqa: F401 (a fixture)


def _reading(volts: float, amps: float = 40.0) -> SimpleNamespace:
    return SimpleNamespace(voltages=[round(volts * 1000)] + [65535] * 9, current_battery=amps * 100)


def _drain_to(battery: FcBattery, cmd, soc: float) -> None:
    """Readings at full voltage while the counted charge falls to `soc`."""
    hours = (1.0 - soc) * 16.0 / 40.0
    battery.on_reading(_reading(24.3), 0.0, cmd)
    battery.on_reading(_reading(24.3), hours * 3600.0, cmd)


def test_critical_with_land_action_says_px4s_words_and_lands(flying, fc_params):  # noqa: F811
    cmd, said = flying
    fc_params.values["COM_LOW_BAT_ACT"] = 2.0
    battery = FcBattery(fc_params, said)
    _drain_to(battery, cmd, 0.10)
    assert battery.warning is BatteryWarning.LOW and said.texts == ["Low battery level"]
    assert cmd.mode is FlightMode.LOITER
    battery.on_reading(_reading(24.3), (0.9 + 0.04) * 16.0 / 40.0 * 3600.0, cmd)  # to 6 %
    assert battery.warning is BatteryWarning.CRITICAL
    assert said.texts[1:3] == ["Low battery level", "Failsafe: battery critical: landing"]
    assert cmd.mode is FlightMode.LAND


def test_warn_action_only_warns(flying, fc_params):  # noqa: F811
    cmd, said = flying
    battery = FcBattery(fc_params, said)
    _drain_to(battery, cmd, 0.06)
    assert battery.warning is BatteryWarning.CRITICAL
    assert said.texts == ["Low battery level"] and cmd.mode is FlightMode.LOITER


def test_warning_only_rises_while_armed(flying, fc_params):  # noqa: F811
    cmd, said = flying
    battery = FcBattery(fc_params, said)
    _drain_to(battery, cmd, 0.10)
    fc_params.values["BAT_LOW_THR"] = 0.05
    battery.on_reading(_reading(24.3), 1.0, cmd)
    assert battery.warning is BatteryWarning.LOW
