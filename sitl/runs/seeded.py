"""Seeded in-process flights on a process pool: one task per (world, control, scenario,
allocator, seed), results returned in key order whatever the pool's completion order."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from concurrent.futures import Executor, as_completed
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from firmware_model import ControlOptions, Vehicle
from firmware_model.rotation import quat_to_rot, rot_to_euler

from ..fc.control.params import control_assignments, default_control
from ..physics.world import World
from . import inprocess
from .scenarios import get_scenario
from .step import StepSample

__all__ = ["CONTROLS", "FlightKey", "SeededFlight", "Trace", "control_title", "fly_all"]

CONTROLS: dict[str, ControlOptions] = {
    "paper": ControlOptions.PAPER,  # eq. 10 and eq. 17 as printed
    "fc": default_control(),  # what the FC flies by default
}
"""The control choices a campaign flies, by the name reports use."""
_CONTROL_WORDS = {"paper": "the paper's control as printed", "fc": "the FC defaults"}


def control_title(name: str) -> str:
    """`the FC defaults (AC_RATE_FF=1, UC_MIX_SAT=1 tilt)`: a control in words and parameters."""
    options = CONTROLS[name]
    params = ", ".join(f"{n}={v:g}" for n, v in control_assignments(options))
    return f"{_CONTROL_WORDS[name]} ({params} {options.mixer.name.lower()})"


Array32 = NDArray[np.float32]
TRACE_EVERY = 5
"""Keep one control step in this many for figures (250 Hz control → 50 Hz)."""


@dataclass(frozen=True, order=True)
class FlightKey:
    """One deterministic flight; keys sort in the order reports list them."""

    world: str
    control: str  # a CONTROLS name
    scenario: str
    allocator: str
    seed: int

    def describe(self) -> str:
        """`world scenario allocator seed N (control)`, for progress lines."""
        return f"{self.world} {self.scenario} {self.allocator} seed {self.seed} ({self.control})"


@dataclass(frozen=True)
class Trace:
    """The FC's view of a flight at 50 Hz, for figures: n samples, float32."""

    time_s: Array32  # n
    pos_ned_m: Array32  # n×3, estimated
    pos_sp_ned_m: Array32  # n×3
    att_rpy_rad: Array32  # n×3, estimated
    att_sp_rpy_rad: Array32  # n×3
    tilt_rad: Array32  # n×4, measured
    unit_thrust_n: Array32  # n×4, measured


@dataclass(frozen=True)
class SeededFlight:
    """A flown key: its `octo scenario --json` scores, its trace and the CPU time it took
    (what a campaign costs, whatever else the machine runs)."""

    key: FlightKey
    scores: dict[str, Any]
    trace: Trace
    cpu_s: float


class _Recorder:
    """Keeps every TRACE_EVERY-th step of a flight as the FC saw it."""

    def __init__(self) -> None:
        self.count = 0
        self.rows: list[list[float]] = []

    def __call__(self, sample: StepSample) -> None:
        self.count += 1
        if (self.count - 1) % TRACE_EVERY:
            return
        row = [sample.time_s, *sample.pos_ned_m, *sample.pos_sp_ned_m]
        row += [*rot_to_euler(quat_to_rot(sample.q_wb)), *rot_to_euler(sample.R_sp_wb)]
        row += [*sample.tilt_rad, *sample.unit_thrust_n]
        self.rows.append(row)

    def trace(self) -> Trace:
        table: NDArray[np.float32] = np.array(self.rows, dtype=np.float32).reshape(-1, 21)
        t0 = table[0, 0] if len(table) else 0.0
        return Trace(
            table[:, 0] - t0,
            table[:, 1:4],
            table[:, 4:7],
            table[:, 7:10],
            table[:, 10:13],
            table[:, 13:17],
            table[:, 17:21],
        )


def _fly(key: FlightKey, vehicle: Vehicle, world: World) -> SeededFlight:
    """One flight in this process (the pool's task)."""
    recorder = _Recorder()
    started = time.process_time()
    scores = inprocess.run(
        get_scenario(key.scenario),
        vehicle,
        key.allocator,
        key.seed,
        recorder,
        world,
        control=CONTROLS[key.control],
    )
    return SeededFlight(key, scores, recorder.trace(), time.process_time() - started)


def fly_all(
    keys: Iterable[FlightKey],
    vehicle: Vehicle,
    worlds: dict[str, World],
    executor: Executor,
    say: Callable[[str], None] = print,
) -> list[SeededFlight]:
    """Fly every key on `executor` (a campaign's: `sweep.executors.campaign_executor`) and
    return the flights sorted by key, so nothing depends on who finished first."""
    todo = sorted(set(keys))
    done: list[SeededFlight] = []
    futures = [executor.submit(_fly, key, vehicle, worlds[key.world]) for key in todo]
    for future in as_completed(futures):
        flight = future.result()
        done.append(flight)
        progress = f"[{len(done)}/{len(todo)}] {flight.key.describe()}"
        say(f"octo paper: {progress}, {flight.cpu_s:.1f} CPU-s")
    return sorted(done, key=lambda flight: flight.key)
