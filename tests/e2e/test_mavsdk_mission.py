"""MAVSDK's Mission plugin uploads a two-waypoint mission with return to launch after it,
downloads it back, and the vehicle flies it from the ground: takeoff, both waypoints, RTL."""

from __future__ import annotations

import math

import pytest
from mavsdk.plugins.action import Action
from mavsdk.plugins.mission import Mission, MissionItem, MissionPlan
from mavsdk.plugins.telemetry import Telemetry

from sitl.geo import DEFAULT_HOME

from .mavsdk_helpers import mavsdk_system, until

pytestmark = [pytest.mark.processes, pytest.mark.timeout(180)]

_WAYPOINTS_NE_M = ((5.0, 0.0), (5.0, 4.0))
_HEIGHT_M = 3.0


def _item(north_m: float, east_m: float) -> MissionItem:
    lat, lon, _ = DEFAULT_HOME.to_global(north_m, east_m, 0.0)
    return MissionItem(
        latitude_deg=lat,
        longitude_deg=lon,
        relative_altitude_m=_HEIGHT_M,
        speed_m_s=2.0,
        acceptance_radius_m=0.3,
    )


def _ned(telemetry: Telemetry) -> tuple[float, float, float]:
    pos = telemetry.position_velocity_ned().position
    return pos.north_m, pos.east_m, pos.down_m


def test_mission_of_two_waypoints_then_rtl_flies_and_lands_at_home():
    # Every check reads a steady state (the upload, the progress at the end, the landed spot).
    with mavsdk_system(speed="max") as system:
        telemetry, action, mission = Telemetry(system), Action(system), Mission(system)
        until(lambda: telemetry.health().is_armable, 30, "armable")
        action.set_return_to_launch_altitude(4.0)
        mission.set_return_to_launch_after_mission(True)
        mission.upload_mission(MissionPlan([_item(n, e) for n, e in _WAYPOINTS_NE_M]))
        downloaded = mission.download_mission()
        assert len(downloaded.mission_items) == len(_WAYPOINTS_NE_M)
        first = downloaded.mission_items[0]
        assert first.latitude_deg == pytest.approx(_item(*_WAYPOINTS_NE_M[0]).latitude_deg)
        assert first.relative_altitude_m == pytest.approx(_HEIGHT_M)
        assert mission.get_return_to_launch_after_mission()
        action.arm()
        mission.start_mission()
        north, east = _WAYPOINTS_NE_M[0]
        until(lambda: math.dist(_ned(telemetry), (north, east, -_HEIGHT_M)) < 0.4, 40, "wp 1")
        north, east = _WAYPOINTS_NE_M[1]
        until(lambda: math.dist(_ned(telemetry), (north, east, -_HEIGHT_M)) < 0.4, 30, "wp 2")
        until(lambda: _ned(telemetry)[2] < -3.8, 20, "RTL's climb to 4 m")
        until(mission.is_mission_finished, 20, "the mission to be finished")
        progress = mission.mission_progress()
        assert progress.current == progress.total == len(_WAYPOINTS_NE_M)
        until(lambda: not telemetry.armed(), 60, "RTL's landing and disarm")
        north, east, down = _ned(telemetry)
        assert math.hypot(north, east) < 0.3 and abs(down) < 0.2
