"""The process pair as users start it (`octo sim --headless`) and the lockstep under a stall."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from sitl.link import MavClient, mavlink
from sitl.processes.launcher import SitlProcesses

M = mavlink
pytestmark = [pytest.mark.processes, pytest.mark.timeout(90)]


def test_sim_headless_says_where_to_connect_and_flies_for_its_duration():
    client = MavClient()
    try:
        done = subprocess.run(
            [
                sys.executable,
                "-m",
                "sitl",
                "sim",
                "--headless",
                "--duration",
                "4",
                "--sim-port",
                "0",
                "--udp-out",
                f"127.0.0.1:{client.port}",
            ],
            capture_output=True,
            text=True,
            timeout=60,
        )
        heartbeat = client.wait_heartbeat(1.0)
    finally:
        client.close()
    assert done.returncode == 0, done.stderr
    assert f"streaming to udp 127.0.0.1:{client.port}" in done.stdout
    assert "MAVProxy" in done.stdout and "MAVSDK" in done.stdout
    assert heartbeat.type == M.MAV_TYPE_OCTOROTOR


def test_a_stalled_fc_makes_physics_resend_and_the_run_continues(tmp_path):
    client = MavClient()
    processes = SitlProcesses(
        ["--reply-timeout", "0.3"],
        ["--udp-out", f"127.0.0.1:{client.port}"],
        log_dir=tmp_path,
    )
    with processes:
        client.wait(lambda m: m.get_type() == "HOME_POSITION", 15, "home")
        fc = processes.procs["fc"]
        os.killpg(fc.pid, signal.SIGSTOP)
        time.sleep(1.0)
        os.killpg(fc.pid, signal.SIGCONT)
        before = client.wait(lambda m: m.get_type() == "ATTITUDE", 5, "ATTITUDE").time_boot_ms
        time.sleep(0.5)
        after = client.wait(lambda m: m.get_type() == "ATTITUDE", 5, "ATTITUDE").time_boot_ms
    client.close()
    log = (tmp_path / "sitl.log").read_text()
    assert "no actuator reply" in log and "resending" in log
    assert after > before  # sim time moves again: no deadlock


@pytest.mark.timeout(600)  # four pitch45 flights: a bound on a loaded host, not a speed target
def test_bench_sitl_reports_both_cores_real_time_factors_from_one_run():
    done = subprocess.run(
        [sys.executable, "-m", "sitl", "bench", "sitl", "--json", "--rounds", "1"],
        capture_output=True,
        text=True,
        timeout=580,
    )
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    flown = (report["scenario"], report["allocator"], report["world"])
    assert flown == ("pitch45", "mn", "outdoor")
    assert report["mavlink_sim_time_s"] == report["sim_time_s"]
    assert report["rounds"] == 1
    for core in (report, report["reference"]):
        assert core["inprocess_wall_s"] <= core["inprocess_median_wall_s"]
        assert core["mavlink_wall_s"] <= core["mavlink_median_wall_s"]
        assert core["inprocess_rtf"] > 0 and core["mavlink_rtf"] > 0
        assert core["speed_ratio"] == pytest.approx(
            core["mavlink_rtf"] / core["inprocess_rtf"], rel=0.01
        )
    assert report["core_speedup"] == pytest.approx(
        report["reference"]["inprocess_wall_s"] / report["inprocess_wall_s"], rel=0.01
    )
    assert set(report["fc_stages_us"]) == {
        "decode", "estimator", "controller", "allocator", "mixer", "encode", "telemetry"
    }  # fmt: skip
    assert min(report["critical_path_us"].values()) > 0  # the FC's stages were read
    # An FC that does no work is faster than the real one, on any host.
    assert report["floor_rtf"] > report["mavlink_rtf"] and report["fc_beyond_floor_us"] > 0
    # The floor is the physics plus the link, so it costs more than the physics alone.
    assert 0 < report["physics_frame_us"] < report["floor_frame_us"]
    frame_us = 1e6 * report["mavlink_wall_s"] / (report["mavlink_sim_time_s"] * 250)
    step_us = 1e6 * report["inprocess_wall_s"] / (report["sim_time_s"] * 250)
    assert report["mavlink_overhead_us"] == pytest.approx(frame_us - step_us, abs=0.1)
    assert report["overhead_allowed_us"] == pytest.approx(40.0)
    assert isinstance(report["meets_targets"], bool)  # the targets are the bench's, not CI's


def _statustext(needle):
    return lambda m: m.get_type() == "STATUSTEXT" and needle in m.text


@pytest.mark.timeout(30)
def test_fc_survives_stalled_and_restarted_physics_and_still_answers(tmp_path):
    """Two stalls longer than COM_SIM_LOSS_T, then kill/restart cycles: the FC never crashes.

    A closed simulator socket once stayed in the FC's select() set and crashed it with
    "file descriptor cannot be a negative integer (-1)".
    """
    client = MavClient()
    processes = SitlProcesses(
        ["--speed", "2"],
        ["--allocator", "fd", "--udp-out", f"127.0.0.1:{client.port}"],
        log_dir=tmp_path,
    )
    try:
        with processes:
            client.wait(lambda m: m.get_type() == "HOME_POSITION", 15, "home")
            value = client.set_param("COM_SIM_LOSS_T", 0.3, M.MAV_PARAM_TYPE_REAL32).param_value
            assert value == pytest.approx(0.3)
            for _ in range(2):
                physics = processes.procs["physics"].pid
                os.killpg(physics, signal.SIGSTOP)
                try:
                    client.wait(_statustext("simulator lost (silent"), 3, "stall failsafe")
                finally:
                    os.killpg(physics, signal.SIGCONT)
                client.wait(_statustext("Simulator data resumed"), 3, "resume")
            # Back to the default: the kills below close the socket (seen at once), and a
            # 0.3 s bound would call a loaded host's hiccup in a new run a stall.
            value = client.set_param("COM_SIM_LOSS_T", 2.0, M.MAV_PARAM_TYPE_REAL32).param_value
            assert value == pytest.approx(2.0)
            arm = client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1)
            assert arm.result == M.MAV_RESULT_ACCEPTED, client.statustext[-3:]
            for _ in range(4):
                processes.kill("physics")
                client.wait(_statustext("simulator lost (connection closed)"), 1, "loss")
                processes.start_physics()
                client.wait(_statustext("Simulator connected"), 3, "reconnect")
                assert processes.procs["fc"].poll() is None
            client.wait(lambda m: m.get_type() == "HOME_POSITION", 5, "home of the new run")
            hb = client.wait_heartbeat(3)
            assert hb.system_status != M.MAV_STATE_CRITICAL
            arm = client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1)
            assert arm.result == M.MAV_RESULT_ACCEPTED, client.statustext[-3:]
            assert processes.procs["fc"].poll() is None
    finally:
        client.close()
    log = (tmp_path / "sitl.log").read_text()
    assert "negative integer" not in log and "Traceback" not in log
