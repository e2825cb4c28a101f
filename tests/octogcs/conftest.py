"""Fixtures: a scripted vehicle, a GCS session on a free port, and (when sitl runs) a live sim."""

from __future__ import annotations

import socket
from collections.abc import Iterator

import pytest

from octogcs.session import GcsSession

from .fake_vehicle import FakeVehicle


def free_udp_port() -> int:
    """A loopback UDP port free right now."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        port: int = sock.getsockname()[1]
        return port


@pytest.fixture
def gcs_port() -> int:
    return free_udp_port()


@pytest.fixture
def vehicle(gcs_port: int) -> Iterator[FakeVehicle]:
    fake = FakeVehicle(gcs_port).start()
    yield fake
    fake.stop()


@pytest.fixture
def session(gcs_port: int, vehicle: FakeVehicle) -> Iterator[GcsSession]:
    gcs = GcsSession(f"udpin:127.0.0.1:{gcs_port}").start()
    assert gcs.link.wait_vehicle(5.0), "the fake vehicle was not heard"
    yield gcs
    gcs.stop()
