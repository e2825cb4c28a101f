"""Whole MN flights do not depend on which basis of null(W) a factorisation would return."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from firmware_model import Effectiveness, FlightCore
from sitl.runs import inprocess
from sitl.runs.scenarios import get_scenario

from ..blas_kernels import on_x86_64, run_python

_BUILD = Effectiveness.from_geometry.__func__  # type: ignore[attr-defined]
_TIMES = ("wall_time_s", "alloc_us")
_ROTATED_32 = np.array(
    [[math.cos(0.56), -math.sin(0.56)], [math.sin(0.56), math.cos(0.56)]]
)  # ≈ 32°, as one host's OpenBLAS kernel turned the SVD's basis
_REFLECTED = np.array([[0.0, 1.0], [1.0, 0.0]])


def _scores(name, vehicle):
    result = inprocess.run(get_scenario(name), vehicle, "mn", seed=0)
    return {key: value for key, value in result.items() if key not in _TIMES}


def _use_basis(monkeypatch, Q):
    def turned(cls, geometry):
        eff = _BUILD(cls, geometry)
        return dataclasses.replace(eff, N_W=eff.N_W @ Q)

    monkeypatch.setattr(Effectiveness, "from_geometry", classmethod(turned))


@pytest.mark.parametrize("name", ["pitch45", "roll35"])
def test_mn_flights_give_the_same_json_in_a_rotated_or_reflected_basis(monkeypatch, vehicle, name):
    reference = _scores(name, vehicle)
    assert reference["mn_fallback_steps"] == 0 and not reference["diverged"]
    default_N_W = FlightCore(vehicle, "mn").eff.N_W
    for Q in (_ROTATED_32, _REFLECTED):
        _use_basis(monkeypatch, Q)
        core = FlightCore(vehicle, "mn")
        np.testing.assert_allclose(core.eff.N_W, default_N_W @ Q)  # the flight below uses it
        assert core.allocator.basis_map is not None
        assert _scores(name, vehicle) == reference


@pytest.mark.processes
@on_x86_64
@pytest.mark.parametrize("name", ["pitch45", "roll35"])
def test_mn_flights_give_the_same_json_under_the_haswell_blas_kernel(vehicle, name):
    """The kernel whose SVD basis once broke MN on another host (docs/allocation.md)."""
    args = ["-m", "sitl", "scenario", name, "--allocator", "mn", "--json"]
    there = json.loads(run_python(args, "Haswell"))
    assert {k: v for k, v in there.items() if k not in _TIMES} == _scores(name, vehicle)
