"""Hostile sensor messages from the simulator link at the FC's own estimator, in process.

What `octo fc` does with each frame's HIL_GPS, OCTO_UNIT_SENSOR and HIL_SENSOR when EKF_TYPE is
ekf: decode them into a SensorFrame and update the estimator. Whatever the values, it never
raises, every estimate it returns (the hostile frame's own and each after it) is finite, and
the faulty samples are counted.
"""

from __future__ import annotations

import io
from dataclasses import fields

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from firmware_model import VehicleEstimate
from sitl.fc.estimation.estimator import FcEstimation
from sitl.fc.param_table import param_table
from sitl.fc.params import ParamStore
from sitl.fc.topics.reporter import Reporter
from sitl.geo import DEFAULT_HOME, isa_pressure_hpa
from sitl.link import mavlink

from .budget import examples, survived, thrown
from .strategies import hostile_floats

M = mavlink
_STEP_US = 4000


class _Quiet(Reporter):
    def __init__(self) -> None:
        self.log = io.StringIO()

    def say(self, severity: int, text: str) -> None:
        self.log.write(text + "\n")

    def ack(self, command: int, result: int, progress: int = 0) -> None:
        pass


def _sensor(time_us: int, values: list[float]) -> object:
    """HIL_SENSOR with accel, gyro, mag (9 values) and abs pressure (the 10th)."""
    return M.MAVLink_hil_sensor_message(time_us, *values, 0.0, 0.0, 15.0, 0x1BFF, 0)


_STILL = [0.0, 0.0, -9.80665, 0.0, 0.0, 0.0, 0.216, 0.015, 0.428]
_PRESSURE_2M = isa_pressure_hpa(DEFAULT_HOME.alt_m + 2.0)
_HOME_E7 = round(DEFAULT_HOME.lat_deg * 1e7), round(DEFAULT_HOME.lon_deg * 1e7)
_ALT_2M_MM = round(DEFAULT_HOME.alt_m * 1000) + 2000


def _gps(time_us: int, lat: int, lon: int, alt: int, vel: list[int]) -> object:
    return M.MAVLink_hil_gps_message(time_us, 3, lat, lon, alt, 100, 100, 0, *vel, 65535, 12, 0, 0)


def _units(time_us: int, tilt: list[float], rate: list[float]) -> object:
    return M.MAVLink_octo_unit_sensor_message(time_us, tilt, rate)


def _assert_finite(estimate: VehicleEstimate | None) -> None:
    """A complete frame always gives an estimate, and every number in it is finite (checked
    field by field, not through the estimate's own `finite`)."""
    assert estimate is not None
    for name in (f.name for f in fields(estimate)):
        assert np.all(np.isfinite(getattr(estimate, name))), (name, getattr(estimate, name))


def _good_frames(estimation: FcEstimation, start_us: int, count: int) -> int:
    """A still vehicle 2 m up at home, GPS at 10 Hz, every estimate finite; returns the next
    frame's time."""
    time_us = start_us
    for k in range(count):
        if k % 25 == 0:
            estimation.decoder.on_gps(_gps(time_us, *_HOME_E7, _ALT_2M_MM, [0, 0, 0]))
        estimation.decoder.on_units(_units(time_us, [0.0] * 4, [0.0] * 4))
        _assert_finite(estimation.update(_sensor(time_us, [*_STILL, _PRESSURE_2M])))
        estimation.tell_changes()  # the status and its STATUSTEXT, as the FC after its reply
        time_us += _STEP_US
    return time_us


_int32 = st.integers(-(2**31), 2**31 - 1)
_int16 = st.integers(-(2**15), 2**15 - 1)


@settings(max_examples=examples(100))
@given(
    st.lists(hostile_floats(), min_size=10, max_size=10),
    st.lists(hostile_floats(), min_size=8, max_size=8),
    st.tuples(_int32, _int32, _int32, st.lists(_int16, min_size=3, max_size=3)),
)
def test_hostile_sensor_samples_never_raise_and_the_estimate_stays_finite(
    vehicle, sensor_values, unit_values, gps_values
):
    thrown("fc-sensors", 3)
    params = ParamStore(param_table(vehicle), lambda _spec, _value: None)
    estimation = FcEstimation(vehicle, params, _Quiet(), DEFAULT_HOME)
    time_us = _good_frames(estimation, 0, 100)
    lat, lon, alt, vel = gps_values
    estimation.decoder.on_gps(_gps(time_us, lat, lon, alt, vel))
    estimation.decoder.on_units(_units(time_us, unit_values[:4], unit_values[4:]))
    _assert_finite(estimation.update(_sensor(time_us, sensor_values)))  # the hostile frame's own
    estimation.tell_changes()
    _good_frames(estimation, time_us + _STEP_US, 6)  # and each one after it
    survived("fc-sensors", 3)
