"""Neural-network min–max (MN, §5.2): a 6-20-10-2 tanh MLP maps u_d to Z*, with a guard.

Because W N_W = 0, any Z meets the wrench; a wrong Z can only unbalance the units or push one
past its limit. So the output is checked: weights trained for another vehicle file, an input
outside the training envelope, a unit over its limit, or a peak thrust over 1 % above FD's own
sends the call to the exact min–max (MMX), counted. With a unit out the network (trained on four
units) is not asked: the unique three-unit allocation answers, flagged FALLBACK and counted.

Z only means something in a basis of null(W): the weights carry the N_W they were trained in.
The same matrix is used as is; another basis of the same plane gets Z through the exact 2×2
orthogonal map between the two; a different plane means the network is never asked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..effectiveness import Effectiveness
from ..rotation import Vec
from ..vehicle import Vehicle
from .base import AllocationFlags, AllocationInput, Allocator
from .mmx import ExactMinMax

__all__ = ["WEIGHTS_FORMAT", "MlpWeights", "NeuralMinMax"]

WEIGHTS_FORMAT = "octogcs-mn-2"
_BASIS_TOL = 1e-9
"""Largest entry-wise difference at which two nullspace bases count as the same matrix."""
_ENVELOPE_MARGIN = 0.05
"""How far (in normalised units) past the training inputs' range MN still trusts itself."""
_FD_TOLERANCE = 0.01
"""MN may be this much worse than FD's peak (where FD is already optimal, as in hover)."""


@dataclass(frozen=True)
class MlpWeights:
    """Layer matrices, input/output normalisation and the training-input box of one network."""

    layers: tuple[tuple[Vec, Vec], ...]  # (W, b) per layer; hidden layers use tanh
    input_mean: Vec
    input_std: Vec
    output_mean: Vec
    output_std: Vec
    input_low: Vec  # per normalised input: smallest value seen in training
    input_high: Vec
    nullspace_basis: Vec  # 8×2, the N_W the targets Z* were computed in
    metadata: dict[str, Any]

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> MlpWeights:
        """Weights from the trainer's JSON structure (see `sitl.nn.train`)."""
        if data.get("format") == "octogcs-mn-1":
            raise ValueError(
                "MN weights of format octogcs-mn-1 do not say which nullspace basis they were "
                "trained in: retrain them with `octo train-nn`"
            )
        if data.get("format") != WEIGHTS_FORMAT:
            raise ValueError(f"not an MN weights file (format {data.get('format')!r})")
        if data.get("activation") != "tanh":
            raise ValueError(f"unsupported activation {data.get('activation')!r}")
        layers = tuple(
            (np.array(layer["W"], dtype=float), np.array(layer["b"], dtype=float))
            for layer in data["layers"]
        )
        if layers[0][0].shape[1] != 6 or layers[-1][0].shape[0] != 2:
            raise ValueError("MN weights must map 6 inputs to 2 outputs")
        basis = np.array(data.get("nullspace_basis", []), dtype=float)
        if basis.shape != (8, 2):
            raise ValueError(f"MN weights' nullspace basis must be 8×2, not {basis.shape}")
        return cls(
            layers=layers,
            input_mean=np.array(data["input_mean"], dtype=float),
            input_std=np.array(data["input_std"], dtype=float),
            output_mean=np.array(data["output_mean"], dtype=float),
            output_std=np.array(data["output_std"], dtype=float),
            input_low=np.array(data["input_low"], dtype=float),
            input_high=np.array(data["input_high"], dtype=float),
            nullspace_basis=basis,
            metadata=dict(data.get("metadata", {})),
        )

    def normalise(self, u_d: Vec) -> Vec:
        """The network's input for a wrench."""
        x: Vec = (u_d - self.input_mean) / self.input_std
        return x

    def inside(self, x: Vec) -> bool:
        """Whether a normalised input lies in the (slightly widened) training box."""
        return all(
            low <= value <= high
            for value, low, high in zip(x.tolist(), *self._widened_box, strict=True)
        )

    @cached_property
    def _widened_box(self) -> tuple[list[float], list[float]]:
        """The training box widened by the margin, as plain floats (asked every step)."""
        return (
            [low - _ENVELOPE_MARGIN for low in self.input_low.tolist()],
            [high + _ENVELOPE_MARGIN for high in self.input_high.tolist()],
        )

    def predict(self, x: Vec) -> Vec:
        """Z = f_θ(u_d) for a normalised input, in newtons, in the basis it was trained in."""
        h = x
        for W, b in self.layers[:-1]:
            h = np.tanh(W @ h + b)
        W, b = self.layers[-1]
        z: Vec = (W @ h + b) * self.output_std + self.output_mean
        return z


class NeuralMinMax(Allocator):
    """Z from the MLP every control step; MMX answers (and is counted) when the guard trips."""

    name = "mn"
    description = "neural-network min-max: 6-20-10-2 MLP for Z, guarded, MMX fallback (§5.2)"

    def __init__(
        self, effectiveness: Effectiveness, vehicle: Vehicle, weights: MlpWeights | None = None
    ) -> None:
        super().__init__(effectiveness, vehicle)
        if weights is None:
            from .mn_default_weights import WEIGHTS

            weights = MlpWeights.from_dict(WEIGHTS)
        self.net = weights
        self.exact = ExactMinMax(effectiveness, vehicle)
        self.basis_map, self.notice = _basis_map(weights.nullspace_basis, effectiveness.N_W)
        if weights.metadata.get("vehicle_sha256") != vehicle.sha256:
            self.notice = "MN weights were trained for another vehicle file: MMX answers"
        self.calls = 0
        self.fallbacks = 0

    def reset(self) -> None:
        """Zero the counters too."""
        super().reset()
        self.calls = 0
        self.fallbacks = 0

    def network_z(self, x: Vec) -> Vec:
        """The network's Z for a normalised input, in the basis in use (no guard)."""
        z = self.net.predict(x)
        if self.basis_map is None:
            return z
        rotated: Vec = self.basis_map @ z
        return rotated

    def _solve(self, u_d: Vec, inp: AllocationInput) -> tuple[Vec, Vec, AllocationFlags]:
        self.calls += 1
        x = self.net.normalise(u_d)
        if self.notice is None and self.net.inside(x):
            p = self.eff.W_pinv @ u_d
            Z = self.network_z(x)
            F = p + self.eff.N_W @ Z
            peak, fd_peak = _peak_unit_force(F), _peak_unit_force(p)
            if peak <= inp.unit_limit_n and peak <= fd_peak * (1.0 + _FD_TOLERANCE):
                return F, Z, AllocationFlags.NONE
        self.fallbacks += 1
        F, Z, flags = self.exact._solve(u_d, inp)
        return F, Z, flags | AllocationFlags.FALLBACK

    def _solve_units_out(self, u_d: Vec, inp: AllocationInput) -> tuple[Vec, Vec, AllocationFlags]:
        """The network was trained on four units: its guard refuses, the unique answer stands."""
        self.calls += 1
        self.fallbacks += 1
        F, Z, flags = super()._solve_units_out(u_d, inp)
        return F, Z, flags | AllocationFlags.FALLBACK


def _basis_map(trained: Vec, in_use: Vec) -> tuple[Vec | None, str | None]:
    """The map R with Z_in_use = R Z_trained (None: the same matrix), or why there is none.

    F = N_t Z_t = N_u R Z_t needs N_t = N_u R: R = N_uᵀ N_t, exact when both are orthonormal
    bases of one plane, and then R is orthogonal (a rotation or a reflection).
    """
    if np.abs(trained - in_use).max() <= _BASIS_TOL:
        return None, None
    R = in_use.T @ trained
    same_plane = np.abs(in_use @ R - trained).max() <= _BASIS_TOL
    if not same_plane or np.abs(R.T @ R - np.eye(2)).max() > _BASIS_TOL:
        return None, "MN weights were trained in another nullspace than this W's: MMX answers"
    return R, None


def _peak_unit_force(F: Vec) -> float:
    """`peak_unit_thrust_n` in plain floats: on eight values 6× faster than numpy's (2 µs
    against 12 µs here), and MN's guard takes it twice a step."""
    values = F.tolist()
    return max(math.hypot(values[i], values[i + 1]) for i in range(0, len(values), 2))
