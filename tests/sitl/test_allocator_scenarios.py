"""Section 6.1 with the saturation-aware allocators, through the real `octo scenario` CLI."""

from __future__ import annotations

import pytest

from .octo_cli import scenario

UNITS_1_3, UNITS_2_4 = (0, 2), (1, 3)


@pytest.mark.parametrize("allocator", ["ns", "mm", "mmx"])
def test_pitch45_holds_with_ns_mm_and_mmx(allocator):
    result = scenario("pitch45", "--allocator", allocator)
    assert not result["diverged"], result["end_reason"]


@pytest.mark.parametrize("allocator", ["mm", "mmx"])
def test_min_max_keeps_every_motor_below_its_limit_and_tilts_past_80deg(allocator):
    result = scenario("pitch45", "--allocator", allocator)
    assert max(result["motor_saturated_s"]) == 0
    assert max(result["max_motor_thrust_kgf"]) < result["motor_limit_kgf"]
    assert all(result["max_tilt_deg"][u] >= 80 for u in UNITS_1_3)
    hold = result["hold_unit_thrust_kgf"]
    assert max(hold) - min(hold[u] for u in (0, 1, 2)) < 0.02  # three units share the peak


def test_ns_survives_with_units_1_and_3_near_the_limit():
    result = scenario("pitch45", "--allocator", "ns")
    hold, unit_limit = result["hold_unit_thrust_kgf"], 2 * result["motor_limit_kgf"]
    assert all(hold[u] > 0.95 * unit_limit for u in UNITS_1_3)
    assert all(hold[u] < 0.7 * unit_limit for u in UNITS_2_4)


def test_at_30deg_min_max_lowers_the_peak_and_mm_tracks_mmx():
    fd = max(scenario("pitch45", "--allocator", "fd", "--amplitude", "30")["hold_unit_thrust_kgf"])
    mmx = max(
        scenario("pitch45", "--allocator", "mmx", "--amplitude", "30")["hold_unit_thrust_kgf"]
    )
    mm = max(scenario("pitch45", "--allocator", "mm", "--amplitude", "30")["hold_unit_thrust_kgf"])
    assert mmx <= 0.95 * fd
    assert mm == pytest.approx(mmx, rel=0.02)


@pytest.mark.parametrize("name", ["pitch45", "roll35"])
def test_mn_network_answers_every_step_below_every_limit_within_1pct_of_mmx(name):
    mn = scenario(name, "--allocator", "mn")
    mmx = scenario(name, "--allocator", "mmx")
    assert not mn["diverged"]
    assert (mn["mn_fallback_steps"], mn["mn_fallback_s"]) == (0, 0)
    assert (mmx["mn_fallback_steps"], mmx["mn_fallback_s"]) == (None, None)
    assert max(mn["motor_saturated_s"]) == 0
    assert max(mn["hold_unit_thrust_kgf"]) <= 1.01 * max(mmx["hold_unit_thrust_kgf"])


def test_mn_flies_the_roll35_test_without_saturating_where_fd_does():
    mn = scenario("roll35", "--allocator", "mn")
    fd = scenario("roll35", "--allocator", "fd")
    assert not mn["diverged"]
    assert max(mn["motor_saturated_s"]) == 0
    assert all(fd["motor_saturated_s"][m] > 0 for m in (2, 3, 6, 7))
