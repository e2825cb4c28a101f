"""Wind at the vehicle: mean wind + Dryden turbulence (MIL-F-8785C, low altitude) + 1-cosine gusts.

The turbulence is Taylor's frozen field carried past the vehicle at the mean wind speed (in hover
the vehicle's own speed is small; ours), each axis an exactly discretised Dryden filter; axes:
u along the mean wind, v across it (to its right), w down. Equations in docs/physics.md.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from .core import compiled_kernels
from .noise import Stream, stream_rng
from .world import WindParams

__all__ = ["DrydenScales", "WindField", "dryden_scales", "one_minus_cosine"]

_FT_M = 0.3048
_KT_MPS = 1852.0 / 3600.0
_MIN_HEIGHT_FT = 10.0  # MIL-F-8785C's low-altitude model is defined from 10 ft
_MAX_HEIGHT_FT = 1000.0  # ... up to 1000 ft, where the medium/high-altitude model takes over
_SQRT3 = math.sqrt(3.0)
_DRAWS_PER_STEP = 5  # u one normal, v two, w two, in that order
_BLOCK_STEPS = 256


@dataclass(frozen=True)
class DrydenScales:
    """Scale lengths L and intensities σ of the three axes at one height."""

    length_u_m: float  # L_u = L_v
    length_w_m: float
    sigma_u_mps: float  # σ_u = σ_v
    sigma_w_mps: float


def dryden_scales(height_m: float, w20_kt: float) -> DrydenScales:
    """MIL-F-8785C low altitude, h in feet clamped to [10, 1000]: L_w = h, σ_w = 0.1·W20,
    L_u = L_v = h/(0.177 + 0.000823h)^1.2, σ_u = σ_v = σ_w/(0.177 + 0.000823h)^0.4."""
    return _scales_at(min(_MAX_HEIGHT_FT, max(_MIN_HEIGHT_FT, height_m / _FT_M)), w20_kt)


@functools.lru_cache(maxsize=64)
def _scales_at(h_ft: float, w20_kt: float) -> DrydenScales:
    """The scales at a clamped height (cached: low flights all sit on the 10 ft floor)."""
    base = 0.177 + 0.000823 * h_ft
    sigma_w = 0.1 * w20_kt * _KT_MPS
    return DrydenScales(
        length_u_m=h_ft / base**1.2 * _FT_M,
        length_w_m=h_ft * _FT_M,
        sigma_u_mps=sigma_w / base**0.4,
        sigma_w_mps=sigma_w,
    )


def one_minus_cosine(since_start_s: float, amplitude_mps: float, duration_s: float) -> float:
    """A 1-cosine gust: A/2·(1 − cos(2π t/D)) for 0 ≤ t ≤ D, else 0."""
    if not 0.0 <= since_start_s <= duration_s:
        return 0.0
    return 0.5 * amplitude_mps * (1.0 - math.cos(2.0 * math.pi * since_start_s / duration_s))


@functools.lru_cache(maxsize=64)
def _first_order_step(
    sigma: float, length_m: float, speed_mps: float, dt_s: float
) -> tuple[float, float]:
    """u_{k+1} = e^{−VΔt/L} u_k + σ√(1 − e^{−2VΔt/L}) n: the decay and the noise gain."""
    decay = math.exp(-speed_mps * dt_s / length_m)
    return decay, sigma * math.sqrt(1.0 - decay * decay)


@functools.lru_cache(maxsize=64)
def _second_order_step(sigma: float, p: float, dt_s: float) -> tuple[float, ...]:
    """e^{AΔt} = e^{−pΔt}[[1 + pΔt, Δt], [−p²Δt, 1 − pΔt]] and the Cholesky factor of
    Q_d = q ∫₀^Δt e^{−2ps} [s, 1 − ps]ᵀ[s, 1 − ps] ds, from I_n = ∫₀^Δt sⁿ e^{−2ps} ds."""
    q = sigma * sigma / p
    e = math.exp(-p * dt_s)
    a = 2.0 * p
    ea = math.exp(-a * dt_s)
    i0 = (1.0 - ea) / a
    i1 = (i0 - dt_s * ea) / a
    i2 = (2.0 * i1 - dt_s * dt_s * ea) / a
    q11 = q * i2
    q12 = q * (i1 - p * i2)
    q22 = q * (i0 - 2.0 * p * i1 + p * p * i2)
    l11 = math.sqrt(q11)
    l21 = q12 / l11
    l22 = math.sqrt(max(0.0, q22 - l21 * l21))
    return e * (1.0 + p * dt_s), e * dt_s, -e * p * p * dt_s, e * (1.0 - p * dt_s), l11, l21, l22


class _FirstOrder:
    """Dryden H_u = σ√(2L/πV)/(1 + (L/V)s): an exact Gauss–Markov step, stationary from the
    start."""

    def __init__(self, rng: np.random.Generator) -> None:
        self._rng = rng
        self.value = 0.0
        self._started = False

    def step(self, sigma: float, length_m: float, speed_mps: float, dt_s: float) -> float:
        if not self._started:
            self.value = sigma * self._rng.standard_normal()
            self._started = True
            return self.value
        decay, gain = _first_order_step(sigma, length_m, speed_mps, dt_s)
        self.value = decay * self.value + gain * self._rng.standard_normal()
        return self.value


class _SecondOrder:
    """Dryden H_v, H_w = σ√(L/πV)(1 + √3(L/V)s)/(1 + (L/V)s)²: with p = V/L the state space
    x1'' = −2p x1' − p² x1 + ξ, y = p² x1 + √3 p x2, ξ white of intensity q = σ²/p, stepped by
    its exact transition e^{AΔt} and exact process-noise covariance; stationary from the start."""

    def __init__(self, rng: np.random.Generator) -> None:
        self._rng = rng
        self._x1 = self._x2 = 0.0
        self._started = False

    def step(self, sigma: float, length_m: float, speed_mps: float, dt_s: float) -> float:
        p = speed_mps / length_m
        n1, n2 = self._rng.standard_normal(2).tolist()
        if not self._started:  # the stationary covariance: diag(q/4p³, q/4p), q = σ²/p
            self._x1 = sigma / (2.0 * p * p) * n1
            self._x2 = sigma / (2.0 * p) * n2
            self._started = True
        else:
            f11, f12, f21, f22, l11, l21, l22 = _second_order_step(sigma, p, dt_s)
            x1, x2 = self._x1, self._x2
            self._x1 = f11 * x1 + f12 * x2 + l11 * n1
            self._x2 = f21 * x1 + f22 * x2 + l21 * n1 + l22 * n2
        return p * p * self._x1 + _SQRT3 * p * self._x2


class _Gusts:
    """1-cosine gusts along the mean wind, starting after seeded exponential intervals."""

    def __init__(self, params: WindParams, rng: np.random.Generator) -> None:
        self._rng = rng
        self._amplitude = params.gust_amplitude_mps
        self._duration = params.gust_duration_s
        self._interval = params.gust_mean_interval_s
        self.start_s = self._rng.exponential(self._interval)

    def speed(self, time_s: float) -> float:
        while time_s > self.start_s + self._duration:
            self.start_s += self._duration + self._rng.exponential(self._interval)
        return one_minus_cosine(time_s - self.start_s, self._amplitude, self._duration)


class WindField:
    """The wind at the vehicle, NED; `sample` is called once a frame with the frame's length.
    `compiled` steps the Dryden filters in the compiled core's kernel (core.py), on the same
    draws of the same stream drawn in blocks: the same values."""

    def __init__(self, params: WindParams, seed: int, compiled: bool = False) -> None:
        self.params = params
        from_rad = math.radians(params.mean_from_deg)
        self.along = (-math.cos(from_rad), -math.sin(from_rad), 0.0)  # where the wind blows to
        self.across = (-self.along[1], self.along[0], 0.0)  # 90° to its right, seen from above
        self._speed_mps = max(params.mean_speed_mps, params.frozen_field_min_speed_mps)
        turbulence_rng = stream_rng(seed, Stream.TURBULENCE)
        self._turbulent = params.turbulence_w20_kt > 0.0
        self._u = _FirstOrder(turbulence_rng)
        self._v = _SecondOrder(turbulence_rng)
        self._w = _SecondOrder(turbulence_rng)
        self._gusts = (
            _Gusts(params, stream_rng(seed, Stream.GUSTS))
            if params.gust_amplitude_mps > 0.0
            else None
        )
        self.active = self._turbulent or self._gusts is not None or params.mean_speed_mps > 0.0
        kernels = compiled_kernels() if compiled else None
        self._kernel = None if kernels is None else kernels.turbulence_step
        self._rng = turbulence_rng
        self._filters = np.zeros(6)  # started, u, v's x1 x2, w's x1 x2
        self._block = np.zeros((0, _DRAWS_PER_STEP))
        self._next = 0
        self._out = np.zeros(3)

    def turbulence(self, height_m: float, dt_s: float) -> tuple[float, float, float]:
        """One step of the Dryden filters: (u, v, w) in the wind axes, m/s."""
        if not self._turbulent:
            return 0.0, 0.0, 0.0
        if self._kernel is not None:
            return self._turbulence_compiled(height_m, dt_s)
        scales = dryden_scales(height_m, self.params.turbulence_w20_kt)
        speed = self._speed_mps
        return (
            self._u.step(scales.sigma_u_mps, scales.length_u_m, speed, dt_s),
            self._v.step(scales.sigma_u_mps, scales.length_u_m, speed, dt_s),
            self._w.step(scales.sigma_w_mps, scales.length_w_m, speed, dt_s),
        )

    def _turbulence_compiled(self, height_m: float, dt_s: float) -> tuple[float, float, float]:
        """`turbulence` by the kernel, the stream's normals drawn many steps at a time."""
        if self._next == len(self._block):
            self._block = self._rng.standard_normal((_BLOCK_STEPS, _DRAWS_PER_STEP))
            self._next = 0
        w20_kt, speed = self.params.turbulence_w20_kt, self._speed_mps
        self._kernel(
            self._filters, self._block, self._next, height_m, w20_kt, speed, dt_s, self._out
        )
        self._next += 1
        u, v, w = self._out.tolist()
        return u, v, w

    def sample(self, time_s: float, height_m: float, dt_s: float) -> list[float]:
        """Mean + gust along the wind, turbulence in the wind axes, for the next `dt_s`."""
        u, v, w = self.turbulence(height_m, dt_s)
        gust = self._gusts.speed(time_s) if self._gusts is not None else 0.0
        along = self.params.mean_speed_mps + gust + u
        (an, ae, _), (cn, ce, _) = self.along, self.across
        return [along * an + v * cn, along * ae + v * ce, w]
