"""A switch of allocator in flight: the new method starts from the old one's last allocation."""

from __future__ import annotations

import math

import numpy as np

from firmware_model import (
    AllocationFlags,
    AllocationInput,
    FlightCore,
    FlightOutput,
    Setpoint,
    VehicleEstimate,
    make_allocator,
    peak_unit_thrust_n,
)
from firmware_model.rotation import euler_to_rot, rot_to_quat


def _hold_45deg_pitch(core: FlightCore, steps: int, start_step: int = 0) -> FlightOutput:
    """Fly `steps` control steps holding still at 45° pitch; returns the last output."""
    R = euler_to_rot(0.0, math.radians(45.0), 0.0)
    est = VehicleEstimate(
        np.zeros(3), np.zeros(3), rot_to_quat(R), np.zeros(3), np.zeros(4), np.zeros(4)
    )
    out = None
    for k in range(start_step, start_step + steps):
        out = core.step(k * core.dt_s, est, Setpoint(np.zeros(3), R))
    assert out is not None
    return out


def test_mm_taking_over_from_mmx_at_45deg_pitch_keeps_the_unit_thrusts(vehicle):
    own = _hold_45deg_pitch(FlightCore(vehicle, "mm"), 1000)  # where MM settles by itself
    core = FlightCore(vehicle, "mmx")
    before = _hold_45deg_pitch(core, 100)
    peak_n = peak_unit_thrust_n(before.allocation.F)
    assert math.isclose(peak_unit_thrust_n(own.allocation.F), peak_n, rel_tol=1e-3)  # they agree
    core.set_allocator("mm")
    at_switch = _hold_45deg_pitch(core, 1, start_step=100)
    # Unseeded, MM's step bound starts from Z = 0: F jumps ~15 N towards FD's unbalanced answer.
    assert np.abs(at_switch.allocation.F - before.allocation.F).max() < 0.1
    assert math.isclose(peak_unit_thrust_n(at_switch.allocation.F), peak_n, rel_tol=1e-3)


def test_ns_taking_over_from_mmx_moves_off_its_allocation_only_gradually(vehicle):
    core = FlightCore(vehicle, "mmx")
    before = _hold_45deg_pitch(core, 100)
    core.set_allocator("ns")
    at_switch = _hold_45deg_pitch(core, 1, start_step=100)
    assert np.abs(at_switch.allocation.F - before.allocation.F).max() < 0.5


def test_a_non_finite_wrench_right_after_a_switch_uses_the_old_methods_last_one(vehicle, eff):
    u_d = np.array([0.0, 0.0, -86.0, 0.5, -0.3, 0.1])
    inp = AllocationInput(0.0, np.zeros(4), np.full(4, 21.6), 2 * vehicle.motor_limit_n)
    mmx = make_allocator("mmx", eff, vehicle)
    mmx.allocate(u_d, inp)
    handover = mmx.handover()
    assert handover is not None
    fd = make_allocator("fd", eff, vehicle)
    fd.take_over(handover)
    result = fd.allocate(np.full(6, math.nan), inp)
    assert result.flags & AllocationFlags.INVALID_INPUT
    np.testing.assert_allclose(result.F, eff.W_pinv @ u_d)


def test_a_reset_method_hands_nothing_on(vehicle, eff):
    mmx = make_allocator("mmx", eff, vehicle)
    inp = AllocationInput(0.0, np.zeros(4), np.full(4, 21.6), 2 * vehicle.motor_limit_n)
    mmx.allocate(np.array([0.0, 0.0, -86.0, 0.0, 0.0, 0.0]), inp)
    mmx.reset()
    assert mmx.handover() is None


def test_a_three_unit_answer_leaves_the_nullspace_state_of_mm_alone(vehicle, eff):
    out = (False, True, True, True)
    inp = AllocationInput(0.0, np.zeros(4), np.full(4, 21.6), 2 * vehicle.motor_limit_n, out)
    mmx = make_allocator("mmx", eff, vehicle)
    mmx.allocate(np.array([0.0, 0.0, -86.0, 0.0, 0.0, 0.0]), inp)
    handover = mmx.handover()
    assert handover is not None and handover.allocation.flags & AllocationFlags.UNIT_OUT
    mm = make_allocator("mm", eff, vehicle)
    mm.take_over(handover)
    fresh = make_allocator("mm", eff, vehicle)
    healthy = AllocationInput(0.0, np.zeros(4), np.full(4, 21.6), 2 * vehicle.motor_limit_n)
    u_d = np.array([0.0, 0.0, -86.0, 0.0, 1.0, 0.0])
    np.testing.assert_array_equal(mm.allocate(u_d, healthy).F, fresh.allocate(u_d, healthy).F)
