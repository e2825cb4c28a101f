"""`octo sim --headless` ended by SIGTERM, SIGHUP or SIGKILL leaves no process and no port;
with its TUI, closing the terminal stops everything too."""

from __future__ import annotations

import fcntl
import os
import re
import select
import signal
import socket
import struct
import subprocess
import termios
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from sitl.processes.launcher import free_udp_port, octo_command

pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]
_GONE_WITHIN_S = 3.0
_BANNER = re.compile(r"physics on tcp 127\.0\.0\.1:(\d+)")


def _children(pid: int) -> dict[int, str]:
    """pid → command line of the live children of `pid`."""
    found: dict[int, str] = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit() and _alive(int(entry.name)):
            try:
                ppid = int((entry / "stat").read_text().rsplit(") ", 1)[1].split()[1])
                cmdline = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode()
            except (OSError, IndexError):
                continue
            if ppid == pid:
                found[int(entry.name)] = cmdline
    return found


def _alive(pid: int) -> bool:
    """Running, not a zombie waiting for its (new) parent to reap it."""
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(") ", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state != "Z"


@pytest.fixture
def gcs() -> Iterator[socket.socket]:
    """A ground station's port the FC streams to."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", free_udp_port()))
    yield sock
    sock.close()


def _heard(sock: socket.socket, within_s: float) -> bool:
    sock.settimeout(within_s)
    try:
        sock.recv(65536)
    except (TimeoutError, BlockingIOError):
        return False
    return True


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGKILL])
def test_octo_sim_leaves_no_process_and_no_port_after_a_signal(
    signum: signal.Signals, gcs: socket.socket
) -> None:
    port = gcs.getsockname()[1]
    argv = octo_command("sim", "--headless", "--sim-port", "0", "--udp-out", f"127.0.0.1:{port}")
    sim = subprocess.Popen(
        argv, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, start_new_session=True
    )
    children: dict[int, str] = {}
    try:
        assert sim.stdout is not None
        banner = _BANNER.search(sim.stdout.readline())
        assert banner, "no banner from octo sim"
        sim_port = int(banner.group(1))
        children = _children(sim.pid)
        assert sorted(" physics " in c or " fc " in c for c in children.values()) == [True, True]
        assert _heard(gcs, 5.0), "the FC does not stream"

        os.kill(sim.pid, signum)
        code = sim.wait(timeout=10)
        assert code == (-signal.SIGKILL if signum == signal.SIGKILL else 0)
        deadline = time.monotonic() + _GONE_WITHIN_S
        while any(_alive(pid) for pid in children) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not [children[pid] for pid in children if _alive(pid)]

        with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
            # As `octo physics` binds it: a killed link leaves TIME_WAIT behind, which only
            # SO_REUSEADDR passes; a process still listening there fails the bind all the same.
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            probe.bind(("127.0.0.1", sim_port))  # the physics port is free again
        while _heard(gcs, 0.0):
            pass  # what was sent before the end
        assert not _heard(gcs, 0.5), "something still streams to the ground station"
    finally:
        for pid in [sim.pid, *children]:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
        sim.wait(timeout=10)


def _controlling_tty() -> None:
    """In the child: a session of its own with the pty (stdin) as its terminal."""
    os.setsid()
    fcntl.ioctl(0, termios.TIOCSCTTY, 0)


def test_octo_sim_with_its_tui_stops_everything_when_its_terminal_closes(tmp_path: Path) -> None:
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 32, 100, 0, 0))
    argv = octo_command("sim", "--sim-port", "0", "--udp-out", f"127.0.0.1:{free_udp_port()}")
    sim = subprocess.Popen(
        argv,
        stdin=slave,
        stdout=slave,
        stderr=slave,
        cwd=tmp_path,
        preexec_fn=_controlling_tty,
        env={**os.environ, "TERM": "xterm-256color"},
    )
    os.close(slave)
    children: dict[int, str] = {}
    try:
        screen = b""
        deadline = time.monotonic() + 60.0
        while b"CONNECTED" not in screen and time.monotonic() < deadline:
            if select.select([master], [], [], 0.2)[0]:
                screen += os.read(master, 65536)
        assert b"CONNECTED" in screen, "the TUI never heard the FC"
        children = _children(sim.pid)
        assert len(children) == 2, children
        os.close(master)  # the terminal window closes: SIGHUP
        master = -1
        assert sim.wait(timeout=10) == 0
        deadline = time.monotonic() + _GONE_WITHIN_S
        while any(_alive(pid) for pid in children) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not [children[pid] for pid in children if _alive(pid)]
    finally:
        if master >= 0:
            os.close(master)
        for pid in [sim.pid, *children]:
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
        sim.wait(timeout=10)


def test_train_nn_pool_workers_die_with_a_killed_octo_train_nn(tmp_path: Path) -> None:
    argv = octo_command("train-nn", "--flights", "4", "--envelope", "2000", "--jobs", "2")
    proc = subprocess.Popen(
        [*argv, "--out", str(tmp_path)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    try:
        deadline = time.monotonic() + 60.0
        while len(workers := _children(proc.pid)) < 2 and time.monotonic() < deadline:
            time.sleep(0.2)
        assert len(workers) >= 2, workers  # the pool's spawned workers (and its tracker)
        time.sleep(1.0)  # past their start-up, into the flights
        proc.kill()
        proc.wait(10)
        deadline = time.monotonic() + _GONE_WITHIN_S
        while any(_alive(pid) for pid in workers) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not [cmd for pid, cmd in workers.items() if _alive(pid)]
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
