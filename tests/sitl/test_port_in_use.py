"""A busy port is one line that names it and who holds it, and exit status 2, for every
command that binds one: the physics, the FC, the launcher and the ground station."""

from __future__ import annotations

import os
import re
import socket
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from octogcs.host import port_in_use
from sitl.processes.launcher import free_udp_port

pytestmark = pytest.mark.timeout(120)


@pytest.fixture
def tcp_port() -> Iterator[int]:
    """A loopback TCP port this test process listens on."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind(("127.0.0.1", 0))
        sock.listen(1)
        yield sock.getsockname()[1]


@pytest.fixture
def udp_port() -> Iterator[int]:
    """A loopback UDP port this test process has bound."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        yield sock.getsockname()[1]


def _one_line(package: str, *args: str, cwd: Path) -> str:
    """The single stderr line of a command that must fail with status 2."""
    done = subprocess.run(
        [sys.executable, "-m", package, *args], capture_output=True, text=True, timeout=90, cwd=cwd
    )
    lines = done.stderr.strip().splitlines()
    assert done.returncode == 2, done.stderr
    assert len(lines) == 1, done.stderr
    return lines[0]


def _held_by_us(protocol: str, port: int) -> re.Pattern[str]:
    return re.compile(
        rf"^octo(gcs)?: error: {protocol} port {port} on 127\.0\.0\.1 is in use "
        rf"by pid {os.getpid()} \(.*python.*\)$"
    )


@pytest.mark.processes
def test_physics_names_the_tcp_port_and_its_holder(tcp_port: int, tmp_path: Path) -> None:
    line = _one_line("sitl", "physics", "--listen", f"tcpin:127.0.0.1:{tcp_port}", cwd=tmp_path)
    assert _held_by_us("TCP", tcp_port).match(line), line


@pytest.mark.processes
def test_octo_sim_passes_the_physics_line_on(tcp_port: int, tmp_path: Path) -> None:
    line = _one_line("sitl", "sim", "--headless", "--sim-port", str(tcp_port), cwd=tmp_path)
    assert _held_by_us("TCP", tcp_port).match(line), line


@pytest.mark.processes
def test_fc_names_the_udp_port_and_its_holder(udp_port: int, tmp_path: Path) -> None:
    args = [
        "fc",
        "--udp-in",
        f"127.0.0.1:{udp_port}",
        "--sim",
        "tcp:127.0.0.1:9",
        "--duration",
        "5",
    ]
    line = _one_line("sitl", *args, cwd=tmp_path)
    assert _held_by_us("UDP", udp_port).match(line), line


@pytest.mark.processes
def test_octo_sim_with_the_tui_fails_before_starting_anything(
    udp_port: int, tmp_path: Path
) -> None:
    line = _one_line(
        "sitl", "sim", "--sim-port", "0", "--udp-out", f"127.0.0.1:{udp_port}", cwd=tmp_path
    )
    assert _held_by_us("UDP", udp_port).match(line), line
    assert not (tmp_path / "logs").exists(), "the processes were started"


@pytest.mark.processes
def test_ground_station_names_the_udp_port_and_its_holder(udp_port: int, tmp_path: Path) -> None:
    url = f"udpin:127.0.0.1:{udp_port}"
    line = _one_line(
        "octogcs", "record", "x.mcap", "--connect", url, "--timeout", "1", cwd=tmp_path
    )
    assert _held_by_us("UDP", udp_port).match(line), line


def test_a_port_nobody_visible_holds_is_just_in_use() -> None:
    free = free_udp_port()
    assert str(port_in_use("udp", "127.0.0.1", free)) == f"UDP port {free} on 127.0.0.1 is in use"
