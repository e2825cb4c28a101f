"""The realistic world's acceptance flight: MN hovers 60 s in `outdoor` on its own estimator."""

from __future__ import annotations

import pytest

from sitl.physics.world import load_world
from sitl.runs import inprocess
from sitl.runs.scenarios import get_scenario

pytestmark = pytest.mark.timeout(300)


@pytest.fixture(scope="module")
def outdoor_hover(vehicle):
    outdoor = load_world("outdoor")
    return inprocess.run(get_scenario("hover60"), vehicle, "mn", seed=0, world=outdoor)


def test_the_true_position_holds_within_30_cm_per_axis(outdoor_hover):
    result = outdoor_hover
    assert result["world"] == "outdoor" and result["end_reason"] == "completed"
    assert not result["diverged"]
    assert all(rmse < 0.3 for rmse in result["pos_rmse_m"]), result["pos_rmse_m"]


def test_the_estimate_is_scored_against_the_truth(outdoor_hover):
    result = outdoor_hover
    # RTK GNSS: the position estimate is centimetric; the tilts are filtered from their sensors.
    assert all(0.0 < rmse < 0.05 for rmse in result["est_pos_rmse_m"]), result["est_pos_rmse_m"]
    assert result["dead_reckoning_s"] == 0.0  # GPS aiding never broke
    assert all(0.0 < rmse < 1.0 for rmse in result["est_tilt_rmse_deg"])
    # Measured 0.28 / 0.52 / 0.51° on this seed: above the 0.5°, for the reason the
    # README's "Worlds" section measures (a bound that keeps it from getting worse, not the goal).
    assert all(0.0 < rmse < 1.0 for rmse in result["est_att_rmse_deg"]), result["est_att_rmse_deg"]


@pytest.fixture(scope="module")
def outdoor_yaw_turn(vehicle):
    outdoor = load_world("outdoor")
    return inprocess.run(get_scenario("hoveryaw"), vehicle, "mn", seed=0, world=outdoor)


def test_at_a_fixed_heading_the_estimator_itself_cannot_know_its_tilt_to_half_a_degree(
    outdoor_hover, outdoor_yaw_turn
):
    # In a level hover GPS sees g·δθ + b_a: tilt and accelerometer bias cannot be told apart,
    # and the filter says so (1σ about north and east after 60 s: 0.57 / 0.80° here).
    # A heading turn rotates b_a against the world, the two separate, the 1σ falls (0.19°)
    # and so does the error (0.23 / 0.21° roll / pitch).
    fixed, turned = (
        outdoor_hover["est_att_sigma_ned_deg"],
        outdoor_yaw_turn["est_att_sigma_ned_deg"],
    )
    assert min(fixed[:2]) > 0.45 and max(turned[:2]) < 0.3, (fixed, turned)
    roll_pitch = outdoor_yaw_turn["est_att_rmse_deg"][:2]
    assert all(rmse < 0.5 for rmse in roll_pitch), roll_pitch
    assert all(rmse < 0.3 for rmse in outdoor_yaw_turn["pos_rmse_m"])
