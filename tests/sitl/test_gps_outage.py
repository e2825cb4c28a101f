"""A 5 s GPS outage in `outdoor` is flown through on dead reckoning, then GPS aiding resumes."""

from __future__ import annotations

import pytest

from sitl.physics.world import load_world
from sitl.runs import inprocess
from sitl.runs.scenarios import get_scenario

pytestmark = [pytest.mark.timeout(300), pytest.mark.xdist_group("test_gps_outage")]


@pytest.fixture(scope="module")
def gps_loss(vehicle):
    scenario = get_scenario("gpsloss")
    assert scenario.gps_outage is not None and scenario.gps_outage.length_s == 5.0
    return inprocess.run(scenario, vehicle, "mn", seed=0, world=load_world("outdoor"))


def test_the_estimator_dead_reckons_through_the_outage_and_only_then(gps_loss):
    # Dead reckoning is declared EKF2_DRK_T (0.5 s) after the last fix and ends with the first
    # fix after the outage (its 110 ms latency later): about 4.6 s of the 5 s.
    assert 4.3 < gps_loss["dead_reckoning_s"] < 5.0, gps_loss["dead_reckoning_s"]


def test_the_vehicle_holds_its_position_through_the_outage(gps_loss):
    assert gps_loss["end_reason"] == "completed" and not gps_loss["diverged"]
    assert all(err < 0.5 for err in gps_loss["pos_max_err_m"]), gps_loss["pos_max_err_m"]
    assert all(rmse < 0.1 for rmse in gps_loss["est_pos_rmse_m"]), gps_loss["est_pos_rmse_m"]


def test_without_sensors_the_outage_changes_nothing(vehicle):
    scenario = get_scenario("gpsloss")
    result = inprocess.run(scenario, vehicle, "fd", seed=0)  # the ideal world flies on truth
    assert result["dead_reckoning_s"] is None and result["end_reason"] == "completed"
