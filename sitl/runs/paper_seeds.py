"""`octo paper`'s seed sweep: §6 flown in-process over N seeds per world, each claim judged as a
rate, Table 2 as mean ± std, figures from the median seed, written as report.json and report.md."""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from firmware_model import Vehicle

from ..physics.world import World
from .paper_claims import TABLE_2_COLUMNS, ClaimResult, claims_for, judge
from .paper_figures import plot_median_seeds
from .paper_report import report_markdown
from .seed_stats import mean_std
from .seeded import CONTROLS, FlightKey, SeededFlight, fly_all

__all__ = ["SeedPlan", "SeedReport", "run_paper_seeds"]

TABLE_2_ALLOCATORS = ("fd", "mn")
"""The allocators the paper flew roll35 with (the others could not run on its board)."""

Table2 = dict[str, dict[str, dict[str, dict[str, float]]]]  # world → allocator → column → stat
Fallback = dict[str, dict[str, dict[str, dict[str, float]]]]  # world → control → scenario → stat


@dataclass(frozen=True)
class SeedPlan:
    """What the sweep flies: pitch45 with every allocator and roll35 with those of Table 2,
    under the paper's control with `allocators` and under the FC defaults with `fc_allocators`."""

    worlds: tuple[World, ...]
    seeds: int
    allocators: tuple[str, ...]
    fc_allocators: tuple[str, ...]

    def by_control(self) -> dict[str, tuple[str, ...]]:
        return {"paper": self.allocators, "fc": self.fc_allocators}

    def keys(self) -> list[FlightKey]:
        keys = []
        for world in self.worlds:
            for control, allocators in self.by_control().items():
                for allocator in allocators:
                    scenarios = ["pitch45"]
                    if allocator in TABLE_2_ALLOCATORS:
                        scenarios.append("roll35")
                    keys += [
                        FlightKey(world.name, control, scenario, allocator, seed)
                        for scenario in scenarios
                        for seed in range(self.seeds)
                    ]
        return keys


@dataclass(frozen=True)
class SeedReport:
    """The sweep's judged claims and tables, ready to write."""

    plan: SeedPlan
    claims: list[ClaimResult]
    table2: dict[str, Table2]  # by CONTROLS name
    mn_fallback: Fallback
    figures: list[Path]
    wall_time_s: float
    flights_cpu_s: float  # the flights' CPU time, summed over the workers

    def as_json(self) -> dict[str, Any]:
        """report.json: the claims with their rates, Table 2 under the paper's control (and
        under the FC defaults beside it), the seeds and the wall time."""
        return {
            "claims": [
                {
                    "claim": result.claim.text,
                    "world": result.world,
                    "reproduced": result.verdict,
                    "rate": {c: rate.as_json() for c, rate in result.rates.items()},
                    "evidence": result.evidence,
                }
                for result in self.claims
            ],
            "table2": self.table2.get("paper", {}),
            "table2_fc_defaults": self.table2.get("fc", {}),
            "mn_fallback": self.mn_fallback,
            "controls": {
                name: {"rate_ff_gain": c.rate_ff_gain, "mixer": c.mixer.name.lower()}
                for name, c in CONTROLS.items()
            },
            "seeds": list(range(self.plan.seeds)),
            "wall_time_s": round(self.wall_time_s, 1),
        }


def _table2(flights: Sequence[SeededFlight], control: str) -> Table2:
    """Mean ± std over the seeds of the nine columns, for every world and roll35 allocator."""
    groups: dict[str, dict[str, list[dict[str, Any]]]] = {}
    for flight in flights:
        key = flight.key
        if key.control == control and key.scenario == "roll35":
            groups.setdefault(key.world, {}).setdefault(key.allocator, []).append(flight.scores)
    table: Table2 = {}
    for world, by_allocator in groups.items():
        table[world] = {}
        for allocator, scores in by_allocator.items():
            columns: dict[str, dict[str, float]] = {}
            for score, names in TABLE_2_COLUMNS:
                for k, name in enumerate(names):
                    mean, std = mean_std([s[score][k] for s in scores])
                    columns[name] = {"mean": round(mean, 5), "std": round(std, 5)}
            table[world][allocator] = columns
    return table


def _mn_fallback(flights: Sequence[SeededFlight]) -> Fallback:
    """The share of MN's control steps its guard handed to MMX, per world, control and
    scenario, over the seeds: mean and largest share, and how many flights it fired in."""
    shares: dict[tuple[str, str, str], list[float]] = {}
    for flight in flights:
        key = flight.key
        if key.allocator == "mn":
            share = flight.scores["mn_fallback_s"] / flight.scores["sim_time_s"]
            shares.setdefault((key.world, key.control, key.scenario), []).append(share)
    table: Fallback = {}
    for (world, control, scenario), values in sorted(shares.items()):
        table.setdefault(world, {}).setdefault(control, {})[scenario] = {
            "mean_frac": round(sum(values) / len(values), 5),
            "max_frac": round(max(values), 5),
            "flights_fired": sum(1 for v in values if v > 0),
            "flights": len(values),
        }
    return table


def sweep(
    plan: SeedPlan,
    vehicle: Vehicle,
    out_dir: Path,
    executor: Executor,
    say: Callable[[str], None] = print,
) -> SeedReport:
    """Fly the plan on `executor` and judge it; figures go to `out_dir/figures`."""
    started = time.perf_counter()
    worlds = {world.name: world for world in plan.worlds}
    flights = fly_all(plan.keys(), vehicle, worlds, executor, say)
    flown = sorted({*plan.allocators, *plan.fc_allocators})
    claims = [
        result
        for world in worlds
        for claim in claims_for(flown)
        if (result := judge(claim, world, flights)) is not None
    ]
    table2 = {control: _table2(flights, control) for control in CONTROLS}
    figures = plot_median_seeds(flights, out_dir / "figures")
    cpu_s = sum(flight.cpu_s for flight in flights)
    wall_s = time.perf_counter() - started
    return SeedReport(plan, claims, table2, _mn_fallback(flights), figures, wall_s, cpu_s)


def run_paper_seeds(
    plan: SeedPlan,
    vehicle: Vehicle,
    out_dir: Path,
    executor: Executor,
    say: Callable[[str], None] = print,
) -> Path:
    """Sweep, then write `out_dir/report.json` and `out_dir/report.md`; returns report.md."""
    out_dir.mkdir(parents=True, exist_ok=True)
    report = sweep(plan, vehicle, out_dir, executor, say)
    (out_dir / "report.json").write_text(json.dumps(report.as_json(), indent=2) + "\n")
    markdown = out_dir / "report.md"
    markdown.write_text(report_markdown(report.as_json(), report.figures, out_dir))
    flights = len(plan.keys())
    say(
        f"octo paper: {flights} flights, {report.flights_cpu_s:.0f} CPU-s of flight "
        f"({report.flights_cpu_s / flights:.1f} s each), {report.wall_time_s:.0f} s wall"
    )
    return markdown
