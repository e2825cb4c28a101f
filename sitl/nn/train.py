"""Levenberg–Marquardt training of the 6-20-10-2 MLP (torch, float64, deterministic).

torch has no LM: each epoch builds the Jacobian of the residuals from autograd's per-sample
pre-activation gradients (exact, one backward pass per output), then takes damped Gauss–Newton
steps (JᵀJ + μI) δ = −Jᵀr, as MATLAB's trainlm does: μ shrinks ×0.1 after a step that lowers
the loss and grows ×10 until one does. The paper's "learning rate 0.01" has no meaning in LM;
we read it as trainlm's initial damping μ0 = 0.01. Training also stops, like trainlm's
validation check, once the validation loss has not improved for `patience` epochs.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from firmware_model.allocators.mn import WEIGHTS_FORMAT

from .dataset import Dataset

__all__ = ["HIDDEN", "TrainResult", "train"]

HIDDEN = (20, 10)
_MU_DECREASE, _MU_INCREASE, _MU_MAX = 0.1, 10.0, 1e10


@dataclass(frozen=True)
class TrainResult:
    """The best-epoch weights (in the firmware's JSON structure) and the loss history."""

    weights: dict[str, Any]
    train_loss: list[float]
    val_loss: list[float]
    best_epoch: int
    stop_reason: str


class _Mlp:
    """A tanh MLP over one flat parameter vector, so LM can update it in place."""

    def __init__(self, sizes: tuple[int, ...], generator: torch.Generator) -> None:
        self.shapes = [(sizes[k + 1], sizes[k]) for k in range(len(sizes) - 1)]
        chunks = []
        for rows, cols in self.shapes:
            bound = 1.0 / np.sqrt(cols)  # torch.nn.Linear's default initialisation
            W = (torch.rand(rows, cols, generator=generator, dtype=torch.float64) * 2 - 1) * bound
            b = (torch.rand(rows, generator=generator, dtype=torch.float64) * 2 - 1) * bound
            chunks += [W.reshape(-1), b]
        self.theta = torch.cat(chunks)

    def unpack(self, theta: torch.Tensor) -> list[tuple[torch.Tensor, torch.Tensor]]:
        layers, offset = [], 0
        for rows, cols in self.shapes:
            W = theta[offset : offset + rows * cols].reshape(rows, cols)
            offset += rows * cols
            layers.append((W, theta[offset : offset + rows]))
            offset += rows
        return layers

    def forward(self, theta: torch.Tensor, x: torch.Tensor) -> torch.Tensor:
        h = x
        layers = self.unpack(theta)
        for W, b in layers[:-1]:
            h = torch.tanh(h @ W.T + b)
        W, b = layers[-1]
        return h @ W.T + b

    def jacobian(self, x: torch.Tensor) -> torch.Tensor:
        """d output / d θ for every sample and output: (n·outputs) × len(θ), via autograd."""
        layers = [(W.detach(), b.detach()) for W, b in self.unpack(self.theta)]
        activations = [x]
        pre: list[torch.Tensor] = []
        h = x
        for W, b in layers[:-1]:
            z = (h @ W.T + b).requires_grad_(True)
            pre.append(z)
            h = torch.tanh(z)
            activations.append(h.detach())  # J's values only: a graph here would chain epochs
        W_out, b_out = layers[-1]
        out = h @ W_out.T + b_out
        n, outputs = out.shape
        rows = []
        for k in range(outputs):
            deltas = torch.autograd.grad(out[:, k].sum(), pre, retain_graph=True)
            parts = []
            for delta, a in zip(deltas, activations[:-1], strict=True):
                parts += [torch.einsum("ni,nj->nij", delta, a).reshape(n, -1), delta]
            last = torch.zeros(n, outputs, dtype=x.dtype)
            last[:, k] = 1.0
            parts += [torch.einsum("ni,nj->nij", last, activations[-1]).reshape(n, -1), last]
            rows.append(torch.cat(parts, dim=1))
        return torch.stack(rows, dim=1).reshape(n * outputs, -1)


def train(
    dataset: Dataset,
    validation: np.ndarray,
    epochs: int = 500,
    tolerance: float = 1e-5,
    mu0: float = 0.01,
    seed: int = 0,
    progress: Callable[[int, float, float], None] | None = None,
    patience: int = 25,
) -> TrainResult:
    """Fit Z* = f(u_d) by LM on the rows not in `validation` (a boolean mask); keep the best
    epoch by validation loss. Losses are mean squared errors in normalised output units."""
    torch.manual_seed(seed)
    generator = torch.Generator().manual_seed(seed)
    train_rows = ~validation
    x_all = dataset.u_d
    y_all = dataset.Z
    x_mean, x_std = x_all[train_rows].mean(0), x_all[train_rows].std(0) + 1e-9
    y_mean, y_std = y_all[train_rows].mean(0), y_all[train_rows].std(0) + 1e-9
    xn = torch.from_numpy((x_all - x_mean) / x_std)
    yn = torch.from_numpy((y_all - y_mean) / y_std)
    x_tr, y_tr = xn[torch.from_numpy(train_rows)], yn[torch.from_numpy(train_rows)]
    x_va, y_va = xn[torch.from_numpy(validation)], yn[torch.from_numpy(validation)]
    net = _Mlp((6, *HIDDEN, 2), generator)

    def loss(theta: torch.Tensor, x: torch.Tensor, y: torch.Tensor) -> float:
        with torch.no_grad():
            return float(((net.forward(theta, x) - y) ** 2).mean())

    mu = mu0
    train_hist, val_hist = [loss(net.theta, x_tr, y_tr)], [loss(net.theta, x_va, y_va)]
    best_theta, best_epoch = net.theta.clone(), 0
    stop = "epochs"
    eye = torch.eye(net.theta.numel(), dtype=torch.float64)
    for epoch in range(1, epochs + 1):
        J = net.jacobian(x_tr)
        r = (net.forward(net.theta, x_tr) - y_tr).reshape(-1)
        JtJ, Jtr = J.T @ J, J.T @ r
        current = train_hist[-1]
        while True:
            step = torch.linalg.solve(JtJ + mu * eye, -Jtr)
            candidate = net.theta + step
            trial = loss(candidate, x_tr, y_tr)
            if trial < current:
                net.theta = candidate
                mu = max(mu * _MU_DECREASE, 1e-12)
                break
            mu *= _MU_INCREASE
            if mu > _MU_MAX:
                break
        train_hist.append(loss(net.theta, x_tr, y_tr))
        val_hist.append(loss(net.theta, x_va, y_va))
        if val_hist[-1] < val_hist[best_epoch]:
            best_theta, best_epoch = net.theta.clone(), epoch
        if progress is not None:
            progress(epoch, train_hist[-1], val_hist[-1])
        if mu > _MU_MAX:
            stop = "damping exceeded 1e10 (no step lowers the loss)"
            break
        if train_hist[-1] < tolerance:
            stop = f"training loss below the tolerance {tolerance:g}"
            break
        if epoch - best_epoch >= patience:
            stop = f"validation loss not improved for {patience} epochs"
            break
    layers = net.unpack(best_theta)
    x_low = ((x_all[train_rows] - x_mean) / x_std).min(0)
    x_high = ((x_all[train_rows] - x_mean) / x_std).max(0)
    weights = {
        "format": WEIGHTS_FORMAT,
        "activation": "tanh",
        "layers": [{"W": W.tolist(), "b": b.tolist()} for W, b in layers],
        "input_mean": x_mean.tolist(),
        "input_std": x_std.tolist(),
        "output_mean": y_mean.tolist(),
        "output_std": y_std.tolist(),
        "input_low": x_low.tolist(),
        "input_high": x_high.tolist(),
        "nullspace_basis": dataset.provenance["nullspace_basis"],
        "metadata": {
            **{k: v for k, v in dataset.provenance.items() if k != "nullspace_basis"},
            "train_seed": seed,
            "epochs_run": len(train_hist) - 1,
            "best_epoch": best_epoch,
            "stop_reason": stop,
            "mu0": mu0,
            "patience": patience,
            "tolerance": tolerance,
            "train_rows": int(train_rows.sum()),
            "validation_rows": int(validation.sum()),
            "train_loss": train_hist[best_epoch],
            "validation_loss": val_hist[best_epoch],
        },
    }
    return TrainResult(weights, train_hist, val_hist, best_epoch, stop)
