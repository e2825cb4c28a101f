"""The FC flies on what it measures: no truth reaches it, yet it arms, takes off and hovers."""

from __future__ import annotations

import re

import pytest

from sitl.link import MavClient, mavlink
from sitl.physics.world import load_world
from sitl.processes.launcher import SitlProcesses

M = mavlink
pytestmark = [pytest.mark.processes, pytest.mark.timeout(150)]
_FINAL = re.compile(r"true position at the end ([-\d.]+), ([-\d.]+), ([-\d.]+) m")


def _text(part):
    return lambda m: part in getattr(m, "text", "")


def _is(kind):
    return lambda m: m.get_type() == kind


def test_with_every_truth_message_withheld_it_arms_takes_off_hovers_and_flies_out_a_gps_loss(
    tmp_path,
):
    client = MavClient()
    processes = SitlProcesses(
        ["--no-truth", "--runs", "1"],
        ["--udp-out", f"127.0.0.1:{client.port}"],
        log_dir=tmp_path,
        world=load_world("calm"),
    )
    seen: set[str] = set()
    try:
        with processes:
            client.wait(lambda m: m.get_type() == "HOME_POSITION", 60, "home")
            client.stream_steps()  # truth too, if the FC had any
            assert client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == 0
            assert client.command(M.MAV_CMD_NAV_TAKEOFF, *[0] * 6, 2.0).result == 0
            client.wait(_text("Takeoff complete"), 40, "takeoff")
            inject, gps = M.MAV_CMD_INJECT_FAILURE, M.FAILURE_UNIT_SENSOR_GPS
            assert client.command(inject, gps, M.FAILURE_TYPE_OFF, 0).result == 0
            client.wait(_text("GPS lost, dead reckoning"), 3, "dead reckoning")
            lost_ms = client.wait(_is("LOCAL_POSITION_NED"), 1, "a position").time_boot_ms
            # 5 s of simulated time without a fix (dead reckoning declared 0.5 s into it)
            client.wait(lambda m: _is("LOCAL_POSITION_NED")(m) and m.time_boot_ms > lost_ms + 4500,
                        15, "5 s of dead reckoning")  # fmt: skip
            assert client.command(inject, gps, M.FAILURE_TYPE_OK, 0).result == 0
            client.wait(_text("GPS aiding resumed"), 3, "GPS aiding again")
            for msg in client.messages(3.0):
                seen.add(msg.get_type())
                if msg.get_type() == "ESTIMATOR_STATUS":
                    status = msg
                if msg.get_type() == "LOCAL_POSITION_NED":
                    position = msg
    finally:
        client.close()
    assert "OCTO_CONTROL_STEP" in seen
    assert "OCTO_GROUND_TRUTH" not in seen  # the FC had no truth to forward
    assert status.flags & M.ESTIMATOR_ATTITUDE and status.flags & M.ESTIMATOR_POS_HORIZ_ABS
    assert position.z == pytest.approx(-2.0, abs=0.2)
    log = (tmp_path / "sitl.log").read_text()
    north, east, down = (float(v) for v in _FINAL.search(log).groups())
    assert abs(north) < 0.5 and abs(east) < 0.5 and down == pytest.approx(-2.0, abs=0.3)
