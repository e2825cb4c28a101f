"""MN's offline side: the LM Jacobian, a real (tiny) training run, and numpy/torch agreement."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
import torch
from torch.func import jacrev

from firmware_model import Effectiveness
from firmware_model.allocators.mn import MlpWeights
from sitl.nn.dataset import Dataset, envelope_wrenches, targets_for
from sitl.nn.train import _Mlp, train

from ..blas_kernels import KERNELS, on_x86_64, run_python


def _provenance(vehicle):
    basis = Effectiveness.from_geometry(vehicle.geometry).N_W.tolist()
    return {"flights": 0, "vehicle_sha256": vehicle.sha256, "nullspace_basis": basis}


def _tiny_dataset(vehicle, count=300):
    u_d = envelope_wrenches(count, seed=4, vehicle=vehicle)
    return Dataset(u_d, targets_for(u_d, "mmx", vehicle), np.full(count, -1), _provenance(vehicle))


_PIPELINE = """
import ctypes, json, sys
from pathlib import Path
import numpy as np
import torch
from firmware_model import Effectiveness
from sitl.nn.dataset import Dataset, FlightJob, envelope_wrenches, fly, targets_for
from sitl.nn.train import train
from sitl.vehicle_file import load_vehicle

torch.set_num_threads(int(sys.argv[1]))
vehicle = load_vehicle()
u_d = np.concatenate(
    [fly(FlightJob(0, "pitch", 30.0, 2.0, 2.0, 7), vehicle), envelope_wrenches(100, 4, vehicle)]
)
basis = Effectiveness.from_geometry(vehicle.geometry).N_W.tolist()
provenance = {"flights": 0, "vehicle_sha256": vehicle.sha256, "nullspace_basis": basis}
dataset = Dataset(u_d, targets_for(u_d, "mmx", vehicle), np.full(len(u_d), -1), provenance)
held_out = np.arange(len(u_d)) % 4 == 0
weights = train(dataset, held_out, epochs=8, seed=9).weights
theta = [v for layer in weights["layers"] for key in ("W", "b") for v in np.ravel(layer[key])]
(openblas,) = Path(np.__path__[0] + ".libs").glob("libscipy_openblas*.so")
corename = ctypes.CDLL(str(openblas)).scipy_openblas_get_corename64_
corename.restype = ctypes.c_char_p
kernel = corename().decode()
print(json.dumps({"kernel": kernel, "u_d": u_d.tolist(), "Z": dataset.Z.tolist(), "theta": theta}))
"""


def _pipeline(threads: int, kernel: str | None) -> dict[str, Any]:
    """The pipeline's outputs as arrays, and "kernel": the OpenBLAS core numpy ran on."""
    out = json.loads(run_python(["-c", _PIPELINE, str(threads)], kernel))
    return {key: value if key == "kernel" else np.array(value) for key, value in out.items()}


@pytest.mark.processes
@on_x86_64
def test_dataset_and_training_agree_across_blas_kernels_and_thread_counts():
    """What travels between hosts: a flight's wrenches, their Z* and an LM run agree to rounding
    (not bit for bit: BLAS kernels round differently) under another kernel and thread count.

    "Another kernel" is one this host does not pick for itself, as OpenBLAS itself reports it
    (a fixed choice such as Haswell is an AVX2 host's own default)."""
    here = _pipeline(2, None)
    other = next(k for k in KERNELS if k.lower() != here["kernel"].lower())
    there = _pipeline(1, other)
    assert there["kernel"] != here["kernel"], (other, here["kernel"])
    np.testing.assert_allclose(there["u_d"], here["u_d"], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(there["Z"], here["Z"], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(there["theta"], here["theta"], rtol=1e-9, atol=1e-9)


def test_autograd_jacobian_matches_torch_func():
    net = _Mlp((6, 20, 10, 2), torch.Generator().manual_seed(1))
    x = torch.randn(7, 6, dtype=torch.float64)
    ours = net.jacobian(x)
    reference = jacrev(lambda theta: net.forward(theta, x))(net.theta).reshape(14, -1)
    torch.testing.assert_close(ours, reference, rtol=1e-12, atol=1e-12)


def test_the_jacobian_carries_no_autograd_graph(vehicle):
    """A J that kept its graph chained each LM step's θ to every earlier epoch's: memory grew by
    one J an epoch (24 GB by epoch 120 of an outdoor-world training, killed by the OOM killer)."""
    net = _Mlp((6, 20, 10, 2), torch.Generator().manual_seed(0))
    x = torch.from_numpy(envelope_wrenches(50, seed=4, vehicle=vehicle) / 50.0)
    J = net.jacobian(x)
    assert not J.requires_grad and J.grad_fn is None
    assert J.shape == (100, net.theta.numel())


def test_lm_training_lowers_the_loss_tenfold_in_seconds(vehicle):
    dataset = _tiny_dataset(vehicle)
    held_out = np.zeros(len(dataset.u_d), bool)
    held_out[::5] = True
    result = train(dataset, held_out, epochs=40, seed=3)
    assert result.train_loss[-1] <= result.train_loss[0] / 10
    assert result.val_loss[result.best_epoch] == min(result.val_loss)


def test_training_is_deterministic_for_a_seed(vehicle):
    dataset = _tiny_dataset(vehicle, 120)
    held_out = np.zeros(len(dataset.u_d), bool)
    held_out[::4] = True
    a, b = (train(dataset, held_out, epochs=5, seed=9) for _ in range(2))
    assert a.train_loss == b.train_loss and a.weights["layers"] == b.weights["layers"]


def test_numpy_inference_matches_the_torch_network(vehicle):
    dataset = _tiny_dataset(vehicle, 120)
    held_out = np.zeros(len(dataset.u_d), bool)
    held_out[::4] = True
    result = train(dataset, held_out, epochs=3, seed=2)
    weights = MlpWeights.from_dict(result.weights)
    net = _Mlp((6, 20, 10, 2), torch.Generator())
    theta = torch.cat(
        [
            torch.tensor(v, dtype=torch.float64).reshape(-1)
            for layer in result.weights["layers"]
            for v in (layer["W"], layer["b"])
        ]
    )
    for u_d in dataset.u_d[:20]:
        x = weights.normalise(u_d)
        expected = net.forward(theta, torch.from_numpy(x[None, :]))[0].numpy()
        np.testing.assert_allclose(
            weights.predict(x), expected * weights.output_std + weights.output_mean, rtol=1e-12
        )
