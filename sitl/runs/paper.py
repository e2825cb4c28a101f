"""`octo paper`: both of the paper's experiments, every allocator, through the whole system.

Each flight runs through `octo physics` + `octo fc` with `octogcs profile` flying and recording
it; the logs are then scored by `octogcs analyze`'s code, and `report.md` puts our Tables 1 and
2 beside the paper's and marks each claim of §6 reproduced or not. A last section flies every
allocator with one motor out (issue 8), in-process and through the processes.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from firmware_model import (
    ALLOCATORS,
    KGF_N,
    UNIT_COUNT,
    ControlOptions,
    Vehicle,
    least_peak_unit_thrust_n,
)
from octogcs.analysis import LogScores, load_series, score_log
from octogcs.analysis.plots import plot_log
from octogcs.analysis.series import LogError

from ..bench.alloc import PAPER_MS, bench_alloc, record
from ..fc.control.params import control_assignments
from ..physics.world import World, ideal_world
from .lockstep import run_mavlink
from .motor_failure import (
    FAIL_AT_S,
    PITCH_DEG,
    WINDOW_S,
    MotorOutResult,
    fly_inprocess,
    fly_processes,
    with_rotors,
)
from .scenarios import get_scenario

__all__ = ["PaperRun", "run_paper"]

PAPER_ALLOCATORS = ("fd", "ns", "mm", "mmx", "mn")
_PAPER_CONTROL = control_assignments(ControlOptions.PAPER)  # §6 as printed: no rate FF, clip
MOTORS_OUT = (1, 3)  # a rotor of unit 1 (tilted by the 20° pitch) and one of unit 2
PROCESS_MOTOR_OUT = 3  # through the processes: one motor per allocator keeps the run short
STRONGER_ROTORS = 1.5  # hypothetical rotors: this times the least per-motor thrust to hover
_HYPOTHETICAL = "in-process, hypothetical rotors"
PAPER_TABLE_2 = {
    "fd": {
        "pos_rmse_m": [0.041, 0.2625, 0.1571],
        "att_rmse_deg": [1.785, 3.211, 2.609],
        "att_max_err_deg": [13.62, 8.384, 6.977],
    },
    "mn": {
        "pos_rmse_m": [0.0245, 0.069, 0.120],
        "att_rmse_deg": [1.504, 1.512, 2.101],
        "att_max_err_deg": [6.276, 2.402, 3.251],
    },
}
_TABLE_2_COLUMNS = (
    ("pos_rmse_m", "position RMSE", "m", ("x", "y", "z")),
    ("att_rmse_deg", "attitude RMSE", "deg", ("roll", "pitch", "yaw")),
    ("att_max_err_deg", "max attitude error", "deg", ("roll", "pitch", "yaw")),
)


@dataclass(frozen=True)
class PaperRun:
    """One scored flight of the report."""

    scenario: str
    allocator: str
    scores: LogScores
    unit_limit_kgf: float


def run_paper(
    vehicle: Vehicle,
    out_dir: Path,
    seed: int = 0,
    world: World | None = None,
    say: Callable[[str], None] = print,
    roll35_allocators: tuple[str, ...] = PAPER_ALLOCATORS,
) -> Path:
    """Fly in `world` (None: the ideal one), record, analyse and write `out_dir/report.md`;
    returns its path. pitch45 flies every allocator, roll35 `roll35_allocators` (Table 2 and
    §6.2 read FD and MN)."""
    world = world or ideal_world()
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "figures").mkdir(exist_ok=True)
    started = time.perf_counter()
    runs: list[PaperRun] = []
    flown = {"pitch45": PAPER_ALLOCATORS, "roll35": roll35_allocators}
    for scenario_name, scenario_allocators in flown.items():
        scenario = get_scenario(scenario_name)
        for allocator in scenario_allocators:
            log = out_dir / f"{scenario_name}-{allocator}.mcap"
            say(f"octo paper: {scenario_name} with {allocator} → {log}")
            run_mavlink(
                scenario,
                vehicle,
                allocator,
                seed,
                log_dir=out_dir,
                log_file=log,
                world=world,
                params=_PAPER_CONTROL,
            )
            try:
                series = load_series(log)
            except LogError as exc:
                raise RuntimeError(f"{log}: {exc}") from exc
            cap_kgf = scenario.motor_cap_kgf or vehicle.limits.motor_thrust_cap_kgf
            plot_log(series, out_dir / "figures", cap_kgf)
            runs.append(PaperRun(scenario_name, allocator, score_log(series), 2 * cap_kgf))
    say("octo paper: timing the allocators (Table 1)")
    timing = bench_alloc(vehicle, record(vehicle, seed=seed))
    say("octo paper: one motor out, every allocator")
    motor_out = _motor_out_runs(vehicle, seed, out_dir)
    report = out_dir / "report.md"
    text = _report(runs, timing, time.perf_counter() - started, seed, world)
    report.write_text(text + _motor_out_section(vehicle, motor_out))
    return report


def _motor_out_caps(vehicle: Vehicle) -> list[float]:
    """The vehicle's motor cap and, if higher, the most the rotors allow (MOT_CAP_KGF max)."""
    return sorted({vehicle.limits.motor_thrust_cap_kgf, vehicle.rotor.max_thrust_kgf})


def _needed_motor_kgf(vehicle: Vehicle) -> float:
    """The least per-motor thrust that could hover on three units (any unit out, any attitude)."""
    return min(least_peak_unit_thrust_n(vehicle, unit) for unit in range(UNIT_COUNT)) / KGF_N / 2.0


def _motor_out_runs(vehicle: Vehicle, seed: int, out_dir: Path) -> list[tuple[str, MotorOutResult]]:
    """Reference and motor-out flights in-process at each cap; one motor out through the
    processes at the vehicle's own cap; in-process again with hypothetical rotors strong
    enough to hover on three units, which tells a thrust limit from a control limit."""
    results: list[tuple[str, MotorOutResult]] = []
    for cap in _motor_out_caps(vehicle):
        capped = vehicle.with_motor_cap(cap)
        for allocator in PAPER_ALLOCATORS:
            for motor in (None, *MOTORS_OUT):
                results.append(("in-process", fly_inprocess(capped, allocator, motor, seed)))
    for allocator in PAPER_ALLOCATORS:
        flight = fly_processes(vehicle, allocator, PROCESS_MOTOR_OUT, seed, log_dir=out_dir)
        results.append(("processes", flight))
    stronger = with_rotors(vehicle, round(STRONGER_ROTORS * _needed_motor_kgf(vehicle), 1))
    for allocator in PAPER_ALLOCATORS:
        for motor in MOTORS_OUT:
            flight = fly_inprocess(stronger, allocator, motor, seed)
            results.append((_HYPOTHETICAL, flight))
    return results


def _motor_out_section(vehicle: Vehicle, results: list[tuple[str, MotorOutResult]]) -> str:
    """The report's "Motor failure" section: the static bound, then every flight measured."""
    limit_kgf = vehicle.unit_limit_n / KGF_N
    needed_kgf = 2.0 * _needed_motor_kgf(vehicle)
    caps = _motor_out_caps(vehicle)
    cap_note = (
        f"The rotors allow no more than the default cap ({vehicle.rotor.max_thrust_kgf:g} kgf, "
        "MOT_CAP_KGF's maximum), so there is no higher-cap row."
        if len(caps) == 1
        else f"Rows at {caps[-1]:g} kgf use the most the rotors allow (MOT_CAP_KGF's maximum)."
    )
    own = [r for run, r in results if r.motor is not None and run != _HYPOTHETICAL]
    strong = [r for run, r in results if run == _HYPOTHETICAL]
    strong_held = sum(r.held for r in strong)
    lost_after = [r.lost_after_s for r in strong if r.lost_after_s is not None]
    strong_note = (
        f"With hypothetical rotors of {strong[0].cap_kgf:.1f} kgf ({STRONGER_ROTORS:g}× the "
        f"least that could hover; not this vehicle) {strong_held} of {len(strong)} held"
    )
    if lost_after:
        strong_note += (
            f"; control was lost {min(lost_after):.2f}–{max(lost_after):.2f} s after the failure"
        )
    if not strong_held:
        strong_note += (
            ": thrust is not the only limit. The unique allocation asks the unit opposite the "
            "one out for a very different tilt at once: about 90° when the pitch leans the "
            "weight onto its lateral axis, or ≈ 0 thrust, where it has no tilt torque (at most "
            "l·T_i) and its vertical force, the only moment about that axis, can push one way "
            "only. A free hinge needs time to swing a unit that far"
        )
    lines = [
        "",
        "## Motor failure: one rotor out",
        "",
        f"At {FAIL_AT_S:g} s, 1 s into a {PITCH_DEG:g}° pitch hold, MAV_CMD_INJECT_FAILURE "
        "stops one rotor in the physics; the FC takes the command as the health flag, shuts "
        "that unit down (a free hinge cannot balance one rotor) and every allocator gives the "
        "unique allocation over the other three units. Scored over the "
        f"{WINDOW_S:g} s after the failure; 'held' means within the divergence limits "
        "(position 1 m, attitude 30°) throughout.",
        "",
        f"Static bound: with any one unit out, the least largest unit thrust that holds the "
        f"weight at any body attitude is {needed_kgf:.2f} kgf; the unit limit is "
        f"{limit_kgf:.2f} kgf (2 × {vehicle.motor_limit_n / KGF_N:g} kgf). The unit opposite "
        "the one out cannot lift without a pitch or roll moment only the missing unit could "
        f"balance, so the two others carry the weight. Hovering would take at least a "
        f"{needed_kgf / 2:.2f} kgf motor cap, before any margin for control. {cap_note} "
        "The thrust given can pass the limit by the seed's ±1 % rotor spread.",
        "",
        f"Motor-out flights of this vehicle held: {sum(r.held for r in own)} of {len(own)}. "
        f"{strong_note}.",
        "",
        "| run | allocator | motor out (unit) | cap (kgf) | held | control lost after (s) "
        "| altitude loss (m) | max attitude error (°) | unit thrust asked at the failure (kgf) "
        "| peak unit thrust given (kgf) | unit limit (kgf) |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for run, r in results:
        motor = "none" if r.motor is None else f"{r.motor} ({(r.motor + 1) // 2})"
        lost = "-" if r.lost_after_s is None else f"{r.lost_after_s:.3f}"
        lines.append(
            f"| {run} | {r.allocator} | {motor} | {r.cap_kgf:.2f} | "
            f"{'yes' if r.held else '**no**'} | {lost} | {r.altitude_loss_m:.2f} | "
            f"{r.max_att_err_deg:.1f} | {r.asked_unit_kgf:.2f} | {r.peak_unit_kgf:.2f} | "
            f"{r.unit_limit_kgf:.2f} |"
        )
    return "\n".join(lines) + "\n"


def _find(runs: list[PaperRun], scenario: str, allocator: str) -> LogScores:
    return next(r.scores for r in runs if r.scenario == scenario and r.allocator == allocator)


def _first(scores: LogScores, unit: int) -> float:
    """When either rotor of a unit (0-based) first hit its limit; infinity if never."""
    times = scores.motor_first_saturated_at_s[2 * unit : 2 * unit + 2]
    return min((t for t in times if t is not None), default=float("inf"))


def _time(value: float) -> str:
    return "never" if value == float("inf") else f"{value:.2f}"


def _claims(runs: list[PaperRun]) -> list[tuple[str, bool, str]]:
    """Each claim of §6, whether this simulator reproduces it, and the evidence."""
    fd = _find(runs, "pitch45", "fd")
    fd_roll, mn_roll = _find(runs, "roll35", "fd"), _find(runs, "roll35", "mn")
    limit = next(r.unit_limit_kgf for r in runs if r.scenario == "pitch45")

    fd_first = [_first(fd, u) for u in range(UNIT_COUNT)]
    lost = fd.diverged_at_s if fd.diverged_at_s is not None else float("inf")
    claims = [
        ("§6.1: FD diverges on the 45° pitch trapezoid", fd.diverged,
         f"diverged {fd.diverged_at_s} s into the profile"),
        ("§6.1: under FD units 1 and 3 saturate; units 2 and 4 not before control is lost",
         max(fd_first[0], fd_first[2]) < lost <= min(fd_first[1], fd_first[3]),
         "first saturated per unit (s into the profile): " + " ".join(_time(t) for t in fd_first)
         + f"; control lost at {fd.diverged_at_s} s"),
    ]  # fmt: skip
    for allocator in ("ns", "mm", "mmx", "mn"):
        scores = _find(runs, "pitch45", allocator)
        claims.append((f"§6.1: {allocator.upper()} holds pitch45", not scores.diverged,
                       f"diverged: {scores.diverged}"))  # fmt: skip
    for allocator in ("mm", "mmx", "mn"):
        scores = _find(runs, "pitch45", allocator)
        claims.append((
            f"§6.1: {allocator.upper()} keeps every motor below its limit and tilts to ≥ 80°",
            max(scores.motor_saturated_s) == 0 and min(scores.max_tilt_deg[0::2]) >= 80,
            f"max saturated {max(scores.motor_saturated_s):.2f} s, tilt 1/3 "
            f"{scores.max_tilt_deg[0]:.1f}/{scores.max_tilt_deg[2]:.1f}°",
        ))  # fmt: skip
    ns = _find(runs, "pitch45", "ns")
    claims.append((
        "§6.1: NS holds with units 1 and 3 near the limit, 2 and 4 near half thrust",
        min(ns.max_unit_thrust_kgf[0::2]) > 0.95 * limit
        and max(ns.mean_unit_thrust_kgf[1::2]) < 0.75 * limit,
        "max unit thrust " + " ".join(f"{v:.2f}" for v in ns.max_unit_thrust_kgf)
        + f" kgf (limit {limit:g})",
    ))  # fmt: skip
    roll_first = [_first(fd_roll, u) for u in range(UNIT_COUNT)]
    claims.append((
        "§6.2: under the 1.4 kgf cap FD saturates units 2 and 4, before units 1 and 3",
        max(roll_first[1], roll_first[3]) < min(roll_first[0], roll_first[2]),
        "first saturated per unit (s into the profile): " + " ".join(_time(t) for t in roll_first),
    ))  # fmt: skip
    claims.append(("§6.2: MN flies roll35 without saturating", max(mn_roll.motor_saturated_s) == 0,
                   f"max saturated {max(mn_roll.motor_saturated_s):.2f} s"))  # fmt: skip
    better = [
        getattr(mn_roll, key)[k] < getattr(fd_roll, key)[k]
        for key, *_ in _TABLE_2_COLUMNS
        for k in range(3)
    ]
    claims.append(("§6.2: MN beats FD on every Table 2 column", all(better),
                   f"{sum(better)} of 9 columns"))  # fmt: skip
    return claims


def _report(
    runs: list[PaperRun], timing: dict[str, Any], elapsed_s: float, seed: int, world: World
) -> str:
    lines = [
        "# The paper's results in this simulator",
        "",
        f"Li et al., Drones 2025, §6, reproduced by `octo paper` (seed {seed}, world "
        f"`{world.name}`, {elapsed_s / 60:.1f} min). Every flight ran through `octo physics` + "
        "`octo fc` in "
        "lockstep, flown and recorded by `octogcs profile`, scored by `octogcs analyze` over "
        "the profile (ramp up, hold, ramp down). Figures: `figures/`.",
        "",
        "## Claims of §6",
        "",
        "| claim | reproduced | evidence |",
        "|---|---|---|",
    ]
    lines += [
        f"| {claim} | {'yes' if ok else '**no**'} | {evidence} |"
        for claim, ok, evidence in _claims(runs)
    ]
    lines += ["", "## Table 1: compute time per allocator call", ""]
    lines += [
        "| allocator | mean µs | p99 µs | × FD (ours) | × FD (paper) |",
        "|---|---|---|---|---|",
    ]
    for name, row in timing["allocators"].items():
        if name not in PAPER_ALLOCATORS:
            continue
        paper = PAPER_MS.get(name)
        paper_ratio = "-" if paper is None else f"≥ {paper / PAPER_MS['fd']:g}"
        lines.append(
            f"| {name} | {row['mean_us']:.1f} | {row['p99_us']:.1f} | "
            f"{row['ratio_to_fd']:.2f} | {paper_ratio} |"
        )
    lines += [
        "",
        f"{timing['wrenches']} calls recorded from pitch45; times vary from run to run, ratios "
        "much less. The paper's FD is '< 0.1 ms', so its ratios are lower bounds; NS and MM "
        "solve at 50 Hz here, so their mean includes one solve in five calls.",
        "",
        "## Table 2: roll35 under the 1.4 kgf cap, FD vs MN",
        "",
        "| | FD (ours) | FD (paper, flight) | MN (ours) | MN (paper, flight) |",
        "|---|---|---|---|---|",
    ]
    ours = {a: _find(runs, "roll35", a) for a in ("fd", "mn")}
    for key, title, unit, axes in _TABLE_2_COLUMNS:
        for k, axis in enumerate(axes):
            lines.append(
                f"| {title} {axis} ({unit}) | {getattr(ours['fd'], key)[k]:.4g} | "
                f"{PAPER_TABLE_2['fd'][key][k]:g} | {getattr(ours['mn'], key)[k]:.4g} | "
                f"{PAPER_TABLE_2['mn'][key][k]:g} |"
            )
    lines += [
        "",
        "The paper's numbers are from a real flight (wind, sensor noise, a real estimator); "
        + (
            "ours from the simulator with an ideal estimator, so only the comparison between "
            "the two allocators is meaningful, not the absolute values."
            if world.estimator == "truth"
            else f"ours from the simulator's `{world.name}` world, scored on the true state, "
            "with the FC flying on its own estimator."
        ),
        "",
        "## Every flight",
        "",
        "| scenario | allocator | diverged | max unit thrust 1–4 (kgf) | motors saturated (s) "
        "| balance over hold | max tilt 1–4 (°) | att RMSE r p y (°) | MN fallback steps |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for run in runs:
        s = run.scores
        balance = "-" if s.balance_hold is None else f"{s.balance_hold:.3f}"
        fallback = (
            f"{s.fallback_steps} ({100 * s.fallback_share:.1f} %)" if run.allocator == "mn" else "-"
        )
        lines.append(
            f"| {run.scenario} | {run.allocator} | {'yes' if s.diverged else 'no'} | "
            + " ".join(f"{v:.2f}" for v in s.max_unit_thrust_kgf)
            + f" | {sum(s.motor_saturated_s):.2f} | {balance} | "
            + " ".join(f"{v:.0f}" for v in s.max_tilt_deg)
            + " | "
            + " ".join(f"{v:.2f}" for v in s.att_rmse_deg)
            + f" | {fallback} |"
        )
    lines += ["", "MN fallback steps: control steps of the whole log on which MN's guard refused "
              "the network and MMX answered (share of all steps).",
              "", "Allocators available but not in the paper: "
              + ", ".join(sorted(set(ALLOCATORS) - set(PAPER_ALLOCATORS))) + "."]  # fmt: skip
    return "\n".join(lines) + "\n"
