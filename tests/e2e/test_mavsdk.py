"""MAVSDK (the native `mavsdk` package), an offboard API, flies the vehicle: healthy and
armable, arm, take off, offboard attitude 20° pitch followed while the position holds."""

from __future__ import annotations

import math
import time

import pytest
from mavsdk.plugins.action import Action
from mavsdk.plugins.offboard import Attitude, Offboard
from mavsdk.plugins.telemetry import Telemetry

from .mavsdk_helpers import mavsdk_system as _mavsdk_system
from .mavsdk_helpers import until as _until

pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]


@pytest.fixture
def mavsdk_system():
    with _mavsdk_system() as system:
        yield system


def test_mavsdk_arms_takes_off_and_follows_offboard_20deg_pitch(mavsdk_system):
    telemetry, action, offboard = (
        Telemetry(mavsdk_system),
        Action(mavsdk_system),
        Offboard(mavsdk_system),
    )
    health = _until(
        lambda: (h := telemetry.health()).is_armable and h.is_home_position_ok and h,
        30,
        "healthy and armable",
    )
    assert health.is_local_position_ok and health.is_global_position_ok
    action.arm()
    action.takeoff()
    _until(lambda: telemetry.position_velocity_ned().position.down_m < -2.3, 30, "takeoff")
    time.sleep(1.0)
    hold = telemetry.position_velocity_ned().position
    yaw_deg = telemetry.attitude_euler().yaw_deg
    offboard.set_attitude(Attitude(0.0, 20.0, yaw_deg, 0.5))
    offboard.start()
    _until(lambda: abs(telemetry.attitude_euler().pitch_deg - 20.0) < 1.0, 15, "20 deg pitch")
    worst_pitch_err, worst_drift = 0.0, 0.0
    end = time.monotonic() + 2.0
    while time.monotonic() < end:
        pitch = telemetry.attitude_euler().pitch_deg
        pos = telemetry.position_velocity_ned().position
        drift = math.dist(
            (pos.north_m, pos.east_m, pos.down_m), (hold.north_m, hold.east_m, hold.down_m)
        )
        worst_pitch_err = max(worst_pitch_err, abs(pitch - 20.0))
        worst_drift = max(worst_drift, drift)
        time.sleep(0.05)
    assert worst_pitch_err < 1.0
    assert worst_drift < 0.25
    offboard.stop()
