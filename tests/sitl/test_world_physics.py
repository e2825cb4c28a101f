"""The world's physics: drag, motor lag up and down, Coulomb friction, thrust-map error, the
accelerometer's specific force, wind pushing the vehicle; ideal flies exactly as before."""

import dataclasses
import math

import numpy as np
import pytest

from firmware_model import Effectiveness
from sitl.physics import OctoPhysics, load_world
from sitl.physics.model import _A, _AD, _OM, _V

HOLD = np.array([0.0, 0.0, -2.0])
IDEAL = load_world("ideal")
CALM = load_world("calm")
OUTDOOR = load_world("outdoor")


def _with(world, section, **values):
    return dataclasses.replace(
        world, **{section: dataclasses.replace(getattr(world, section), **values)}
    )


def test_ideal_world_is_the_default_and_keeps_the_seeds_draws(vehicle):
    default, ideal = OctoPhysics(vehicle, seed=5), OctoPhysics(vehicle, seed=5, world=IDEAL)
    spread = 1.0 + vehicle.rotor.spread_frac * np.random.default_rng(5).standard_normal((2, 8))
    assert np.array_equal(ideal.k_thrust, vehicle.rotor.thrust_coefficient_n_s2 * spread[0])
    for physics in (default, ideal):
        physics.reset_hover(HOLD, 0.05, 0.05)
        physics.advance(physics.hover_throttle() * 1.01, 200)
    assert np.array_equal(default.state, ideal.state)
    assert np.array_equal(default.truth().wind_ned_mps, [0.0, 0.0, 0.0])


def test_drag_force_and_moment_match_hand_values(vehicle):
    k_rd, cda = 6.8e-4, 0.1
    world = _with(IDEAL, "aero", rotor_drag_n_per_radps_mps=k_rd, body_drag_area_m2=cda)
    world = _with(world, "actuators", spread_frac=0.0)  # equal speeds: no yaw from drag
    physics = OctoPhysics(vehicle, seed=0, world=world)
    physics.reset_hover(HOLD)
    x = physics.state.copy()
    x[_V] = [2.0, 0.0, 0.0]  # flying north at 2 m/s
    physics._wind = [-1.0, 0.0, 0.0]  # into a 1 m/s wind from the north
    speeds = x[_OM]
    fx, fy, fz, mx, my, mz = physics._drag(x.tolist())
    rotor_fx = -k_rd * speeds.sum() * 3.0  # level, untilted: all 3 m/s is ⊥ to every thrust axis
    body_fx = -0.5 * 1.17 * cda * 3.0 * 3.0
    assert (fx, fy, fz) == pytest.approx((rotor_fx + body_fx, 0.0, 0.0), abs=1e-12)
    h = vehicle.geometry.joint_height_m  # the hinges sit h below the CoG: r_z F_x about y
    assert (mx, my, mz) == pytest.approx((0.0, h * rotor_fx, 0.0), abs=1e-12)


def test_rotor_drag_leaves_the_part_along_a_tilted_thrust_axis(vehicle):
    k_rd = 6.8e-4
    world = _with(IDEAL, "aero", rotor_drag_n_per_radps_mps=k_rd)
    physics = OctoPhysics(vehicle, seed=0, world=world)
    physics.reset_hover(HOLD)
    eff = Effectiveness.from_geometry(vehicle.geometry)
    x = physics.state.copy()
    x[_A] = [0.5, 0.0, 0.0, 0.0]
    x[_V] = [1.0, 2.0, -0.5]
    physics._wind = [0.0, 0.0, 0.0]
    force = np.array(physics._drag(x.tolist())[:3])
    expected = np.zeros(3)
    for i in range(4):
        s_i = eff.lateral_axis[i]
        d = math.sin(x[_A][i]) * s_i - math.cos(x[_A][i]) * np.array([0.0, 0.0, 1.0])
        v = x[_V]  # level body, no rotation: the body velocity is the NED one
        expected += -k_rd * (x[_OM][2 * i] + x[_OM][2 * i + 1]) * (v - (v @ d) * d)
    np.testing.assert_allclose(force, expected, rtol=1e-12, atol=1e-12)


def _lag_fraction(physics, start_frac, target_frac, steps):
    """Fraction of a rotor speed step reached after `steps` physics steps."""
    physics.reset_hover(HOLD)
    max_speed = physics.max_speed_rps
    physics.state[_OM] = start_frac * max_speed
    physics.advance(np.full(8, target_frac), steps)
    moved = physics.state[_OM][0] / max_speed - start_frac
    return moved / (target_frac - start_frac)


def test_motor_lag_up_is_faster_than_down(vehicle):
    physics = OctoPhysics(vehicle, seed=0, world=CALM)
    up = CALM.actuators.time_constant_up_s
    down = CALM.actuators.time_constant_down_s
    assert up < down
    steps = 20
    t = steps * physics.dt_s
    assert _lag_fraction(physics, 0.4, 0.6, steps) == pytest.approx(1 - math.exp(-t / up), abs=1e-6)
    assert _lag_fraction(physics, 0.6, 0.4, steps) == pytest.approx(
        1 - math.exp(-t / down), abs=1e-6
    )


def test_hinge_coulomb_friction_adds_a_smooth_constant_torque(vehicle):
    coulomb = 0.005
    world = _with(IDEAL, "actuators", hinge_coulomb_friction_nm=coulomb)
    viscous = vehicle.unit.hinge_friction_nms
    accelerations = []
    for w in (IDEAL, world):
        physics = OctoPhysics(vehicle, seed=0, world=w)
        physics.reset_hover(HOLD)
        x = physics.state.copy()
        x[_OM] = 0.0
        rates = [0.5, 0.005, -0.5, 0.0]  # fast, inside the smoothing, backwards, still
        x[_AD] = rates
        accelerations.append(np.array(physics._derivative(x.tolist(), [0.0] * 8)[_AD]))
    ideal, with_coulomb = accelerations
    # the hinge torque enters α̈ linearly: the ratio of the two is the ratio of the torques
    eps = world.actuators.hinge_coulomb_smoothing_rps
    for unit in (0, 1, 2):
        rate = rates[unit]
        ratio = (viscous * rate + coulomb * math.tanh(rate / eps)) / (viscous * rate)
        assert with_coulomb[unit] / ideal[unit] == pytest.approx(ratio, rel=1e-9)
    assert with_coulomb[0] / ideal[0] == pytest.approx(1.0 + coulomb / (viscous * 0.5), rel=1e-6)


def test_the_fcs_thrust_map_is_off_by_a_seeded_error_within_its_bound(vehicle):
    errors = [OctoPhysics(vehicle, seed, CALM).thrust_map_error_frac for seed in range(40)]
    bound = CALM.actuators.thrust_map_error_max_frac
    assert all(-bound <= e <= bound for e in errors) and np.std(errors) > bound / 3
    assert OctoPhysics(vehicle, 3, IDEAL).thrust_map_error_frac == 0.0
    physics = OctoPhysics(vehicle, 3, CALM)
    spread = 1.0 + CALM.actuators.spread_frac * np.random.default_rng(3).standard_normal((2, 8))
    k_file = vehicle.rotor.thrust_coefficient_n_s2
    expected = k_file * (1.0 + physics.thrust_map_error_frac) * spread[0]
    np.testing.assert_allclose(physics.k_thrust, expected, rtol=1e-15)


def test_specific_force_on_the_ground_is_the_reaction_and_in_free_fall_zero(vehicle):
    g = vehicle.body.gravity_mps2
    physics = OctoPhysics(vehicle, seed=0, world=CALM)
    physics.reset_hover(np.zeros(3))
    physics.spin_down()
    assert physics.truth().specific_force_body_mps2 == pytest.approx([0.0, 0.0, -g])
    physics.advance(np.zeros(8), 4, ground_z_m=0.0)
    assert physics.truth().specific_force_body_mps2 == pytest.approx([0.0, 0.0, -g])
    physics.reset_hover(HOLD)
    physics.spin_down()
    physics.state[_OM] = 0.0
    physics.advance(np.zeros(8), 4)  # no ground: falling
    assert np.abs(physics.truth().specific_force_body_mps2).max() < 0.01


def test_specific_force_in_hover_is_minus_g(vehicle):
    g = vehicle.body.gravity_mps2
    for world in (IDEAL, CALM):
        physics = OctoPhysics(vehicle, seed=0, world=world)
        physics.reset_hover(HOLD)
        assert physics.truth().specific_force_body_mps2 == pytest.approx([0.0, 0.0, -g])
        throttle = physics.hover_throttle()
        for _ in range(50):
            physics.advance(throttle, 4)
        force = physics.truth().specific_force_body_mps2
        assert force == pytest.approx([0.0, 0.0, -g], abs=1e-3)


def test_outdoor_wind_pushes_a_hovering_vehicle_downwind(vehicle):
    physics = OctoPhysics(vehicle, seed=0, world=OUTDOOR)
    physics.reset_hover(HOLD)
    throttle = physics.hover_throttle()
    winds = []
    for _ in range(250):  # 1 s open loop at the hover throttles
        physics.advance(throttle, 4)
        winds.append(physics.truth().wind_ned_mps)
    truth = physics.truth()
    assert np.mean(winds, axis=0)[1] > 1.0  # from the west: blowing east
    assert truth.vel_ned_mps[1] > 0.3 and truth.pos_ned_m[1] > 0.15
    assert abs(truth.pos_ned_m[0]) < truth.pos_ned_m[1]
    still = OctoPhysics(vehicle, seed=0, world=CALM)  # the same vehicle in still air stays
    still.reset_hover(HOLD)
    still.advance(still.hover_throttle(), 1000)
    assert abs(still.truth().pos_ned_m[1]) < 0.02
