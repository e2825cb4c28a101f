"""Seeded sensor errors: white noise plus a Gauss–Markov bias, and a fixed delay line."""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from enum import IntEnum
from typing import Generic, TypeVar

import numpy as np

__all__ = ["DelayLine", "SensorNoise", "Stream", "per_sample_sigma", "stream_rng"]


def per_sample_sigma(density: float, dt_s: float) -> float:
    """White noise of density σ_d (per √Hz) sampled every dt: σ = σ_d·√f."""
    return density / math.sqrt(dt_s)


class SensorNoise:
    """Per-axis error e = b + σ_w·n, b_{k+1} = b_k·exp(−Δt/τ) + σ_b·√Δt·n' (Gazebo's IMU model);
    b starts at a seeded Gaussian turn-on value. With every σ zero it draws nothing."""

    def __init__(
        self,
        rng: np.random.Generator,
        dt_s: float,
        white_sigma: Sequence[float],
        walk_density: Sequence[float] = (0.0,),
        tau_s: float = math.inf,
        turn_on_sigma: float = 0.0,
    ) -> None:
        self._rng = rng
        self._axes = len(white_sigma)
        self._white = np.asarray(white_sigma, dtype=float)
        self._walk = np.asarray(walk_density, dtype=float) * math.sqrt(dt_s)
        self._decay = math.exp(-dt_s / tau_s)
        self.bias = np.zeros(self._axes)
        if turn_on_sigma:
            self.bias = turn_on_sigma * rng.standard_normal(self._axes)
        self.active = bool(turn_on_sigma or np.any(self._white) or np.any(self._walk))

    def add(self, value: np.ndarray) -> np.ndarray:
        """The value as measured: the bias steps once, then value + bias + white noise."""
        if not self.active:
            return value
        draws = self._rng.standard_normal(2 * self._axes)
        self.bias = self.bias * self._decay + self._walk * draws[: self._axes]
        measured: np.ndarray = value + self.bias + self._white * draws[self._axes :]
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
