"""One unit out (a failed rotor): every allocator gives the unique three-unit allocation."""

import math

import numpy as np
import pytest

from firmware_model import (
    ALLOCATORS,
    KGF_N,
    AllocationFlags,
    AllocationInput,
    FlightCore,
    Setpoint,
    VehicleEstimate,
    least_peak_unit_thrust_n,
    make_allocator,
)
from firmware_model.rotation import euler_to_rot

PAPER = ("fd", "ns", "mm", "mmx", "mn")


def _input(vehicle, healthy, time_s=0.0):
    mg = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    return AllocationInput(time_s, np.zeros(4), np.full(4, mg / 4), vehicle.unit_limit_n, healthy)


def _hover_wrench(vehicle, pitch_deg=0.0):
    R = euler_to_rot(0.0, math.radians(pitch_deg), 0.0)
    force = vehicle.body.mass_kg * R.T @ np.array([0.0, 0.0, -vehicle.body.gravity_mps2])
    return np.concatenate([force, np.zeros(3)])


@pytest.mark.parametrize("out", range(4))
def test_every_allocator_gives_the_same_exact_allocation_without_the_unit(vehicle, eff, out):
    healthy = tuple(i != out for i in range(4))
    u_d = _hover_wrench(vehicle, 20.0) + [3.0, -2.0, 1.0, 0.2, -0.1, 0.05]
    answers = []
    for name in PAPER:
        result = make_allocator(name, eff, vehicle).allocate(u_d, _input(vehicle, healthy))
        np.testing.assert_allclose(eff.W @ result.F, u_d, atol=1e-9)
        np.testing.assert_array_equal(result.F[2 * out : 2 * out + 2], 0.0)
        assert result.flags & AllocationFlags.UNIT_OUT
        answers.append(result.F)
    for F in answers[1:]:
        np.testing.assert_allclose(F, answers[0], atol=1e-9)


def test_mn_falls_back_and_counts_it_on_three_units(vehicle, eff):
    mn = make_allocator("mn", eff, vehicle)
    result = mn.allocate(_hover_wrench(vehicle), _input(vehicle, (True, False, True, True)))
    assert result.flags & AllocationFlags.FALLBACK
    assert (mn.calls, mn.fallbacks) == (1, 1)


def test_level_hover_on_three_units_needs_half_the_weight_on_two_of_them(vehicle, eff):
    """The + cross: the unit opposite the one out cannot lift without a pitch or roll moment."""
    result = make_allocator("mmx", eff, vehicle).allocate(
        _hover_wrench(vehicle), _input(vehicle, (True, False, True, True))
    )
    mg = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    np.testing.assert_allclose(result.thrust_n[[0, 2]], mg / 2, rtol=1e-3)
    assert result.thrust_n[3] < 0.01 * mg
    assert result.flags & AllocationFlags.INFEASIBLE  # 4.4 kgf > 2 x 1.7 kgf
    assert result.thrust_n.max() / KGF_N > vehicle.unit_limit_n / KGF_N


def test_two_units_out_cannot_meet_a_sideways_force(vehicle, eff):
    """Units 1 and 3 lie on the y arm and push in the x–z plane: no F_y without 2 or 4."""
    u_d = _hover_wrench(vehicle) + [0.0, 5.0, 0.0, 0.0, 0.0, 0.0]
    result = make_allocator("fd", eff, vehicle).allocate(
        u_d, _input(vehicle, (True, False, True, False))
    )
    assert result.flags & AllocationFlags.INFEASIBLE
    assert abs((eff.W @ result.F)[1]) < 1e-9


@pytest.mark.parametrize("name", ["ns", "mm"])
def test_slow_nullspace_allocators_restart_their_z_when_the_unit_is_back(vehicle, eff, name):
    allocator = make_allocator(name, eff, vehicle)
    u_d = _hover_wrench(vehicle, 30.0)
    for k in range(20):
        allocator.allocate(u_d, _input(vehicle, (True,) * 4, k * 0.004))
    assert np.any(allocator.Z != 0.0)
    allocator.allocate(u_d, _input(vehicle, (False, True, True, True), 0.08))
    np.testing.assert_array_equal(allocator.Z, 0.0)
    back = allocator.allocate(u_d, _input(vehicle, (True,) * 4, 0.084))
    assert not back.flags & AllocationFlags.UNIT_OUT
    np.testing.assert_allclose(eff.W @ back.F, u_d, atol=1e-9)


def test_healthy_units_leave_every_allocator_as_it_was(vehicle, eff):
    """With every unit healthy each method answers with its own solve, step for step: F and Z
    as a twin allocator's `_solve` gives them, not the units-out path's unique W_h⁺ u_d (which
    at 20° pitch differs from every nullspace method's Z but NS's, zero this far from the
    limit)."""
    u_d = _hover_wrench(vehicle, 20.0)
    for name in sorted(ALLOCATORS):
        flown, twin = make_allocator(name, eff, vehicle), make_allocator(name, eff, vehicle)
        for k in range(20):  # NS and MM move their Z at the slow rate: more than one step
            inp = AllocationInput(k * 0.004, np.zeros(4), np.full(4, 20.0), vehicle.unit_limit_n)
            plain = flown.allocate(u_d, inp)
            F, Z, _flags = twin._solve(u_d, inp)
            assert not plain.flags & AllocationFlags.UNIT_OUT, name
            np.testing.assert_array_equal(plain.F, F, err_msg=name)
            np.testing.assert_array_equal(plain.Z, Z, err_msg=name)


def test_flight_core_shuts_both_rotors_of_a_unit_out(vehicle):
    core = FlightCore(vehicle, "fd")
    core.set_unit_health((True, True, False, True))
    est = VehicleEstimate(
        np.array([0.0, 0.0, -2.0]), np.zeros(3), np.array([1.0, 0, 0, 0]), np.zeros(3),
        np.zeros(4), np.zeros(4),
    )  # fmt: skip
    out = core.step(0.0, est, Setpoint.level(np.array([0.0, 0.0, -2.0])))
    np.testing.assert_array_equal(out.motors.throttle[4:6], 0.0)
    np.testing.assert_array_equal(out.motors.thrust_n[4:6], 0.0)
    assert np.all(out.motors.throttle[[0, 1, 2, 3, 6, 7]] > 0.0)
    assert out.allocation.flags & AllocationFlags.UNIT_OUT
    with pytest.raises(ValueError, match="4 flags"):
        core.set_unit_health((True, True))


def test_every_allocation_flag_is_in_the_mavlink_dialect():
    from octogcs.dialect import octo

    entries = octo.enums["OCTO_ALLOCATION_FLAGS"]
    for flag in AllocationFlags:
        if flag:
            assert entries[flag.value].name == f"OCTO_ALLOCATION_{flag.name}"


def test_least_peak_over_attitudes_bounds_the_level_hover(vehicle):
    """At any attitude no better than level hover's mg/2 on two units, but not far below."""
    level = vehicle.body.mass_kg * vehicle.body.gravity_mps2 / 2.0
    for unit in range(4):
        least = least_peak_unit_thrust_n(vehicle, unit)
        assert 0.9 * level < least <= level * (1.0 + 1e-9)
