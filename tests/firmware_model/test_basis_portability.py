"""N_W and the allocators' answers are the same under each OpenBLAS kernel a host may pick
(the SVD of W returns its nullspace basis rotated on some of them)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from ..blas_kernels import KERNELS, on_x86_64, run_python

pytestmark = pytest.mark.processes

_PROBE = """
import json, math
import numpy as np
from firmware_model import AllocationInput, Effectiveness, default_vehicle_path, make_allocator
from firmware_model import parse_vehicle
from firmware_model.rotation import euler_to_rot

path = default_vehicle_path()
vehicle = parse_vehicle(path.read_bytes(), str(path))
eff = Effectiveness.from_geometry(vehicle.geometry)
inp = AllocationInput(0.0, np.zeros(4), np.zeros(4), 2 * vehicle.motor_limit_n)
mass_g = vehicle.body.mass_kg * vehicle.body.gravity_mps2
answers = {}
for name in ("mn", "mmx", "fd"):
    allocator = make_allocator(name, eff, vehicle)
    rows = []
    for roll, pitch in [(0, 0), (0, 30), (0, 45), (35, 0), (-20, 25)]:
        R = euler_to_rot(math.radians(roll), math.radians(pitch), 0.0)
        u_d = np.concatenate([-R.T @ [0.0, 0.0, mass_g], [0.02, -0.01, 0.03]])
        rows.append(allocator.allocate(u_d, inp).F.tolist())
    answers[name] = rows
    answers[name + "_fallbacks"] = getattr(allocator, "fallbacks", 0)
print(json.dumps({"N_W": eff.N_W.tolist(), **answers}))
"""


@on_x86_64
def test_nullspace_basis_and_allocations_agree_under_every_blas_kernel():
    reference = json.loads(run_python(["-c", _PROBE], None))
    for kernel in KERNELS:
        other = json.loads(run_python(["-c", _PROBE], kernel))
        np.testing.assert_allclose(other["N_W"], reference["N_W"], rtol=0, atol=1e-12)
        for name in ("mn", "mmx", "fd"):
            np.testing.assert_allclose(other[name], reference[name], rtol=0, atol=1e-9)
        assert other["mn_fallbacks"] == reference["mn_fallbacks"] == 0
