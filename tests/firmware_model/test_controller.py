import math

import numpy as np
import pytest

from firmware_model import NominalController, Setpoint, VehicleEstimate
from firmware_model.rotation import euler_to_rot, rot_to_quat

HOLD = np.array([0.0, 0.0, -2.0])


def _estimate(pos=HOLD, vel=(0, 0, 0), R=None, rates=(0, 0, 0)):
    R = np.eye(3) if R is None else R
    return VehicleEstimate(
        pos_ned_m=np.asarray(pos, float),
        vel_ned_mps=np.asarray(vel, float),
        q_wb=rot_to_quat(R),
        rates_body_rps=np.asarray(rates, float),
        unit_tilt_rad=np.zeros(4),
        unit_rate_rps=np.zeros(4),
    )


def test_at_the_setpoint_the_wrench_is_the_weight(vehicle):
    wrench = NominalController(vehicle).update(_estimate(), Setpoint.level(HOLD), 0.004)
    mg = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    np.testing.assert_allclose(wrench.u_d, [0, 0, -mg, 0, 0, 0], atol=1e-12)


def test_holding_an_attitude_still_cancels_gravity_in_the_body_frame(vehicle):
    """Eq. 8 at rest: F_B = −m Rᵀ g, which tilts with the body."""
    R = euler_to_rot(0.0, math.radians(45.0), 0.0)
    wrench = NominalController(vehicle).update(_estimate(R=R), Setpoint(HOLD, R), 0.004)
    mg = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    np.testing.assert_allclose(
        wrench.u_d[:3], [mg * math.sin(math.pi / 4), 0, -mg * math.cos(math.pi / 4)], atol=1e-9
    )


def test_position_error_pushes_towards_the_setpoint(vehicle):
    wrench = NominalController(vehicle).update(
        _estimate(pos=HOLD + [0.5, -0.5, 0.5]), Setpoint.level(HOLD), 0.004
    )
    assert wrench.u_P[0] < 0 and wrench.u_P[1] > 0 and wrench.u_P[2] < 0


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_attitude_error_commands_a_restoring_moment(vehicle, axis):
    angles = [0.0, 0.0, 0.0]
    angles[axis] = math.radians(10.0)
    wrench = NominalController(vehicle).update(
        _estimate(R=euler_to_rot(*angles)), Setpoint.level(HOLD), 0.004
    )
    assert wrench.att_error[axis] > 0
    assert wrench.u_d[3 + axis] < 0


def test_integrators_are_clamped(vehicle):
    controller = NominalController(vehicle)
    far = _estimate(pos=HOLD + [50.0, 0, 0], R=euler_to_rot(1.0, 0, 0))
    for _ in range(20000):
        controller.update(far, Setpoint.level(HOLD), 0.004)
    assert np.all(
        np.abs(controller.velocity_pid.integral) <= vehicle.gains.position.vel_i_limit_mps2 + 1e-12
    )
    assert np.all(
        np.abs(controller.rate_pid.integral) <= vehicle.gains.attitude.rate_i_limit_rps2 + 1e-12
    )
