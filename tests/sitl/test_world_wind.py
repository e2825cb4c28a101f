"""Dryden turbulence (MIL-F-8785C low altitude) and 1-cosine gusts against their definitions."""

import dataclasses
import itertools
import math

import numpy as np
import pytest
from scipy.signal import welch

from sitl.physics import load_world
from sitl.physics.wind import WindField, dryden_scales, one_minus_cosine

# Its module-scoped fixture is built once, on one worker.
pytestmark = pytest.mark.xdist_group("test_world_wind")

OUTDOOR = load_world("outdoor").wind
TURBULENCE_ONLY = dataclasses.replace(OUTDOOR, gust_amplitude_mps=0.0)
DT_S = 0.05  # the filters are discretised exactly: any step gives the same process
HEIGHT_M = 2.0  # below 10 ft: the model's floor


def test_scales_at_ten_feet_in_light_turbulence_are_the_standards():
    scales = dryden_scales(HEIGHT_M, 15.0)
    assert scales.length_w_m == pytest.approx(3.048)
    assert scales.length_u_m == pytest.approx(23.05, abs=0.01)  # 10/0.18523^1.2 ft
    assert scales.sigma_w_mps == pytest.approx(0.7717, abs=1e-4)  # 0.1 × 15 kt
    assert scales.sigma_u_mps == pytest.approx(1.515, abs=1e-3)
    high = dryden_scales(100.0 * 0.3048, 30.0)  # 100 ft, moderate
    assert high.length_w_m == pytest.approx(30.48)
    assert high.sigma_w_mps == pytest.approx(3.0 * 1852 / 3600)


@pytest.fixture(scope="module")
def turbulence():
    field = WindField(TURBULENCE_ONLY, seed=3)
    return np.array([field.turbulence(HEIGHT_M, DT_S) for _ in range(300_000)])


def test_turbulence_has_the_standard_intensities(turbulence):
    scales = dryden_scales(HEIGHT_M, 15.0)
    assert turbulence.mean(axis=0) == pytest.approx([0.0, 0.0, 0.0], abs=0.2)
    expected = [scales.sigma_u_mps, scales.sigma_u_mps, scales.sigma_w_mps]
    assert turbulence.std(axis=0) == pytest.approx(expected, rel=0.1)


def _dryden_psd_per_hz(f_hz, sigma, length_m, speed_mps, second_order):
    """One-sided per-Hz Φ: 2π Φ(ω = 2πf), Φ_u = σ²(2L/πV)/(1 + (Lω/V)²),
    Φ_v,w = σ²(L/πV)(1 + 3(Lω/V)²)/(1 + (Lω/V)²)²."""
    x2 = (length_m * 2.0 * math.pi * f_hz / speed_mps) ** 2
    if second_order:
        phi = sigma**2 * length_m / (math.pi * speed_mps) * (1 + 3 * x2) / (1 + x2) ** 2
    else:
        phi = sigma**2 * 2 * length_m / (math.pi * speed_mps) / (1 + x2)
    return 2.0 * math.pi * phi


@pytest.mark.parametrize(("axis", "second_order"), [(0, False), (1, True), (2, True)])
def test_turbulence_spectra_follow_dryden(turbulence, axis, second_order):
    scales = dryden_scales(HEIGHT_M, 15.0)
    sigma = scales.sigma_w_mps if axis == 2 else scales.sigma_u_mps
    length = scales.length_w_m if axis == 2 else scales.length_u_m
    f, psd = welch(turbulence[:, axis], fs=1.0 / DT_S, nperseg=2**13)
    expected = _dryden_psd_per_hz(f, sigma, length, OUTDOOR.mean_speed_mps, second_order)
    edges = np.geomspace(0.01, 2.0, 7)  # bands from below the corner to well above it
    for low, high in itertools.pairwise(edges):
        band = (f >= low) & (f < high)
        ratio = psd[band].mean() / expected[band].mean()
        assert ratio == pytest.approx(1.0, abs=0.2), (low, high)


def test_one_minus_cosine_gust_shape():
    assert one_minus_cosine(-0.01, 2.0, 3.0) == 0.0
    assert one_minus_cosine(0.0, 2.0, 3.0) == 0.0
    assert one_minus_cosine(0.75, 2.0, 3.0) == pytest.approx(1.0)
    assert one_minus_cosine(1.5, 2.0, 3.0) == pytest.approx(2.0)
    assert one_minus_cosine(3.0, 2.0, 3.0) == pytest.approx(0.0)
    assert one_minus_cosine(3.01, 2.0, 3.0) == 0.0


def test_gusts_blow_along_the_mean_wind_at_seeded_intervals():
    params = dataclasses.replace(OUTDOOR, turbulence_w20_kt=0.0)
    field = WindField(params, seed=1)
    times = np.arange(0.0, 3000.0, 0.05)
    wind = np.array([field.sample(t, HEIGHT_M, 0.05) for t in times])
    assert np.allclose(wind[:, 0], 0.0, atol=1e-12)  # from the west: all of it east
    gust = wind[:, 1] - params.mean_speed_mps
    assert gust.min() == pytest.approx(0.0, abs=1e-12)
    assert gust.max() == pytest.approx(params.gust_amplitude_mps, rel=1e-3)
    starts = times[1:][(gust[1:] > 0.0) & (gust[:-1] == 0.0)] - 0.05
    intervals = np.diff(starts)
    assert len(starts) > 50
    assert intervals.mean() == pytest.approx(
        params.gust_duration_s + params.gust_mean_interval_s, rel=0.2
    )
    first = (times >= starts[0]) & (times <= starts[0] + params.gust_duration_s)
    shape = [one_minus_cosine(t - starts[0], params.gust_amplitude_mps, 3.0) for t in times[first]]
    np.testing.assert_allclose(gust[first], shape, atol=0.11)  # start known to one sample


def test_mean_wind_blows_from_its_bearing():
    params = dataclasses.replace(
        OUTDOOR, turbulence_w20_kt=0.0, gust_amplitude_mps=0.0, mean_from_deg=45.0
    )
    wind = WindField(params, seed=0).sample(0.0, HEIGHT_M, DT_S)
    expected = -3.0 / math.sqrt(2.0)
    np.testing.assert_allclose(wind, [expected, expected, 0.0], atol=1e-12)  # to the south-west
