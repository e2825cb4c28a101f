"""Seeded sensor errors: white noise plus a Gauss–Markov bias, and a fixed delay line."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from enum import IntEnum
from typing import Generic, TypeVar

import numpy as np

__all__ = ["BLOCK_FRAMES", "DelayLine", "SensorNoise", "Stream", "per_sample_sigma", "stream_rng"]

BLOCK_FRAMES = 256
"""Rows of draws a noise source takes from its generator at once."""


def per_sample_sigma(density: float, dt_s: float) -> float:
    """White noise of density σ_d (per √Hz) sampled every dt: σ = σ_d·√f."""
    return density / math.sqrt(dt_s)


class SensorNoise:
    """Per-axis error e = b + σ_w·n, b_{k+1} = b_k·exp(−Δt/τ) + σ_b·√Δt·n' (Gazebo's IMU model);
    b starts at a seeded Gaussian turn-on value. With every σ zero it draws nothing. The
    compiled core steps the same model on the same blocks of draws
    (_compiled_sensors.measure_into)."""

    def __init__(
        self,
        rng: np.random.Generator,
        dt_s: float,
        white_sigma: Sequence[float],
        walk_density: Sequence[float] | None = None,
        tau_s: float = math.inf,
        turn_on_sigma: float = 0.0,
    ) -> None:
        self._rng = rng
        self.axes = len(white_sigma)
        self.white = [float(v) for v in white_sigma]
        walk = walk_density if walk_density is not None else [0.0] * self.axes
        self.walk = [float(v) * math.sqrt(dt_s) for v in walk]  # σ_b·√Δt
        self.decay = math.exp(-dt_s / tau_s)
        self.bias = [0.0] * self.axes
        if turn_on_sigma:
            self.bias = (turn_on_sigma * rng.standard_normal(self.axes)).tolist()
        self.active = bool(turn_on_sigma or any(self.white) or any(self.walk))
        self._draws: list[list[float]] = []
        self._next = 0

    def block(self) -> np.ndarray:
        """The next BLOCK_FRAMES rows of draws, each the walk's n' then the white n per axis
        (numpy's per-call cost: many frames are drawn at once)."""
        return self._rng.standard_normal((BLOCK_FRAMES, 2 * self.axes))

    def add(self, value: np.ndarray) -> np.ndarray:
        """The value as measured: the bias steps once, then value + bias + white noise."""
        if not self.active:
            return value
        if self._next == len(self._draws):
            self._draws = self.block().tolist()
            self._next = 0
        draws = self._draws[self._next]
        self._next += 1
        axes, decay, bias = self.axes, self.decay, self.bias
        measured = value.tolist()
        for i in range(axes):
            bias[i] = bias[i] * decay + self.walk[i] * draws[i]
            measured[i] += bias[i] + self.white[i] * draws[axes + i]
        return np.array(measured)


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
