"""The FC as a MAVLink vehicle, through the real processes on loopback (ephemeral ports)."""

from __future__ import annotations

import math
import time

import pytest

from sitl.fc.param_table import param_table
from sitl.fc.params import INT32, REAL32, encode_value
from sitl.geo import DEFAULT_HOME
from sitl.link import MavClient, mavlink
from sitl.processes.launcher import SitlProcesses

M = mavlink
pytestmark = [
    pytest.mark.processes,
    pytest.mark.timeout(120),
    pytest.mark.xdist_group("test_mavlink_fc"),
]


def _is(name):
    return lambda m: m.get_type() == name


def _start(client: MavClient, *fc_args: str, speed: str = "4") -> SitlProcesses:
    processes = SitlProcesses(
        ["--speed", speed], ["--allocator", "fd", "--udp-out", f"127.0.0.1:{client.port}", *fc_args]
    )
    processes.__enter__()
    try:
        client.wait_heartbeat(15)
        client.wait(_is("HOME_POSITION"), 15, "HOME_POSITION")
    except BaseException:
        processes.stop()
        raise
    return processes


@pytest.fixture(scope="module")
def vehicle_link():
    """One physics + FC pair for the read-mostly tests of this module."""
    client = MavClient()
    processes = _start(client)
    yield client, processes
    processes.stop()
    client.close()


@pytest.fixture
def fresh_link():
    client = MavClient()
    processes = _start(client)
    yield client, processes
    processes.stop()
    client.close()


def test_heartbeat_is_a_px4_octorotor_component_1(vehicle_link):
    client, _ = vehicle_link
    hb = client.wait_heartbeat()
    assert hb.type == M.MAV_TYPE_OCTOROTOR and hb.autopilot == M.MAV_AUTOPILOT_PX4
    assert hb.get_srcSystem() == 1 and hb.get_srcComponent() == 1
    assert hb.custom_mode == 3 << 16  # POSCTL in PX4's encoding
    assert hb.get_msgbuf()[0] == 0xFD  # MAVLink 2


def test_param_list_is_complete_and_indexed(vehicle_link, vehicle):
    client, _ = vehicle_link
    client.send(M.MAVLink_param_request_list_message(1, 1))
    seen = {}
    for msg in client.messages(5.0):
        if msg.get_type() == "PARAM_VALUE":
            seen[msg.param_index] = msg
            if len(seen) == msg.param_count:
                break
    names = [s.name for s in param_table(vehicle)]
    assert sorted(seen) == list(range(len(names)))
    assert [seen[i].param_id for i in range(len(names))] == names
    assert seen[names.index("CA_METHOD")].param_type == INT32


def test_param_read_by_name_and_by_index(vehicle_link):
    client, _ = vehicle_link
    client.send(M.MAVLink_param_request_read_message(1, 1, b"MOT_CAP_KGF", -1))
    by_name = client.wait(_is("PARAM_VALUE"), 3, "PARAM_VALUE")
    client.send(M.MAVLink_param_request_read_message(1, 1, b"", by_name.param_index))
    by_index = client.wait(_is("PARAM_VALUE"), 3, "PARAM_VALUE")
    assert by_name.param_id == by_index.param_id == "MOT_CAP_KGF"


def test_param_set_is_echoed_and_a_refused_value_is_explained(vehicle_link, vehicle):
    client, _ = vehicle_link
    echo = client.set_param("MPC_TKO_SPEED", 1.5, REAL32)
    assert echo.param_value == pytest.approx(1.5) and echo.param_type == REAL32
    echo = client.set_param("MPC_TKO_SPEED", 99.0, REAL32)
    assert echo.param_value == pytest.approx(1.5)
    assert any("outside" in text for text in client.statustext)
    ca_spec = next(s for s in param_table(vehicle) if s.name == "CA_METHOD")
    echo = client.set_param("CA_METHOD", encode_value(ca_spec, 99), INT32)
    assert echo.param_value == encode_value(ca_spec, 0)


def test_unknown_commands_are_unsupported_and_bad_ones_denied_with_a_reason(vehicle_link):
    client, _ = vehicle_link
    assert client.command(M.MAV_CMD_DO_SET_ROI_NONE).result == M.MAV_RESULT_UNSUPPORTED
    client.statustext.clear()
    ack = client.command(M.MAV_CMD_USER_1, 7, 10, 1, 1, 1)
    assert ack.result == M.MAV_RESULT_DENIED
    client.wait(_is("STATUSTEXT"), 2, "STATUSTEXT")
    assert any("axis" in text for text in client.statustext)
    ack = client.command(M.MAV_CMD_USER_1, 1, 120, 1, 1, 1)
    assert ack.result == M.MAV_RESULT_DENIED


def test_autopilot_version_capabilities_and_request_message(vehicle_link):
    client, _ = vehicle_link
    ack = client.command(M.MAV_CMD_REQUEST_MESSAGE, M.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
    assert ack.result == M.MAV_RESULT_ACCEPTED
    version = client.wait(_is("AUTOPILOT_VERSION"), 2, "AUTOPILOT_VERSION")
    caps = version.capabilities
    assert caps & M.MAV_PROTOCOL_CAPABILITY_MAVLINK2
    assert caps & M.MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET
    assert caps & M.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
    assert caps & M.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE
    assert not caps & M.MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_C_CAST


def test_message_interval_changes_a_stream_rate(vehicle_link):
    client, _ = vehicle_link
    attitude = M.MAVLINK_MSG_ID_ATTITUDE
    assert client.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, attitude, 200_000).result == 0
    time.sleep(0.3)
    count = sum(1 for m in client.messages(2.0) if m.get_type() == "ATTITUDE")
    assert 6 <= count <= 14  # 5 Hz for 2 s, give or take a loaded runner
    assert client.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, attitude, 0).result == 0
    unknown = client.command(M.MAV_CMD_SET_MESSAGE_INTERVAL, 9999, 1000)
    assert unknown.result == M.MAV_RESULT_DENIED


def _waypoint(seq: int, north_m: float, height_m: float) -> object:
    lat, lon, _ = DEFAULT_HOME.to_global(north_m, 0.0, 0.0)
    return M.MAVLink_mission_item_int_message(
        1, 1, seq, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, M.MAV_CMD_NAV_WAYPOINT, 0, 1,
        0.5, 0.3, 0.0, math.nan, round(lat * 1e7), round(lon * 1e7), height_m,
    )  # fmt: skip


def test_a_mission_uploads_downloads_and_clears(vehicle_link):
    client, _ = vehicle_link
    client.send(M.MAVLink_mission_request_list_message(1, 1, M.MAV_MISSION_TYPE_FENCE))
    count = client.wait(_is("MISSION_COUNT"), 2, "MISSION_COUNT")
    assert count.count == 0 and count.mission_type == M.MAV_MISSION_TYPE_FENCE
    items = [_waypoint(0, 2.0, 3.0), _waypoint(1, 4.0, 3.5)]
    client.send(M.MAVLink_mission_count_message(1, 1, len(items), M.MAV_MISSION_TYPE_MISSION))
    for item in items:
        request = client.wait(_is("MISSION_REQUEST_INT"), 2, "MISSION_REQUEST_INT")
        assert request.seq == item.seq
        client.send(item)
    ack = client.wait(_is("MISSION_ACK"), 2, "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_ACCEPTED
    current = client.wait(lambda m: _is("MISSION_CURRENT")(m) and m.total == 2, 3, "current")
    assert (current.seq, current.mission_state) == (0, M.MISSION_STATE_NOT_STARTED)
    client.send(M.MAVLink_mission_request_list_message(1, 1, M.MAV_MISSION_TYPE_MISSION))
    assert client.wait(_is("MISSION_COUNT"), 2, "MISSION_COUNT").count == 2
    for sent in items:
        client.send(M.MAVLink_mission_request_int_message(1, 1, sent.seq, 0))
        got = client.wait(_is("MISSION_ITEM_INT"), 2, "MISSION_ITEM_INT")
        assert (got.seq, got.command, got.x, got.y, got.z) == (
            sent.seq, sent.command, sent.x, sent.y, pytest.approx(sent.z)
        )  # fmt: skip
    client.send(M.MAVLink_mission_clear_all_message(1, 1, M.MAV_MISSION_TYPE_MISSION))
    assert client.wait(_is("MISSION_ACK"), 2, "MISSION_ACK").type == M.MAV_MISSION_ACCEPTED
    client.send(M.MAVLink_mission_request_list_message(1, 1, M.MAV_MISSION_TYPE_MISSION))
    assert client.wait(_is("MISSION_COUNT"), 2, "MISSION_COUNT").count == 0


def test_a_mission_item_the_fc_cannot_fly_is_refused_with_why(vehicle_link):
    client, _ = vehicle_link
    client.statustext.clear()
    client.send(M.MAVLink_mission_count_message(1, 1, 1, M.MAV_MISSION_TYPE_MISSION))
    client.wait(_is("MISSION_REQUEST_INT"), 2, "MISSION_REQUEST_INT")
    orbit = M.MAVLink_mission_item_int_message(
        1, 1, 0, M.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT, M.MAV_CMD_DO_ORBIT, 0, 1,
        5.0, 1.0, 0.0, 0.0, 0, 0, 3.0,
    )  # fmt: skip
    client.send(orbit)
    ack = client.wait(_is("MISSION_ACK"), 2, "MISSION_ACK")
    assert ack.type == M.MAV_MISSION_UNSUPPORTED
    assert any("command 34 unsupported" in text for text in client.statustext)  # ahead of the ACK


def test_timesync_request_is_answered(vehicle_link):
    client, _ = vehicle_link
    client.send(M.MAVLink_timesync_message(0, 123456789))
    reply = client.wait(lambda m: m.get_type() == "TIMESYNC" and m.tc1 != 0, 2, "TIMESYNC")
    assert reply.ts1 == 123456789


def test_malformed_mavlink_is_dropped_and_counted(vehicle_link):
    client, _ = vehicle_link
    assert client.vehicle is not None
    for _ in range(5):
        client.sock.sendto(b"\xfd\x09\x00\x00\x07garbage-not-a-frame", client.vehicle)
    status = client.wait(lambda m: m.get_type() == "SYS_STATUS" and m.errors_comm > 0, 3, "errors")
    assert status.errors_comm >= 1
    assert client.command(M.MAV_CMD_DO_SET_ROI_NONE).result == M.MAV_RESULT_UNSUPPORTED


def test_sys_status_says_healthy_and_armable(vehicle_link):
    client, _ = vehicle_link
    status = client.wait(_is("SYS_STATUS"), 3, "SYS_STATUS")
    prearm = M.MAV_SYS_STATUS_PREARM_CHECK
    gyro = M.MAV_SYS_STATUS_SENSOR_3D_GYRO
    assert status.onboard_control_sensors_present & prearm
    assert status.onboard_control_sensors_health & prearm
    assert status.onboard_control_sensors_health & gyro


def test_arm_take_off_profile_and_land(fresh_link):
    client, _ = fresh_link
    assert client.command(M.MAV_CMD_USER_1, 1, 10, 0.5, 0.5, 0.5).result == M.MAV_RESULT_DENIED
    assert client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    assert client.command(M.MAV_CMD_NAV_TAKEOFF, *[0] * 6, 2.0).result == M.MAV_RESULT_ACCEPTED
    client.wait(lambda m: m.get_type() == "LOCAL_POSITION_NED" and m.z < -1.9, 20, "reaching 2 m")
    ack = client.command(M.MAV_CMD_USER_1, 1, 15, 1.0, 1.0, 1.0)
    assert ack.result == M.MAV_RESULT_IN_PROGRESS
    max_pitch = 0.0
    final = None
    for msg in client.messages(20.0):
        if msg.get_type() == "ATTITUDE":
            max_pitch = max(max_pitch, msg.pitch)
        is_profile_ack = msg.get_type() == "COMMAND_ACK" and msg.command == M.MAV_CMD_USER_1
        if is_profile_ack and msg.result != M.MAV_RESULT_IN_PROGRESS:
            final = msg
            break
    assert final is not None and final.result == M.MAV_RESULT_ACCEPTED
    assert max_pitch == pytest.approx(0.2618, abs=0.03)
    assert any("hold" in text for text in client.statustext)
    assert client.command(M.MAV_CMD_NAV_LAND).result == M.MAV_RESULT_ACCEPTED
    client.wait(
        lambda m: (
            m.get_type() == "HEARTBEAT"
            and m.get_srcComponent() == 1
            and not m.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED
        ),
        30,
        "disarm after landing",
    )


def test_killing_physics_is_reported_within_a_second_and_a_new_run_resumes(fresh_link):
    client, processes = fresh_link
    assert client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    client.statustext.clear()
    killed = time.monotonic()
    processes.kill("physics")
    client.wait(
        lambda m: m.get_type() == "STATUSTEXT" and "simulator lost" in m.text, 2, "failsafe"
    )
    assert time.monotonic() - killed < 1.0
    hb = client.wait_heartbeat()
    assert hb.system_status == M.MAV_STATE_CRITICAL
    assert not hb.base_mode & M.MAV_MODE_FLAG_SAFETY_ARMED
    processes.start_physics()
    client.wait(
        lambda m: m.get_type() == "STATUSTEXT" and "Simulator connected" in m.text, 5, "new run"
    )
    client.wait(_is("HOME_POSITION"), 10, "HOME_POSITION")
    assert processes.procs["fc"].poll() is None
    assert client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED


def test_failure_injection_is_accepted_for_motors_and_the_gps_only(fresh_link):
    client, _ = fresh_link
    inject = M.MAV_CMD_INJECT_FAILURE
    motor = M.FAILURE_UNIT_SYSTEM_MOTOR
    assert client.command(inject, motor, M.FAILURE_TYPE_OFF, 3).result == M.MAV_RESULT_ACCEPTED
    assert client.command(inject, motor, M.FAILURE_TYPE_OFF, 12).result == M.MAV_RESULT_DENIED
    gps = M.FAILURE_UNIT_SENSOR_GPS
    assert client.command(inject, gps, M.FAILURE_TYPE_OFF, 2).result == M.MAV_RESULT_DENIED
    assert client.command(inject, gps, M.FAILURE_TYPE_OFF, 1).result == M.MAV_RESULT_ACCEPTED
    assert client.command(inject, gps, M.FAILURE_TYPE_OK, 0).result == M.MAV_RESULT_ACCEPTED
    mag = M.FAILURE_UNIT_SENSOR_MAG
    assert client.command(inject, mag, M.FAILURE_TYPE_OFF, 0).result == M.MAV_RESULT_UNSUPPORTED
    stuck = M.FAILURE_TYPE_STUCK
    assert client.command(inject, gps, stuck, 0).result == M.MAV_RESULT_UNSUPPORTED


def test_offboard_setpoint_loss_falls_back_to_position_hold(fresh_link):
    client, _ = fresh_link
    assert client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == M.MAV_RESULT_ACCEPTED
    assert client.command(M.MAV_CMD_NAV_TAKEOFF, *[0] * 6, 2.0).result == M.MAV_RESULT_ACCEPTED
    client.wait(lambda m: m.get_type() == "LOCAL_POSITION_NED" and m.z < -1.9, 20, "2 m")
    refused = client.command(M.MAV_CMD_DO_SET_MODE, 1, 6, 0)
    assert refused.result == M.MAV_RESULT_DENIED  # no setpoints yet
    level = [1.0, 0.0, 0.0, 0.0]
    for _ in range(3):
        client.send(M.MAVLink_set_attitude_target_message(0, 1, 1, 0b111, level, 0, 0, 0, 0.5))
        time.sleep(0.1)
    assert client.command(M.MAV_CMD_DO_SET_MODE, 1, 6, 0).result == M.MAV_RESULT_ACCEPTED
    stopped = time.monotonic()
    client.wait(
        lambda m: m.get_type() == "STATUSTEXT" and "offboard setpoints lost" in m.text,
        3,
        "the offboard-loss failsafe",
    )
    assert time.monotonic() - stopped < 1.5
    loiter = 4 << 16 | 3 << 24
    client.wait(lambda m: m.get_type() == "HEARTBEAT" and m.custom_mode == loiter, 3, "LOITER")
