"""The sensor model: noise statistics match the world's parameters; ideal measures the truth."""

import dataclasses
import math

import numpy as np
import pytest

from firmware_model.rotation import quat_to_rot
from sitl.physics import OctoPhysics, PhysicsTruth, load_world
from sitl.physics.sensors import SensorModel

DT_S = 0.004  # the vehicle's 250 Hz control rate
CALM = load_world("calm")
IDEAL = load_world("ideal")


def _truth(time_s=0.0, pos=(0.0, 0.0, -2.0), vel=(0.0, 0.0, 0.0)):
    """A vehicle held level at a point: every sensor's error shows on a constant."""
    zeros4 = np.zeros(4)
    return PhysicsTruth(
        time_s=time_s,
        pos_ned_m=np.array(pos),
        vel_ned_mps=np.array(vel),
        q_wb=np.array([1.0, 0.0, 0.0, 0.0]),
        rates_body_rps=np.zeros(3),
        tilt_rad=zeros4,
        tilt_rate_rps=zeros4,
        unit_rate_rps=zeros4,
        motor_thrust_n=np.zeros(8),
        unit_thrust_n=zeros4,
        specific_force_body_mps2=np.array([0.0, 0.0, -9.80665]),
        wind_ned_mps=np.zeros(3),
    )


def _only(section, **values):
    """The ideal world with one section's values replaced."""
    return dataclasses.replace(
        IDEAL, **{section: dataclasses.replace(getattr(IDEAL, section), **values)}
    )


def _series(world, vehicle, frames, seed=0, truth_at=None):
    sensors = SensorModel(world, vehicle, seed, DT_S)
    return [sensors.measure(truth_at(k) if truth_at else _truth(k * DT_S)) for k in range(frames)]


def test_gyro_white_noise_variance_is_density_squared_times_rate(vehicle):
    density = CALM.imu.gyro_noise_density_rps_rthz
    frames = _series(_only("imu", gyro_noise_density_rps_rthz=density), vehicle, 20000)
    gyro = np.array([f.imu.gyro_body_rps for f in frames])
    assert gyro.var(axis=0) == pytest.approx([density**2 / DT_S] * 3, rel=0.04)


def test_accel_white_noise_variance_is_density_squared_times_rate(vehicle):
    density = CALM.imu.accel_noise_density_mps2_rthz
    frames = _series(_only("imu", accel_noise_density_mps2_rthz=density), vehicle, 20000)
    accel = np.array([f.imu.accel_body_mps2 for f in frames]) - [0.0, 0.0, -9.80665]
    assert accel.var(axis=0) == pytest.approx([density**2 / DT_S] * 3, rel=0.04)


def test_gyro_allan_deviation_at_one_second_is_its_noise_density(vehicle):
    """The calm gyro (white + bias walk + turn-on bias): ADEV(1 s) ≈ σ_d, as datasheets read it."""
    per_second = round(1.0 / DT_S)
    frames = _series(CALM, vehicle, per_second * 300)
    gyro = np.array([f.imu.gyro_body_rps for f in frames])
    means = gyro.reshape(300, per_second, 3).mean(axis=1)
    adev = np.sqrt(0.5 * np.mean(np.diff(means, axis=0) ** 2, axis=0))
    assert adev == pytest.approx([CALM.imu.gyro_noise_density_rps_rthz] * 3, rel=0.12)


def test_accel_bias_random_walk_grows_as_its_density_times_root_time(vehicle):
    walk = CALM.imu.accel_bias_walk_mps3_rthz
    world = _only("imu", accel_bias_walk_mps3_rthz=walk, accel_bias_tau_s=1e9)
    frames = _series(world, vehicle, 250 * 800)
    bias = np.array([f.imu.accel_body_mps2 for f in frames])[::250]  # one a second
    steps = np.diff(bias, axis=0)
    assert steps.var(axis=0) == pytest.approx([walk**2 * 1.0] * 3, rel=0.12)


def test_turn_on_biases_are_gaussian_with_the_worlds_sigma(vehicle):
    sigma = CALM.imu.gyro_turn_on_bias_sigma_rps
    world = _only("imu", gyro_turn_on_bias_sigma_rps=sigma)
    first = np.array([_series(world, vehicle, 1, seed)[0].imu.gyro_body_rps for seed in range(400)])
    assert first.std() == pytest.approx(sigma, rel=0.1)
    assert abs(first.mean()) < 4.0 * sigma / math.sqrt(first.size)


def test_magnetometer_reads_the_field_in_body_axes_with_its_noise(vehicle):
    density = CALM.mag.noise_density_gauss_rthz
    frames = _series(_only("mag", noise_density_gauss_rthz=density), vehicle, 20000)
    field = np.array([f.mag.field_body_gauss for f in frames])
    assert field.mean(axis=0) == pytest.approx(CALM.mag.field_ned_gauss, abs=3e-4)
    assert field.var(axis=0) == pytest.approx([density**2 / DT_S] * 3, rel=0.04)


def test_barometer_height_has_its_white_noise_and_a_slow_drift(vehicle):
    frames = _series(_only("baro", noise_m=CALM.baro.noise_m), vehicle, 20000)
    height = np.array([f.baro.height_m for f in frames])
    assert height.mean() == pytest.approx(2.0, abs=0.01)
    assert height.std() == pytest.approx(CALM.baro.noise_m, rel=0.03)
    drift = CALM.baro.drift_walk_mps_rthz
    frames = _series(_only("baro", drift_walk_mps_rthz=drift), vehicle, 250 * 400)
    height = np.array([f.baro.height_m for f in frames])[::250]
    assert np.diff(height).std() == pytest.approx(drift, rel=0.12)  # per second


def test_gps_comes_at_its_rate_with_its_latency_and_noise(vehicle):
    world = dataclasses.replace(CALM, gps=dataclasses.replace(CALM.gps, walk_tau_s=1e9))
    sensors = SensorModel(world, vehicle, 0, DT_S)
    fixes = []
    for k in range(250 * 200):
        t = k * DT_S
        frame = sensors.measure(_truth(t, pos=(t, 0.0, -2.0), vel=(1.0, 0.0, 0.0)))
        if frame.gps is not None:
            fixes.append((t, frame.gps))
    assert sensors.gps_every == 25 and len(fixes) == 2000  # 10 Hz
    latency = round(world.gps.latency_s / DT_S) * DT_S  # whole frames: 112 ms at 250 Hz
    late = [(t, g) for t, g in fixes if t > 1.0]
    error = np.array([g.pos_ned_m - [t - latency, 0.0, -2.0] for t, g in late])
    assert np.abs(error.mean(axis=0)).max() < 0.05
    white = np.diff(error, axis=0)  # 0.1 s apart: the white part dominates, walk adds ≈ 1 %
    expected = [world.gps.horizontal_noise_m] * 2 + [world.gps.vertical_noise_m]
    assert white.std(axis=0) / math.sqrt(2.0) == pytest.approx(expected, rel=0.08)
    vel = np.array([g.vel_ned_mps for _, g in late]) - [1.0, 0.0, 0.0]
    expected = [world.gps.horizontal_vel_noise_mps] * 2 + [world.gps.vertical_vel_noise_mps]
    assert vel.std(axis=0) == pytest.approx(expected, rel=0.08)
    assert all(g.fix_type == 3 for _, g in fixes)


def test_unit_sensors_lag_one_step_with_their_noise_and_bias(vehicle):
    def truth_at(k):
        truth = _truth(k * DT_S)
        return dataclasses.replace(truth, tilt_rad=np.full(4, 0.01 * k))

    frames = _series(CALM, vehicle, 5000, truth_at=truth_at)
    tilt = np.array([f.units.tilt_rad for f in frames])
    error = tilt[1:] - 0.01 * np.arange(4999)[:, None]  # one frame late
    assert error.std(axis=0) == pytest.approx([math.radians(0.5)] * 4, rel=0.06)
    bias = error.mean(axis=0)
    assert np.all(np.abs(bias) < math.radians(2.5)) and np.ptp(bias) > 1e-3  # per unit
    rate = np.array([f.units.rate_rps for f in frames])
    density = CALM.unit_sensor.gyro_noise_density_rps_rthz
    assert rate.var(axis=0) == pytest.approx([density**2 / DT_S] * 4, rel=0.1)


def test_ideal_measures_exactly_the_truth(vehicle):
    physics = OctoPhysics(vehicle, seed=4)
    physics.reset_hover(np.array([1.0, -2.0, -3.0]), 0.1, 0.1)
    sensors = SensorModel(IDEAL, vehicle, 4, DT_S)
    for k in range(60):
        truth = physics.truth()
        frame = sensors.measure(truth)
        assert np.array_equal(frame.imu.accel_body_mps2, truth.specific_force_body_mps2)
        assert np.array_equal(frame.imu.gyro_body_rps, truth.rates_body_rps)
        assert np.array_equal(frame.units.tilt_rad, truth.tilt_rad)
        assert np.array_equal(frame.units.rate_rps, truth.unit_rate_rps)
        assert frame.baro.height_m == -truth.pos_ned_m[2]
        field = quat_to_rot(truth.q_wb).T @ np.array(IDEAL.mag.field_ned_gauss)
        np.testing.assert_allclose(frame.mag.field_body_gauss, field, rtol=0, atol=1e-15)
        assert (frame.gps is not None) == (k % 25 == 0)
        if frame.gps is not None:
            assert np.array_equal(frame.gps.pos_ned_m, truth.pos_ned_m)
            assert np.array_equal(frame.gps.vel_ned_mps, truth.vel_ned_mps)
        physics.advance(physics.hover_throttle(), 4)


def test_the_same_seed_measures_the_same_and_another_seed_not(vehicle):
    a, b, c = (_series(CALM, vehicle, 30, seed)[-1] for seed in (1, 1, 2))
    assert np.array_equal(a.imu.gyro_body_rps, b.imu.gyro_body_rps)
    assert not np.array_equal(a.imu.gyro_body_rps, c.imu.gyro_body_rps)
