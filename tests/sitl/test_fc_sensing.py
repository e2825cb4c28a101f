"""The FC decodes the simulator's sensor messages into the estimator's frame, and decides
when its estimate is fit to fly on."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from firmware_model import EstimatorStatus
from sitl.fc.estimation.estimator import Readiness
from sitl.fc.estimation.sensing import SensorDecoder
from sitl.geo import GeoOrigin, isa_altitude_m, isa_pressure_hpa
from sitl.link import mavlink
from sitl.physics.hil import HIL_SENSOR_FIELDS

M = mavlink
ORIGIN = GeoOrigin(47.0, 8.0, 500.0)
_M_PER_DEG_LAT = 6_371_000.0 * math.pi / 180.0


def _sensor(time_us, pressure_hpa, fields=HIL_SENSOR_FIELDS):
    return M.MAVLink_hil_sensor_message(
        time_us, 0.1, -0.2, -9.8, 0.01, 0.02, -0.03, 0.2, 0.01, 0.4,
        pressure_hpa, 0.0, 0.0, 15.0, fields, 0,
    )  # fmt: skip


def _units(time_us):
    return M.MAVLink_octo_unit_sensor_message(time_us, [0.1, 0.2, 0.3, 0.4], [1.0, 2.0, 3.0, 4.0])


def _gps(north_m, alt_m, vn_mps):
    lat = ORIGIN.lat_deg + north_m / _M_PER_DEG_LAT
    return M.MAVLink_hil_gps_message(
        0, 3, round(lat * 1e7), round(ORIGIN.lon_deg * 1e7), round(alt_m * 1000.0),
        100, 100, 0, round(vn_mps * 100.0), 0, 0, 65535, 12, 0, 0,
    )  # fmt: skip


def test_a_frame_carries_every_sensor_of_its_hil_sensor():
    decoder = SensorDecoder(ORIGIN)
    decoder.on_gps(_gps(north_m=10.0, alt_m=ORIGIN.alt_m + 3.0, vn_mps=1.25))
    decoder.on_units(_units(4000))
    frame = decoder.frame(_sensor(4000, isa_pressure_hpa(ORIGIN.alt_m + 2.0)))
    assert frame is not None and frame.time_s == pytest.approx(0.004)
    np.testing.assert_allclose(frame.imu.accel_body_mps2, [0.1, -0.2, -9.8], rtol=1e-6)
    np.testing.assert_allclose(frame.imu.gyro_body_rps, [0.01, 0.02, -0.03], rtol=1e-6)
    np.testing.assert_allclose(frame.mag.field_body_gauss, [0.2, 0.01, 0.4], rtol=1e-6)
    assert frame.baro.height_m == pytest.approx(2.0, abs=0.01)  # float32 pressure: ~1 cm
    np.testing.assert_allclose(frame.gps.pos_ned_m, [10.0, 0.0, -3.0], atol=0.01)
    np.testing.assert_allclose(frame.gps.vel_ned_mps, [1.25, 0.0, 0.0])
    np.testing.assert_allclose(frame.units.tilt_rad, [0.1, 0.2, 0.3, 0.4], rtol=1e-6)
    # GPS belongs to the frame it came in: the next one has none.
    decoder.on_units(_units(8000))
    assert decoder.frame(_sensor(8000, 1000.0)).gps is None


def test_a_frame_without_its_unit_sample_or_with_sensors_not_updated():
    decoder = SensorDecoder(ORIGIN)
    assert decoder.frame(_sensor(4000, 1000.0)) is None  # no OCTO_UNIT_SENSOR yet
    decoder.on_units(_units(4000))
    assert decoder.frame(_sensor(8000, 1000.0)) is None  # one of another frame
    decoder.on_units(_units(8000))
    frame = decoder.frame(_sensor(8000, 1000.0, fields=0b111111))  # accel and gyro only
    assert frame is not None and frame.mag is None and frame.baro is None


def test_isa_altitude_inverts_pressure():
    for alt_m in (-100.0, 0.0, 488.0, 3000.0):
        assert isa_altitude_m(isa_pressure_hpa(alt_m)) == pytest.approx(alt_m, abs=1e-6)
    assert isa_pressure_hpa(0.0) == pytest.approx(1013.25)
    assert isa_pressure_hpa(1000.0) == pytest.approx(898.75, abs=0.05)  # ISA table


def _status(aligned=True, gps_age_s=0.1):
    fields = {f.name: 0 for f in dataclasses.fields(EstimatorStatus)}
    return EstimatorStatus(**{**fields, "aligned": aligned, "gps_fusion_age_s": gps_age_s,
                              "dead_reckoning": False})  # fmt: skip


def test_ready_only_after_unbroken_gps_aiding_for_the_required_time():
    readiness = Readiness(required_s=2.0)
    assert not readiness.update(0.0, _status(aligned=False))
    assert not readiness.update(1.0, _status())  # aiding starts here
    assert not readiness.update(2.9, _status())
    assert readiness.update(3.0, _status())
    assert not readiness.update(3.1, _status(gps_age_s=2.0))  # an outage starts it again
    assert not readiness.update(4.0, _status())
    assert readiness.update(6.0, _status())
