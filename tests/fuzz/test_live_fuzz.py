"""Hostile bytes over real sockets: at a running FC's GCS port, and on both ends of the sim link.

Each example throws a burst, then checks the target still works as the protocol says: the FC
answers a TIMESYNC, or the next lockstep frame is answered (by the FC) or sent (by physics).
"""

from __future__ import annotations

import socket
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sitl.link import MavClient, mavlink
from sitl.processes.launcher import SitlProcesses
from sitl.vehicle_file import load_vehicle

from .budget import examples, survived, thrown, timeout_s
from .live import RESYNC, SimFrames, StreamPeer, answers_timesync, sim_time_s
from .strategies import broken_bytes, gcs_message, hostile_floats, hostile_message

M = mavlink
pytestmark = [pytest.mark.processes, pytest.mark.timeout(timeout_s(120))]
_SIM_IDS = (
    M.MAVLINK_MSG_ID_HIL_SENSOR,
    M.MAVLINK_MSG_ID_HIL_STATE_QUATERNION,
    M.MAVLINK_MSG_ID_OCTO_UNIT_STATE,
    M.MAVLINK_MSG_ID_HIL_GPS,
    M.MAVLINK_MSG_ID_HIL_ACTUATOR_CONTROLS,
)
_PACKER = StreamPeer(socket.socket(), 0, ()).codec  # packs hostile messages for any side


def _hostile_bytes(messages: st.SearchStrategy) -> st.SearchStrategy[bytes]:
    """A well-formed frame with hostile values, or one broken at the byte level."""
    frames = messages.map(_PACKER.pack)
    return st.one_of(frames, frames.flatmap(broken_bytes))


def _statustext(client: MavClient, needle: str) -> bool:
    return any(needle in text for text in client.statustext)


@pytest.fixture(scope="module")
def live_pair(tmp_path_factory):
    """`octo physics` + `octo fc` at speed 1, and a ground station on the FC's GCS port."""
    client = MavClient()
    log_dir = tmp_path_factory.mktemp("sitl")
    processes = SitlProcesses(
        ["--speed", "1"],
        ["--allocator", "fd", "--udp-out", f"127.0.0.1:{client.port}"],
        log_dir=log_dir,
    )
    with processes:
        client.wait_heartbeat(15)
        client.wait(lambda m: m.get_type() == "HOME_POSITION", 15, "HOME_POSITION")
        yield client, processes, log_dir / "sitl.log", time.monotonic(), sim_time_s(client)
    client.close()


def _sys_status(client: MavClient, ok) -> bool:
    """Whether a SYS_STATUS `ok` accepts comes (asked for: its stream may be turned off)."""
    for _ in range(6):
        client.send(
            M.MAVLink_command_long_message(
                1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, M.MAVLINK_MSG_ID_SYS_STATUS, *[0] * 6
            )
        )
        try:
            client.wait(lambda m: m.get_type() == "SYS_STATUS" and ok(m), 0.5, "SYS_STATUS")
        except TimeoutError:
            continue
        return True
    return False


@settings(max_examples=examples(40))
@given(st.lists(st.lists(_hostile_bytes(gcs_message()), min_size=1, max_size=4), max_size=6))
def test_the_fc_survives_hostile_datagrams_at_its_gcs_port(live_pair, datagrams):
    client, processes, _, _, _ = live_pair
    thrown("fc-gcs", sum(len(d) for d in datagrams))
    for frames in datagrams:
        client.sock.sendto(b"".join(frames), client.vehicle)
    assert answers_timesync(client)
    assert processes.procs["fc"].poll() is None
    survived("fc-gcs", sum(len(d) for d in datagrams))


def test_after_the_gcs_fuzz_the_fc_kept_lockstep_counted_and_summed_up_the_drops(live_pair):
    client, processes, log, started_wall, started_sim_s = live_pair
    assert _sys_status(client, lambda m: m.errors_comm > 0 and m.errors_count1 > 0)
    if not _statustext(client, "bad messages in the last"):
        client.wait(lambda m: "bad messages in the last" in getattr(m, "text", ""), 11, "summary")
    wall_s = time.monotonic() - started_wall
    sim_s = sim_time_s(client) - started_sim_s
    assert sim_s > 0.5 * wall_s, f"{sim_s:.1f} s simulated in {wall_s:.1f} s at speed 1"
    assert "no actuator reply" not in log.read_text(), "physics waited for the FC"
    assert all(proc.poll() is None for proc in processes.procs.values())


def test_messages_for_another_system_are_not_answered_over_the_link(live_pair):
    client = live_pair[0]
    probe = M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES
    client.send(M.MAVLink_command_long_message(42, 1, probe, 0, 1, *[0] * 6))
    with pytest.raises(TimeoutError):
        client.wait(lambda m: m.get_type() == "COMMAND_ACK" and m.command == probe, 1, "ACK")
    assert client.command(probe, 1).result == M.MAV_RESULT_ACCEPTED


def _sim_message():
    return st.sampled_from(_SIM_IDS).flatmap(hostile_message)


@pytest.fixture(scope="module")
def fake_physics(tmp_path_factory):
    """A real `octo fc` connected to this test as its simulator, and a GCS on its UDP port."""
    client = MavClient()
    server = socket.create_server(("127.0.0.1", 0))
    processes = SitlProcesses(
        [],
        ["--allocator", "fd", "--udp-out", f"127.0.0.1:{client.port}"],
        log_dir=tmp_path_factory.mktemp("fc"),
        sim_port=server.getsockname()[1],
    )
    try:
        processes.start_fc()
        server.settimeout(15)
        sock, _ = server.accept()
        peer = StreamPeer.physics_side(sock)
        frames = SimFrames(load_vehicle())
        client.wait_heartbeat(15)
        yield peer, frames, client, processes
        peer.close()
    finally:
        processes.stop()
        server.close()
        client.close()


def _answered(peer: StreamPeer, frames: SimFrames) -> float | None:
    """Send the next whole frame; the seconds its HIL_ACTUATOR_CONTROLS took (None: never)."""
    time_us, data = frames.next(peer.codec)
    sent = time.monotonic()
    peer.send(RESYNC + data)
    reply = peer.wait(
        lambda m: (
            m.get_msgId() == M.MAVLINK_MSG_ID_HIL_ACTUATOR_CONTROLS and m.time_usec == time_us
        ),
        2.0,
    )
    return None if reply is None else time.monotonic() - sent


@settings(max_examples=examples(40))
@given(st.lists(_hostile_bytes(_sim_message()), max_size=8))
def test_the_fc_answers_every_whole_frame_amid_hostile_simulator_bytes(fake_physics, pieces):
    peer, frames, _, processes = fake_physics
    thrown("fc-sim", len(pieces))
    peer.send(b"".join(pieces))
    latency_s = _answered(peer, frames)
    assert latency_s is not None, "a whole frame went unanswered"
    assert latency_s < 0.5, f"the reply took {latency_s:.3f} s"
    assert processes.procs["fc"].poll() is None
    survived("fc-sim", len(pieces))


def test_after_the_sim_fuzz_the_fc_reports_the_sim_link_drops(fake_physics):
    peer, frames, client, _ = fake_physics
    peer.send(b"\xfd\x05garbage" + RESYNC)
    assert _answered(peer, frames) is not None
    assert _sys_status(client, lambda m: m.errors_comm > 0)


@pytest.fixture(scope="module")
def fake_fc(tmp_path_factory):
    """A real `octo physics` (as fast as lockstep allows) with this test connected as its FC."""
    processes = SitlProcesses(["--reply-timeout", "5"], [], log_dir=tmp_path_factory.mktemp("ph"))
    try:
        port = processes.start_physics()
        peer = StreamPeer.fc_side(socket.create_connection(("127.0.0.1", port), timeout=5))
        first = _next_frame(peer, -1)
        assert first is not None, "physics sent no frame"
        yield peer, processes, {"frame_us": first}  # the frame waiting for its reply
        peer.close()
    finally:
        processes.stop()


def _next_frame(peer: StreamPeer, after_us: int) -> int | None:
    frame = peer.wait(
        lambda m: (
            m.get_msgId() == M.MAVLINK_MSG_ID_HIL_SENSOR and m.id == 0 and m.time_usec > after_us
        ),
        2.0,
    )
    return None if frame is None else frame.time_usec


@settings(max_examples=examples(40))
@given(
    st.lists(_hostile_bytes(hostile_message(M.MAVLINK_MSG_ID_HIL_ACTUATOR_CONTROLS)), max_size=8),
    st.lists(hostile_floats(), min_size=16, max_size=16),
    st.integers(0, 255),
)
def test_physics_steps_on_amid_hostile_actuator_bytes_and_values(fake_fc, pieces, controls, mode):
    peer, processes, waiting = fake_fc
    thrown("physics", len(pieces) + 1)
    time_us = waiting["frame_us"]
    reply = M.MAVLink_hil_actuator_controls_message(time_us, controls, mode, 1)
    peer.send(b"".join(pieces) + RESYNC + _PACKER.pack(reply))
    next_us = _next_frame(peer, time_us)
    assert next_us is not None, "physics stopped after a hostile reply"
    waiting["frame_us"] = next_us
    assert processes.procs["physics"].poll() is None
    survived("physics", len(pieces) + 1)


def test_sim_link_drops_add_up_across_runs_and_unknown_ids_count(tmp_path):
    """SYS_STATUS errors_comm never falls when a new physics run connects."""
    client = MavClient()
    server = socket.create_server(("127.0.0.1", 0))
    processes = SitlProcesses(
        [],
        ["--allocator", "fd", "--udp-out", f"127.0.0.1:{client.port}"],
        log_dir=tmp_path,
        sim_port=server.getsockname()[1],
    )
    unknown_id = bytes([0xFD, 1, 0, 0, 0, 1, 51, 0x60, 0xEA, 0x00, 0x00, 0x12, 0x34])  # 60000
    counts: list[int] = []
    try:
        processes.start_fc()
        server.settimeout(15)
        for run in range(2):
            sock, _ = server.accept()  # the FC reconnects at once when a run ends
            peer = StreamPeer.physics_side(sock)
            frames = SimFrames(load_vehicle())
            if run == 0:
                client.wait_heartbeat(15)
            peer.send(unknown_id * 3 + RESYNC)
            assert _answered(peer, frames) is not None
            floor = counts[-1] + 3 if counts else 3
            assert _sys_status(client, lambda m, at_least=floor: m.errors_comm >= at_least), floor
            counts.append(floor)
            peer.close()
    finally:
        processes.stop()
        server.close()
        client.close()
