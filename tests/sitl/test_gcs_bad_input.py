"""The FC's answers to bad GCS input: refusals with reasons, drop counters, the drop summary."""

from __future__ import annotations

import math

import pytest

from sitl.fc.mavlink.drops import DROP_WINDOW_S
from sitl.fc.params import REAL32
from sitl.link import mavlink

from ..fuzz.harness import InProcessFc

M = mavlink
NAN, INF = math.nan, math.inf


@pytest.fixture
def fc(vehicle):
    return InProcessFc(vehicle)


def _texts(msgs) -> list[str]:
    return [m.text for m in msgs if m.get_type() == "STATUSTEXT"]


def _command(fc: InProcessFc, command: int, *params: float):
    values = [*params, *[0.0] * (7 - len(params))]
    sent = fc.handle(M.MAVLink_command_long_message(1, 1, command, 0, *values))
    (ack,) = [m for m in sent if m.get_type() == "COMMAND_ACK"]
    return ack.result, "".join(_texts(sent))  # a long reason comes in 50-byte chunks


@pytest.mark.parametrize(
    ("command", "params", "why"),
    [
        (M.MAV_CMD_DO_SET_MODE, (NAN, 4, 3), "base mode (param1) must be finite"),
        (M.MAV_CMD_DO_SET_MODE, (1, INF, 3), "custom main mode (param2) must be finite"),
        (M.MAV_CMD_DO_SET_MODE, (1, 4.5, 3), "must be a whole number"),
        (M.MAV_CMD_REQUEST_MESSAGE, (NAN,), "message id (param1) must be finite"),
        (M.MAV_CMD_SET_MESSAGE_INTERVAL, (30, NAN), "interval (param2) must be finite"),
        (M.MAV_CMD_SET_MESSAGE_INTERVAL, (30, -5), "must be -1 (off), 0 (default) or > 0"),
        (M.MAV_CMD_USER_1, (1, NAN, 1, 1, 1), "profile amplitude (param2) must be finite"),
        (M.MAV_CMD_USER_1, (1, 10, 1, 1, 1, INF), "profile start delay (param6) must be finite"),
        (M.MAV_CMD_USER_1, (2, 1e6, 1, 1, 1), "within +-360 deg"),
        (M.MAV_CMD_USER_1, (1, 10, 1e9, 1, 1), "<= 600 s"),
        (M.MAV_CMD_NAV_TAKEOFF, (0, 0, 0, 0, 0, 0, -INF), "takeoff altitude (param7)"),
        (M.MAV_CMD_NAV_TAKEOFF, (0, 0, 0, 0, 0, 0, -3), "below home"),
    ],
)
def test_a_command_with_an_unusable_param_is_denied_with_the_reason(fc, command, params, why):
    result, text = _command(fc, command, *params)
    assert result == M.MAV_RESULT_DENIED
    assert why in text


def test_disarm_with_a_nan_force_flag_is_a_plain_disarm(fc):
    assert _command(fc, M.MAV_CMD_COMPONENT_ARM_DISARM, 1)[0] == M.MAV_RESULT_ACCEPTED
    assert _command(fc, M.MAV_CMD_COMPONENT_ARM_DISARM, 0, NAN)[0] == M.MAV_RESULT_ACCEPTED
    assert not fc.fc.commander.armed


def test_a_refused_interval_leaves_the_stream_rate(fc):
    before = fc.link.streams.interval_us(M.MAVLINK_MSG_ID_ATTITUDE)
    _command(fc, M.MAV_CMD_SET_MESSAGE_INTERVAL, M.MAVLINK_MSG_ID_ATTITUDE, NAN)
    assert fc.link.streams.interval_us(M.MAVLINK_MSG_ID_ATTITUDE) == before


def test_an_unknown_mission_type_is_answered_unsupported_and_counted(fc):
    rejected = fc.fc.gcs.rejected
    sent = fc.handle(M.MAVLink_mission_request_list_message(1, 1, 77))
    (ack,) = [m for m in sent if m.get_type() == "MISSION_ACK"]
    assert ack.type == M.MAV_MISSION_UNSUPPORTED and ack.mission_type == 77
    assert fc.fc.gcs.rejected == rejected + 1


def test_a_flood_of_bad_setpoints_is_counted_each_and_noted_once(fc):
    sent = []
    for _ in range(100):
        sent += fc.handle(M.MAVLink_set_attitude_target_message(0, 1, 1, 0, [NAN] * 4, 0, 0, 0, 0))
        far = M.MAVLink_set_position_target_local_ned_message(
            0, 1, 1, M.MAV_FRAME_LOCAL_NED, 0, 1e7, 0, -2, *[0.0] * 8
        )
        sent += fc.handle(far)
    assert fc.fc.gcs.rejected == 200
    notes = [m for m in sent if m.get_type() == "STATUSTEXT" and m.chunk_seq == 0]
    assert len(notes) == 2
    offboard = fc.fc.commander.offboard_target()
    assert offboard.pos_ned_m is None and offboard.R_wb is None


def test_a_param_set_of_the_wrong_type_is_echoed_unchanged_and_explained(fc):
    before = fc.fc.params["CA_METHOD"]
    sent = fc.handle(M.MAVLink_param_set_message(1, 1, b"CA_METHOD", 1.0, REAL32))
    (echo,) = [m for m in sent if m.get_type() == "PARAM_VALUE"]
    assert fc.fc.params["CA_METHOD"] == before
    assert echo.param_type == M.MAV_PARAM_TYPE_INT32
    assert "CA_METHOD is INT32, not REAL32" in "".join(_texts(sent))


def test_drops_are_summed_up_once_a_window_and_rated_in_sys_status(fc):
    tel, status = fc.fc.telemetry, fc.fc.status
    start = 1000.0
    assert tel.drop_summary(start) is None
    status.dropped, status.received, status.rejected = 30, 90, 10
    assert tel.drop_summary(start + DROP_WINDOW_S / 2) is None
    summary = tel.drop_summary(start + DROP_WINDOW_S)
    assert summary.text == "Dropped 30 bad messages in the last 10 s"
    sys_status = tel.sys_status()
    assert sys_status.drop_rate_comm == 2500  # c%: 30 of 120
    assert (sys_status.errors_comm, sys_status.errors_count1) == (30, 10)
    assert tel.drop_summary(start + 2 * DROP_WINDOW_S) is None  # nothing new: no text, rate 0
    assert tel.sys_status().drop_rate_comm == 0
    status.dropped = 70_000
    assert tel.sys_status().errors_comm == 0xFFFF


def test_a_frame_of_an_unknown_message_id_is_counted_as_dropped(fc):
    frame = bytearray(fc.frame(M.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3)))
    frame[7:10] = (12345).to_bytes(3, "little")  # no such message: the codec passes it on
    rejected = fc.fc.gcs.rejected
    sent = fc.feed(bytes(frame))
    assert fc.fc.gcs.rejected == rejected + 1
    assert "not in this FC's dialect" in "".join(_texts(sent))


def test_a_flood_of_param_list_requests_gets_one_list_each_half_second(fc):
    request = M.MAVLink_param_request_list_message(1, 1)
    count = len(fc.fc.params.specs)
    for wall in (100.0, 100.2, 100.45):
        fc.fc.gcs.handle(request, wall, fc.link)
    values = [m for m in fc.sent if m.get_type() == "PARAM_VALUE"]
    assert len(values) == count  # one list, the repeats dropped
    assert fc.fc.gcs.rejected == 2
    fc.fc.gcs.handle(request, 100.5, fc.link)
    assert len([m for m in fc.sent if m.get_type() == "PARAM_VALUE"]) == 2 * count
