"""The paper's section 6.1/6.2 observations under FD, through the real `octo scenario` CLI."""

from __future__ import annotations

import json

import pytest

from .octo_cli import PAPER_CONTROL, octo, scenario

pytestmark = pytest.mark.processes

REQUIRED_KEYS = {
    "scenario": str,
    "allocator": str,
    "seed": int,
    "sim_time_s": float,
    "wall_time_s": float,
    "diverged": bool,
    "pos_rmse_m": 3,
    "att_rmse_deg": 3,
    "att_max_err_deg": 3,
    "max_unit_thrust_kgf": 4,
    "hold_unit_thrust_kgf": 4,
    "max_motor_thrust_kgf": 8,
    "motor_limit_kgf": float,
    "motor_saturated_s": 8,
    "max_tilt_deg": 4,
    "alloc_us": dict,
}


def test_json_has_every_documented_key():
    result = scenario("hover", "--allocator", "fd")
    for key, kind in REQUIRED_KEYS.items():
        if isinstance(kind, int):
            assert len(result[key]) == kind, key
        else:
            assert isinstance(result[key], kind), key
    assert set(result["alloc_us"]) >= {"mean", "p99"}
    assert result["scenario"] == "hover" and result["allocator"] == "fd" and result["seed"] == 0


def test_hover_holds_to_a_centimetre_and_half_a_degree():
    result = scenario("hover", "--allocator", "fd")
    assert not result["diverged"]
    assert result["sim_time_s"] == pytest.approx(10.0)
    assert max(result["pos_rmse_m"]) < 0.01
    assert max(result["att_rmse_deg"]) < 0.5


def test_fd_fails_at_45deg_pitch_as_the_paper_says():
    result = scenario("pitch45", "--allocator", "fd", *PAPER_CONTROL)
    unit_max = result["max_unit_thrust_kgf"]
    saturated = result["motor_saturated_s"]
    limit = result["motor_limit_kgf"]
    assert limit == 1.7
    assert result["diverged"]
    # Units 1 and 3 carry the pitch, reach the unit limit, and their motors saturate…
    assert min(unit_max[0], unit_max[2]) > max(unit_max[1], unit_max[3])
    assert min(unit_max[0], unit_max[2]) > 0.99 * 2 * limit
    assert all(saturated[m] > 0 for m in (0, 4)) and saturated[1] + saturated[5] > 0
    # …while units 2 and 4 stay well below the limit and never saturate.
    assert max(unit_max[1], unit_max[3]) < 0.7 * 2 * limit
    assert all(saturated[m] == 0 for m in (2, 3, 6, 7))


def test_fd_holds_the_same_profile_at_20deg():
    result = scenario("pitch45", "--allocator", "fd", "--amplitude", "20")
    assert not result["diverged"]
    assert max(result["motor_saturated_s"]) == 0
    assert result["hold_unit_thrust_kgf"][0] < 2 * result["motor_limit_kgf"]


def test_fd_saturates_units_2_and_4_at_35deg_roll_under_the_1_4kgf_cap():
    result = scenario("roll35", "--allocator", "fd", *PAPER_CONTROL)
    saturated = result["motor_saturated_s"]
    first = result["motor_first_saturated_at_s"]
    assert result["motor_limit_kgf"] == 1.4
    assert all(saturated[m] > 0 for m in (2, 3, 6, 7))
    # Units 2 and 4 are the first to hit the cap; the others follow only as control is lost.
    first_2_4 = min(t for m, t in enumerate(first) if m in (2, 3, 6, 7) and t is not None)
    first_1_3 = [t for m, t in enumerate(first) if m in (0, 1, 4, 5) and t is not None]
    assert all(first_2_4 < t for t in first_1_3)


def test_same_seed_gives_the_same_flight():
    a, b = (octo("scenario", "hover", "--seed", "5", "--json") for _ in range(2))
    drop = {"wall_time_s", "alloc_us"}
    first, second = json.loads(a.stdout), json.loads(b.stdout)
    assert {k: v for k, v in first.items() if k not in drop} == {
        k: v for k, v in second.items() if k not in drop
    }
    assert first["pos_rmse_m"] != scenario("hover", "--allocator", "fd")["pos_rmse_m"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["scenario", "hover", "--amplitude", "10"], "has no profile"),
        (["scenario", "pitch45", "--amplitude", "120"], "exceeds"),
        (["scenario", "pitch45", "--motor-limit", "9"], "motor cap"),
        (["scenario", "pitch45", "--motor-limit", "-1"], "--motor-limit"),
        (["scenario", "hover", "--seed", "-3"], "--seed"),
        (["scenario", "hover", "--vehicle", "/no/such.toml"], "cannot read vehicle file"),
        (["sim", "--speed", "fast"], "--speed"),
        (["scenario", "hover", "--live", "--speed", "0"], "--speed"),
        (["scenario", "hover", "--live", "--json"], "--live"),
        (["scenario", "hover", "--param", "AC_RATE_FF=2"], "AC_RATE_FF=2 outside [0, 1]"),
        (["scenario", "hover", "--param", "UC_MIX_SAT=3"], "UC_MIX_SAT=3 outside [0, 1]"),
        (["scenario", "hover", "--param", "AC_ATT_P_R=1"], "takes AC_RATE_FF, UC_MIX_SAT"),
        (["scenario", "hover", "--param", "AC_RATE_FF"], "NAME=VALUE"),
    ],
)
def test_bad_flags_get_one_readable_line(args, message):
    done = octo(*args)
    assert done.returncode == 2
    assert message in done.stderr
    assert "Traceback" not in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_unknown_scenario_and_allocator_are_refused_by_the_parser():
    for args in (["scenario", "loop"], ["scenario", "hover", "--allocator", "pid"]):
        done = octo(*args)
        assert done.returncode == 2 and "invalid choice" in done.stderr


def test_live_scenario_flies_and_prints_live_lines():
    done = octo("scenario", "hover", "--live", "--speed", "max")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert "in-process" in lines[0]
    assert sum(line.startswith("t=") for line in lines) == 20
    assert "hover / fd / seed 0 / world ideal: held" in done.stdout
