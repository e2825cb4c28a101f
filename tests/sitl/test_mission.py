"""AUTO.MISSION on a commander whose vehicle follows its setpoint exactly: items in order,
their arrivals reported, holds timed, and a land, return or last item ending the mission."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sitl.fc.commander.commander import Commander
from sitl.fc.mavlink.mission_items import item_from_message
from sitl.fc.mavlink.progress_streams import event_messages, mission_current
from sitl.fc.navigator.mission import MissionState
from sitl.fc.navigator.mission_items import PROFILE_COMMAND, MissionItemError
from sitl.fc.topics.modes import FlightMode
from sitl.geo import DEFAULT_HOME
from sitl.link import mavlink

from .commander_helpers import HOME, Said, follow_setpoints, level_at

M = mavlink
_REL = M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT


def _msg(seq, command, params=(0.0, 0.0, 0.0, math.nan), ned=None, frame=_REL, z=None):
    """A MISSION_ITEM_INT at a local point (north, east, height above home), or none."""
    x = y = 0
    alt = 0.0 if z is None else z
    if ned is not None:
        lat, lon, _ = DEFAULT_HOME.to_global(ned[0], ned[1], 0.0)
        x, y, alt = round(lat * 1e7), round(lon * 1e7), ned[2]
    return M.MAVLink_mission_item_int_message(1, 1, seq, frame, command, 0, 1, *params, x, y, alt)


def _mission(*msgs):
    return tuple(item_from_message(msg, seq) for seq, msg in enumerate(msgs))


def _wp(seq, north, east, height, hold_s=0.0, radius_m=0.0):
    return _msg(
        seq, M.MAV_CMD_NAV_WAYPOINT, (hold_s, radius_m, 0.0, math.nan), (north, east, height)
    )


@pytest.fixture
def ground(vehicle, fc_params):
    """A disarmed commander on the ground at home, home known with its geodetic frame."""
    said = Said()
    cmd = Commander(vehicle, fc_params, said)
    fc_params.values.update(MIS_TAKEOFF_ALT=2.0, MPC_TKO_SPEED=1.0, MPC_XY_CRUISE=2.0)
    cmd.home_found(HOME)
    cmd.on_estimate(0.0, level_at(0.0))
    return cmd, said


def _fly_from_ground(cmd, seconds):
    """Arm in AUTO.MISSION, lift off, then follow the setpoints; the trace of (mode, point)."""
    assert cmd.set_mode(FlightMode.MISSION, 0.0) is None
    assert cmd.arm() is None
    cmd.on_estimate(0.004, level_at(0.0))  # the climb starts
    cmd.on_estimate(0.008, level_at(0.1))  # below the climb setpoint: lifting off
    return follow_setpoints(cmd, seconds, 0.012)


def test_a_mission_started_on_the_ground_climbs_then_flies_its_waypoints_in_order(ground):
    cmd, said = ground
    cmd.replace_mission(_mission(_wp(0, 4.0, 0.0, 3.0, hold_s=1.0), _wp(1, 4.0, 3.0, 3.0)))
    trace = _fly_from_ground(cmd, 15.0)
    points = [pos for mode, pos in trace]
    climb = [p for p in points if p[2] > -1.9]
    assert all(abs(p[0]) < 1e-9 for p in climb)  # straight up to MIS_TAKEOFF_ALT first
    assert np.allclose(points[-1], [4.0, 3.0, -3.0], atol=0.02)  # 1e-7 deg: 1 cm
    assert cmd.take_events().reached == (0, 1)
    assert cmd.mode is FlightMode.LOITER and "Mission finished: holding" in said.texts
    assert cmd.mission_progress().state is MissionState.COMPLETE
    at_first = [k for k, p in enumerate(points) if np.allclose(p, [4.0, 0.0, -3.0], atol=0.02)]
    assert len(at_first) * 0.004 == pytest.approx(1.0, abs=0.04)  # held 1 s (±2 cm: ±3 steps)


def test_reached_and_current_go_out_once_each(ground):
    cmd, _ = ground
    cmd.replace_mission(_mission(_wp(0, 2.0, 0.0, 2.0), _wp(1, 2.0, 2.0, 2.0)))
    first = [m for m in event_messages(cmd.take_events()) if m.get_type().startswith("MISSION")]
    assert [(m.get_type(), m.seq, m.total) for m in first] == [("MISSION_CURRENT", 0, 2)]
    _fly_from_ground(cmd, 10.0)
    sent = event_messages(cmd.take_events())
    reached = [m.seq for m in sent if m.get_type() == "MISSION_ITEM_REACHED"]
    assert reached == [0, 1]
    current = [m for m in sent if m.get_type() == "MISSION_CURRENT"][-1]
    assert current.mission_state == M.MISSION_STATE_COMPLETE
    again = event_messages(cmd.take_events())
    assert [m for m in again if m.get_type().startswith("MISSION")] == []


def test_a_land_item_flies_over_its_point_then_lands_and_disarms(ground):
    cmd, said = ground
    land = _msg(1, M.MAV_CMD_NAV_LAND, (0.0, 0.0, 0.0, math.nan), (3.0, 0.0, 0.0))
    cmd.replace_mission(_mission(_wp(0, 0.0, 0.0, 2.0), land))
    trace = _fly_from_ground(cmd, 30.0)
    assert not cmd.armed and "Landed: disarming" in said.texts
    landing = [pos for mode, pos in trace if mode is FlightMode.LAND]
    assert landing and all(abs(p[0] - landing[0][0]) < 1e-9 for p in landing)  # straight down
    assert landing[0][0] == pytest.approx(3.0, abs=0.02)


def test_a_return_item_hands_over_to_rtl(ground):
    cmd, _ = ground
    rtl = _msg(1, M.MAV_CMD_NAV_RETURN_TO_LAUNCH)
    cmd.replace_mission(_mission(_wp(0, 3.0, 0.0, 2.0), rtl))
    trace = _fly_from_ground(cmd, 40.0)
    assert FlightMode.RTL in {mode for mode, _ in trace}
    assert not cmd.armed and np.linalg.norm(trace[-1][1][:2]) < 1e-9
    assert cmd.take_events().reached == (0, 1)


def test_change_speed_and_profile_items_act_where_the_vehicle_is(ground):
    cmd, said = ground
    speed = _msg(1, M.MAV_CMD_DO_CHANGE_SPEED, (1.0, 0.5, -1.0, 0.0), frame=M.MAV_FRAME_MISSION)
    profile = _msg(2, PROFILE_COMMAND, (1.0, 10.0, 0.5, 0.5, 0.0), frame=M.MAV_FRAME_MISSION, z=0.5)
    cmd.replace_mission(_mission(_wp(0, 0.0, 0.0, 2.0), speed, profile, _wp(3, 1.0, 0.0, 2.0)))
    trace = _fly_from_ground(cmd, 12.0)
    assert cmd.guidance().cruise_mps == 0.5
    assert "Profile pitch: hold" in said.texts
    glide = [pos[0] for mode, pos in trace if 0.0 < pos[0] < 1.0]
    assert len(glide) * 0.004 == pytest.approx(2.0, abs=0.05)  # 1 m at 0.5 m/s, after the profile
    assert cmd.take_events().reached == (0, 3)


def test_another_mode_pauses_the_mission_and_auto_mission_resumes_its_item(ground):
    cmd, _ = ground
    cmd.replace_mission(_mission(_wp(0, 0.0, 0.0, 2.0), _wp(1, 20.0, 0.0, 2.0)))
    _fly_from_ground(cmd, 5.0)
    assert cmd.mission_progress().seq == 1
    assert cmd.set_mode(FlightMode.LOITER, 0.0) is None
    paused = mission_current(cmd.mission_progress())
    assert (paused.seq, paused.mission_state, paused.mission_mode) == (1, M.MISSION_STATE_PAUSED, 2)
    assert cmd.set_mode(FlightMode.MISSION, 0.0) is None
    follow_setpoints(cmd, 15.0, 6.0)
    assert cmd.take_events().reached == (0, 1)


def test_missions_that_cannot_fly_are_refused_with_why(ground):
    cmd, _ = ground
    assert cmd.set_mode(FlightMode.MISSION, 0.0) == "no mission uploaded"
    cmd.replace_mission(_mission(_wp(0, 2000.0, 0.0, 2.0)))
    assert cmd.set_mode(FlightMode.MISSION, 0.0) is None  # disarmed: checked at arming
    assert cmd.arm() == "mission: mission item 0 is more than 1000 m from home"
    cmd.replace_mission(_mission(_wp(0, 2.0, 0.0, 0.2)))
    assert cmd.arm() == "mission: mission item 0 is 0.2 m above home (min 0.5)"
    cmd.replace_mission(_mission(_wp(0, 2.0, 0.0, 2.0)))
    assert cmd.arm() is None
    assert cmd.mission_upload_refusal() == "the mission is being flown: switch to HOLD first"


@pytest.mark.parametrize(
    ("msg", "result", "why"),
    [
        (_msg(0, M.MAV_CMD_DO_ORBIT), M.MAV_MISSION_UNSUPPORTED, "command 34 unsupported"),
        (_wp(0, 1.0, 0.0, 2.0, hold_s=-1.0), M.MAV_MISSION_INVALID_PARAM1, "hold -1 s"),
        (_wp(0, 1.0, 0.0, 2.0, radius_m=-1.0), M.MAV_MISSION_INVALID_PARAM2, "radius"),
        (
            _msg(0, M.MAV_CMD_NAV_WAYPOINT, frame=M.MAV_FRAME_LOCAL_NED),
            M.MAV_MISSION_UNSUPPORTED_FRAME,
            "not a global frame",
        ),
        (
            _msg(0, M.MAV_CMD_DO_CHANGE_SPEED, (1.0, 9.0, -1.0, 0.0), frame=M.MAV_FRAME_MISSION),
            M.MAV_MISSION_INVALID_PARAM2,
            "speed 9",
        ),
        (
            _msg(0, PROFILE_COMMAND, (3.0, 10.0, 1.0, 1.0), frame=M.MAV_FRAME_MISSION, z=1.0),
            M.MAV_MISSION_INVALID_PARAM1,
            "profile axis 3",
        ),
        (
            _msg(0, PROFILE_COMMAND, (1.0, 95.0, 1.0, 1.0), frame=M.MAV_FRAME_MISSION, z=1.0),
            M.MAV_MISSION_INVALID_PARAM2,
            "amplitude",
        ),
        (
            _msg(0, PROFILE_COMMAND, (1.0, 10.0, 1.0, 1.0), frame=M.MAV_FRAME_MISSION, z=math.nan),
            M.MAV_MISSION_INVALID_PARAM7,
            "ramp down nan",
        ),
    ],
)
def test_an_item_that_cannot_be_flown_is_refused_at_upload(msg, result, why):
    with pytest.raises(MissionItemError, match=why) as refused:
        item_from_message(msg, 0)
    assert refused.value.result == result


def test_an_item_out_of_sequence_is_refused():
    with pytest.raises(MissionItemError) as refused:
        item_from_message(_wp(3, 1.0, 0.0, 2.0), 2)
    assert refused.value.result == M.MAV_MISSION_INVALID_SEQUENCE
