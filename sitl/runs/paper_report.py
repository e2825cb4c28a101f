"""report.md of the seed sweep, written from report.json's own dict so the two cannot differ."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from .paper import PAPER_TABLE_2
from .paper_claims import TABLE_2_COLUMNS
from .seeded import CONTROLS, control_title

__all__ = ["report_markdown"]


def _rate(rate: dict[str, Any] | None) -> str:
    if rate is None:
        return "not flown"
    low, high = rate["wilson95"]
    return f"{rate['successes']}/{rate['n']} ({100 * low:.0f}–{100 * high:.0f} %)"


def _claims(report: dict[str, Any]) -> list[str]:
    lines = [
        "| world | claim | verdict | paper's control | FC defaults | evidence |",
        "|---|---|---|---|---|---|",
    ]
    for c in report["claims"]:
        evidence = "; ".join(f"{control}: {text}" for control, text in c["evidence"].items())
        verdict = c["reproduced"] if c["reproduced"] != "not reproduced" else "**not reproduced**"
        lines.append(
            f"| {c['world']} | {c['claim']} | {verdict} | {_rate(c['rate'].get('paper'))} | "
            f"{_rate(c['rate'].get('fc'))} | {evidence} |"
        )
    return lines


def _table2(table: dict[str, Any], control: str) -> list[str]:
    lines: list[str] = []
    for world, by_allocator in table.items():
        allocators = sorted(by_allocator)
        header = " | ".join(
            f"{a.upper()} (ours) | {a.upper()} (paper, flight)"
            if a in PAPER_TABLE_2
            else f"{a.upper()} (ours)"
            for a in allocators
        )
        lines += [
            "",
            f"World `{world}`, {control_title(control)}; mean ± std over the seeds:",
            "",
            f"| column | {header} |",
            "|---|" + "---|" * sum(2 if a in PAPER_TABLE_2 else 1 for a in allocators),
        ]
        for key, names in TABLE_2_COLUMNS:
            for k, name in enumerate(names):
                cells = []
                for a in allocators:
                    stat = by_allocator[a][name]
                    cells.append(f"{stat['mean']:.4g} ± {stat['std']:.2g}")
                    if a in PAPER_TABLE_2:
                        cells.append(f"{PAPER_TABLE_2[a][key][k]:g}")
                lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def _fallback(table: dict[str, Any]) -> list[str]:
    """MN's guard: what share of its steps MMX answered, per world, control and scenario."""
    lines = [
        "| world | control | scenario | MMX answered (seed mean) | largest | flights it fired in |",
        "|---|---|---|---|---|---|",
    ]
    for world, by_control in table.items():
        for control, by_scenario in by_control.items():
            for scenario, stat in by_scenario.items():
                lines.append(
                    f"| {world} | {control} | {scenario} | {100 * stat['mean_frac']:.2f} % | "
                    f"{100 * stat['max_frac']:.2f} % | {stat['flights_fired']}/{stat['flights']} |"
                )
    return lines


def report_markdown(report: dict[str, Any], figures: list[Path], out_dir: Path) -> str:
    """The claims table, Table 2 under each control beside the paper's flight, the figures."""
    seeds = len(report["seeds"])
    worlds = sorted({c["world"] for c in report["claims"]})
    lines = [
        "# The paper's §6 over seeds",
        "",
        f"Li et al., Drones 2025, §6, flown by `octo paper` in-process: {seeds} seeds per world "
        f"({', '.join(f'`{w}`' for w in worlds)}), {report['wall_time_s'] / 60:.1f} min. A claim "
        "is judged in every flight; it is *reproduced* under a control when its Wilson 95 % "
        "interval lies above one half (it holds in most seeded flights), *not reproduced* when "
        "below, *undecided* when the interval holds one half. Rates: flights where it held / "
        "seeds (95 % interval). Controls: "
        + "; ".join(f"`{name}` is {control_title(name)}" for name in CONTROLS)
        + ". Scores are of the true state over the profile; figures show the FC's view.",
        "",
        "## Claims of §6",
        "",
        *_claims(report),
        "",
        "## Table 2: roll35 under the 1.4 kgf cap",
    ]
    for control, key in (("paper", "table2"), ("fc", "table2_fc_defaults")):
        lines += _table2(report[key], control)
    lines += [
        "",
        "The paper's numbers are of one real flight; its FD max roll error is printed 13.62°, "
        "MN's 6.276° in the table and 5.276° in the text (the table's is used).",
        "",
        "## MN's guard",
        "",
        "The share of MN's control steps its guard handed to the exact min–max (outside the "
        "training box, a unit over its limit, or a peak over 1 % above FD's), over the flown "
        "time of each seed:",
        "",
        *_fallback(report["mn_fallback"]),
        "",
        "## Figures (median seed of MN's attitude RMSE; FD beside MN)",
        "",
    ]
    lines += [f"![{path.stem}]({os.path.relpath(path, out_dir)})" for path in figures]
    return "\n".join(lines) + "\n"
