"""Hostile GCS input at the FC's GcsHandler, in process: nothing raises, commands are answered.

The messages are packed and decoded as on the wire (float32, field ranges), so what the
handler sees is what a hostile ground station can send.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitl.fc.params import decode_value, encode_value
from sitl.link import mavlink

from .budget import examples, survived, thrown
from .harness import InProcessFc
from .strategies import (
    GCS_MESSAGE_IDS,
    broken_bytes,
    gcs_message,
    hostile_floats,
    hostile_message,
)

# Its module-scoped fixture is built once, on one worker.
pytestmark = pytest.mark.xdist_group("test_gcs_fuzz")

M = mavlink
_OTHERS = st.sampled_from([2, 42, 254, 255])
_COMMAND_IDS = (M.MAVLINK_MSG_ID_COMMAND_LONG, M.MAVLINK_MSG_ID_COMMAND_INT)
# The params (0-based) each handled command reads; a non-finite one must be DENIED. For
# _INF_ONLY, NaN means "the default" as MAVLink allows, and only ±inf is refused.
_USED = {
    M.MAV_CMD_COMPONENT_ARM_DISARM: (0,),
    M.MAV_CMD_DO_SET_MODE: (0, 1, 2),
    M.MAV_CMD_REQUEST_MESSAGE: (0,),
    M.MAV_CMD_SET_MESSAGE_INTERVAL: (0, 1),
    M.MAV_CMD_GET_MESSAGE_INTERVAL: (0,),
    M.MAV_CMD_USER_1: (0, 1, 2, 3, 4),
    M.MAV_CMD_INJECT_FAILURE: (0, 1, 2),
}
_INF_ONLY = {M.MAV_CMD_NAV_TAKEOFF: (6,), M.MAV_CMD_USER_1: (5,)}


@pytest.fixture(scope="module")
def fc(vehicle):
    return InProcessFc(vehicle)


def _wire(fc: InProcessFc, msg):
    """`msg` as the FC decodes it off the wire."""
    (decoded,) = fc.fc.codec.parse(fc.frame(msg))
    return decoded


def _of(sent, name):
    return [m for m in sent if m.get_type() == name]


def _check_reply(fc: InProcessFc, msg, sent) -> None:
    """What every reply must satisfy, whatever the message held."""
    assert fc.packs(sent)
    if getattr(msg, "target_system", 0) not in (0, 1):
        assert sent == [], "a message for another system was answered"
        return
    if msg.get_msgId() in _COMMAND_IDS:
        acks = _of(sent, "COMMAND_ACK")
        assert [a.command for a in acks] == [msg.command], "one COMMAND_ACK per command"
        if acks[0].result == M.MAV_RESULT_DENIED:
            assert _of(sent, "STATUSTEXT"), "a DENIED command says why"


@settings(max_examples=examples(300))
@given(st.lists(gcs_message(), min_size=1, max_size=6))
def test_hostile_messages_never_raise_and_every_command_gets_one_ack(fc, messages):
    thrown("fc-gcs", len(messages))
    for msg in messages:
        decoded = _wire(fc, msg)
        _check_reply(fc, decoded, fc.handle(decoded))
    assert fc.packs(fc.every_stream())  # every stream still builds
    fc.make_ready()
    survived("fc-gcs", len(messages))


@st.composite
def _command_with_a_bad_used_param(draw):
    command = draw(st.sampled_from(sorted({*_USED, *_INF_ONLY})))
    bad = [(i, v) for i in _USED.get(command, ()) for v in (math.nan, math.inf, -math.inf)]
    bad += [(i, v) for i in _INF_ONLY.get(command, ()) for v in (math.inf, -math.inf)]
    index, value = draw(st.sampled_from(bad))
    params = draw(st.lists(hostile_floats(), min_size=7, max_size=7))
    params[index] = value
    return M.MAVLink_command_long_message(1, 1, command, 0, *params)


@settings(max_examples=examples(200))
@given(_command_with_a_bad_used_param())
def test_a_command_with_a_non_finite_param_it_reads_is_denied_with_a_reason(fc, msg):
    thrown("fc-gcs")
    sent = fc.handle(_wire(fc, msg))
    (ack,) = _of(sent, "COMMAND_ACK")
    assert ack.result == M.MAV_RESULT_DENIED
    assert _of(sent, "STATUSTEXT")
    fc.make_ready()
    survived("fc-gcs")


@settings(max_examples=examples(150))
@given(st.sampled_from(GCS_MESSAGE_IDS).flatmap(hostile_message), _OTHERS)
def test_messages_for_other_systems_are_ignored(fc, msg, other):
    if not hasattr(msg, "target_system"):
        msg = M.MAVLink_command_long_message(
            other, 1, M.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, *[0] * 6
        )
    msg.target_system = other
    thrown("fc-gcs")
    values = dict(fc.fc.params.values)
    armed, mode = fc.fc.commander.armed, fc.fc.commander.mode
    assert fc.handle(_wire(fc, msg)) == []
    assert fc.fc.params.values == values
    assert (fc.fc.commander.armed, fc.fc.commander.mode) == (armed, mode)
    survived("fc-gcs")


@settings(max_examples=examples(300))
@given(st.data())
def test_a_refused_param_set_leaves_the_value_and_echoes_it_with_a_reason(fc, data):
    store = fc.fc.params
    spec = data.draw(st.sampled_from(store.specs))
    wire_type = data.draw(
        st.sampled_from(
            [
                spec.type,
                M.MAV_PARAM_TYPE_REAL32,
                M.MAV_PARAM_TYPE_INT32,
                M.MAV_PARAM_TYPE_UINT8,
                0,
                200,
            ]
        )
    )
    wire_value = data.draw(hostile_floats())
    thrown("fc-gcs")
    before = store[spec.name]
    msg = M.MAVLink_param_set_message(1, 1, spec.name.encode(), wire_value, wire_type)
    sent = fc.handle(_wire(fc, msg))
    (echo,) = _of(sent, "PARAM_VALUE")
    assert echo.param_id == spec.name and echo.param_type == spec.type
    value = decode_value(spec, fc.fc.codec.parse(fc.frame(msg))[0].param_value)
    acceptable = wire_type == spec.type and math.isfinite(value) and spec.min <= value <= spec.max
    if _of(sent, "STATUSTEXT"):  # refused: range, type, or a check of the FC's own
        assert store[spec.name] == before
    else:
        assert acceptable and store[spec.name] == value
    assert echo.param_value == pytest.approx(encode_value(spec, store[spec.name]), nan_ok=True)
    store.values[spec.name] = before
    fc.fc.commander.param_changed(spec.name)
    survived("fc-gcs")


_PROBE = M.MAVLink_command_long_message(
    1, 1, M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES, 0, 1, *[0] * 6
)
_RESYNC = bytes(300)  # longer than any frame: a bogus header's "frame" ends inside it


@settings(max_examples=examples(300))
@given(st.lists(gcs_message(), min_size=1, max_size=4), st.data())
def test_broken_frames_are_dropped_and_counted_and_whole_ones_still_answered(fc, messages, data):
    stream = b"".join(data.draw(broken_bytes(fc.frame(msg))) for msg in messages)
    broken = len(messages)
    probe = fc.frame(_PROBE)
    thrown("fc-gcs", broken)
    dropped = fc.fc.codec.dropped
    sent = fc.feed(stream + _RESYNC + probe)
    assert fc.fc.codec.dropped > dropped
    acks = [a for a in _of(sent, "COMMAND_ACK") if a.command == _PROBE.command]
    assert acks and acks[-1].result == M.MAV_RESULT_ACCEPTED
    assert fc.packs(sent)
    fc.make_ready()
    survived("fc-gcs", broken)


def test_a_truncated_frame_does_not_hold_back_the_whole_frame_after_it_in_a_datagram(fc):
    probe = fc.frame(_PROBE)
    fc.feed(b"\xfd\xff\x00")  # a header of a 255-byte payload, and nothing more: one datagram
    sent = fc.feed(probe)  # the next datagram, a whole command
    assert [a.command for a in _of(sent, "COMMAND_ACK")] == [_PROBE.command]
