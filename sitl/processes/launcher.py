"""Start the physics and FC processes (`octo physics`, `octo fc`) and always stop them.

They die with this process however it ends (SIGKILL included, see octogcs.host.lifeline);
spawn from the main thread, as Linux ties that to the spawning thread."""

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

from octogcs.host import child_env

from ..errors import SitlError
from ..physics.world import World, ideal_world

__all__ = [
    "SitlProcessError",
    "SitlProcesses",
    "free_udp_port",
    "octo_command",
    "world_fc_args",
]

_LISTENING = re.compile(r"listening on tcpin:([\d.]+):(\d+)")
_FC_UP = re.compile(r"^octo fc: system \d+, streaming")
_ERROR_PREFIX = "octo: error: "
# A loaded 2-core machine takes 8 s to import numpy and the dialect; on a fresh clone the
# physics also compiles its kernels before it listens (6 s on a quiet one).
_START_TIMEOUT_S = 60.0


class SitlProcessError(SitlError, RuntimeError):
    """A child ended: its own error line (a busy port, a bad flag) and its exit status."""

    def __init__(self, message: str, exit_code: int) -> None:
        super().__init__(message)
        self.exit_code = exit_code


def octo_command(*args: str) -> list[str]:
    """argv that runs `octo ARGS` with this interpreter."""
    return [sys.executable, "-m", "sitl", *args]


def world_fc_args(world: World) -> list[str]:
    """The `octo fc` flags a world asks for: its estimator, and the parameters an operator of
    this vehicle would set for its sensors (an RTK receiver's GPS noise, say)."""
    args = ["--estimator", world.estimator]
    for name, value in sorted(world.fc_params.items()):
        args += ["--param", f"{name}={value:g}"]
    return args


def free_udp_port() -> int:
    """A UDP port free right now on loopback (for peers that must bind a known port)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as sock:
        sock.bind(("127.0.0.1", 0))
        port: int = sock.getsockname()[1]
        return port


@dataclass
class SitlProcesses:
    """A physics process and an FC process in their own process groups; a context manager.

    Both are told the world (None: the ideal one): the physics simulates it, the FC estimates
    as it asks (`world_fc_args`, before `fc_args`, which may override them)."""

    physics_args: Sequence[str]
    fc_args: Sequence[str]
    log_dir: Path | None = None  # None: inherit stderr
    sim_port: int = 0
    world: World | None = None
    procs: dict[str, subprocess.Popen[bytes]] = field(default_factory=dict)
    _logs: list[IO[bytes]] = field(default_factory=list)
    _errors: dict[str, str] = field(default_factory=dict)  # each child's `octo: error:` line

    def __post_init__(self) -> None:
        world = self.world or ideal_world()
        self.physics_args = [*self.physics_args, "--world", world.source]
        self.fc_args = [*world_fc_args(world), *self.fc_args]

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

    def start_physics(self, timeout_s: float = _START_TIMEOUT_S) -> int:
        """Start `octo physics` listening on `sim_port` (0: a free one); returns that port."""
        line = self._start(
            "physics",
            [*self.physics_args, "--listen", f"tcpin:127.0.0.1:{self.sim_port}"],
            _LISTENING,
            timeout_s,
        )
        self.sim_port = int(line.group(2))
        return self.sim_port

    def start_fc(self, timeout_s: float = _START_TIMEOUT_S) -> None:
        """Start `octo fc` connecting to the physics port; returns once its links are open."""
        self._start(
            "fc", [*self.fc_args, "--sim", f"tcp:127.0.0.1:{self.sim_port}"], _FC_UP, timeout_s
        )

    def check(self) -> None:
        """Raise SitlProcessError when a process has ended (they serve until stopped)."""
        for name, proc in self.procs.items():
            if proc.poll() is not None:
                raise self._failure(name, proc)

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

    def _start(
        self, name: str, args: list[str], ready: re.Pattern[str], timeout_s: float
    ) -> re.Match[str]:
        """Spawn `octo NAME ARGS` and read its stderr until a line matches `ready`."""
        if self.log_dir is not None and not self._logs:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            self._logs.append((self.log_dir / "sitl.log").open("ab"))
        proc = subprocess.Popen(
            octo_command(name, *args),
            stdin=subprocess.DEVNULL,
            stdout=self._sink,
            stderr=subprocess.PIPE,
            start_new_session=True,  # the terminal's Ctrl-C reaches us only: we stop them
            env=child_env(),  # and they die with us (follow_parent)
        )
        self.procs[name] = proc
        assert proc.stderr is not None
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            line = self._copy(name, proc.stderr.readline())
            match = ready.search(line)
            if match:
                self._drain(name, proc)
                return match
            if not line and proc.poll() is not None:
                break
        if proc.poll() is None:
            raise RuntimeError(f"octo {name} did not start within {timeout_s:g} s")
        raise self._failure(name, proc)

    def _copy(self, name: str, raw: bytes) -> str:
        """Pass one stderr line on (to the log, or our stderr), keeping the error line for
        `_failure`: on a terminal the launcher says it once, in its own words."""
        line = raw.decode(errors="replace")
        if line.startswith(_ERROR_PREFIX):
            self._errors[name] = line[len(_ERROR_PREFIX) :].strip()
            if self._sink is None:
                return line
        sink = self._sink or sys.stderr.buffer
        try:
            sink.write(raw)
            sink.flush()
        except (ValueError, OSError):
            pass  # the log was closed by stop(): the run is over
        return line

    def _drain(self, name: str, proc: subprocess.Popen[bytes]) -> None:
        """Keep copying the piped stderr so the child never blocks on a full pipe."""

        def copy() -> None:
            assert proc.stderr is not None
            for raw in proc.stderr:
                self._copy(name, raw)

        threading.Thread(target=copy, daemon=True).start()

    def _failure(self, name: str, proc: subprocess.Popen[bytes]) -> SitlProcessError:
        code = proc.wait()
        if code == 0:
            return SitlProcessError(f"octo {name} ended", 1)
        return SitlProcessError(
            self._errors.get(name, f"octo {name} exited with code {code}"), code
        )
