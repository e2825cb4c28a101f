"""The FC's replies PX4 peers expect: PING answered, PARAM_ERROR on a refused parameter."""

from __future__ import annotations

import pytest

from sitl.fc.params import REAL32
from sitl.link import mavlink

from ..fuzz.harness import InProcessFc

M = mavlink


@pytest.fixture
def fc(vehicle):
    return InProcessFc(vehicle)


def _of(sent, name):
    return [m for m in sent if m.get_type() == name]


def _wire(fc: InProcessFc, msg):
    """`msg` as it arrives from a GCS (255/190): its source ids set."""
    (decoded,) = fc.fc.codec.parse(fc.frame(msg))
    return decoded


def test_a_ping_request_is_answered_to_its_sender_with_its_time_and_seq(fc):
    sent = fc.handle(_wire(fc, M.MAVLink_ping_message(123_456_789, 42, 0, 0)))
    (pong,) = _of(sent, "PING")
    assert (pong.time_usec, pong.seq) == (123_456_789, 42)
    assert (pong.target_system, pong.target_component) == (255, M.MAV_COMP_ID_MISSIONPLANNER)


def test_a_ping_addressed_to_us_is_a_reply_and_not_answered(fc):
    assert _of(fc.handle(_wire(fc, M.MAVLink_ping_message(1, 2, 1, 1))), "PING") == []


@pytest.mark.parametrize(
    ("name", "value", "kind", "error"),
    [
        (b"MPC_TKO_SPEED", 1e6, REAL32, M.MAV_PARAM_ERROR_VALUE_OUT_OF_RANGE),
        (b"CA_METHOD", 1.0, REAL32, M.MAV_PARAM_ERROR_VALUE_OUT_OF_RANGE),  # the wrong type
        (b"NO_SUCH_PARAM", 1.0, REAL32, M.MAV_PARAM_ERROR_DOES_NOT_EXIST),
    ],
)
def test_a_refused_param_set_gets_param_error_and_the_unchanged_echo(fc, name, value, kind, error):
    sent = fc.handle(_wire(fc, M.MAVLink_param_set_message(1, 1, name, value, kind)))
    (param_error,) = _of(sent, "PARAM_ERROR")
    assert param_error.param_id == name.decode() and param_error.error == error
    assert (param_error.target_system, param_error.target_component) == (255, 190)
    known = name in (b"MPC_TKO_SPEED", b"CA_METHOD")
    assert len(_of(sent, "PARAM_VALUE")) == int(known)
    if known:
        assert param_error.param_index == fc.fc.params.index[name.decode()]


def test_a_param_that_changes_only_disarmed_is_permission_denied_in_flight(fc):
    assert fc.fc.commander.arm() is None
    gain = fc.fc.params["AC_ATT_P_R"]
    sent = fc.handle(_wire(fc, M.MAVLink_param_set_message(1, 1, b"AC_ATT_P_R", gain, REAL32)))
    (param_error,) = _of(sent, "PARAM_ERROR")
    assert param_error.error == M.MAV_PARAM_ERROR_PERMISSION_DENIED


def test_an_accepted_param_set_gets_no_param_error(fc):
    sent = fc.handle(_wire(fc, M.MAVLink_param_set_message(1, 1, b"MPC_TKO_SPEED", 1.2, REAL32)))
    assert _of(sent, "PARAM_ERROR") == [] and len(_of(sent, "PARAM_VALUE")) == 1


def test_reading_an_unknown_param_gets_param_error(fc):
    sent = fc.handle(_wire(fc, M.MAVLink_param_request_read_message(1, 1, b"NOPE", -1)))
    (param_error,) = _of(sent, "PARAM_ERROR")
    assert param_error.error == M.MAV_PARAM_ERROR_DOES_NOT_EXIST
