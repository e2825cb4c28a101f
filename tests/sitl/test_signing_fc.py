"""An FC started with --signing-key-file, through the real processes on loopback.

The tests share one FC and run in file order: the first makes the FC's first rejection, so it
can check that the FC says so exactly once.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from sitl.link import Codec, MavClient, mavlink
from sitl.processes.launcher import SitlProcesses

M = mavlink
pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]
KEY = bytes(range(100, 132))
NO_ACK_S = 1.5  # an accepted command is ACKed within milliseconds
_ARM = M.MAV_CMD_COMPONENT_ARM_DISARM


def _arm(value: float) -> object:
    return M.MAVLink_command_long_message(1, 1, _ARM, 0, value, 0, 0, 0, 0, 0, 0)


def _is(name: str):
    return lambda m: m.get_type() == name


class Vehicle:
    """The processes and two ground stations on their own --udp-out streams."""

    def __init__(self, tmp: Path) -> None:
        key_file = tmp / "fc.key"
        key_file.write_text(KEY.hex() + "\n")
        self.signed = MavClient(signing_key=KEY)
        self.plain = MavClient()  # no key: hears the FC (signed frames decode), is not obeyed
        outs = [
            arg for c in (self.signed, self.plain) for arg in ("--udp-out", f"127.0.0.1:{c.port}")
        ]
        self.processes = SitlProcesses(
            ["--speed", "2"],
            ["--allocator", "fd", "--signing-key-file", str(key_file), *outs],
            log_dir=tmp,
        )
        self.log = tmp / "sitl.log"

    def start(self) -> Vehicle:
        self.processes.__enter__()
        self.signed.wait(_is("HOME_POSITION"), 20, "HOME_POSITION")
        self.plain.wait_heartbeat(5)
        return self

    def stop(self) -> None:
        self.processes.stop()
        self.signed.close()
        self.plain.close()

    def armed(self) -> bool:
        hb = self.signed.wait_heartbeat(3)
        return bool(hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)

    def errors_comm(self) -> int:
        return int(self.signed.wait(_is("SYS_STATUS"), 3, "SYS_STATUS").errors_comm)

    def drain(self) -> None:
        """Read what earlier tests left queued (both clients hear every ACK the FC sends)."""
        for client in (self.signed, self.plain):
            list(client.messages(0.3))

    def no_ack(self, client: MavClient) -> bool:
        try:
            client.wait(lambda m: _is("COMMAND_ACK")(m) and m.command == _ARM, NO_ACK_S, "ACK")
        except TimeoutError:
            return True
        return False


@pytest.fixture(scope="module")
def fc(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Vehicle]:
    vehicle = Vehicle(tmp_path_factory.mktemp("signed")).start()
    yield vehicle
    vehicle.stop()


def test_unsigned_arm_and_param_set_are_refused_counted_and_said_once(fc: Vehicle):
    before = fc.errors_comm()
    for _ in range(3):
        fc.plain.send(_arm(1))
        assert fc.no_ack(fc.plain)
    fc.plain.send(
        M.MAVLink_param_set_message(1, 1, b"MIS_TAKEOFF_ALT", 7.0, M.MAV_PARAM_TYPE_REAL32)
    )
    assert not fc.armed()
    echo = fc.signed.set_param("MIS_TAKEOFF_ALT", 3.0, M.MAV_PARAM_TYPE_REAL32)
    assert echo.param_value == pytest.approx(3.0)  # the signed set lands, the unsigned did not
    assert fc.errors_comm() >= before + 4
    list(fc.plain.messages(1.0))  # the STATUSTEXT of the last rejections, if any
    said = [text for text in fc.plain.statustext if text.startswith("Signing:")]
    assert len(said) == 1 and said[0].startswith("Signing: rejected unsigned COMMAND_LONG")


def test_signed_arm_is_accepted_and_its_replay_refused(fc: Vehicle):
    arm = fc.signed.send(_arm(1))
    ack = fc.signed.wait(lambda m: _is("COMMAND_ACK")(m) and m.command == _ARM, 3, "ARM ACK")
    assert ack.result == M.MAV_RESULT_ACCEPTED and fc.armed()
    assert fc.signed.command(_ARM, 0).result == M.MAV_RESULT_ACCEPTED
    assert not fc.armed()
    fc.drain()
    before = fc.errors_comm()
    fc.signed.send_frame(arm)  # the same signed bytes: a recorded command played back
    assert fc.no_ack(fc.signed)
    assert not fc.armed() and fc.errors_comm() > before


def test_wrongly_signed_arm_is_refused(fc: Vehicle):
    fc.drain()
    before = fc.errors_comm()
    forger = Codec(255, 190, signing_key=bytes(32))
    fc.plain.send_frame(forger.pack(_arm(1)))
    assert fc.no_ack(fc.plain) and fc.no_ack(fc.signed)
    assert not fc.armed() and fc.errors_comm() > before


def test_setup_signing_over_udp_is_refused_and_the_key_stays(fc: Vehicle):
    new_key = list(bytes(range(32)))
    fc.signed.send(M.MAVLink_setup_signing_message(1, 1, new_key, 0))
    fc.signed.wait(
        lambda m: _is("STATUSTEXT")(m) and m.text.startswith("SETUP_SIGNING refused"),
        3,
        "the refusal",
    )
    assert fc.signed.command(_ARM, 0).result == M.MAV_RESULT_ACCEPTED  # still our key


def test_the_key_never_reaches_the_log(fc: Vehicle):
    log = fc.log.read_bytes()
    assert b"MAVLink signing on" in log
    assert KEY.hex().encode() not in log and KEY not in log
