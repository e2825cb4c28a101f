"""Issue 16's control choices through the real `octo scenario` CLI, ideal world: the profile's
rate fed forward and the tilt-priority mixer (the FC's defaults) against eqs. 10, 17 as printed."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from sitl.runs.scenarios import get_scenario

from .octo_cli import PAPER_CONTROL, scenario

pytestmark = pytest.mark.processes

FF_ONLY = ("--param", "UC_MIX_SAT=0")  # feed-forward on, the paper's clipping mixer


def _ramp_corner_peak_deg(vehicle, axis: int, ramp_rate_dps: float, lag_s: float) -> float:
    """Peak attitude error of eq. 10 with the rate fed forward, at a trapezoid's corner: the
    setpoint's rate steps by Ω_d while the body's rate, through the rate PI (ω̇ = K_ωP e_ω +
    K_ωI ∫e_ω) and an actuator lag 1/(τs + 1), has to catch up. Linearised,
    e(s) = −Ω_d s(τs + 1) / (τs⁴ + s³ + K_ωP s² + (K_ωP K_R + K_ωI) s + K_ωI K_R)."""
    gains = vehicle.gains.attitude
    k_r, k_p, k_i = gains.att_kp[axis], gains.rate_kp[axis], gains.rate_ki[axis]
    numerator = np.polymul([1.0, 0.0], [lag_s, 1.0])
    denominator = np.polyadd(
        np.polymul([lag_s, 1.0], [1.0, 0.0, 0.0, 0.0]), np.polymul([k_p, k_i], [1.0, k_r])
    )
    _, error = signal.impulse(signal.lti(numerator, denominator), T=np.linspace(0, 5, 50_001))
    return float(ramp_rate_dps * np.abs(error).max())


@pytest.mark.parametrize(("name", "axis"), [("pitch45", 1), ("roll35", 0)])
def test_mn_tracks_the_paper_profiles_within_half_a_degree_rms_on_every_axis(name, axis, vehicle):
    """RMSE under 0.5° on every axis, and so is the peak off the profile's axis. On it the
    peak cannot be: at each corner of the trapezoid the setpoint's rate steps by Ω_d (9°/s
    for pitch45, 7°/s for roll35) and the rate loop lags it. With ideal actuators the linear
    cascade already peaks at 0.73° / 0.57° (`_ramp_corner_peak_deg`). The units' tilt loop
    (crossover K_iP/J_a = 25 rad/s), the rotors' lag and the FC's one-step delay, lumped as
    one lag of the sum of their time constants (τ = 64 ms, the small-time-constant rule),
    raise it to 1.0° / 0.79°. The peak must lie between the two (measured 0.85° / 0.60°)."""
    result = scenario(name, "--allocator", "mn")
    assert not result["diverged"]
    assert max(result["att_rmse_deg"]) < 0.5, result["att_rmse_deg"]
    assert max(result["motor_saturated_s"]) == 0
    peaks = result["att_max_err_deg"]
    assert all(peaks[other] < 0.5 for other in range(3) if other != axis), peaks
    profile = get_scenario(name).profile
    ramp_rate_dps = math.degrees(profile.amplitude_rad / profile.ramp_up_s)
    lag_s = (
        vehicle.unit.hinge_inertia_kgm2 / vehicle.gains.unit.rate_kp
        + vehicle.rotor.time_constant_s
        + 1.0 / vehicle.rates.control_hz
    )
    ideal = _ramp_corner_peak_deg(vehicle, axis, ramp_rate_dps, 0.0)
    lagged = _ramp_corner_peak_deg(vehicle, axis, ramp_rate_dps, lag_s)
    assert ideal <= peaks[axis] <= lagged, (ideal, peaks[axis], lagged)


@pytest.mark.parametrize(("name", "seed"), [("pitch45", 18), ("pitch45", 2), ("roll35", 14)])
def test_mn_stays_within_half_a_degree_on_the_seeds_the_old_integrators_lost(name, seed):
    """The seeds where the rotors' spread left the most error with K_ωI = 2/2/1 (yaw 1.94°,
    1.44°; pitch 0.80°, yaw 1.56°): the rate integrators must answer it (docs/vehicle.md §4)."""
    result = scenario(name, "--allocator", "mn", "--seed", str(seed))
    assert not result["diverged"]
    assert max(result["att_rmse_deg"]) < 0.5, result["att_rmse_deg"]


@pytest.mark.parametrize("name", ["pitch45", "roll35"])
def test_without_feedforward_the_ramps_lag_by_rate_over_k_r(name):
    """A pure P attitude loop lags a 7 or 9°/s ramp by Ω_d/K_R ≈ 2.3–3°: RMSE over a degree."""
    axis = 1 if name == "pitch45" else 0
    paper = scenario(name, "--allocator", "mn", *PAPER_CONTROL)
    assert paper["att_rmse_deg"][axis] > 1.0
    assert scenario(name, "--allocator", "mn")["att_rmse_deg"][axis] < 0.3


@pytest.mark.parametrize("name", ["pitch45", "roll35"])
def test_fd_keeps_flying_with_tilt_priority_where_clipping_loses_it(name):
    tilt = scenario(name, "--allocator", "fd")
    clip = scenario(name, "--allocator", "fd", *FF_ONLY)
    assert not tilt["diverged"] and clip["diverged"]
    assert max(tilt["att_rmse_deg"]) < 3.0
    assert sum(tilt["motor_saturated_s"]) > 0  # it flies saturated, on its hinge torque


def test_mixer_policy_changes_nothing_while_no_motor_saturates():
    tilt = scenario("pitch45", "--allocator", "mmx")
    clip = scenario("pitch45", "--allocator", "mmx", *FF_ONLY)
    drop = {"wall_time_s", "alloc_us"}
    assert {k: v for k, v in tilt.items() if k not in drop} == {
        k: v for k, v in clip.items() if k not in drop
    }
