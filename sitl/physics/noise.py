"""Seeded sensor errors: white noise plus a Gauss–Markov bias, and a fixed delay line."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from enum import IntEnum
from typing import Generic, TypeVar

import numpy as np

from .core import compiled_kernels

__all__ = ["DelayLine", "SensorNoise", "Stream", "per_sample_sigma", "stream_rng"]

_BLOCK_FRAMES = 256


def per_sample_sigma(density: float, dt_s: float) -> float:
    """White noise of density σ_d (per √Hz) sampled every dt: σ = σ_d·√f."""
    return density / math.sqrt(dt_s)


class SensorNoise:
    """Per-axis error e = b + σ_w·n, b_{k+1} = b_k·exp(−Δt/τ) + σ_b·√Δt·n' (Gazebo's IMU model);
    b starts at a seeded Gaussian turn-on value. With every σ zero it draws nothing. `compiled`
    steps it in the compiled core's kernel (core.py), on the same draws: the same values."""

    def __init__(
        self,
        rng: np.random.Generator,
        dt_s: float,
        white_sigma: Sequence[float],
        walk_density: Sequence[float] | None = None,
        tau_s: float = math.inf,
        turn_on_sigma: float = 0.0,
        compiled: bool = False,
    ) -> None:
        self._rng = rng
        self._axes = len(white_sigma)
        self._white = [float(v) for v in white_sigma]
        walk = walk_density if walk_density is not None else [0.0] * self._axes
        self._walk = [float(v) * math.sqrt(dt_s) for v in walk]
        self._decay = math.exp(-dt_s / tau_s)
        self.bias: list[float] | np.ndarray = [0.0] * self._axes
        if turn_on_sigma:
            self.bias = (turn_on_sigma * rng.standard_normal(self._axes)).tolist()
        self.active = bool(turn_on_sigma or any(self._white) or any(self._walk))
        self._draws: list[list[float]] = []
        self._next = 0
        kernels = compiled_kernels() if compiled else None
        self._kernel = None if kernels is None else kernels.noise_add
        if self._kernel is not None:  # the kernel steps the bias in place
            self.bias = np.array(self.bias)
        self._arrays = (np.array(self._walk), np.array(self._white))
        self._block = np.zeros((0, 2 * self._axes))

    def add(self, value: np.ndarray) -> np.ndarray:
        """The value as measured: the bias steps once, then value + bias + white noise."""
        if not self.active:
            return value
        if self._kernel is not None:
            return self._add_compiled(value)
        if self._next == len(self._draws):  # numpy's per-call cost: draw many frames at once
            self._draws = self._rng.standard_normal((_BLOCK_FRAMES, 2 * self._axes)).tolist()
            self._next = 0
        draws = self._draws[self._next]
        self._next += 1
        axes, decay, bias = self._axes, self._decay, self.bias
        measured = value.tolist()
        for i in range(axes):
            bias[i] = bias[i] * decay + self._walk[i] * draws[i]
            measured[i] += bias[i] + self._white[i] * draws[axes + i]
        return np.array(measured)

    def _add_compiled(self, value: np.ndarray) -> np.ndarray:
        """`add` by the kernel: the same blocks of draws, kept as an array."""
        if self._next == len(self._block):
            self._block = self._rng.standard_normal((_BLOCK_FRAMES, 2 * self._axes))
            self._next = 0
        walk, white = self._arrays
        measured = np.empty(self._axes)
        self._kernel(value, self.bias, walk, white, self._decay, self._block, self._next, measured)
        self._next += 1
        return measured


_T = TypeVar("_T")


class DelayLine(Generic[_T]):
    """Hands back what was pushed `frames` pushes ago (the first value until it is that full)."""

    def __init__(self, frames: int) -> None:
        self._values: deque[_T] = deque(maxlen=frames + 1)

    def push(self, value: _T) -> _T:
        """Store this frame's value and return the delayed one."""
        self._values.append(value)
        return self._values[0]


class Stream(IntEnum):
    """The k of each noise source's generator default_rng([seed, k]); default_rng(seed) stays
    OctoPhysics's own (spread and initial offset), so a new source never shifts an old draw."""

    GYRO = 1
    ACCEL = 2
    MAG = 3
    BARO = 4
    GPS_POSITION = 5
    GPS_VELOCITY = 6
    UNIT_TILT = 7
    TURBULENCE = 8
    GUSTS = 9
    THRUST_MAP = 10
    UNIT_GYRO = 11


def stream_rng(seed: int, stream: Stream) -> np.random.Generator:
    """The generator of one noise source for a run's seed."""
    return np.random.default_rng([seed, int(stream)])
