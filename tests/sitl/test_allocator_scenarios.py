"""Section 6.1 with the saturation-aware allocators, through the real `octo scenario` CLI."""

from __future__ import annotations

import pytest

from firmware_model import AllocationFlags, AllocationInput, Effectiveness, make_allocator
from sitl.runs import inprocess
from sitl.runs.scenarios import get_scenario
from sitl.runs.step import StepSample

from .octo_cli import scenario

pytestmark = pytest.mark.processes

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
def test_mn_network_answers_every_step_below_every_limit_within_1pct_of_mmx(name, vehicle):
    """Every control step of MN's flight: the network answered (no fallback), its peak unit
    thrust is below the unit limit and within 1 % of the exact min–max's (MMX, itself checked
    against Clarabel) for the same u_d; and over the whole flight, and its hold, MN's measured
    peak is within 1 % of MMX's own flight's."""
    mn = scenario(name, "--allocator", "mn")
    mmx = scenario(name, "--allocator", "mmx")
    assert not mn["diverged"]
    assert (mn["mn_fallback_steps"], mn["mn_fallback_s"]) == (0, 0)
    assert (mmx["mn_fallback_steps"], mmx["mn_fallback_s"]) == (None, None)
    assert max(mn["motor_saturated_s"]) == 0
    assert max(mn["max_motor_thrust_kgf"]) < mn["motor_limit_kgf"]
    assert max(mn["max_unit_thrust_kgf"]) <= 1.01 * max(mmx["max_unit_thrust_kgf"])
    assert max(mn["hold_unit_thrust_kgf"]) <= 1.01 * max(mmx["hold_unit_thrust_kgf"])
    flown = vehicle.with_motor_cap(get_scenario(name).motor_cap_kgf)
    exact = make_allocator("mmx", Effectiveness.from_geometry(flown.geometry), flown)
    steps: list[tuple[float, float, float]] = []  # (time, MN's peak, MMX's peak)

    def compare(sample: StepSample) -> None:
        assert not sample.flags & AllocationFlags.FALLBACK, sample.time_s
        inp = AllocationInput(
            sample.time_s, sample.tilt_rad, sample.thrust_sp_n, flown.unit_limit_n
        )
        reference = exact.allocate(sample.u_d, inp).thrust_n.max()
        steps.append((sample.time_s, float(sample.thrust_sp_n.max()), float(reference)))

    inprocess.run(get_scenario(name), vehicle, "mn", observer=compare)
    assert len(steps) == round(get_scenario(name).duration_s * vehicle.rates.control_hz)
    over = [s for s in steps if not s[1] <= min(1.01 * s[2], flown.unit_limit_n)]
    assert not over, over[:5]


def test_mn_flies_the_roll35_test_without_saturating_where_fd_does():
    mn = scenario("roll35", "--allocator", "mn")
    fd = scenario("roll35", "--allocator", "fd")
    assert not mn["diverged"]
    assert max(mn["motor_saturated_s"]) == 0
    assert all(fd["motor_saturated_s"][m] > 0 for m in (2, 3, 6, 7))
