"""StreamRequests: intervals asked of the vehicle until confirmed, and again after a restart."""

from __future__ import annotations

from typing import Any

import pytest

from octogcs.dialect import mavlink
from octogcs.services.streams import OFF, RECHECK_S, StreamRequests

M = mavlink
STEP = M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP
TRUTH = M.MAVLINK_MSG_ID_OCTO_GROUND_TRUTH


class _FakeLink:
    """What StreamRequests uses of a Link: a target, subscribe and send."""

    def __init__(self) -> None:
        self.target: tuple[int, int] | None = None
        self.sent: list[Any] = []
        self.listeners: list[Any] = []

    def subscribe(self, listener: Any) -> None:
        self.listeners.append(listener)

    def send(self, msg: Any) -> None:
        self.sent.append(msg)

    def hear(self, msg: Any) -> None:
        msg.pack(M.MAVLink(None, srcSystem=1, srcComponent=1))  # sets the source ids
        for listener in self.listeners:
            listener(msg, 0)

    def asked(self) -> list[tuple[int, int, float]]:
        out = [(m.command, int(m.param1), m.param2) for m in self.sent]
        self.sent.clear()
        return out


class _Clock:
    def __init__(self) -> None:
        self.now_s = 0.0

    def __call__(self) -> float:
        return self.now_s


def _heartbeat() -> Any:
    return M.MAVLink_heartbeat_message(M.MAV_TYPE_OCTOROTOR, M.MAV_AUTOPILOT_PX4, 0, 0, 3, 3)


@pytest.fixture
def setup():
    link, clock = _FakeLink(), _Clock()
    return link, clock, StreamRequests(link, clock)


def test_a_stream_is_asked_at_the_first_heartbeat_and_until_confirmed(setup):
    link, clock, streams = setup
    streams.want("recorder", STEP, 1)
    assert link.asked() == []  # no vehicle yet
    link.target = (1, 1)
    link.hear(_heartbeat())
    assert link.asked() == [
        (M.MAV_CMD_SET_MESSAGE_INTERVAL, STEP, 1.0),
        (M.MAV_CMD_GET_MESSAGE_INTERVAL, STEP, 0.0),
    ]
    clock.now_s = 1.0
    link.hear(_heartbeat())
    assert len(link.asked()) == 2  # not confirmed: asked again
    link.hear(M.MAVLink_message_interval_message(STEP, 1))
    assert streams.confirmed(STEP)
    clock.now_s = 2.0
    link.hear(_heartbeat())
    assert link.asked() == []


def test_the_shortest_wanted_interval_wins_and_a_released_stream_goes_off(setup):
    link, _clock, streams = setup
    link.target = (1, 1)
    streams.want("model", STEP, 50_000)
    streams.want("recorder", STEP, 1)
    assert streams.interval_us(STEP) == 1
    streams.release("recorder")
    assert streams.interval_us(STEP) == 50_000
    streams.release("model")
    assert streams.interval_us(STEP) == OFF
    assert link.asked()[-2] == (M.MAV_CMD_SET_MESSAGE_INTERVAL, STEP, float(OFF))


def test_after_a_silent_vehicle_everything_is_asked_again(setup):
    """Every stream asked of the vehicle, at its own interval, and the one turned off too (a
    restarted vehicle streams it at its default again): none is left confirmed."""
    link, clock, streams = setup
    link.target = (1, 1)
    wanted = {STEP: 1, M.MAVLINK_MSG_ID_ATTITUDE: 50_000, TRUTH: OFF}
    streams.want("recorder", STEP, 1)
    streams.want("model", M.MAVLINK_MSG_ID_ATTITUDE, 50_000)
    streams.want("truth", TRUTH, 20_000)
    streams.release("truth")
    for msg_id, interval_us in wanted.items():
        link.hear(M.MAVLink_message_interval_message(msg_id, interval_us))
        assert streams.confirmed(msg_id)
    link.asked()
    clock.now_s = 10.0  # the vehicle restarted (a new run): it forgot the intervals
    link.hear(_heartbeat())
    link.asked()  # the confirmed streams' regular check
    clock.now_s = 20.0
    link.hear(_heartbeat())
    assert not any(streams.confirmed(msg_id) for msg_id in wanted)
    asked = link.asked()
    assert sorted(asked) == sorted(
        [(M.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, float(us)) for msg_id, us in wanted.items()]
        + [(M.MAV_CMD_GET_MESSAGE_INTERVAL, msg_id, 0.0) for msg_id in wanted]
    )


def test_a_confirmed_stream_is_checked_now_and_then_and_asked_again_if_forgotten(setup):
    link, clock, streams = setup
    link.target = (1, 1)
    streams.want("recorder", STEP, 1)
    link.hear(M.MAVLink_message_interval_message(STEP, 1))
    link.asked()
    beats = []
    for second in range(1, round(RECHECK_S) + 1):  # a heartbeat a second
        clock.now_s = float(second)
        link.hear(_heartbeat())
        beats.append(link.asked())
    assert beats[:-1] == [[]] * (len(beats) - 1)
    assert beats[-1] == [(M.MAV_CMD_GET_MESSAGE_INTERVAL, STEP, 0.0)]
    link.hear(M.MAVLink_message_interval_message(STEP, OFF))  # restarted in a blink
    assert not streams.confirmed(STEP)
    clock.now_s += 1.0
    link.hear(_heartbeat())
    assert (M.MAV_CMD_SET_MESSAGE_INTERVAL, STEP, 1.0) in link.asked()


def test_a_vehicle_without_the_stream_is_asked_a_few_times_only(setup):
    link, clock, streams = setup
    link.target = (1, 1)
    streams.want("recorder", STEP, 1)
    for second in range(1, 20):
        clock.now_s = float(second)
        link.hear(_heartbeat())
        link.hear(M.MAVLink_message_interval_message(STEP, 0))  # not available
    sets = [a for a in link.asked() if a[0] == M.MAV_CMD_SET_MESSAGE_INTERVAL]
    assert len(sets) == 5


def test_a_non_positive_interval_is_refused():
    with pytest.raises(ValueError, match="> 0 us"):
        StreamRequests(_FakeLink()).want("x", STEP, 0)
