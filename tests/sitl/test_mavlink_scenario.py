"""`octo scenario --mavlink` flies through the real processes and agrees with the in-process run."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from .octo_cli import PAPER_CONTROL

pytestmark = [pytest.mark.processes, pytest.mark.timeout(240)]


def _octo(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "sitl", *args], capture_output=True, text=True, timeout=200
    )


def _scenario(*args: str) -> dict:
    done = _octo("scenario", *args, "--json")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.mark.parametrize("args", [("hover", "--seed", "3"), ("pitch45", "--amplitude", "20")])
def test_mavlink_run_agrees_with_the_in_process_run(args):
    local, remote = _scenario(*args), _scenario(*args, "--mavlink")
    assert set(remote) == set(local)
    for key in ("scenario", "allocator", "seed", "sim_time_s", "diverged", "end_reason"):
        assert remote[key] == local[key], key
    assert remote["motor_limit_kgf"] == local["motor_limit_kgf"]
    # Float32 on the wire is the only difference: the flights agree to well under 1 %.
    for key in ("pos_rmse_m", "att_rmse_deg", "att_max_err_deg"):
        assert remote[key] == pytest.approx(local[key], rel=0.02, abs=2e-4), key
    for key in ("max_unit_thrust_kgf", "max_tilt_deg", "hold_unit_thrust_kgf"):
        assert remote[key] == pytest.approx(local[key], rel=1e-3, abs=1e-3), key
    assert remote["motor_saturated_s"] == local["motor_saturated_s"]


def test_mavlink_fd_pitch45_fails_like_the_in_process_run():
    local = _scenario("pitch45", *PAPER_CONTROL)
    remote = _scenario("pitch45", *PAPER_CONTROL, "--mavlink")  # as the FC's --params
    assert local["diverged"] and remote["diverged"]
    assert remote["diverged_at_s"] == pytest.approx(local["diverged_at_s"], abs=0.1)
    saturated = remote["motor_saturated_s"]
    assert all(saturated[m] > 0 for m in (0, 4))
    assert all(saturated[m] == 0 for m in (2, 3, 6, 7))


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["physics", "--listen", "udp:1.2.3.4:5"], "must look like tcpin:HOST:PORT"),
        (["physics", "--start", "1,2"], "--start"),
        (["physics", "--speed", "0"], "--speed"),
        (["physics", "--sensor-hz", "300"], "must divide"),
        (["fc", "--sim", "tcp:127.0.0.1:notaport"], "is not a number"),
        (["fc", "--udp-out", "nohost"], "must look like"),
        (["sim", "--headless", "--duration", "-1"], "--duration"),
    ],
)
def test_bad_process_flags_get_one_readable_line(args, message):
    done = _octo(*args)
    assert done.returncode == 2, done.stderr
    assert message in done.stderr
    assert "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
