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


def _turned(eff, Q):
    """The same effectiveness with N_W in another orthonormal basis of its nullspace."""
    return dataclasses.replace(eff, N_W=eff.N_W @ Q)


def _rotation(angle_deg):
    c, s = math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg))
    return np.array([[c, -s], [s, c]])


OTHER_BASES = {
    "rotated 32 deg": _rotation(32.0),
    "rotated 180 deg": _rotation(180.0),
    "reflected": np.array([[1.0, 0.0], [0.0, -1.0]]),
    "reflected and rotated": np.array([[-1.0, 0.0], [0.0, 1.0]]) @ _rotation(-121.0),
}


def test_default_weights_are_for_this_vehicle_network_and_basis(vehicle, eff):
    mn = make_allocator("mn", eff, vehicle)
    assert isinstance(mn, NeuralMinMax)
    assert mn.notice is None and mn.basis_map is None
    np.testing.assert_allclose(WEIGHTS["nullspace_basis"], eff.N_W, atol=1e-12)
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
    with pytest.raises(ValueError, match="nullspace basis they were trained in"):
        MlpWeights.from_dict(WEIGHTS | {"format": "octogcs-mn-1"})
    with pytest.raises(ValueError, match="8×2"):
        MlpWeights.from_dict(WEIGHTS | {"nullspace_basis": [[1.0, 0.0]] * 6})
    with pytest.raises(ValueError, match="8×2"):
        MlpWeights.from_dict({k: v for k, v in WEIGHTS.items() if k != "nullspace_basis"})


@pytest.mark.parametrize("basis", OTHER_BASES.values(), ids=OTHER_BASES.keys())
def test_mn_gives_the_same_allocation_in_any_basis_of_the_nullspace(vehicle, eff, basis):
    """Another LAPACK may hand N_W back rotated or reflected: MN maps Z into it, exactly."""
    here, there = (
        make_allocator("mn", eff, vehicle),
        make_allocator("mn", _turned(eff, basis), vehicle),
    )
    assert there.notice is None
    np.testing.assert_allclose(there.basis_map, basis.T, atol=1e-12)
    for roll, pitch in [(0, 0), (0, 30), (0, 45), (35, 0), (-20, 25), (10, -40)]:
        u_d = _still(vehicle, roll, pitch) + np.array([0.5, -0.3, 1.0, 0.05, -0.04, 0.02])
        a, b = here.allocate(u_d, _input(vehicle)), there.allocate(u_d, _input(vehicle))
        np.testing.assert_allclose(b.F, a.F, rtol=0, atol=1e-9)
        np.testing.assert_allclose(basis @ b.Z, a.Z, atol=1e-9)
    assert here.fallbacks == there.fallbacks == 0


def test_weights_trained_in_another_nullspace_are_refused_and_counted(vehicle, eff):
    """A basis of another plane (another geometry's W) cannot be mapped: MMX answers, counted."""
    weights = MlpWeights.from_dict(WEIGHTS)
    plane = np.linalg.qr(np.random.default_rng(5).standard_normal((8, 2)))[0]
    mn = NeuralMinMax(eff, vehicle, dataclasses.replace(weights, nullspace_basis=plane))
    assert mn.notice is not None and "another nullspace" in mn.notice
    exact = make_allocator("mmx", eff, vehicle)
    for pitch in (0, 20):
        result = mn.allocate(_still(vehicle, 0, pitch), _input(vehicle))
        assert result.flags & AllocationFlags.FALLBACK
        best = exact.allocate(_still(vehicle, 0, pitch), _input(vehicle))
        np.testing.assert_allclose(result.F, best.F)
    assert (mn.calls, mn.fallbacks) == (2, 2)


def test_weights_for_another_vehicle_are_never_trusted(vehicle, eff):
    other = dataclasses.replace(vehicle, sha256="0" * 64)
    mn = NeuralMinMax(eff, other)
    assert mn.notice is not None and "another vehicle file" in mn.notice
    result = mn.allocate(_still(vehicle, 0, 30), _input(vehicle))
    assert result.flags & AllocationFlags.FALLBACK and mn.fallbacks == 1
