"""The FC's per-link telemetry scheduler (LinkStreams) and the interval commands on it."""

from __future__ import annotations

import pytest

from sitl.fc.mavlink.streams import DEFAULT_HZ, OFF, LinkStreams
from sitl.link import mavlink

from ..fuzz.harness import CapturedLink, InProcessFc

M = mavlink
ATTITUDE = M.MAVLINK_MSG_ID_ATTITUDE
STEP = M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP
TRUTH = M.MAVLINK_MSG_ID_OCTO_GROUND_TRUTH


def _sends(streams: LinkStreams, msg_id: int, start_s: float, seconds: float, tick_s: float):
    """How often `msg_id` is due when `due` is called every `tick_s` for `seconds`."""
    ticks = round(seconds / tick_s)
    return sum(msg_id in streams.due(start_s + i * tick_s) for i in range(ticks))


def test_a_new_link_streams_the_defaults_and_no_step_streams():
    streams = LinkStreams()
    assert streams.interval_us(ATTITUDE) == round(1e6 / DEFAULT_HZ[ATTITUDE])
    assert streams.interval_us(STEP) == OFF and streams.interval_us(TRUTH) == OFF
    assert not streams.wants_steps
    assert not streams.step_due(STEP, 0)
    assert STEP not in streams.due(0.0) and TRUTH not in streams.due(1.0)


def test_wall_streams_go_out_at_their_interval():
    streams = LinkStreams()
    assert _sends(streams, ATTITUDE, 100.0, 1.0, 0.002) == 20  # 20 Hz
    streams.set_interval(ATTITUDE, 1_000_000)
    assert _sends(streams, ATTITUDE, 200.0, 3.0, 0.002) == 3
    streams.set_interval(ATTITUDE, OFF)
    assert _sends(streams, ATTITUDE, 300.0, 1.0, 0.002) == 0
    streams.set_interval(ATTITUDE, 0)  # the default again
    assert streams.interval_us(ATTITUDE) == 50_000


def test_a_step_stream_at_the_control_period_or_less_goes_out_every_step():
    streams = LinkStreams()
    streams.set_interval(STEP, 1)
    assert streams.wants_steps
    assert all(streams.step_due(STEP, t) for t in range(0, 400_000, 4_000))
    streams.set_interval(TRUTH, 4_000)
    assert all(streams.step_due(TRUTH, t) for t in range(0, 400_000, 4_000))


def test_a_step_stream_is_decimated_in_sim_time_and_restarts_with_a_new_run():
    streams = LinkStreams()
    streams.set_interval(STEP, 50_000)
    sent = [t for t in range(0, 1_000_000, 4_000) if streams.step_due(STEP, t)]
    assert len(sent) == 20
    assert streams.step_due(STEP, 0)  # the clock went back: a new run, due at once


def test_bad_intervals_and_unknown_streams_raise():
    streams = LinkStreams()
    with pytest.raises(ValueError, match="-1 \\(off\\)"):
        streams.set_interval(ATTITUDE, -5)
    with pytest.raises(KeyError):
        streams.set_interval(M.MAVLINK_MSG_ID_PARAM_VALUE, 1000)
    assert streams.interval_us(M.MAVLINK_MSG_ID_PARAM_VALUE) == 0  # not available


@pytest.fixture
def fc(vehicle):
    return InProcessFc(vehicle)


def _command(fc: InProcessFc, link: CapturedLink, command: int, *params: float) -> list:
    values = [*params, *[0.0] * (7 - len(params))]
    fc.sent.clear()
    fc.fc.gcs.handle(M.MAVLink_command_long_message(1, 1, command, 0, *values), 0.0, link)
    return list(fc.sent)


def test_set_message_interval_changes_only_the_link_it_came_on(fc):
    other = CapturedLink(fc.sent)
    sent = _command(fc, fc.link, M.MAV_CMD_SET_MESSAGE_INTERVAL, ATTITUDE, 1_000_000)
    assert [m.result for m in sent if m.get_type() == "COMMAND_ACK"] == [M.MAV_RESULT_ACCEPTED]
    assert fc.link.streams.interval_us(ATTITUDE) == 1_000_000
    assert other.streams.interval_us(ATTITUDE) == 50_000


def test_get_message_interval_answers_this_links_interval(fc):
    _command(fc, fc.link, M.MAV_CMD_SET_MESSAGE_INTERVAL, STEP, 1)
    for msg_id, expected in ((STEP, 1), (TRUTH, OFF), (ATTITUDE, 50_000), (9999, 0)):
        sent = _command(fc, fc.link, M.MAV_CMD_GET_MESSAGE_INTERVAL, msg_id)
        (ack,) = [m for m in sent if m.get_type() == "COMMAND_ACK"]
        (reply,) = [m for m in sent if m.get_type() == "MESSAGE_INTERVAL"]
        assert ack.result == M.MAV_RESULT_ACCEPTED
        assert (reply.message_id, reply.interval_us) == (msg_id, expected)


@pytest.mark.parametrize(
    ("params", "why"),
    [
        ((M.MAVLINK_MSG_ID_PARAM_VALUE, 1000), "cannot be streamed"),
        ((ATTITUDE, 3e9), "<= 2147483647 us"),
        ((ATTITUDE, -2), "must be -1 (off), 0 (default) or > 0"),
    ],
)
def test_an_interval_out_of_range_is_denied_with_the_reason(fc, params, why):
    sent = _command(fc, fc.link, M.MAV_CMD_SET_MESSAGE_INTERVAL, *params)
    (ack,) = [m for m in sent if m.get_type() == "COMMAND_ACK"]
    assert ack.result == M.MAV_RESULT_DENIED
    assert why in "".join(m.text for m in sent if m.get_type() == "STATUSTEXT")


def test_get_message_interval_of_an_impossible_id_is_denied(fc):
    sent = _command(fc, fc.link, M.MAV_CMD_GET_MESSAGE_INTERVAL, 70_000)
    (ack,) = [m for m in sent if m.get_type() == "COMMAND_ACK"]
    assert ack.result == M.MAV_RESULT_DENIED
