"""docs/mavlink.md's status section lists every message the FC answers or sends, every command
it handles and every mode it flies: a new one cannot land undocumented."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from sitl.fc.mavlink.commands import _HANDLERS
from sitl.fc.topics.modes import FlightMode
from sitl.link import mavlink

from ..fuzz.harness import InProcessFc

# Its module-scoped fixture is built once, on one worker.
pytestmark = pytest.mark.xdist_group("test_mavlink_doc")

M = mavlink
_DOC = Path(__file__).parents[2] / "docs" / "mavlink.md"
_MESSAGES = {
    v: k.removeprefix("MAVLINK_MSG_ID_")
    for k, v in vars(M).items()
    if k.startswith("MAVLINK_MSG_ID_")
}
_COMMANDS = {
    v: k.removeprefix("MAV_CMD_")
    for k, v in vars(M).items()
    if k.startswith("MAV_CMD_") and isinstance(v, int) and not k.endswith("ENUM_END")
}


@pytest.fixture(scope="module")
def status() -> set[str]:
    """The backticked names of the status section."""
    text = _DOC.read_text()
    section = text.split("## Status: every message, command and mode", 1)[1].split("\n## ", 1)[0]
    return set(re.findall(r"`([A-Z0-9_]+)`", section))


def test_every_message_answered_or_sent_is_in_the_status_section(vehicle, status):
    fc = InProcessFc(vehicle).fc
    handled = {_MESSAGES[i] for i in fc.gcs.dispatch}
    sent = {_MESSAGES[i] for i in fc.telemetry.builders}
    assert handled - status == set()
    assert sent - status == set()


def test_every_command_handled_and_mode_flown_is_in_the_status_section(status):
    assert {_COMMANDS[c] for c in _HANDLERS} - status == set()
    assert {mode.name for mode in FlightMode} - status == set()
