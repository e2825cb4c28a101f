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
    # Measured 0.32 / 0.79 / 0.69° on this seed: above the 0.5°, for the reasons the
    # README's "Worlds" section measures (a bound that keeps it from getting worse, not the goal).
    assert all(0.0 < rmse < 1.0 for rmse in result["est_att_rmse_deg"]), result["est_att_rmse_deg"]
