"""The hot paths written out on plain floats equal the matrix forms they replaced."""

from __future__ import annotations

import math

import numpy as np
import pytest

from firmware_model import (
    MixerPolicy,
    NominalController,
    Setpoint,
    UnitControllers,
    VehicleEstimate,
)
from firmware_model.rotation import euler_to_rot, quat_to_rot, rot_to_quat, vee


def _matrix_form(vehicle, est, sp, rate_ff_gain, dt_s, velocity_pid, rate_pid):
    """Eqs. 8 and 10 as numpy matrices (the controller's earlier form), with the same PIDs."""
    pos, att = vehicle.gains.position, vehicle.gains.attitude
    J = np.diag(vehicle.body.inertia_kgm2)
    R = quat_to_rot(est.q_wb)
    vel_d = np.array(pos.pos_kp) * (sp.pos_ned_m - est.pos_ned_m)
    u_P = velocity_pid.update(vel_d - est.vel_ned_mps, est.vel_ned_mps, dt_s)
    att_error = 0.5 * vee(sp.R_wb.T @ R - R.T @ sp.R_wb)
    rates_d = -np.array(att.att_kp) * att_error + rate_ff_gain * (R.T @ (sp.R_wb @ sp.rates_d_rps))
    omega = est.rates_body_rps
    u_A = rate_pid.update(rates_d - omega, omega, dt_s)
    force_b = vehicle.body.mass_kg * R.T @ (u_P - np.array([0, 0, vehicle.body.gravity_mps2]))
    moment_b = np.cross(omega, J @ omega) + J @ u_A
    return np.concatenate([force_b, moment_b, u_P, u_A, att_error, rates_d])


@pytest.mark.parametrize("rate_ff_gain", [0.0, 1.0])
def test_the_controller_equals_its_matrix_form(vehicle, rate_ff_gain):
    rng = np.random.default_rng(17)
    controller = NominalController(vehicle, rate_ff_gain)
    reference = NominalController(vehicle, rate_ff_gain)  # its PIDs carry the reference state
    for _ in range(300):
        est = VehicleEstimate(
            pos_ned_m=rng.normal(0.0, 2.0, 3),
            vel_ned_mps=rng.normal(0.0, 1.0, 3),
            q_wb=rot_to_quat(euler_to_rot(*rng.uniform(-3.0, 3.0, 3))),
            rates_body_rps=rng.normal(0.0, 2.0, 3),
            unit_tilt_rad=np.zeros(4),
            unit_rate_rps=np.zeros(4),
        )
        sp = Setpoint(
            rng.normal(0.0, 2.0, 3), euler_to_rot(*rng.uniform(-3.0, 3.0, 3)), rng.normal(0, 1, 3)
        )
        w = controller.update(est, sp, 0.004)
        got = np.concatenate([w.u_d, w.u_P, w.u_A, w.att_error, w.rates_d])
        expected = _matrix_form(
            vehicle, est, sp, rate_ff_gain, 0.004, reference.velocity_pid, reference.rate_pid
        )
        np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-12)


def _numpy_mixer(unit_thrust, torque, lever, cap, policy):
    """Eqs. 17 and 18 and both saturation policies as numpy array operations."""
    d = torque / lever
    demanded = np.empty(8)
    demanded[0::2], demanded[1::2] = 0.5 * (unit_thrust + d), 0.5 * (unit_thrust - d)
    if policy is MixerPolicy.TILT:
        diff = np.clip(d, -cap, cap)
        margin = np.abs(diff)
        collective = np.minimum(np.maximum(unit_thrust, margin), 2.0 * cap - margin)
        split = np.empty(8)
        split[0::2], split[1::2] = 0.5 * (collective + diff), 0.5 * (collective - diff)
    else:
        split = demanded
    return np.minimum(np.maximum(split, 0.0), cap), demanded >= cap


@pytest.mark.parametrize("policy", list(MixerPolicy))
def test_the_mixer_equals_its_array_form_bit_for_bit_nan_included(vehicle, eff, policy):
    units = UnitControllers(vehicle.with_motor_cap(1.4), eff, policy)
    rng = np.random.default_rng(5)
    for k in range(400):
        unit_thrust = rng.uniform(-5.0, 40.0, 4)
        torque = rng.normal(0.0, 2.0, 4)
        if k % 10 == 0:
            torque[k % 4] = math.nan
        if k % 15 == 0:
            unit_thrust[(k + 1) % 4] = math.nan
        motors = units.mix(unit_thrust.tolist(), torque.tolist())
        thrust, saturated = _numpy_mixer(
            unit_thrust, torque, units.lever_m, units.motor_limit_n, policy
        )
        np.testing.assert_array_equal(motors.thrust_n, thrust)
        np.testing.assert_array_equal(motors.saturated, saturated)
        np.testing.assert_array_equal(motors.throttle, np.sqrt(thrust / units.max_design_thrust_n))
        np.testing.assert_array_equal(motors.unit_torque_nm, torque)
