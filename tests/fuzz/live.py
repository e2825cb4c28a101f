"""Real processes and sockets for the fuzz tests: a fake simulator, a fake FC, a sim frame."""

from __future__ import annotations

import itertools
import socket
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from firmware_model import Vehicle
from sitl.geo import DEFAULT_HOME
from sitl.link import Codec, MavClient, mavlink
from sitl.physics.hil import HilEncoder
from sitl.physics.model import OctoPhysics
from sitl.physics.process import SIM_COMPONENT_ID
from sitl.physics.sensors import SensorModel
from sitl.physics.world import ideal_world

__all__ = ["RESYNC", "SimFrames", "StreamPeer", "answers_timesync", "sim_time_s"]

M = mavlink
RESYNC = bytes(300)
"""Longer than any MAVLink frame and free of magic bytes: a bogus header's "frame" ends inside
it, so the parser is back in step for what follows (a stream parser must wait for the length
a header promises; the fuzz checks what comes after, not that wait)."""
_PROBES = itertools.count(0x5EED0000)  # TIMESYNC ts1 values no hostile input will echo
_ASKS = 3  # a request can be lost in a socket buffer a flood has filled: ask again


def _fresh(client: MavClient) -> None:
    """Forget what the FC sent before now (a flood leaves seconds of stream queued)."""
    for _ in client.messages(0.05):
        pass


def sim_time_s(client: MavClient) -> float:
    """The FC's sim time now, from an ATTITUDE it is asked for (its stream may be off)."""
    _fresh(client)
    request = M.MAVLink_command_long_message(
        1, 1, M.MAV_CMD_REQUEST_MESSAGE, 0, M.MAVLINK_MSG_ID_ATTITUDE, *[0] * 6
    )
    for _ in range(_ASKS):
        client.send(request)
        try:
            return (
                client.wait(lambda m: m.get_type() == "ATTITUDE", 1.0, "ATTITUDE").time_boot_ms
                / 1e3
            )
        except TimeoutError:
            continue
    raise TimeoutError("the FC did not say its time")


def answers_timesync(client: MavClient) -> bool:
    """Whether the FC answers a TIMESYNC request (after bytes that resynchronise its parser)."""
    for _ in range(_ASKS):
        probe = next(_PROBES)
        client.sock.sendto(RESYNC, client.vehicle)
        client.send(M.MAVLink_timesync_message(0, probe))
        try:
            reply = client.wait(
                lambda m, p=probe: m.get_type() == "TIMESYNC" and m.ts1 == p, 1.0, "TIMESYNC"
            )
        except TimeoutError:
            continue
        return bool(reply.tc1 != 0)
    return False


class SimFrames:
    """Sensor frames as `octo physics` sends them, of a vehicle at rest on the ground."""

    def __init__(self, vehicle: Vehicle) -> None:
        self.physics = OctoPhysics(vehicle, 0)
        self.physics.reset_hover(np.zeros(3), 0.0, 0.0)
        self.physics.spin_down()
        self.frame_dt_s = 1.0 / vehicle.rates.control_hz
        self.sensors = SensorModel(ideal_world(), vehicle, 0, self.frame_dt_s, gps_hz=10.0)
        self.hil = HilEncoder(DEFAULT_HOME, vehicle.body.gravity_mps2)

    def next(self, codec: Codec) -> tuple[int, bytes]:
        """The next frame's time (us) and bytes; GPS every 25th frame."""
        time_us = round(self.physics.time_s * 1e6)
        msgs = self.hil.messages(self.sensors.sample(self.physics))
        self.physics.time_s += self.frame_dt_s
        return time_us, b"".join(codec.encode(*m) for m in msgs)


class StreamPeer:
    """One end of the simulator TCP link, speaking as physics (component 51) or as the FC."""

    def __init__(self, sock: socket.socket, component_id: int, fast: tuple[int, ...]) -> None:
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.sock = sock
        self.codec = Codec(1, component_id, fast=fast)

    @classmethod
    def physics_side(cls, sock: socket.socket) -> StreamPeer:
        """The simulator's end: reads HIL_ACTUATOR_CONTROLS."""
        return cls(sock, SIM_COMPONENT_ID, (M.MAVLINK_MSG_ID_HIL_ACTUATOR_CONTROLS,))

    @classmethod
    def fc_side(cls, sock: socket.socket) -> StreamPeer:
        """The FC's end: reads the sensor frames."""
        return cls(sock, M.MAV_COMP_ID_AUTOPILOT1, (M.MAVLINK_MSG_ID_HIL_SENSOR,))

    def send(self, data: bytes) -> None:
        """Write bytes as they are."""
        self.sock.sendall(data)

    def wait(self, match: Callable[[Any], bool], timeout_s: float) -> Any | None:
        """The first message `match` accepts within `timeout_s` (None: none came)."""
        deadline = time.monotonic() + timeout_s
        while (remaining := deadline - time.monotonic()) > 0.0:
            self.sock.settimeout(remaining)
            try:
                data = self.sock.recv(65536)
            except TimeoutError:
                return None
            if not data:
                return None
            for msg in self.codec.parse(data):
                if match(msg):
                    return msg
        return None

    def close(self) -> None:
        """Close the socket."""
        self.sock.close()
