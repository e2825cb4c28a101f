"""Two pymavlink peers on their own links to the real processes, as a QGC user's tools see them:
intervals are per link, GET_MESSAGE_INTERVAL answers, VFR_HUD streams at PX4's rate, and over a
hovering minute of sim time pymavlink counts (almost) no lost packets, with the dialect's
control steps going to the one peer that asked for them; MANUAL_CONTROL flies POSCTL, and
pymavlink's MAVLink FTP client downloads the component metadata."""

from __future__ import annotations

import json
import math
import select
import socket
import time
import zlib
from collections import Counter
from collections.abc import Callable
from typing import Any

import pytest
from pymavlink import mavftp, mavutil

from octogcs.dialect import EVERY_STEP_US
from octogcs.dialect import mavlink as octo
from sitl.processes.launcher import SitlProcesses, free_udp_port

pytestmark = [pytest.mark.processes, pytest.mark.timeout(300)]
M = octo
HOVER_SIM_S = 60.0  # the bar: a hovering minute
_RECEIVE_BUFFER_BYTES = 4 << 20  # net.core.rmem_max here (the kernel clamps a larger ask to it)
_SPEED = "4"  # sim seconds per wall second: the minute takes 15 s of wall time here
ATTITUDE = M.MAVLINK_MSG_ID_ATTITUDE
STEP = M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP


class Peer:
    """A pymavlink connection listening where the FC streams; every message kept with its
    arrival time. `project_dialect` False: a tool that knows only common.xml."""

    def __init__(self, port: int, system_id: int, project_dialect: bool) -> None:
        self.conn = mavutil.mavlink_connection(
            f"udpin:127.0.0.1:{port}",
            source_system=system_id,
            source_component=M.MAV_COMP_ID_MISSIONPLANNER,
            dialect="common",
        )
        # Room for seconds of the streams: the loss counted is the FC's, not this process's
        # falling behind on a host whose cores every parallel test shares (the default 208 KiB
        # holds half a second of them).
        self.conn.port.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, _RECEIVE_BUFFER_BYTES)
        if project_dialect:  # as octogcs does: the generated module of octo.xml
            self.conn.mav = octo.MAVLink(
                self.conn, srcSystem=system_id, srcComponent=M.MAV_COMP_ID_MISSIONPLANNER
            )
            self.conn.mav.robust_parsing = True
        self.received: list[tuple[float, Any]] = []
        self.looked = 0  # messages before this index have been looked at by `_until`

    def pump(self) -> None:
        """Take every message waiting."""
        while (msg := self.conn.recv_msg()) is not None:
            if msg.get_type() != "BAD_DATA":
                self.received.append((time.monotonic(), msg))

    def command(self, command: int, *params: float) -> None:
        """COMMAND_LONG to the vehicle (1/1)."""
        values = [*params, *[0.0] * (7 - len(params))]
        self.conn.mav.command_long_send(1, 1, command, 0, *values)

    def loss(self) -> tuple[int, int]:
        """pymavlink's own counters: (lost, received) as mavutil's packet_loss() uses them."""
        return self.conn.mav_loss, self.conn.mav_count


def _until(peers: list[Peer], match: Callable[[Peer, Any], bool], timeout_s: float, what: str):
    """Pump every peer until `match(peer, msg)` holds for a message not yet looked at (each
    peer's `looked` index moves past what was examined); returns it."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        for peer in peers:
            peer.pump()
            while peer.looked < len(peer.received):
                _, msg = peer.received[peer.looked]
                peer.looked += 1
                if match(peer, msg):
                    return msg
        select.select([p.conn.fd for p in peers], [], [], 0.01)
    raise AssertionError(f"no {what} within {timeout_s:g} s")


def _ack(peer: Peer, peers: list[Peer], command: int, *params: float) -> int:
    peer.command(command, *params)
    ack = _until(
        peers,
        lambda p, m: p is peer and m.get_type() == "COMMAND_ACK" and m.command == command,
        5.0,
        f"COMMAND_ACK {command}",
    )
    return int(ack.result)


def _take_off(peer: Peer, peers: list[Peer]) -> None:
    """Arm and take off to 2 m from `peer`'s link; back once the FC says it is there."""
    assert _ack(peer, peers, M.MAV_CMD_COMPONENT_ARM_DISARM, 1) == M.MAV_RESULT_ACCEPTED
    assert _ack(peer, peers, M.MAV_CMD_NAV_TAKEOFF, 0, 0, 0, math.nan, math.nan, math.nan, 2.0) == 0
    _until(
        peers,
        lambda p, m: p is peer and m.get_type() == "STATUSTEXT" and "Takeoff complete" in m.text,
        60,
        "takeoff",
    )


def _interval(peer: Peer, peers: list[Peer], msg_id: int) -> int:
    assert _ack(peer, peers, M.MAV_CMD_GET_MESSAGE_INTERVAL, msg_id) == M.MAV_RESULT_ACCEPTED
    reply = _until(
        peers,
        lambda p, m: p is peer and m.get_type() == "MESSAGE_INTERVAL" and m.message_id == msg_id,
        5.0,
        "MESSAGE_INTERVAL",
    )
    return int(reply.interval_us)


@pytest.fixture
def peers():
    port_a, port_b = free_udp_port(), free_udp_port()
    gcs = Peer(port_a, 255, project_dialect=True)  # octogcs-like: asks for the control steps
    sdk = Peer(port_b, 245, project_dialect=False)  # a plain tool that knows only common.xml
    fc_args = ["--udp-out", f"127.0.0.1:{port_a}", "--udp-out", f"127.0.0.1:{port_b}"]
    try:
        with SitlProcesses(["--speed", _SPEED], fc_args):
            yield gcs, sdk
    finally:
        gcs.conn.close()
        sdk.conn.close()


def _rate_hz(peer: Peer, msg_type: str, since: float, until: float) -> float:
    count = sum(1 for at, m in peer.received if since <= at <= until and m.get_type() == msg_type)
    return count / (until - since)


def test_two_links_keep_their_own_intervals_and_lose_nothing_over_a_hovering_minute(peers):
    gcs, sdk = peers
    both = [gcs, sdk]
    for peer in both:
        _until(both, lambda p, m, peer=peer: p is peer and m.get_type() == "HEARTBEAT", 20, "beat")
    _until(both, lambda p, m: p is gcs and m.get_type() == "HOME_POSITION", 30, "home")

    # The SDK app slows ATTITUDE on its link; the GCS asks for the control steps on its own.
    assert _ack(sdk, both, M.MAV_CMD_SET_MESSAGE_INTERVAL, ATTITUDE, 1e6) == M.MAV_RESULT_ACCEPTED
    assert _ack(gcs, both, M.MAV_CMD_SET_MESSAGE_INTERVAL, STEP, EVERY_STEP_US) == 0
    assert _interval(sdk, both, ATTITUDE) == 1_000_000
    assert _interval(gcs, both, ATTITUDE) == 50_000
    assert _interval(sdk, both, STEP) == -1  # off: never asked for on this link
    assert _interval(gcs, both, STEP) == EVERY_STEP_US

    _take_off(gcs, both)

    start = _until(both, lambda p, m: p is gcs and m.get_type() == "ATTITUDE", 5, "ATTITUDE")
    start_wall = time.monotonic()
    loss_before = {id(p): p.loss() for p in both}
    last = _until(
        both,
        lambda p, m: (
            p is gcs
            and m.get_type() == "ATTITUDE"
            and m.time_boot_ms - start.time_boot_ms >= HOVER_SIM_S * 1000
        ),
        HOVER_SIM_S * 3,
        "a hovering minute",
    )
    end_wall = time.monotonic()
    wall_s = end_wall - start_wall
    assert last.time_boot_ms - start.time_boot_ms >= HOVER_SIM_S * 1000

    for peer in both:
        lost_before, count_before = loss_before[id(peer)]
        lost, count = peer.loss()
        lost, count = lost - lost_before, count - count_before
        print(f"peer {peer.conn.source_system}: {lost} lost of {lost + count} in {wall_s:.1f} s")
        assert count > 0 and lost / (lost + count) < 0.01

    window = [(at, m) for at, m in gcs.received if start_wall <= at <= end_wall]
    steps = Counter(m.get_type() for _, m in window)["OCTO_CONTROL_STEP"]
    assert steps >= 0.95 * 250 * HOVER_SIM_S  # every control step, on the link that asked
    assert all(m.get_msgId() != STEP for _, m in sdk.received)  # and none on the other
    assert all(m.get_type() != "UNKNOWN_52501" for _, m in sdk.received)

    assert _rate_hz(gcs, "ATTITUDE", start_wall, end_wall) == pytest.approx(20.0, rel=0.15)
    assert _rate_hz(sdk, "ATTITUDE", start_wall, end_wall) == pytest.approx(1.0, rel=0.25)
    for peer in both:
        assert _rate_hz(peer, "VFR_HUD", start_wall, end_wall) == pytest.approx(4.0, rel=0.15)

    hud = next(m for _, m in reversed(sdk.received) if m.get_type() == "VFR_HUD")
    home = next(m for _, m in sdk.received if m.get_type() == "HOME_POSITION")
    assert hud.groundspeed < 0.5 and abs(hud.climb) < 0.5
    assert hud.alt == pytest.approx(home.altitude / 1000.0 + 2.0, abs=0.5)
    assert 5 <= hud.throttle <= 95
    gps = next(m for _, m in reversed(sdk.received) if m.get_type() == "GPS_RAW_INT")
    assert gps.vel < 0xFFFF and gps.h_acc > 0 and gps.v_acc > 0 and gps.vel_acc > 0


def _on(peer: Peer, msg_type: str) -> Callable[[Peer, Any], bool]:
    return lambda p, m: p is peer and m.get_type() == msg_type


def test_a_plain_pymavlink_tool_gets_pings_param_errors_and_the_messages_it_requests(peers):
    gcs, sdk = peers
    both = [gcs, sdk]
    home = _until(both, _on(sdk, "HOME_POSITION"), 30, "home")

    sdk.conn.mav.ping_send(123_456, 7, 0, 0)
    pong = _until(both, _on(sdk, "PING"), 5, "PING reply")
    assert (pong.time_usec, pong.seq, pong.target_system) == (123_456, 7, 245)

    sdk.conn.mav.param_set_send(1, 1, b"MPC_TKO_SPEED", 1e6, M.MAV_PARAM_TYPE_REAL32)
    refused = _until(both, _on(sdk, "PARAM_ERROR"), 5, "PARAM_ERROR")
    assert refused.param_id == "MPC_TKO_SPEED"
    assert refused.error == M.MAV_PARAM_ERROR_VALUE_OUT_OF_RANGE

    requested = {}
    for msg_id, name in (
        (M.MAVLINK_MSG_ID_HIGHRES_IMU, "HIGHRES_IMU"),
        (M.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN, "GPS_GLOBAL_ORIGIN"),
    ):
        assert _ack(sdk, both, M.MAV_CMD_REQUEST_MESSAGE, msg_id) == M.MAV_RESULT_ACCEPTED
        requested[name] = _until(both, _on(sdk, name), 5, name)  # sent after the ACK
    imu, origin = requested["HIGHRES_IMU"], requested["GPS_GLOBAL_ORIGIN"]
    assert imu.zacc == pytest.approx(-9.81, abs=0.3)  # at rest on the ground: −g in FRD
    assert imu.fields_updated & 0b111_111  # accel and gyro fresh
    assert origin.latitude == pytest.approx(home.latitude, abs=100)  # home sits at the origin
    assert all(m.get_type() != "HIGHRES_IMU" for _, m in gcs.received)  # asked on the other


def test_manual_control_from_a_plain_pymavlink_tool_moves_the_vehicle_in_posctl(peers):
    gcs, sdk = peers
    both = [gcs, sdk]
    _until(both, _on(sdk, "HOME_POSITION"), 30, "home")
    _take_off(sdk, both)
    posctl = M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
    assert _ack(sdk, both, M.MAV_CMD_DO_SET_MODE, posctl, 3, 0) == M.MAV_RESULT_ACCEPTED
    before = _until(both, _on(sdk, "LOCAL_POSITION_NED"), 5, "position")
    deadline = time.monotonic() + 30.0
    moved = None
    while moved is None and time.monotonic() < deadline:  # half stick forward, at 20 Hz
        sdk.conn.mav.manual_control_send(1, 500, 0, 500, 0, 0)  # throttle centred: hold height
        time.sleep(0.05)
        sdk.pump()
        moved = next(
            (
                m
                for _, m in sdk.received[-20:]
                if m.get_type() == "LOCAL_POSITION_NED" and m.x - before.x > 1.5
            ),
            None,
        )
    assert moved is not None, "the vehicle did not fly forward on the stick"
    assert abs(moved.z - before.z) < 0.5
    assert moved.vx > 0.3  # flying forward, not drifting


def test_pymavlink_mavftp_downloads_the_metadata_component_metadata_points_to(peers, tmp_path):
    gcs, sdk = peers
    both = [gcs, sdk]
    _until(both, _on(gcs, "HEARTBEAT"), 20, "heartbeat")
    metadata_id = M.MAVLINK_MSG_ID_COMPONENT_METADATA
    assert _ack(gcs, both, M.MAV_CMD_REQUEST_MESSAGE, metadata_id) == M.MAV_RESULT_ACCEPTED
    announced = _until(both, _on(gcs, "COMPONENT_METADATA"), 5, "COMPONENT_METADATA")
    assert announced.uri.startswith("mftp://")
    ftp = mavftp.MAVFTP(gcs.conn, target_system=1, target_component=1)
    files = {}
    for name, path in (("general", announced.uri.removeprefix("mftp://")), ("params", None)):
        if path is None:
            (entry,) = json.loads(files["general"])["metadataTypes"]
            path = entry["uri"].removeprefix("mftp://")
        local = tmp_path / f"{name}.json"
        ftp.cmd_get([path, str(local)])
        assert ftp.process_ftp_reply("get", timeout=30).error_code == 0
        files[name] = local.read_bytes()
    assert zlib.crc32(files["general"]) == announced.file_crc
    assert zlib.crc32(files["params"]) == entry["fileCrc"]
    described = {p["name"]: p for p in json.loads(files["params"])["parameters"]}
    assert "MMX" in described["CA_METHOD"]["shortDesc"] and described["CA_METHOD"]["max"] == 5
