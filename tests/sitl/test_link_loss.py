"""Lost links through the real processes at --speed max: the failsafes run on wall time."""

from __future__ import annotations

import struct
import time
from collections.abc import Callable
from typing import Any

import pytest

from sitl.fc.params import INT32, REAL32
from sitl.fc.topics.modes import FlightMode
from sitl.link import MavClient, mavlink
from sitl.processes.launcher import SitlProcesses

M = mavlink
pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]
_HEARTBEAT_PERIOD_S = 0.25
_LOSS_S = 1.0  # COM_DL_LOSS_T in these tests: its least value, still four heartbeats
_FAIL_ACT_S = 1.0  # COM_FAIL_ACT_T: long enough to see the hold before the landing
_CANCEL_ACT_S = 2.0  # COM_FAIL_ACT_T where the link comes back before the landing


class _Gcs:
    """A ground station that sends its heartbeat while it waits, until told to go quiet."""

    def __init__(self, client: MavClient) -> None:
        self.client = client
        self.beating = True
        self.last_beat = 0.0
        self.sim_time_s = 0.0  # from ATTITUDE.time_boot_ms: the FC's sim clock

    def beat(self) -> None:
        if self.beating and time.monotonic() - self.last_beat >= _HEARTBEAT_PERIOD_S:
            self.client.send(
                M.MAVLink_heartbeat_message(M.MAV_TYPE_GCS, M.MAV_AUTOPILOT_INVALID, 0, 0, 0, 3)
            )
            self.last_beat = time.monotonic()

    def wait(self, match: Callable[[Any], bool], timeout_s: float, what: str) -> Any:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.beat()
            for msg in self.client.messages(0.05):
                if msg.get_type() == "ATTITUDE":
                    self.sim_time_s = msg.time_boot_ms / 1000.0
                if match(msg):
                    return msg
        raise TimeoutError(f"no {what} within {timeout_s} s")


def _set_int(client: MavClient, name: str, value: int) -> None:
    """PARAM_SET of an INT32 parameter (byte-wise in the float, as PX4) and check the echo."""
    wire = struct.unpack("<f", struct.pack("<i", value))[0]
    echo = client.set_param(name, wire, INT32)
    assert struct.unpack("<i", struct.pack("<f", echo.param_value))[0] == value


def _text(fragment: str) -> Callable[[Any], bool]:
    return lambda m: m.get_type() == "STATUSTEXT" and fragment in m.text


def _mode(mode: FlightMode) -> Callable[[Any], bool]:
    return lambda m: m.get_type() == "HEARTBEAT" and m.custom_mode == mode.custom_mode


@pytest.fixture
def flying():
    """Physics at --speed 0.5 + FC, a heartbeating GCS, the vehicle hovering at 1 m. Half speed
    is a ratio any host keeps (a slow one only lowers it), so sim and wall time stay apart."""
    client = MavClient()
    processes = SitlProcesses(
        ["--speed", "0.5"], ["--allocator", "fd", "--udp-out", f"127.0.0.1:{client.port}"]
    )
    processes.__enter__()
    try:
        client.wait_heartbeat(15)
        gcs = _Gcs(client)
        gcs.wait(lambda m: m.get_type() == "HOME_POSITION", 15, "HOME_POSITION")
        for name, value, kind in (
            ("COM_DL_LOSS_T", _LOSS_S, REAL32),
            ("COM_FAIL_ACT_T", _FAIL_ACT_S, REAL32),
        ):
            assert client.set_param(name, value, kind).param_value == pytest.approx(value)
        yield client, gcs
    finally:
        processes.stop()
        client.close()


def _take_off(client: MavClient, gcs: _Gcs) -> None:
    assert client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    # 1 m: the failsafes act on any height; the landing from there takes half the time.
    assert client.command(M.MAV_CMD_NAV_TAKEOFF, *[0] * 6, 1.0).result == M.MAV_RESULT_ACCEPTED
    gcs.wait(_text("Takeoff complete"), 20, "takeoff")


def test_gcs_loss_holds_then_lands_after_wall_seconds_not_sim_seconds(flying):
    client, gcs = flying
    _set_int(client, "NAV_DLL_ACT", 3)
    _take_off(client, gcs)
    gcs.wait(lambda m: m.get_type() == "ATTITUDE", 5, "ATTITUDE")
    gcs.beating = False
    quiet_wall, quiet_sim = gcs.last_beat, gcs.sim_time_s
    gcs.wait(_text("GCS link lost: holding, landing in 1 s"), 10, "the GCS-loss failsafe")
    lost_wall, lost_sim = time.monotonic() - quiet_wall, gcs.sim_time_s - quiet_sim
    assert _LOSS_S <= lost_wall < _LOSS_S + 0.5
    # At --speed 0.5 the sim clock lags the wall: a sim-time timeout would not have fired yet.
    assert lost_sim < 0.75 * lost_wall
    gcs.wait(_mode(FlightMode.LOITER), 2, "LOITER")
    gcs.wait(_text("Landing"), 3, "the landing")
    assert time.monotonic() - quiet_wall == pytest.approx(_LOSS_S + _FAIL_ACT_S, abs=0.5)
    gcs.wait(_text("Landed"), 20, "the touchdown")
    gcs.beating = True
    gcs.wait(_text("GCS link regained"), 3, "the link regained")


def test_gcs_back_before_the_landing_cancels_it_and_keeps_holding(flying):
    client, gcs = flying
    _set_int(client, "NAV_DLL_ACT", 3)
    echo = client.set_param("COM_FAIL_ACT_T", _CANCEL_ACT_S, REAL32).param_value
    assert echo == pytest.approx(_CANCEL_ACT_S)
    _take_off(client, gcs)
    gcs.beating = False
    lost = f"GCS link lost: holding, landing in {_CANCEL_ACT_S:g} s"
    gcs.wait(_text(lost), 10, "the GCS-loss failsafe")
    gcs.beating = True
    gcs.wait(_text("GCS link regained: holding, landing cancelled"), 3, "the link regained")
    heartbeat = gcs.wait(_mode(FlightMode.LOITER), 2, "LOITER")
    assert heartbeat.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED
    with pytest.raises(TimeoutError):
        gcs.wait(_text("Landing"), _CANCEL_ACT_S + 0.5, "no landing")


def test_offboard_loss_holds_within_com_of_loss_t_wall(flying):
    client, gcs = flying
    _set_int(client, "COM_OBL_ACT", 0)
    _take_off(client, gcs)
    level = [1.0, 0.0, 0.0, 0.0]
    for _ in range(3):
        client.send(M.MAVLink_set_attitude_target_message(0, 1, 1, 0b111, level, 0, 0, 0, 0.5))
        gcs.wait(lambda m: m.get_type() == "ATTITUDE", 1, "ATTITUDE")
    assert client.command(M.MAV_CMD_DO_SET_MODE, 1, 6, 0).result == M.MAV_RESULT_ACCEPTED
    stopped = time.monotonic()
    gcs.wait(_text("offboard setpoints lost: holding"), 3, "the offboard-loss failsafe")
    assert time.monotonic() - stopped < 0.5 + 0.4  # COM_OF_LOSS_T 0.5 s, wall
    gcs.wait(_mode(FlightMode.LOITER), 2, "LOITER")
