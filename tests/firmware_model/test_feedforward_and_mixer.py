"""Rate feed-forward of the commanded profile (eq. 10 + RᵀR_d·Ω_d) and the unit mixer's
saturation policies (eq. 17 under the motor cap)."""

import math

import numpy as np
import pytest

from firmware_model import (
    ControlOptions,
    MixerPolicy,
    NominalController,
    Setpoint,
    TrapezoidProfile,
    UnitControllers,
    VehicleEstimate,
)
from firmware_model.rotation import euler_to_rot, hat, rot_to_quat

HOLD = np.array([0.0, 0.0, -2.0])
DT_S = 0.004


def _estimate(R, rates=(0.0, 0.0, 0.0)):
    return VehicleEstimate(
        pos_ned_m=HOLD,
        vel_ned_mps=np.zeros(3),
        q_wb=rot_to_quat(R),
        rates_body_rps=np.asarray(rates, float),
        unit_tilt_rad=np.zeros(4),
        unit_rate_rps=np.zeros(4),
    )


def test_rate_feedforward_adds_the_setpoint_rate_seen_from_the_body(vehicle):
    R = euler_to_rot(0.1, 0.5, -0.2)
    R_d = euler_to_rot(-0.05, 0.6, 0.1)
    omega_d = np.array([0.3, -0.8, 0.2])
    est, sp = _estimate(R, rates=(0.1, 0.2, -0.1)), Setpoint(HOLD, R_d, omega_d)
    paper = NominalController(vehicle).update(est, sp, DT_S)
    fed = NominalController(vehicle, rate_ff_gain=1.0).update(est, sp, DT_S)
    half = NominalController(vehicle, rate_ff_gain=0.5).update(est, sp, DT_S)
    np.testing.assert_allclose(
        paper.rates_d, -np.array(vehicle.gains.attitude.att_kp) * paper.att_error
    )
    np.testing.assert_allclose(fed.rates_d - paper.rates_d, R.T @ R_d @ omega_d, atol=1e-15)
    np.testing.assert_allclose(half.rates_d - paper.rates_d, 0.5 * R.T @ R_d @ omega_d, atol=1e-15)
    # The rate loop turns the extra rate into angular acceleration through K_ωP (first step:
    # no derivative yet, the integrator has one step of it).
    kp, ki = (np.array(g) for g in (vehicle.gains.attitude.rate_kp, vehicle.gains.attitude.rate_ki))
    np.testing.assert_allclose(
        fed.u_A - paper.u_A, (kp + ki * DT_S) * (R.T @ R_d @ omega_d), atol=1e-12
    )


def test_paper_setting_ignores_the_setpoint_rate_and_a_still_setpoint_changes_nothing(vehicle):
    R, R_d = euler_to_rot(0.0, 0.3, 0.0), euler_to_rot(0.0, 0.4, 0.0)
    est = _estimate(R)
    moving = Setpoint(HOLD, R_d, np.array([0.0, 0.2, 0.0]))
    still = Setpoint(HOLD, R_d)
    paper = NominalController(vehicle).update(est, moving, DT_S)
    np.testing.assert_array_equal(
        paper.u_d, NominalController(vehicle).update(est, still, DT_S).u_d
    )
    fed_still = NominalController(vehicle, rate_ff_gain=1.0).update(est, still, DT_S)
    np.testing.assert_array_equal(fed_still.u_d, paper.u_d)


@pytest.mark.parametrize("axis", ["roll", "pitch", "yaw"])
def test_profile_body_rate_is_the_rate_of_its_attitude(axis):
    """Ṙ_d = R_d [Ω_d]×, by central differences inside each ramp, about a non-zero heading."""
    profile = TrapezoidProfile(axis, math.radians(35.0), 5.0, 10.0, 4.0, start_s=1.0)
    for time_s in (3.0, 10.0, 17.0, 0.5, 22.0):
        h = 1e-5
        R_dot = (profile.attitude(time_s + h, 0.3) - profile.attitude(time_s - h, 0.3)) / (2 * h)
        expected = profile.attitude(time_s, 0.3) @ hat(profile.body_rates(time_s))
        np.testing.assert_allclose(R_dot, expected, atol=1e-8)
    assert profile.body_rates(3.0)[("roll", "pitch", "yaw").index(axis)] == pytest.approx(
        math.radians(7.0)
    )


def test_control_options_refuse_a_feedforward_gain_outside_0_to_1():
    for gain in (-0.1, 1.5, math.nan):
        with pytest.raises(ValueError, match="feed-forward gain must be in"):
            ControlOptions(gain, MixerPolicy.TILT)
    assert ControlOptions(0.0, MixerPolicy.CLIP) == ControlOptions.PAPER


def _unit_forces(eff, thrust_n, tilt_rad):
    F = np.empty(8)
    F[0::2] = thrust_n * np.sin(tilt_rad)
    F[1::2] = thrust_n * np.cos(tilt_rad)
    return eff.unit_force_body(F)


def _mix(vehicle, eff, policy, thrust_n, desired_tilt_deg):
    """One step of the four units, unit 1 lagging its desired tilt: it asks for hinge torque."""
    units = UnitControllers(vehicle, eff, policy)
    tilt = np.radians([desired_tilt_deg, 0.0, 0.0, 0.0])
    return units.update(
        _unit_forces(eff, np.asarray(thrust_n, float), tilt),
        np.eye(3),
        np.zeros(3),
        np.zeros(4),
        np.zeros(4),
        DT_S,
    )


CAPPED_THRUST_N = [27.0, 20.0, 20.0, 20.0]  # unit 1 at 98 % of the 1.4 kgf unit limit


def test_tilt_priority_keeps_the_hinge_torque_when_the_collective_saturates(vehicle, eff):
    capped = vehicle.with_motor_cap(1.4)
    cap, lever = capped.motor_limit_n, capped.geometry.lever_half_length_m
    tilt = _mix(capped, eff, MixerPolicy.TILT, CAPPED_THRUST_N, 20.0)
    clip = _mix(capped, eff, MixerPolicy.CLIP, CAPPED_THRUST_N, 20.0)
    wanted = tilt.unit_torque_nm[0] / lever
    assert 0.5 * (CAPPED_THRUST_N[0] + wanted) > cap  # eq. 17 puts rotor 1 over the cap
    t1, t2 = tilt.thrust_n[0], tilt.thrust_n[1]
    assert t1 - t2 == pytest.approx(wanted, rel=1e-12)
    assert t1 == pytest.approx(cap) and 0.0 <= t2 <= cap
    assert t1 + t2 == pytest.approx(2 * cap - wanted)  # the collective gave way, not the torque
    assert clip.thrust_n[0] - clip.thrust_n[1] < 0.7 * wanted  # clipping ate the torque
    assert tilt.saturated[0] and clip.saturated[0]
    # Units that fit are split as eq. 17 says under either policy.
    np.testing.assert_array_equal(tilt.thrust_n[2:], clip.thrust_n[2:])


def test_tilt_priority_raises_the_collective_under_a_torque_it_cannot_split(vehicle, eff):
    thrust = [1.0, 20.0, 20.0, 20.0]  # unit 1 nearly idle, asked to turn hard
    motors = _mix(vehicle, eff, MixerPolicy.TILT, thrust, 60.0)
    wanted = motors.unit_torque_nm[0] / vehicle.geometry.lever_half_length_m
    assert wanted > thrust[0]
    assert motors.thrust_n[0] - motors.thrust_n[1] == pytest.approx(wanted, rel=1e-12)
    assert motors.thrust_n[1] == 0.0


def test_tilt_priority_gives_the_most_torque_when_even_the_difference_exceeds_the_cap(vehicle, eff):
    soft = vehicle.with_motor_cap(vehicle.body.mass_kg / 8.0 * 1.05)  # just above hover
    cap = soft.motor_limit_n
    motors = _mix(soft, eff, MixerPolicy.TILT, [2 * cap, 20.0, 20.0, 20.0], 120.0)
    assert motors.unit_torque_nm[0] / soft.geometry.lever_half_length_m > cap
    assert motors.thrust_n[0] == pytest.approx(cap) and motors.thrust_n[1] == 0.0


def test_clip_policy_is_eq_17_clipped_rotor_by_rotor(vehicle, eff):
    capped = vehicle.with_motor_cap(1.4)
    motors = _mix(capped, eff, MixerPolicy.CLIP, CAPPED_THRUST_N, 20.0)
    split = motors.unit_torque_nm / capped.geometry.lever_half_length_m
    unit_thrust = np.array(CAPPED_THRUST_N)  # up to rounding: the units take |f_i|
    expected = np.empty(8)
    expected[0::2] = 0.5 * (unit_thrust + split)
    expected[1::2] = 0.5 * (unit_thrust - split)
    np.testing.assert_allclose(
        motors.thrust_n, np.clip(expected, 0.0, capped.motor_limit_n), rtol=1e-14
    )
    assert motors.thrust_n[0] == capped.motor_limit_n
