"""MAVSDK's Action.goto_location flies to a point and holds it, Telemetry.raw_gps says so with
a speed and accuracies; Action.return_to_launch climbs to the return altitude, flies home and
lands near it."""

from __future__ import annotations

import math
import time
from typing import Any

import pytest
from mavsdk.plugins.action import Action
from mavsdk.plugins.telemetry import Telemetry

from sitl.geo import DEFAULT_HOME

from .mavsdk_helpers import mavsdk_system, until

pytestmark = [pytest.mark.processes, pytest.mark.timeout(150)]


def _ned(telemetry: Telemetry) -> tuple[float, float, float]:
    pos = telemetry.position_velocity_ned().position
    return pos.north_m, pos.east_m, pos.down_m


def _home(telemetry: Telemetry) -> Any:
    """MAVSDK's home once it has one (before HOME_POSITION arrives its altitude is NaN, and a
    goto to NaN + 3 m keeps the altitude)."""
    home = telemetry.home()
    return home if math.isfinite(home.absolute_altitude_m) else None


def test_goto_location_then_return_to_launch_lands_near_home():
    with mavsdk_system() as system:
        telemetry, action = Telemetry(system), Action(system)
        until(lambda: telemetry.health().is_armable, 30, "armable")
        home = until(lambda: _home(telemetry), 10, "HOME_POSITION")  # may follow armable
        action.set_return_to_launch_altitude(4.0)
        assert action.get_return_to_launch_altitude() == pytest.approx(4.0)
        action.arm()
        action.takeoff()
        until(lambda: _ned(telemetry)[2] < -2.3, 30, "takeoff")
        time.sleep(1.0)
        lat, lon, _ = DEFAULT_HOME.to_global(6.0, 4.0, 0.0)
        action.goto_location(lat, lon, home.absolute_altitude_m + 3.0, 90.0)
        until(
            lambda: math.dist(_ned(telemetry), (6.0, 4.0, -3.0)) < 0.3,
            40,
            "arrival at the goto point",
        )
        until(lambda: abs(telemetry.attitude_euler().yaw_deg - 90.0) < 5.0, 15, "heading 90")
        gps, info = telemetry.raw_gps(), telemetry.gps_info()
        assert gps.latitude_deg == pytest.approx(lat, abs=1e-5)  # ≈ 1 m: the receiver's noise
        assert gps.velocity_m_s < 3.0  # a real speed (it read 655.35 m/s, "unknown", before)
        assert gps.horizontal_uncertainty_m > 0 and gps.vertical_uncertainty_m > 0
        assert info.num_satellites > 0 and info.fix_type.value >= 3
        action.return_to_launch()
        highest = until(lambda: _ned(telemetry)[2] < -3.9 and _ned(telemetry), 20, "climb")
        assert math.dist(highest[:2], (6.0, 4.0)) < 0.5  # climbed before returning
        until(lambda: not telemetry.armed(), 60, "RTL's landing and disarm")
        north, east, down = _ned(telemetry)
        assert math.hypot(north, east) < 0.2 and abs(down) < 0.2
