"""A measured frame on the wire: OCTO_UNIT_SENSOR, HIL_GPS and HIL_SENSOR carry the SensorFrame."""

import numpy as np
import pytest

from sitl.geo import DEFAULT_HOME, isa_pressure_hpa
from sitl.link import Codec
from sitl.physics import OctoPhysics, load_world
from sitl.physics.hil import HIL_SENSOR_FIELDS, HilEncoder
from sitl.physics.sensors import SensorModel


def test_a_calm_frame_decodes_to_its_measurements(vehicle):
    world = load_world("calm")
    physics = OctoPhysics(vehicle, seed=7, world=world)
    physics.reset_hover(np.array([1.0, 2.0, -3.0]))
    sensors = SensorModel(world, vehicle, 7, 1.0 / vehicle.rates.control_hz)
    values = sensors.sample(physics)
    truth, measured = values.truth(), values.measured()
    outgoing = HilEncoder(DEFAULT_HOME, vehicle.body.gravity_mps2).messages(values)
    sender, receiver = Codec(1, 51), Codec(1, 1)
    decoded = receiver.parse(b"".join(sender.encode(cls, args) for cls, args in outgoing))
    by_type = {m.get_type(): m for m in decoded}
    assert [m.get_type() for m in decoded][-1] == "HIL_SENSOR"
    unit = by_type["OCTO_UNIT_SENSOR"]
    np.testing.assert_allclose(unit.tilt, measured.units.tilt_rad, atol=1e-6)
    np.testing.assert_allclose(unit.unit_rate, measured.units.rate_rps, atol=1e-6)
    assert not np.allclose(unit.tilt, truth.tilt_rad, atol=1e-4)  # the noise is on the wire
    sensor = by_type["HIL_SENSOR"]
    assert sensor.fields_updated == HIL_SENSOR_FIELDS
    accel = [sensor.xacc, sensor.yacc, sensor.zacc]
    np.testing.assert_allclose(accel, measured.imu.accel_body_mps2, atol=1e-5)
    assert sensor.pressure_alt == pytest.approx(DEFAULT_HOME.alt_m + measured.baro.height_m)
    assert sensor.abs_pressure == pytest.approx(isa_pressure_hpa(sensor.pressure_alt), rel=1e-6)
    gps = by_type["HIL_GPS"]
    north, east, down = DEFAULT_HOME.to_local(gps.lat / 1e7, gps.lon / 1e7, gps.alt / 1000.0)
    np.testing.assert_allclose([north, east, down], measured.gps.pos_ned_m, atol=0.02)
    assert gps.vn == round(measured.gps.vel_ned_mps[0] * 100.0)
