"""The mission protocol's edge cases on an in-process FC: repeats, a lost final ACK, a refused
item that keeps the old mission, other mission types, requests out of range, set current."""

from __future__ import annotations

import math

import pytest

from sitl.geo import DEFAULT_HOME
from sitl.link import mavlink

from ..fuzz.harness import InProcessFc

M = mavlink
_TYPE = M.MAV_MISSION_TYPE_MISSION


@pytest.fixture
def fc(vehicle):
    return InProcessFc(vehicle)


def _wire(fc: InProcessFc, msg):
    (decoded,) = fc.fc.codec.parse(fc.frame(msg))
    return decoded


def _send(fc: InProcessFc, msg) -> list:
    return fc.handle(_wire(fc, msg))


def _of(sent, name):
    return [m for m in sent if m.get_type() == name]


def _wp(seq: int, north_m: float = 2.0, command: int = M.MAV_CMD_NAV_WAYPOINT):
    lat, lon, _ = DEFAULT_HOME.to_global(north_m, 0.0, 0.0)
    return M.MAVLink_mission_item_int_message(
        1, 1, seq, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, command, 0, 1,
        0.0, 0.0, 0.0, math.nan, round(lat * 1e7), round(lon * 1e7), 3.0, _TYPE,
    )  # fmt: skip


def _upload(fc: InProcessFc, items) -> list:
    """Count, then every item; what the last one brought back."""
    sent = _send(fc, M.MAVLink_mission_count_message(1, 1, len(items), _TYPE))
    for item in items:
        (request,) = _of(sent, "MISSION_REQUEST_INT")
        assert request.seq == item.seq and (request.target_system, request.target_component) == (
            255,
            190,
        )
        sent = _send(fc, item)
    return sent


def test_an_upload_is_stored_only_when_its_last_item_is_in(fc):
    sent = _send(fc, M.MAVLink_mission_count_message(1, 1, 2, _TYPE))
    sent = _send(fc, _wp(0))
    assert _of(sent, "MISSION_REQUEST_INT")[0].seq == 1 and fc.fc.commander.mission_items() == ()
    (ack,) = _of(_send(fc, _wp(1, 4.0)), "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_ACCEPTED
    assert [item.seq for item in fc.fc.commander.mission_items()] == [0, 1]


def test_a_repeated_item_is_asked_past_and_a_repeated_count_restarts(fc):
    _send(fc, M.MAVLink_mission_count_message(1, 1, 3, _TYPE))
    _send(fc, _wp(0))
    (again,) = _of(_send(fc, _wp(0)), "MISSION_REQUEST_INT")
    assert again.seq == 1
    (restart,) = _of(
        _send(fc, M.MAVLink_mission_count_message(1, 1, 1, _TYPE)), "MISSION_REQUEST_INT"
    )
    assert restart.seq == 0
    assert _of(_send(fc, _wp(0)), "MISSION_ACK")[0].type == M.MAV_MISSION_ACCEPTED


def test_the_last_item_sent_again_gets_the_lost_ack_again(fc):
    _upload(fc, [_wp(0), _wp(1)])
    (ack,) = _of(_send(fc, _wp(1)), "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_ACCEPTED
    assert fc.fc.gcs.rejected == 0
    _send(fc, _wp(0))  # not the last one: outside an upload, dropped and counted
    assert fc.fc.gcs.rejected == 1


def test_a_refused_item_ends_the_upload_and_keeps_the_old_mission(fc):
    _upload(fc, [_wp(0)])
    sent = _send(fc, M.MAVLink_mission_count_message(1, 1, 2, _TYPE))
    _send(fc, _wp(0, 9.0))
    sent = _send(fc, _wp(1, command=M.MAV_CMD_DO_ORBIT))
    (ack,) = _of(sent, "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_UNSUPPORTED
    assert any("command 34 unsupported" in m.text for m in _of(sent, "STATUSTEXT"))
    (kept,) = fc.fc.commander.mission_items()
    assert kept.lat_deg == pytest.approx(DEFAULT_HOME.to_global(2.0, 0.0, 0.0)[0])


def test_too_many_items_and_other_mission_types(fc):
    (ack,) = _of(_send(fc, M.MAVLink_mission_count_message(1, 1, 501, _TYPE)), "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_NO_SPACE
    fence = M.MAV_MISSION_TYPE_FENCE
    (empty,) = _of(_send(fc, M.MAVLink_mission_count_message(1, 1, 0, fence)), "MISSION_ACK")
    assert (empty.type, empty.mission_type) == (M.MAV_MISSION_ACCEPTED, fence)
    (some,) = _of(_send(fc, M.MAVLink_mission_count_message(1, 1, 4, fence)), "MISSION_ACK")
    assert some.type == M.MAV_MISSION_UNSUPPORTED


def test_download_answers_int_and_float_requests_and_refuses_a_missing_item(fc):
    _upload(fc, [_wp(0), _wp(1, 4.0)])
    (count,) = _of(_send(fc, M.MAVLink_mission_request_list_message(1, 1, _TYPE)), "MISSION_COUNT")
    assert count.count == 2
    (item,) = _of(
        _send(fc, M.MAVLink_mission_request_int_message(1, 1, 1, _TYPE)), "MISSION_ITEM_INT"
    )
    assert (item.seq, item.x, item.z) == (1, _wp(1, 4.0).x, 3.0)
    (old,) = _of(_send(fc, M.MAVLink_mission_request_message(1, 1, 1, _TYPE)), "MISSION_ITEM")
    assert old.x == pytest.approx(DEFAULT_HOME.to_global(4.0, 0.0, 0.0)[0], abs=1e-6)
    (ack,) = _of(_send(fc, M.MAVLink_mission_request_int_message(1, 1, 2, _TYPE)), "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_INVALID_SEQUENCE


def test_set_current_is_answered_by_mission_current(fc):
    _upload(fc, [_wp(0), _wp(1)])
    (current,) = _of(_send(fc, M.MAVLink_mission_set_current_message(1, 1, 1)), "MISSION_CURRENT")
    assert (current.seq, current.total) == (1, 2)
    sent = _send(fc, M.MAVLink_mission_set_current_message(1, 1, 5))
    assert _of(sent, "MISSION_CURRENT") == []
    assert any("item 5 does not exist" in m.text for m in _of(sent, "STATUSTEXT"))
    ack = _of(
        _send(
            fc,
            M.MAVLink_command_long_message(1, 1, M.MAV_CMD_DO_SET_MISSION_CURRENT, 0, 0, *[0] * 6),
        ),
        "COMMAND_ACK",
    )
    assert ack[0].result == M.MAV_RESULT_ACCEPTED and fc.fc.commander.mission_seq() == 0


def test_clear_empties_the_mission(fc):
    _upload(fc, [_wp(0)])
    (ack,) = _of(_send(fc, M.MAVLink_mission_clear_all_message(1, 1, _TYPE)), "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_ACCEPTED and fc.fc.commander.mission_items() == ()
