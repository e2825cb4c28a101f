"""The standard-modes protocol: AVAILABLE_MODES lists what this FC flies, CURRENT_MODE says
what it flies now and what the user asked for, DO_SET_STANDARD_MODE switches by meaning."""

from __future__ import annotations

import pytest

from sitl.fc.mavlink.progress_streams import current_mode, event_messages
from sitl.fc.topics.modes import FlightMode
from sitl.link import mavlink

from ..fuzz.harness import InProcessFc
from .test_commander_failsafes import flying  # noqa: F401 (a fixture)

M = mavlink


@pytest.fixture
def fc(vehicle):
    return InProcessFc(vehicle)


def _command(fc: InProcessFc, command: int, *params: float) -> list:
    values = [*params, *[0.0] * (7 - len(params))]
    (msg,) = fc.fc.codec.parse(fc.frame(M.MAVLink_command_long_message(1, 1, command, 0, *values)))
    return fc.handle(msg)


def _of(sent, name):
    return [m for m in sent if m.get_type() == name]


def test_every_mode_flown_is_listed_with_its_standard_meaning_and_name(fc):
    sent = _command(fc, M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_AVAILABLE_MODES, 0)
    assert _of(sent, "COMMAND_ACK")[0].result == M.MAV_RESULT_ACCEPTED
    modes = _of(sent, "AVAILABLE_MODES")
    assert [m.mode_index for m in modes] == list(range(1, len(FlightMode) + 1))
    assert {m.number_modes for m in modes} == {len(FlightMode)}
    by_name = {m.mode_name: m for m in modes}
    assert by_name["Return"].standard_mode == M.MAV_STANDARD_MODE_SAFE_RECOVERY
    assert by_name["Mission"].custom_mode == FlightMode.MISSION.custom_mode
    assert by_name["Hold"].standard_mode == M.MAV_STANDARD_MODE_NON_STANDARD
    (third,) = _of(_command(fc, M.MAV_CMD_REQUEST_MESSAGE, 435, 3), "AVAILABLE_MODES")
    assert third.mode_index == 3 and third.mode_name == modes[2].mode_name
    refused = _command(fc, M.MAV_CMD_REQUEST_MESSAGE, 435, len(FlightMode) + 1)
    assert _of(refused, "COMMAND_ACK")[0].result == M.MAV_RESULT_DENIED


def test_set_standard_mode_switches_and_current_mode_follows(fc):
    cmd = fc.fc.commander
    sent = _command(fc, M.MAV_CMD_DO_SET_STANDARD_MODE, M.MAV_STANDARD_MODE_ORBIT)
    assert _of(sent, "COMMAND_ACK")[0].result == M.MAV_RESULT_DENIED
    assert event_messages(cmd.take_events())[-1].get_type() == "CURRENT_MODE"  # the first
    assert event_messages(cmd.take_events()) == []  # nothing changed since
    assert cmd.arm() is None and cmd.takeoff(2.0) is None
    (now,) = _of(event_messages(cmd.take_events()), "CURRENT_MODE")
    assert now.standard_mode == M.MAV_STANDARD_MODE_TAKEOFF
    assert now.intended_custom_mode == FlightMode.POSCTL.custom_mode  # a takeoff, not a choice


def test_a_failsafe_mode_differs_from_the_intended_one(flying):  # noqa: F811
    cmd, _ = flying
    assert cmd.set_mode(FlightMode.LOITER, 0.0) is None  # the pilot's choice
    assert cmd.land() is None  # what a failsafe does
    current = current_mode(cmd.report_mode())
    assert (current.standard_mode, current.intended_custom_mode) == (
        M.MAV_STANDARD_MODE_LAND,
        FlightMode.LOITER.custom_mode,
    )
