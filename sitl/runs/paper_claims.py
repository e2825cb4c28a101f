"""The claims of the paper's §6, each judged flight by flight and then as a rate over seeds."""

from __future__ import annotations

import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from firmware_model import UNIT_COUNT

from .metrics import DIVERGED_ATT_DEG, DIVERGED_POS_M
from .seed_stats import Rate
from .seeded import CONTROLS, SeededFlight, control_title

__all__ = ["TABLE_2_COLUMNS", "Claim", "ClaimResult", "claims_for", "judge"]

TABLE_2_COLUMNS = (
    ("pos_rmse_m", ("pos_rmse_x_m", "pos_rmse_y_m", "pos_rmse_z_m")),
    ("att_rmse_deg", ("att_rmse_roll_deg", "att_rmse_pitch_deg", "att_rmse_yaw_deg")),
    ("att_max_err_deg", ("att_max_err_roll_deg", "att_max_err_pitch_deg", "att_max_err_yaw_deg")),
)
"""The nine Table 2 columns: the `octo scenario --json` key and the report's column names."""

Flights = dict[str, SeededFlight]  # one seed's flights of one scenario, by allocator


@dataclass(frozen=True)
class Claim:
    """One sentence of §6 and how one seed's flights of `scenario` show it."""

    text: str
    scenario: str
    allocators: tuple[str, ...]  # the flights it needs
    holds: Callable[[Flights], bool]
    evidence: Callable[[Sequence[Flights]], str]  # over every seed


@dataclass(frozen=True)
class ClaimResult:
    """A claim in one world: its rate under each control flown, and the verdict."""

    claim: Claim
    world: str
    rates: dict[str, Rate]  # by CONTROLS name
    evidence: dict[str, str]

    @property
    def verdict(self) -> str:
        """reproduced / not reproduced / reproduced only with one control, by name; undecided
        when some control's interval straddles one half."""
        verdicts = {control: rate.verdict for control, rate in self.rates.items()}
        if None in verdicts.values():
            return "undecided over these seeds"
        if all(verdicts.values()):
            return "reproduced"
        held = [control for control, verdict in verdicts.items() if verdict]
        if not held:
            return "not reproduced"
        return f"reproduced only with {control_title(held[0])}"


def _first_saturated_s(flight: SeededFlight, unit: int) -> float:
    """When either rotor of a unit (0-based) first reached its cap; infinity if never."""
    times = flight.scores["motor_first_saturated_at_s"][2 * unit : 2 * unit + 2]
    return min((t for t in times if t is not None), default=float("inf"))


def _lost_s(flight: SeededFlight) -> float:
    at = flight.scores["diverged_at_s"]
    return float("inf") if at is None else float(at)


def _until_lost(flight: SeededFlight) -> np.ndarray:
    """The trace's samples before the flight diverged (all of them if it did not)."""
    mask: np.ndarray = flight.trace.time_s < _lost_s(flight)
    return mask


def _position_first(flight: SeededFlight) -> bool:
    """Diverged, and the position error passed its limit before the attitude error did."""
    trace = flight.trace
    pos_err = np.linalg.norm(trace.pos_ned_m - trace.pos_sp_ned_m, axis=1)
    att_err = np.degrees(np.abs(trace.att_rpy_rad - trace.att_sp_rpy_rad)).max(axis=1)
    pos_at = np.flatnonzero(pos_err > DIVERGED_POS_M)
    att_at = np.flatnonzero(att_err > DIVERGED_ATT_DEG)
    if not flight.scores["diverged"] or not len(pos_at):
        return False
    return not len(att_at) or bool(pos_at[0] < att_at[0])


def _max_tilt_13_deg(flight: SeededFlight) -> float:
    """Largest |tilt| of units 1 and 3 before the flight diverged."""
    tilt = flight.trace.tilt_rad[_until_lost(flight)][:, 0::2]
    return float(np.degrees(np.abs(tilt)).max()) if len(tilt) else 0.0


def _least_tilt_13_deg(seeds: Sequence[Flights], allocator: str) -> float:
    """The median over seeds of the smaller of units 1 and 3's largest tilts."""
    return float(statistics.median(min(s[allocator].scores["max_tilt_deg"][0::2]) for s in seeds))


def _unsaturated(flight: SeededFlight) -> bool:
    return not flight.scores["diverged"] and sum(flight.scores["motor_saturated_s"]) == 0


def _when(what: str, values: Sequence[float]) -> str:
    """`what`: never, or the median and range of the seeds where it happened."""
    finite = [v for v in values if v != float("inf")]
    if not finite:
        return f"{what}: never"
    middle = statistics.median(finite)
    return (
        f"{what} in {len(finite)} of {len(values)} seeds, median {middle:.2f} s "
        f"({min(finite):.2f}–{max(finite):.2f} s)"
    )


def _count(name: str, test: Callable[[SeededFlight], bool]) -> Callable[[Sequence[Flights]], str]:
    """Evidence: in how many seeds `test` held for the `name` flight."""
    return lambda seeds: f"{sum(test(s[name]) for s in seeds)} of {len(seeds)} seeds"


def _fd_pitch_saturation(flights: Flights) -> bool:
    fd = flights["fd"]
    first = [_first_saturated_s(fd, unit) for unit in range(UNIT_COUNT)]
    return max(first[0], first[2]) < _lost_s(fd) <= min(first[1], first[3])


def _ns_near_limit(flights: Flights) -> bool:
    ns = flights["ns"].scores
    limit = 2 * ns["motor_limit_kgf"]
    return (
        not ns["diverged"]
        and min(ns["max_unit_thrust_kgf"][0::2]) > 0.95 * limit
        and max(ns["hold_unit_thrust_kgf"][1::2]) < 0.75 * limit
    )


def _ns_thrusts(seeds: Sequence[Flights]) -> str:
    """Median over seeds of units 1/3's peak and 2/4's mean hold thrust, beside the limit."""
    scores = [s["ns"].scores for s in seeds]
    peak = [statistics.median(s["max_unit_thrust_kgf"][u] for s in scores) for u in (0, 2)]
    held = [s["hold_unit_thrust_kgf"] for s in scores if s["hold_unit_thrust_kgf"] is not None]
    hold = [statistics.median(h[u] for h in held) for u in (1, 3)] if held else []
    limit = 2 * scores[0]["motor_limit_kgf"]
    return (
        f"peak units 1/3 {'/'.join(f'{v:.2f}' for v in peak)} kgf, hold units 2/4 "
        f"{'/'.join(f'{v:.2f}' for v in hold) or '-'} kgf (limit {limit:g})"
    )


def _balanced(flights: Flights, allocator: str) -> bool:
    flight = flights[allocator]
    return _unsaturated(flight) and min(flight.scores["max_tilt_deg"][0::2]) >= 80.0


def _fd_roll_saturation(flights: Flights) -> bool:
    fd = flights["fd"]
    first = [_first_saturated_s(fd, unit) for unit in range(UNIT_COUNT)]
    return max(first[1], first[3]) < min(first[0], first[2])


def _mn_beats_fd(flights: Flights) -> bool:
    fd, mn = flights["fd"].scores, flights["mn"].scores
    return all(mn[key][k] < fd[key][k] for key, _ in TABLE_2_COLUMNS for k in range(3))


def _columns_won(seeds: Sequence[Flights]) -> str:
    won = [
        sum(
            s["mn"].scores[key][k] < s["fd"].scores[key][k]
            for key, _ in TABLE_2_COLUMNS
            for k in range(3)
        )
        for s in seeds
    ]
    return (
        f"MN better on {statistics.median(won):g} of 9 columns (median seed), {min(won)}–{max(won)}"
    )


def _min_max_claims(allocator: str) -> list[Claim]:
    name = allocator.upper()
    return [
        Claim(
            f"§6.1: {name} holds pitch45",
            "pitch45",
            (allocator,),
            lambda f: not f[allocator].scores["diverged"],
            lambda seeds: _when("diverged", [_lost_s(s[allocator]) for s in seeds]),
        ),
        Claim(
            f"§6.1: {name} keeps every motor below its cap and tilts units 1 and 3 to ≥ 80°",
            "pitch45",
            (allocator,),
            lambda f: _balanced(f, allocator),
            lambda seeds: (
                f"unsaturated in {sum(_unsaturated(s[allocator]) for s in seeds)} seeds; "
                f"least tilt 1/3 median {_least_tilt_13_deg(seeds, allocator):.1f}°"
            ),
        ),
    ]


def claims_for(allocators: Sequence[str]) -> list[Claim]:
    """The §6 claims that the flown allocators can judge, in the paper's order."""
    claims = [
        Claim(
            "§6.1: FD diverges on the 45° pitch trapezoid (paper: near 6 s)",
            "pitch45",
            ("fd",),
            lambda f: bool(f["fd"].scores["diverged"]),
            lambda seeds: _when("diverged", [_lost_s(s["fd"]) for s in seeds]),
        ),
        Claim(
            "§6.1: FD's position diverges first, its attitude apparently stable",
            "pitch45",
            ("fd",),
            lambda f: _position_first(f["fd"]),
            _count("fd", _position_first),
        ),
        Claim(
            "§6.1: under FD units 1 and 3 saturate, units 2 and 4 not before control is lost",
            "pitch45",
            ("fd",),
            _fd_pitch_saturation,
            lambda seeds: _when(
                "units 1/3 saturated",
                [min(_first_saturated_s(s["fd"], u) for u in (0, 2)) for s in seeds],
            ),
        ),
        Claim(
            "§6.1: under FD units 1 and 3 tilt less than 65° (until control is lost)",
            "pitch45",
            ("fd",),
            lambda f: _max_tilt_13_deg(f["fd"]) < 65.0,
            lambda seeds: (
                "max tilt 1/3 median "
                f"{statistics.median(_max_tilt_13_deg(s['fd']) for s in seeds):.1f}°"
            ),
        ),
        Claim(
            "§6.1: NS holds pitch45",
            "pitch45",
            ("ns",),
            lambda f: not f["ns"].scores["diverged"],
            lambda seeds: _when("diverged", [_lost_s(s["ns"]) for s in seeds]),
        ),
        Claim(
            "§6.1: NS holds with units 1 and 3 near the limit, 2 and 4 near half thrust",
            "pitch45",
            ("ns",),
            _ns_near_limit,
            _ns_thrusts,
        ),
        *_min_max_claims("mm"),
        *_min_max_claims("mmx"),
        *_min_max_claims("mn"),
        Claim(
            "§6.2: under the 1.4 kgf cap FD saturates units 2 and 4, before units 1 and 3",
            "roll35",
            ("fd",),
            _fd_roll_saturation,
            lambda seeds: _when(
                "units 2/4 saturated",
                [min(_first_saturated_s(s["fd"], u) for u in (1, 3)) for s in seeds],
            ),
        ),
        Claim(
            "§6.2: FD completes roll35 under the 1.4 kgf cap",
            "roll35",
            ("fd",),
            lambda f: not f["fd"].scores["diverged"],
            lambda seeds: _when("diverged", [_lost_s(s["fd"]) for s in seeds]),
        ),
        Claim(
            "§6.2: MN flies roll35 without saturating",
            "roll35",
            ("mn",),
            lambda f: _unsaturated(f["mn"]),
            _count("mn", _unsaturated),
        ),
        Claim(
            "§6.2: MN beats FD on every Table 2 column",
            "roll35",
            ("fd", "mn"),
            _mn_beats_fd,
            _columns_won,
        ),
    ]
    flown = set(allocators)
    return [claim for claim in claims if set(claim.allocators) <= flown]


def judge(claim: Claim, world: str, flights: Sequence[SeededFlight]) -> ClaimResult | None:
    """The claim's rate in `world` under every control whose flights it needs were flown
    for every seed; None if no control has them."""
    rates: dict[str, Rate] = {}
    evidence: dict[str, str] = {}
    for control in CONTROLS:
        seeds: dict[int, Flights] = {}
        for flight in flights:
            key = flight.key
            if (key.world, key.control, key.scenario) == (world, control, claim.scenario):
                seeds.setdefault(key.seed, {})[key.allocator] = flight
        complete = [s for _, s in sorted(seeds.items()) if set(claim.allocators) <= set(s)]
        if not complete:
            continue
        rates[control] = Rate(sum(bool(claim.holds(s)) for s in complete), len(complete))
        evidence[control] = claim.evidence(complete)
    return ClaimResult(claim, world, rates, evidence) if rates else None
