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


def test_the_true_position_holds_within_30_cm_rms_per_axis(outdoor_hover):
    """RMS, not peak: the flight starts with the vehicle let go into a 3 m/s mean wind, its
    velocity integrator at zero. The drag of that wind, k_rd ΣΩ V + ½ρC_dA V² = 9.9 + 0.5 N
    (the world's rotor and body drag at the hover's Ω ≈ 604 rad/s), is a step of a_d ≈ 1.18
    m/s² on 8.8 kg; the linearised position cascade, 1 / (s³ + (K_vP + c) s² + (K_vP K_P +
    K_vI) s + K_vI K_P) with the drag's own damping c ≈ 0.41/s, carries the vehicle a_d × 0.25
    s² ≈ 0.29 m downwind 1.85 s after release (measured on seed 0: 0.32 m east at 2.0 s)
    before the integrator brings it back. The world's turbulence (MIL-F-8785C light, σ ≈ 1.5
    m/s horizontally at 2 m) moves it about as far, crosswind too, later in the minute. No
    controller without a wind estimate holds a 30 cm peak here; the RMSE is the hold's
    measure. Without the integrator the mean wind alone would hold the vehicle a_d / (K_vP
    K_P) ≈ 0.47 m downwind: the bound is not one any flight passes."""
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
