"""MN's numpy inference and its guard: any Z meets the wrench, so only limits can suffer."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from firmware_model import AllocationFlags, AllocationInput, make_allocator
from firmware_model.allocators.mn import MlpWeights, NeuralMinMax
from firmware_model.allocators.mn_default_weights import WEIGHTS
from firmware_model.rotation import euler_to_rot


def _still(vehicle, roll_deg, pitch_deg):
    R = euler_to_rot(math.radians(roll_deg), math.radians(pitch_deg), 0.0)
    return np.concatenate(
        [-vehicle.body.mass_kg * R.T @ [0, 0, vehicle.body.gravity_mps2], np.zeros(3)]
    )


def _input(vehicle):
    return AllocationInput(0.0, np.zeros(4), np.zeros(4), 2 * vehicle.motor_limit_n)


def test_default_weights_are_for_this_vehicle_and_this_network(vehicle, eff):
    mn = make_allocator("mn", eff, vehicle)
    assert isinstance(mn, NeuralMinMax)
    assert mn.matches_vehicle
    assert [np.shape(layer["W"]) for layer in WEIGHTS["layers"]] == [(20, 6), (10, 20), (2, 10)]


@pytest.mark.parametrize(("roll", "pitch"), [(0, 0), (0, 30), (0, 45), (35, 0), (-20, 25)])
def test_mn_is_close_to_the_exact_min_max_inside_its_envelope(vehicle, eff, roll, pitch):
    u_d = _still(vehicle, roll, pitch)
    mn = make_allocator("mn", eff, vehicle)
    result = mn.allocate(u_d, _input(vehicle))
    exact = make_allocator("mmx", eff, vehicle).allocate(u_d, _input(vehicle))
    assert mn.fallbacks == 0
    assert result.thrust_n.max() <= 1.03 * exact.thrust_n.max()
    np.testing.assert_allclose(eff.W @ result.F, u_d, atol=1e-9)


def test_guard_sends_out_of_envelope_inputs_to_mmx(vehicle, eff):
    mn = make_allocator("mn", eff, vehicle)
    u_d = _still(vehicle, 0, 80)
    result = mn.allocate(u_d, _input(vehicle))
    exact = make_allocator("mmx", eff, vehicle).allocate(u_d, _input(vehicle))
    assert result.flags & AllocationFlags.FALLBACK
    assert mn.fallbacks == 1 and mn.calls == 1
    np.testing.assert_allclose(result.Z, exact.Z)


def test_guard_catches_a_network_that_is_wrong(vehicle, eff):
    weights = MlpWeights.from_dict(WEIGHTS)
    broken = dataclasses.replace(weights, output_std=weights.output_std * 50)
    mn = NeuralMinMax(eff, vehicle, broken)
    result = mn.allocate(_still(vehicle, 0, 30), _input(vehicle))
    assert result.flags & AllocationFlags.FALLBACK
    exact = make_allocator("mmx", eff, vehicle).allocate(_still(vehicle, 0, 30), _input(vehicle))
    assert result.thrust_n.max() == pytest.approx(exact.thrust_n.max())


def test_weights_from_elsewhere_are_refused_with_a_reason():
    with pytest.raises(ValueError, match="not an MN weights file"):
        MlpWeights.from_dict({"format": "keras"})
    with pytest.raises(ValueError, match="activation"):
        MlpWeights.from_dict(WEIGHTS | {"activation": "relu"})


def test_weights_for_another_vehicle_are_never_trusted(vehicle, eff):
    other = dataclasses.replace(vehicle, sha256="0" * 64)
    mn = NeuralMinMax(eff, other)
    assert not mn.matches_vehicle
    result = mn.allocate(_still(vehicle, 0, 30), _input(vehicle))
    assert result.flags & AllocationFlags.FALLBACK and mn.fallbacks == 1
