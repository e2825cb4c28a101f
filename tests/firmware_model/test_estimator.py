"""The estimator against synthetic truth (tests/firmware_model/estimator_truth.py): alignment,
convergence, bias learning, GPS outage and reset, fault rejection, gates, unit tilts."""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pytest

from firmware_model import Estimator, EstimatorParams, Vehicle, VehicleEstimate
from firmware_model.rotation import quat_to_rot, rot_to_quat
from firmware_model.vehicle import default_vehicle_path, parse_vehicle

from .estimator_truth import Scenario, Truth, generate

RTK = {"EKF2_GPS_P_NOISE": 0.02, "EKF2_GPS_V_NOISE": 0.05}
"""What the FC sets for an RTK-grade GNSS (the `outdoor` world's 1–2 cm)."""
RATE_HZ = 250


@cache
def _vehicle() -> Vehicle:
    path = default_vehicle_path()
    return parse_vehicle(path.read_bytes(), str(path))


def _fly(
    scenario: Scenario, params: EstimatorParams | None = None, start_q_wb: np.ndarray | None = None
) -> tuple[Estimator, list[VehicleEstimate], Truth]:
    frames, truth = generate(scenario)
    estimator = Estimator(params or EstimatorParams().with_values(RTK), _vehicle())
    if start_q_wb is not None:
        estimator.reset(q_wb=start_q_wb, attitude_std_rad=0.6)
    return estimator, [estimator.update(frame) for frame in frames], truth


def _attitude_error_deg(estimates: list[VehicleEstimate], R_wb: np.ndarray) -> np.ndarray:
    """The rotation angle between each estimate's attitude and R_wb (n×3×3)."""
    R_est = np.array([quat_to_rot(e.q_wb) for e in estimates])
    cos = (np.einsum("nji,nji->n", R_wb, R_est) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def _position_error_m(estimates: list[VehicleEstimate], truth: Truth) -> np.ndarray:
    return np.linalg.norm(np.array([e.pos_ned_m for e in estimates]) - truth.pos_ned_m, axis=1)


def _steps(start_s: float, end_s: float) -> slice:
    return slice(round(start_s * RATE_HZ), round(end_s * RATE_HZ))


def _axis_angle_quat(axis: list[float], angle_rad: float) -> np.ndarray:
    a = np.asarray(axis) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle_rad / 2)], math.sin(angle_rad / 2) * a])


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, av, bw, bv = a[0], a[1:], b[0], b[1:]
    return np.concatenate([[aw * bw - av @ bv], aw * bv + bw * av + np.cross(av, bv)])


def test_aligns_roll_pitch_and_yaw_from_the_first_accel_and_mag_samples() -> None:
    estimator, estimates, truth = _fly(Scenario(duration_s=0.1))
    assert estimator.status.aligned
    # One accelerometer sample of a swaying hover: the sway's 0.3 m/s² reads as up to 2° tilt.
    assert _attitude_error_deg(estimates, truth.R_wb)[0] < 3.0


def test_aligns_yaw_when_the_first_magnetometer_sample_comes() -> None:
    no_mag = {k: "mag_missing" for k in range(0, 250, 5)}
    frames, truth = generate(Scenario(duration_s=1.5, corrupt=no_mag))
    estimator = Estimator(EstimatorParams().with_values(RTK), _vehicle())
    estimates = []
    for k, frame in enumerate(frames):
        estimates.append(estimator.update(frame))
        assert estimator.status.aligned == (k >= 250)
    # The heading from one sample, tilt-compensated by a tilt that is itself one accel sample.
    assert _attitude_error_deg(estimates, truth.R_wb)[250:260].max() < 3.0


def test_converges_from_a_30deg_attitude_error_within_20s() -> None:
    scenario = Scenario(duration_s=25.0)
    _, truth = generate(scenario)
    wrong = _quat_mul(
        _axis_angle_quat([1.0, 1.0, 1.0], math.radians(30.0)), rot_to_quat(truth.R_wb[0])
    )
    _, estimates, truth = _fly(scenario, start_q_wb=wrong)
    error = _attitude_error_deg(estimates, truth.R_wb)
    assert error[0] == pytest.approx(30.0, abs=0.5)
    assert error[_steps(20.0, 25.0)].max() < 1.0


def test_learns_a_gyro_bias_of_0_01_rps_per_axis() -> None:
    bias = np.array([0.01, -0.01, 0.01])
    estimator, _, _ = _fly(Scenario(duration_s=40.0, gyro_bias_rps=tuple(bias)))
    np.testing.assert_allclose(estimator.gyro_bias_rps, bias, rtol=0.2)


def test_flies_through_a_5s_gps_outage_and_recovers() -> None:
    scenario = Scenario(duration_s=32.0, gps_outage_s=(20.0, 25.0))
    frames, truth = generate(scenario)
    estimator = Estimator(EstimatorParams().with_values(RTK), _vehicle())
    estimates, accuracy_m = [], []
    for frame in frames:
        estimates.append(estimator.update(frame))
        accuracy_m.append(estimator.status.pos_horiz_accuracy_m)
    before, lost, back = (accuracy_m[round(t * RATE_HZ)] for t in (19.9, 24.9, 31.9))
    assert lost > 5.0 * before and back < 2.0 * before  # the covariance grows, then shrinks
    error = _position_error_m(estimates, truth)
    assert error[_steps(15.0, 20.0)].max() < 0.1
    assert error[_steps(20.0, 25.0)].max() < 1.0  # inertial dead reckoning
    assert error[_steps(28.0, 32.0)].max() < 0.1  # back at GPS level within 3 s
    assert estimator.status.gps_reset_count == 0


def test_holds_tilt_without_any_gps_by_fusing_a_fixed_position() -> None:
    no_gps = Scenario(duration_s=40.0, gyro_bias_rps=(0.005, -0.005, 0.002), gps_outage_s=(0, 40))
    estimator, estimates, truth = _fly(no_gps)
    # Unobserved, a 0.005 rad/s gyro bias would tilt the estimate by 0.3° a second.
    assert _attitude_error_deg(estimates, truth.R_wb)[_steps(30.0, 40.0)].max() < 1.0
    assert _position_error_m(estimates, truth)[_steps(30.0, 40.0)].max() < 2.0
    np.testing.assert_allclose(estimator.gyro_bias_rps, no_gps.gyro_bias_rps, rtol=0.2)


def test_reports_dead_reckoning_during_a_gps_outage() -> None:
    estimator, _, _ = _fly(Scenario(duration_s=12.0, gps_outage_s=(8.0, 13.0)))
    status = estimator.status
    assert status.dead_reckoning
    assert status.gps_fusion_age_s == pytest.approx(4.0, abs=0.25)


def test_resets_to_gps_that_comes_back_10m_away_after_the_reset_timeout() -> None:
    jump = (10.0, 0.0, 0.0)
    scenario = Scenario(
        duration_s=30.0, gps_outage_s=(20.0, 25.0), gps_offset_from_s=25.0, gps_offset_m=jump
    )
    estimator, estimates, truth = _fly(scenario)
    error = np.array([e.pos_ned_m for e in estimates]) - truth.pos_ned_m
    # Gated for EKF2_GPS_RST_T (1 s): the estimate holds its own position...
    assert np.linalg.norm(error[_steps(25.0, 26.0)], axis=1).max() < 1.0
    # ...then position resets onto the (offset) fix and follows it.
    assert estimator.status.gps_reset_count == 1
    assert estimator.status.gps_pos_gated_count >= 5
    assert np.linalg.norm(error[_steps(27.0, 30.0)] - jump, axis=1).max() < 0.1


FAULTS = {
    2500: "accel_nan",
    2600: "gyro_inf",
    2700: "accel_absurd",
    2800: "gyro_absurd",
    2900: "accel_nan",
    3000: "mag_nan",  # a mag step (every 5th)
    3005: "baro_inf",  # a baro step
    3050: "gps_nan",  # a GPS step (every 50th)
    3100: "unit_nan",
}


def test_rejects_and_counts_nan_inf_and_absurd_samples_and_stays_accurate() -> None:
    estimator, estimates, truth = _fly(Scenario(duration_s=20.0, corrupt=FAULTS))
    _, clean, _ = _fly(Scenario(duration_s=20.0))
    status = estimator.status
    assert status.imu_rejected_count == 5
    assert status.mag_rejected_count == 1
    assert status.baro_rejected_count == 1
    assert status.gps_rejected_count == 1
    assert status.unit_rejected_count == 1
    assert all(e.finite for e in estimates)
    # Predicting on the last good IMU sample barely moves the estimate (before the GPS fault:
    # one fix fewer moves it by up to 0.25° here, as any missed fix would)...
    drift = _attitude_error_deg(estimates, np.array([quat_to_rot(e.q_wb) for e in clean]))
    assert drift[_steps(10.0, 12.19)].max() < 0.05
    # ...and the faults leave it as accurate as the clean flight.
    after = _steps(10.0, 20.0)
    error, clean_error = (_attitude_error_deg(e, truth.R_wb)[after] for e in (estimates, clean))
    assert np.sqrt(np.mean(error**2)) < np.sqrt(np.mean(clean_error**2)) + 0.05
    assert _position_error_m(estimates, truth)[after].max() < 0.1


def test_innovation_gate_rejects_an_outlier_gps_fix() -> None:
    scenario = Scenario(duration_s=22.0, gps_outlier_at_s=(20.0,), gps_offset_m=(0.0, 3.0, 0.0))
    estimator, estimates, truth = _fly(scenario)
    status = estimator.status
    assert status.gps_pos_gated_count == 1
    assert status.gps_reset_count == 0
    assert _position_error_m(estimates, truth)[_steps(19.0, 22.0)].max() < 0.1


def test_delayed_gps_is_compared_with_the_state_of_its_own_time() -> None:
    def position_rmse(delay_ms: float) -> float:
        params = EstimatorParams().with_values(RTK | {"EKF2_GPS_DELAY": delay_ms})
        _, estimates, truth = _fly(Scenario(duration_s=20.0), params)
        return float(np.sqrt(np.mean(_position_error_m(estimates, truth)[_steps(5.0, 20.0)] ** 2)))

    compensated = position_rmse(110.0)
    assert compensated < 0.03  # the fixes' own noise: 2 cm per axis
    assert compensated < 0.7 * position_rmse(0.0)  # fused as if current: up to v·d = 5 cm late


def test_tilt_filter_beats_its_biased_noisy_late_sensor() -> None:
    _, estimates, truth = _fly(Scenario(duration_s=10.0))
    window = _steps(2.0, 10.0)
    estimate = np.array([e.unit_tilt_rad for e in estimates])[window]
    filtered_rmse = np.sqrt(np.mean((estimate - truth.unit_tilt_rad[window]) ** 2))
    raw_rmse = np.sqrt(
        np.mean((truth.unit_tilt_meas_rad[window] - truth.unit_tilt_rad[window]) ** 2)
    )
    # The sensor's bias (0.3–0.5°) stays; its noise (0.5°) and one step of lag go.
    assert filtered_rmse < 0.8 * raw_rmse
    assert math.degrees(filtered_rmse) < 0.55


def test_tilt_filter_removes_its_sensors_one_step_lag() -> None:
    exact_but_late = Scenario(
        duration_s=10.0, tilt_noise_rad=0.0, tilt_bias_rad=(0.0,) * 4, unit_rate_noise_rps=0.0
    )
    _, estimates, truth = _fly(exact_but_late)
    window = _steps(6.0, 10.0)  # once the gyro bias, in ω̂, is learnt
    estimate = np.array([e.unit_tilt_rad for e in estimates])[window]
    filtered_rmse = np.sqrt(np.mean((estimate - truth.unit_tilt_rad[window]) ** 2))
    lag_rmse = np.sqrt(
        np.mean((truth.unit_tilt_meas_rad[window] - truth.unit_tilt_rad[window]) ** 2)
    )
    assert filtered_rmse < 0.1 * lag_rmse


@pytest.mark.parametrize("seed", [0, 1])
def test_steady_attitude_rmse_with_realistic_imu_and_rtk_gps_is_below_half_a_degree(
    seed: int,
) -> None:
    scenario = Scenario(duration_s=30.0, seed=seed, gyro_bias_rps=(0.002, -0.003, 0.001))
    _, estimates, truth = _fly(scenario)
    error = _attitude_error_deg(estimates, truth.R_wb)[_steps(10.0, 30.0)]
    assert math.sqrt(np.mean(error**2)) < 0.5
