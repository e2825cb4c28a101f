"""`octo sweep report DIR`: success rates per allocator × axis value with Wilson 95 %
intervals, the amplitude envelope at ≥ 95 % success, and the score distributions."""

from __future__ import annotations

import statistics
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import SitlError
from ..runs.seed_stats import Rate
from .figures import plot_distributions, plot_rates
from .spec import load_spec
from .store import ResultStore
from .tasks import expand

__all__ = ["AXES", "ENVELOPE_RATE", "envelope", "rates_by", "write_report"]

AXES = (
    "amplitude_deg",
    "wind_mps",
    "mass_pct",
    "cog_offset_cm",
    "motor_spread_pct",
    "motor_cap_kgf",
)
"""The axes a report breaks the rates down by, where the sweep varied them."""
ENVELOPE_RATE = 0.95
"""An amplitude is held when at least this share of its flights succeed."""
_AXIS_TITLES = {
    "amplitude_deg": "amplitude (°)",
    "wind_mps": "mean wind (m/s)",
    "mass_pct": "mass (%)",
    "cog_offset_cm": "CoG offset (cm, FRD)",
    "motor_spread_pct": "motor spread (%)",
    "motor_cap_kgf": "motor cap (kgf)",
}


class SweepReportError(SitlError):
    """A directory without sweep results."""

    exit_code = 2


@dataclass(frozen=True)
class AxisRates:
    """One scenario's success rates per allocator and value of one axis."""

    scenario: str
    axis: str
    values: tuple[Any, ...]  # sorted, None (the scenario's or world's own) first
    rates: dict[str, dict[Any, Rate]]  # allocator → value → rate


def _label(value: Any) -> str:
    if value is None:
        return "own"
    if isinstance(value, tuple):
        return "[" + ", ".join(f"{v:g}" for v in value) + "]"
    return f"{value:g}"


def _value(row: dict[str, Any], axis: str) -> Any:
    value = row[axis]
    return tuple(value) if isinstance(value, list) else value


def rates_by(rows: Sequence[dict[str, Any]], scenario: str, axis: str) -> AxisRates:
    """Success per allocator and axis value over one scenario's flown rows."""
    counts: dict[str, dict[Any, list[int]]] = defaultdict(lambda: defaultdict(lambda: [0, 0]))
    for row in rows:
        if row["scenario"] == scenario and row["status"] == "ok":
            count = counts[row["allocator"]][_value(row, axis)]
            count[0] += bool(row["success"])
            count[1] += 1
    values = sorted({v for by in counts.values() for v in by}, key=lambda v: (v is not None, v))
    rates = {
        allocator: {v: Rate(s, n) for v, (s, n) in by.items()} for allocator, by in counts.items()
    }
    return AxisRates(scenario, axis, tuple(values), dict(sorted(rates.items())))


def envelope(by_amplitude: AxisRates) -> dict[str, float | None]:
    """Per allocator, the largest amplitude held (≥ ENVELOPE_RATE success) at it and at every
    smaller amplitude flown; None when the smallest is not held."""
    held: dict[str, float | None] = {}
    for allocator, by_value in by_amplitude.rates.items():
        largest = None
        for amplitude in by_amplitude.values:
            rate = by_value.get(amplitude)
            if rate is None or rate.value < ENVELOPE_RATE:
                break
            largest = amplitude
        held[allocator] = largest
    return held


def _varied(rows: Sequence[dict[str, Any]], scenario: str) -> list[str]:
    ours = [row for row in rows if row["scenario"] == scenario]
    return [axis for axis in AXES if len({_label(_value(r, axis)) for r in ours}) > 1]


def _rate_table(table: AxisRates) -> list[str]:
    labels = [_label(v) for v in table.values]
    lines = [
        f"| allocator | {' | '.join(labels)} |",
        f"|---|{'---|' * len(labels)}",
    ]
    for allocator, by_value in table.rates.items():
        cells = [by_value[v].text() if v in by_value else "–" for v in table.values]
        lines.append(f"| {allocator} | {' | '.join(cells)} |")
    return lines


def _distribution_table(rows: Sequence[dict[str, Any]], scenario: str) -> list[str]:
    lines = [
        "| allocator | flights | peak unit thrust (kgf) median [max] | "
        "max attitude error (°) median [max] |",
        "|---|---|---|---|",
    ]
    by_allocator: dict[str, list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        if row["scenario"] == scenario and row["status"] == "ok":
            by_allocator[row["allocator"]].append(row)
    for allocator, ours in sorted(by_allocator.items()):
        thrust = [r["peak_unit_thrust_kgf"] for r in ours]
        error = [r["att_max_err_deg"] for r in ours]
        lines.append(
            f"| {allocator} | {len(ours)} | {statistics.median(thrust):.3f} [{max(thrust):.3f}] "
            f"| {statistics.median(error):.2f} [{max(error):.2f}] |"
        )
    return lines


def write_report(out_dir: Path) -> Path:
    """Write DIR/report.md and its PNGs beside it; returns the report's path."""
    store = ResultStore(out_dir)
    if not store.has_rows():
        raise SweepReportError(f"{out_dir} holds no sweep results (no {store.rows_dir}/*.parquet)")
    rows = store.table().to_pylist()
    spec = out_dir / "spec.toml"
    ok = [row for row in rows if row["status"] == "ok"]
    errors = [row for row in rows if row["status"] != "ok"]
    planned = load_spec(str(spec)) if spec.exists() else None
    description = planned.description if planned is not None else ""
    of = f" of the spec's {len(expand(planned))}" if planned is not None else ""
    lines = [
        f"# Sweep report: {out_dir.name}",
        "",
        *([f"**{description}**", ""] if description else []),
        f"{len(rows)} tasks{of}: {len(ok)} flown, {len(errors)} failed to run"
        f"{f' (spec: `{spec.name}` in this directory)' if spec.exists() else ''}. "
        "A flight succeeds when it runs to the end "
        "without diverging (position error ≤ 1 m, attitude error ≤ 30°). Rates are successes / "
        "flights with their Wilson 95 % interval; failed tasks count in neither.",
        "",
    ]
    scenarios = sorted({row["scenario"] for row in rows})
    for scenario in scenarios:
        lines += [f"## {scenario}", ""]
        axes = _varied(rows, scenario)
        if "amplitude_deg" in axes:
            held = envelope(rates_by(rows, scenario, "amplitude_deg"))
            lines += [
                f"Envelope: the largest amplitude held in ≥ {ENVELOPE_RATE:.0%} of flights, "
                "at it and every smaller one.",
                "",
                "| allocator | envelope |",
                "|---|---|",
            ]
            lines += [
                f"| {a} | {'below the smallest flown' if v is None else f'{v:g}°'} |"
                for a, v in held.items()
            ]
            lines.append("")
        for axis in axes or ["amplitude_deg"]:
            table = rates_by(rows, scenario, axis)
            png = plot_rates(table, _AXIS_TITLES[axis], [_label(v) for v in table.values], out_dir)
            lines += [f"### Success by {_AXIS_TITLES[axis]}", "", *_rate_table(table), ""]
            lines += [f"![success by {axis}]({png.name})", ""]
        png = plot_distributions(ok, scenario, out_dir)
        lines += [
            "### Peak unit thrust and attitude error",
            "",
            *_distribution_table(rows, scenario),
        ]
        lines += ["", f"![distributions]({png.name})", ""]
    if errors:
        lines += ["## Tasks that failed to run", ""]
        lines += [f"- `{row['key'][:12]}` {row['scenario']} {row['allocator']} seed "
                  f"{row['seed']}: {row['error']}" for row in errors[:20]]  # fmt: skip
        lines.append("")
    path = out_dir / "report.md"
    path.write_text("\n".join(lines))
    return path
