"""Start the physics and FC processes (`octo physics`, `octo fc`) and always stop them."""

from __future__ import annotations

import os
import re
import signal
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

__all__ = ["SitlProcesses", "free_udp_port", "octo_command"]

_LISTENING = re.compile(r"listening on tcpin:([\d.]+):(\d+)")


def octo_command(*args: str) -> list[str]:
    """argv that runs `octo ARGS` with this interpreter."""
    return [sys.executable, "-m", "sitl", *args]


def free_udp_port() -> int:
    """A UDP port free right now on loopback (for peers that must bind a known port)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        port: int = sock.getsockname()[1]
        return port


@dataclass
class SitlProcesses:
    """A physics process and an FC process in their own process groups; a context manager."""

    physics_args: Sequence[str]
    fc_args: Sequence[str]
    log_dir: Path | None = None  # None: inherit stderr
    sim_port: int = 0
    procs: dict[str, subprocess.Popen[bytes]] = field(default_factory=dict)
    _logs: list[IO[bytes]] = field(default_factory=list)

    def __enter__(self) -> SitlProcesses:
        try:
            self.start_physics()
            self.start_fc()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def start_physics(self, timeout_s: float = 10.0) -> int:
        """Start `octo physics` listening on an ephemeral port; returns that port."""
        port = self.sim_port
        proc = self._spawn(
            "physics", [*self.physics_args, "--listen", f"tcpin:127.0.0.1:{port}"], pipe=True
        )
        assert proc.stderr is not None
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            line = proc.stderr.readline().decode(errors="replace")
            if self._sink is not None:
                self._sink.write(line.encode())
                self._sink.flush()
            match = _LISTENING.search(line)
            if match:
                self.sim_port = int(match.group(2))
                self._drain(proc)
                return self.sim_port
            if not line and proc.poll() is not None:
                break
        raise RuntimeError("octo physics did not start listening")

    def start_fc(self) -> None:
        """Start `octo fc` connecting to the physics port."""
        self._spawn("fc", [*self.fc_args, "--sim", f"tcp:127.0.0.1:{self.sim_port}"])

    def kill(self, name: str) -> None:
        """SIGKILL one process group (the physics-loss test)."""
        proc = self.procs.pop(name, None)
        if proc is not None and proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=5)

    def stop(self) -> None:
        """SIGTERM each group, the last started first (the FC does not see its simulator
        vanish and raise a failsafe on the way out); SIGKILL what is left after 3 s."""
        deadline = time.monotonic() + 3.0
        for proc in reversed(self.procs.values()):
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait(timeout=5)
        self.procs.clear()
        for log in self._logs:
            log.close()
        self._logs.clear()

    @property
    def _sink(self) -> IO[bytes] | None:
        return self._logs[0] if self._logs else None

    def _spawn(self, name: str, args: list[str], pipe: bool = False) -> subprocess.Popen[bytes]:
        if self.log_dir is not None and not self._logs:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            self._logs.append((self.log_dir / "sitl.log").open("ab"))
        stderr: int | IO[bytes] | None = subprocess.PIPE if pipe else self._sink
        proc = subprocess.Popen(
            octo_command(name, *args),
            stdin=subprocess.DEVNULL,
            stdout=self._sink,
            stderr=stderr,
            start_new_session=True,
        )
        self.procs[name] = proc
        return proc

    def _drain(self, proc: subprocess.Popen[bytes]) -> None:
        """Keep copying the piped stderr so the child never blocks on a full pipe."""

        def copy() -> None:
            assert proc.stderr is not None
            sink = self._sink or sys.stderr.buffer
            for line in proc.stderr:
                try:
                    sink.write(line)
                    sink.flush()
                except (ValueError, OSError):
                    return  # the log was closed by stop(): the run is over

        threading.Thread(target=copy, daemon=True).start()
