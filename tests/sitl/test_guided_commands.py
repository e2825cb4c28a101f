"""Guided commands through `handle_command`: what is DENIED and why, and what is flown."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sitl.fc.commander.battery import FcBattery
from sitl.fc.mavlink.commands import handle_command
from sitl.fc.mavlink.telemetry import Telemetry
from sitl.fc.topics.modes import FlightMode
from sitl.fc.topics.status import FcStatus
from sitl.geo import DEFAULT_HOME
from sitl.link import mavlink

from .test_commander_failsafes import flying  # noqa: F401 (a fixture)

M = mavlink
NAN = math.nan


@pytest.fixture
def guided(flying, fc_params):  # noqa: F811
    cmd, said = flying
    tel = Telemetry(cmd, FcStatus(), 1, FcBattery(fc_params, said))
    return cmd, tel


def _run(cmd, tel, command, params, frame=None):
    return handle_command(cmd, command, [float(p) for p in params], 0.0, tel, None, frame)


def test_reposition_global_int_glides_to_the_point_in_loiter(guided):
    cmd, tel = guided
    lat, lon, alt = DEFAULT_HOME.to_global(5.0, -3.0, -4.0)
    params = [-1, M.MAV_DO_REPOSITION_FLAGS_CHANGE_MODE, 0, 1.0, lat * 1e7, lon * 1e7, alt]
    result = _run(cmd, tel, M.MAV_CMD_DO_REPOSITION, params, M.MAV_FRAME_GLOBAL_INT)
    assert result.result == M.MAV_RESULT_ACCEPTED and cmd.mode is FlightMode.LOITER
    assert np.allclose(cmd.guidance().glide_to_m, [5.0, -3.0, -4.0], atol=0.02)
    assert cmd.guidance().hold_yaw_rad == 1.0  # radians, as PX4 reads param4


def test_reposition_relative_altitude_only_keeps_the_place(guided):
    cmd, tel = guided
    params = [-1, 0, 0, NAN, 2**31 - 1, 2**31 - 1, 6.0]
    result = _run(cmd, tel, M.MAV_CMD_DO_REPOSITION, params, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT)
    assert result.result == M.MAV_RESULT_ACCEPTED
    assert np.allclose(cmd.guidance().glide_to_m, [0.0, 0.0, -6.0], atol=0.02)


@pytest.mark.parametrize(
    ("params", "frame", "why"),
    [
        ([-1, 0, 0, NAN, 0, 0, 10.0], M.MAV_FRAME_LOCAL_NED, "not a global frame"),
        ([9, 0, 0, NAN, 2**31 - 1, 2**31 - 1, NAN], M.MAV_FRAME_GLOBAL_INT, "speed 9 m/s"),
        ([-1, 0, 0, NAN, 95e7, 0, NAN], M.MAV_FRAME_GLOBAL_INT, "latitude 95 deg"),
        ([-1, 0, 0, NAN, 2**31 - 1, 2**31 - 1, 0.1], M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, "land"),
        ([-1, 0, 0, NAN, 47.5e7, 8.6e7, NAN], M.MAV_FRAME_GLOBAL_INT, "from home"),
    ],
)
def test_reposition_out_of_range_is_denied_with_a_reason(guided, params, frame, why):
    cmd, tel = guided
    result = _run(cmd, tel, M.MAV_CMD_DO_REPOSITION, params, frame)
    assert result.result == M.MAV_RESULT_DENIED and why in result.reason


def test_change_speed_and_its_refusals(guided, fc_params):
    cmd, tel = guided
    assert _run(cmd, tel, M.MAV_CMD_DO_CHANGE_SPEED, [1, 1.5, -1, 0, 0, 0, 0]).result == 0
    assert cmd.guidance().cruise_mps == 1.5
    assert _run(cmd, tel, M.MAV_CMD_DO_CHANGE_SPEED, [1, -2, -1, 0, 0, 0, 0]).result == 0
    assert cmd.guidance().cruise_mps == fc_params["MPC_XY_CRUISE"]
    for params, why in (
        ([1, 40, -1, 0, 0, 0, 0], "speed must be"),
        ([2, 1, 0, 0, 0, 0, 0], "type"),
    ):
        result = _run(cmd, tel, M.MAV_CMD_DO_CHANGE_SPEED, params)
        assert result.result == M.MAV_RESULT_DENIED and why in result.reason


def test_condition_yaw_absolute_relative_and_refused(guided):
    cmd, tel = guided
    assert _run(cmd, tel, M.MAV_CMD_CONDITION_YAW, [90, 0, 1, 0, 0, 0, 0]).result == 0
    assert cmd.guidance().hold_yaw_rad == pytest.approx(math.pi / 2)
    assert _run(cmd, tel, M.MAV_CMD_CONDITION_YAW, [30, 0, -1, 1, 0, 0, 0]).result == 0
    assert cmd.guidance().hold_yaw_rad == pytest.approx(math.radians(-30))  # from heading 0
    result = _run(cmd, tel, M.MAV_CMD_CONDITION_YAW, [400, 0, 1, 0, 0, 0, 0])
    assert result.result == M.MAV_RESULT_DENIED and "0..360" in result.reason


def test_nav_return_to_launch_is_accepted_flying(guided):
    cmd, tel = guided
    assert _run(cmd, tel, M.MAV_CMD_NAV_RETURN_TO_LAUNCH, [0] * 7).result == 0
    assert cmd.mode is FlightMode.RTL
