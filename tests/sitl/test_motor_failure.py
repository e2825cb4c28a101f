"""Motor-out flights: the harness, the physics and the processes agree with the static bound."""

import io
import math
import time

import numpy as np
import pytest

from firmware_model import KGF_N, AllocationInput, least_peak_unit_thrust_n, make_allocator
from firmware_model.rotation import euler_to_rot
from sitl.link import Endpoint, MavClient, mavlink
from sitl.physics import OctoPhysics
from sitl.physics.process import PhysicsConfig, PhysicsServer
from sitl.physics.sensors import SensorModel
from sitl.physics.world import load_world
from sitl.processes.launcher import SitlProcesses
from sitl.runs.motor_failure import (
    PITCH_DEG,
    fly_inprocess,
    fly_processes,
)

M = mavlink

pytestmark = pytest.mark.timeout(120)


def test_reference_flight_holds_the_20_degree_pitch_on_four_units(vehicle):
    result = fly_inprocess(vehicle, "mmx", None)
    assert result.held and not result.unit_out_flagged
    assert result.max_att_err_deg < 2.0 and result.altitude_loss_m < 0.05


def test_allocation_asked_at_the_failure_is_the_unique_three_unit_one(vehicle, eff):
    result = fly_inprocess(vehicle, "fd", 3)
    assert result.unit_out_flagged
    R = euler_to_rot(0.0, math.radians(PITCH_DEG), 0.0)
    weight = vehicle.body.mass_kg * R.T @ np.array([0.0, 0.0, -vehicle.body.gravity_mps2])
    static = make_allocator("fd", eff, vehicle).allocate(
        np.concatenate([weight, np.zeros(3)]),
        AllocationInput(
            0.0, np.zeros(4), np.zeros(4), vehicle.unit_limit_n, (True, False, True, True)
        ),
    )
    assert result.asked_unit_kgf == pytest.approx(static.thrust_n.max() / KGF_N, rel=0.03)


def test_no_allocator_holds_where_the_static_bound_exceeds_the_unit_limit(vehicle):
    feasible = min(least_peak_unit_thrust_n(vehicle, u) for u in range(4)) <= vehicle.unit_limit_n
    for allocator in ("fd", "ns", "mm", "mmx", "mn"):
        result = fly_inprocess(vehicle, allocator, 1)
        assert result.unit_out_flagged
        assert feasible or not result.held, allocator


@pytest.mark.processes
def test_motor_failure_through_the_processes_matches_the_in_process_flight(vehicle):
    inproc = fly_inprocess(vehicle, "mn", 3)
    through = fly_processes(vehicle, "mn", 3)
    assert through.unit_out_flagged
    assert through.held == inproc.held
    assert through.asked_unit_kgf == pytest.approx(inproc.asked_unit_kgf, rel=0.02)
    if inproc.lost_after_s is not None:
        assert through.lost_after_s == pytest.approx(inproc.lost_after_s, abs=0.02)
    assert through.altitude_loss_m == pytest.approx(inproc.altitude_loss_m, abs=0.2)


def _is_text(msg):
    return msg.get_type() == "STATUSTEXT"


def _text(fragment):
    return lambda m: m.get_type() == "STATUSTEXT" and fragment in m.text


@pytest.mark.processes
def test_inject_failure_reaches_the_physics_and_ok_restores_the_rotor(tmp_path):
    client = MavClient()
    fc_args = ["--allocator", "mn", "--udp-out", f"127.0.0.1:{client.port}"]
    try:
        with SitlProcesses(["--speed", "max"], fc_args, log_dir=tmp_path):
            client.wait(lambda m: m.get_type() == "HOME_POSITION", 15, "home")
            assert client.command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1).result == 0
            inject = (M.MAV_CMD_INJECT_FAILURE, M.FAILURE_UNIT_SYSTEM_MOTOR)
            assert client.command(*inject, M.FAILURE_TYPE_OFF, 3, keep=_is_text).result == 0
            client.wait(_text("motor 3 failed: unit 2 shut down"), 3, "the FC's report")
            assert client.command(*inject, M.FAILURE_TYPE_OK, 3, keep=_is_text).result == 0
            client.wait(_text("motor 3 restored: all units flying"), 3, "the restore")
            time.sleep(0.5)  # the physics logs each after the frame that carried it
    finally:
        client.close()
    log = (tmp_path / "sitl.log").read_text()
    assert "octo physics: motor 3 failed at t=" in log
    assert "octo physics: motor 3 restored at t=" in log


def test_physics_server_takes_motor_and_gps_failures_and_ignores_the_rest_quietly(vehicle):
    log = io.StringIO()
    server = PhysicsServer(PhysicsConfig(vehicle, Endpoint("tcpin", "127.0.0.1", 0)), log)
    try:
        physics = OctoPhysics(vehicle)
        sensors = SensorModel(load_world("calm"), vehicle, 0, 1.0 / vehicle.rates.control_hz)

        def command(*params):
            values = [*params, *[0.0] * (7 - len(params))]
            return M.MAVLink_command_long_message(0, 0, M.MAV_CMD_INJECT_FAILURE, 0, *values)

        motor = M.FAILURE_UNIT_SYSTEM_MOTOR
        gps = M.FAILURE_UNIT_SENSOR_GPS
        server._on_command(command(motor, M.FAILURE_TYPE_OFF, 5), physics, sensors)
        assert physics.failed_rotors == {4}
        for hostile in (math.nan, 2.5, 9.0, -1.0):
            server._on_command(command(motor, M.FAILURE_TYPE_OFF, hostile), physics, sensors)
        server._on_command(command(gps, M.FAILURE_TYPE_OFF, 2), physics, sensors)
        server._on_command(command(M.FAILURE_UNIT_SENSOR_MAG, M.FAILURE_TYPE_OFF), physics, sensors)
        assert physics.failed_rotors == {4} and not sensors.gps_failed
        assert server.ignored_commands == 6 and log.getvalue().count("ignored command") == 1
        server._on_command(command(motor, M.FAILURE_TYPE_OK, 0), physics, sensors)
        assert physics.failed_rotors == frozenset()
        server._on_command(command(gps, M.FAILURE_TYPE_OFF, 1), physics, sensors)
        assert sensors.gps_failed and "GPS failed at t=" in log.getvalue()
        assert all(sensors.measure(physics.truth()).gps is None for _ in range(100))
        server._on_command(command(gps, M.FAILURE_TYPE_OK, 0), physics, sensors)
        assert any(sensors.measure(physics.truth()).gps is not None for _ in range(100))
    finally:
        server.server.close()
