"""MAVSDK's Telemetry.battery over a flight on a small pack: the voltage sags when the rotors
lift and the remaining charge falls; at critical, COM_LOW_BAT_ACT 2 lands and disarms."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest
from mavsdk.plugins.action import Action
from mavsdk.plugins.telemetry import Telemetry

from sitl.physics.world import load_world

from .mavsdk_helpers import mavsdk_system, until

pytestmark = [pytest.mark.processes, pytest.mark.timeout(150)]


def _small_pack_world(tmp_path: Path):
    """The ideal world (truth estimate: no GPS wait) with the outdoor pack cut to 0.2 Ah: at
    the hover's 40 A it reaches critical in about 17 s of flight."""
    ideal = Path(load_world("ideal").source).read_text()
    outdoor = Path(load_world("outdoor").source).read_text()
    pack = outdoor[outdoor.index("[battery]") :]
    pack = re.sub(r"capacity_mah = [0-9.]+", "capacity_mah = 200.0", pack)
    path = tmp_path / "small_pack.toml"
    path.write_text(ideal[: ideal.index("[battery]")] + pack)
    return load_world(str(path))


def test_battery_falls_over_a_flight_and_critical_lands(tmp_path):
    world = _small_pack_world(tmp_path)
    fc_args = ("--param", "BAT1_CAPACITY=200", "--param", "COM_LOW_BAT_ACT=2")
    with mavsdk_system(world, fc_args) as system:
        telemetry, action = Telemetry(system), Action(system)
        until(lambda: telemetry.health().is_armable, 30, "armable")
        on_ground = until(lambda: telemetry.battery(), 10, "a battery reading")
        assert 24.0 < on_ground.voltage_v < 25.3 and on_ground.remaining_percent > 95.0
        action.arm()
        action.takeoff()
        until(lambda: telemetry.position_velocity_ned().position.down_m < -2.3, 30, "takeoff")
        time.sleep(3.0)
        hovering = telemetry.battery()
        assert hovering.voltage_v < on_ground.voltage_v - 0.5  # ~40 A through 20 mOhm
        assert 30.0 < hovering.current_battery_a < 60.0
        assert hovering.remaining_percent < on_ground.remaining_percent - 3.0
        until(lambda: not telemetry.armed(), 90, "the low-battery landing and disarm")
        landed = telemetry.battery()
        assert landed.remaining_percent < 8.0
        assert landed.voltage_v < hovering.voltage_v
