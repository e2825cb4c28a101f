"""Issue 16's control choices through the real `octo scenario` CLI, ideal world: the profile's
rate fed forward and the tilt-priority mixer (the FC's defaults) against eqs. 10, 17 as printed."""

from __future__ import annotations

import pytest

from .octo_cli import PAPER_CONTROL, scenario

FF_ONLY = ("--param", "UC_MIX_SAT=0")  # feed-forward on, the paper's clipping mixer


@pytest.mark.parametrize("name", ["pitch45", "roll35"])
def test_mn_tracks_the_paper_profiles_within_half_a_degree_on_every_axis(name):
    result = scenario(name, "--allocator", "mn")
    assert not result["diverged"]
    assert max(result["att_rmse_deg"]) < 0.5, result["att_rmse_deg"]
    assert max(result["motor_saturated_s"]) == 0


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
