"""MAVProxy, a real ground station, flies the vehicle: connect, fetch every parameter, set one,
arm, take off. MAVProxy is driven through its interactive shell on a pipe."""

from __future__ import annotations

import os
import queue
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from sitl.fc.param_table import param_table
from sitl.link import MavClient
from sitl.processes.launcher import SitlProcesses, free_udp_port

pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]
MAVPROXY = Path(sys.executable).with_name("mavproxy.py")


class Shell:
    """mavproxy.py in its own process group, its output lines on a queue."""

    def __init__(self, port: int, workdir: Path) -> None:
        self.proc = subprocess.Popen(
            [
                sys.executable,
                str(MAVPROXY),
                f"--master=udpin:127.0.0.1:{port}",
                "--mav20",
                "--no-state",
                "--default-modules=param,arm,mode,cmdlong,misc",
            ],
            cwd=workdir,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
            start_new_session=True,
        )
        self.lines: queue.Queue[str] = queue.Queue()
        self.seen: list[str] = []
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            self.lines.put(line.rstrip())

    def send(self, command: str) -> None:
        assert self.proc.stdin is not None
        self.proc.stdin.write(command + "\n")
        self.proc.stdin.flush()

    def expect(self, text: str, timeout_s: float) -> str:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            try:
                line = self.lines.get(timeout=0.2)
            except queue.Empty:
                continue
            self.seen.append(line)
            if text in line:
                return line
        raise AssertionError(f"MAVProxy never printed {text!r}; last lines: {self.seen[-15:]}")

    def stop(self) -> None:
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait(timeout=5)


@pytest.fixture
def mavproxy_and_vehicle(tmp_path):
    port = free_udp_port()
    observer = MavClient()
    fc_args = ["--udp-out", f"127.0.0.1:{port}", "--udp-out", f"127.0.0.1:{observer.port}"]
    processes = SitlProcesses(["--speed", "2"], fc_args)
    shell = None
    try:
        processes.__enter__()
        shell = Shell(port, tmp_path)
        yield shell, observer
    finally:
        if shell is not None:
            shell.stop()
        processes.stop()
        observer.close()


def test_mavproxy_fetches_params_sets_one_arms_and_takes_off(mavproxy_and_vehicle, vehicle):
    shell, observer = mavproxy_and_vehicle
    count = len(param_table(vehicle))
    shell.expect(f"Received {count} parameters", 40)
    shell.send("param set MPC_TKO_SPEED 1.5")
    observer.wait(
        lambda m: (
            m.get_type() == "PARAM_VALUE"
            and m.param_id == "MPC_TKO_SPEED"
            and m.param_value == pytest.approx(1.5)
        ),
        10,
        "the PARAM_SET echo",
    )
    shell.send("param show MPC_TKO_SPEED")
    assert "1.5" in shell.expect("MPC_TKO_SPEED", 10)
    observer.wait(lambda m: m.get_type() == "HOME_POSITION", 10, "home")
    shell.send("arm throttle")
    shell.expect("ARMED", 15)
    shell.send("takeoff 2")
    observer.wait(
        lambda m: m.get_type() == "LOCAL_POSITION_NED" and m.z < -1.8, 30, "climbing to 2 m"
    )
    assert any("Taking off" in text for text in observer.statustext)
