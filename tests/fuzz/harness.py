"""An FC wired as `octo fc` wires it, without sockets: GCS messages in, what it sends out."""

from __future__ import annotations

import io
import time
from typing import Any

import numpy as np

from firmware_model import Vehicle, VehicleEstimate
from sitl.fc import FcConfig, FlightController
from sitl.fc.mavlink.streams import LinkStreams
from sitl.fc.topics.home import HomePosition
from sitl.geo import DEFAULT_HOME
from sitl.link import Codec, Endpoint, mavlink

__all__ = ["CapturedLink", "InProcessFc", "level_estimate"]

M = mavlink
_NOWHERE = Endpoint("tcp", "127.0.0.1", 9)  # never connected: nothing calls the loop


def level_estimate(**changes: Any) -> VehicleEstimate:
    """On the ground, level, at rest; `changes` replace fields (hostile values)."""
    values: dict[str, Any] = {
        "pos_ned_m": np.zeros(3),
        "vel_ned_mps": np.zeros(3),
        "q_wb": np.array([1.0, 0.0, 0.0, 0.0]),
        "rates_body_rps": np.zeros(3),
        "unit_tilt_rad": np.zeros(4),
        "unit_rate_rps": np.zeros(4),
    }
    values.update(changes)
    return VehicleEstimate(**values)


class CapturedLink:
    """A ground-station link that keeps what is sent on it (the `Origin` of a message)."""

    def __init__(self, sent: list[Any]) -> None:
        self.streams = LinkStreams()
        self.sent = sent

    def send(self, msg: Any) -> None:
        """Keep `msg`."""
        self.sent.append(msg)


class InProcessFc:
    """A FlightController with its GCS output captured and a GCS-side codec to talk to it."""

    def __init__(self, vehicle: Vehicle) -> None:
        self.fc = FlightController(FcConfig(vehicle, _NOWHERE, outputs=()), io.StringIO())
        self.sent: list[Any] = []
        self.gcs = Codec(255, M.MAV_COMP_ID_MISSIONPLANNER)
        self.fc.gcs.send = self.sent.append
        self.link = CapturedLink(self.sent)  # the one link messages come on
        self.make_ready()

    def __repr__(self) -> str:
        return "InProcessFc()"  # a failing example prints its fixtures

    def make_ready(self) -> None:
        """Simulator data and a home: ready to arm, as after the first frames of a run."""
        fc = self.fc
        fc.commander.home_found(HomePosition(DEFAULT_HOME, (0.0, 0.0, 0.0)))
        fc.status.sim_fresh = True
        fc.commander.simulator_resumed()
        fc.commander.on_estimate(fc.commander.snapshot.time_s, level_estimate())

    def handle(self, msg: Any) -> list[Any]:
        """Hand one message to the GCS handler; returns what the FC sent in reply."""
        self.sent.clear()
        self.fc.gcs.handle(msg, time.monotonic(), self.link)
        return list(self.sent)

    def feed(self, data: bytes) -> list[Any]:
        """One datagram as it would arrive on a GCS link; returns what the FC sent in reply."""
        self.sent.clear()
        for msg in self.fc.codec.parse(data, datagram=True):
            self.fc.gcs.handle(msg, time.monotonic(), self.link)
        return list(self.sent)

    def frame(self, msg: Any) -> bytes:
        """`msg` packed by the GCS side."""
        return self.gcs.pack(msg)

    def every_stream(self) -> list[Any]:
        """One of every message the FC can stream (those with something to say)."""
        built = (build() for build in self.fc.telemetry.builders.values())
        return [msg for msg in built if msg is not None]

    def packs(self, msgs: list[Any]) -> bool:
        """Every message packs into a frame (no field out of its type's range)."""
        for msg in msgs:
            self.fc.codec.pack(msg)
        return True
