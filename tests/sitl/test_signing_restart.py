"""The signing timestamp outlives a restart: a restarted FC refuses a frame captured before it."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

from octogcs.link.signing_store import state_dir
from sitl.link import MavClient, mavlink
from sitl.processes.launcher import SitlProcesses

M = mavlink
pytestmark = pytest.mark.timeout(120)
KEY = bytes(range(7, 39))
_ARM = M.MAV_CMD_COMPONENT_ARM_DISARM
_NO_ACK_S = 1.5  # an accepted command is ACKed within milliseconds


def _is_arm_ack(msg: object) -> bool:
    return msg.get_type() == "COMMAND_ACK" and msg.command == _ARM  # type: ignore[attr-defined]


def _armed(gcs: MavClient) -> bool:
    return bool(gcs.wait_heartbeat(5).base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED)


@pytest.mark.processes
def test_a_frame_captured_before_an_fc_restart_is_refused_after_it(tmp_path: Path) -> None:
    key_file = tmp_path / "fc.key"
    key_file.write_text(KEY.hex() + "\n")
    gcs = MavClient(signing_key=KEY)
    fc_args = ["--allocator", "fd", "--signing-key-file", str(key_file)]
    processes = SitlProcesses(
        ["--speed", "2"], [*fc_args, "--udp-out", f"127.0.0.1:{gcs.port}"], log_dir=tmp_path
    )
    try:
        with processes:
            gcs.wait(lambda m: m.get_type() == "HOME_POSITION", 30, "HOME_POSITION")
            captured = gcs.send(M.MAVLink_command_long_message(1, 1, _ARM, 0, 1, 0, 0, 0, 0, 0, 0))
            assert gcs.wait(_is_arm_ack, 3, "ARM ACK").result == M.MAV_RESULT_ACCEPTED
            assert gcs.command(_ARM, 0).result == M.MAV_RESULT_ACCEPTED  # disarmed again

            fc = processes.procs.pop("fc")
            os.killpg(fc.pid, signal.SIGTERM)  # as a user's Ctrl-C or a service manager
            assert fc.wait(timeout=10) == 0
            processes.start_fc()
            gcs.wait(lambda m: m.get_type() == "HOME_POSITION", 30, "the new FC")

            gcs.send_frame(captured)
            with pytest.raises(TimeoutError):
                gcs.wait(_is_arm_ack, _NO_ACK_S, "ACK")
            assert not _armed(gcs)
            assert gcs.command(_ARM, 0).result == M.MAV_RESULT_ACCEPTED  # fresh frames pass
    finally:
        gcs.close()
    stored = (state_dir() / "signing-timestamps.json").read_text()
    assert KEY.hex() not in stored and len(stored) > 20


def test_a_restarted_sender_never_reuses_a_timestamp_even_with_the_clock_set_back(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    import time

    from sitl.link import Codec

    heartbeat = M.MAVLink_heartbeat_message(6, 8, 0, 0, 0, 3)
    first = Codec(255, 190, signing_key=KEY)
    for _ in range(3):
        first.pack(heartbeat)
    last_used = first.mav.signing.timestamp - 1  # pymavlink counts up after each frame
    assert first.timestamps is not None
    first.timestamps.close()
    hour_ago = time.time() - 3600.0
    monkeypatch.setattr("octogcs.link.signing.time.time", lambda: hour_ago)
    second = Codec(255, 190, signing_key=KEY)
    assert second.mav.signing.timestamp > last_used
