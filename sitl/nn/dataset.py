"""(u_d, Z*) pairs for MN: wrenches from simulated flights and from the reachable envelope."""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Callable
from concurrent.futures import Executor, as_completed
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from firmware_model import (
    UNIT_COUNT,
    AllocationInput,
    Effectiveness,
    TrapezoidProfile,
    Vehicle,
    make_allocator,
)
from firmware_model.rotation import Vec, euler_to_rot

from ..physics.world import World
from ..runs import inprocess
from ..runs.scenarios import get_scenario
from ..runs.step import StepSample
from ..vehicle_file import load_vehicle

__all__ = [
    "TARGETS",
    "Dataset",
    "FlightJob",
    "envelope_wrenches",
    "flight_jobs",
    "generate",
    "load_dataset",
    "targets_for",
]

TARGETS = ("mmx", "mm")
_FLIGHT_ALLOCATOR = "mmx"  # the flights must hold their attitude to be worth learning from
_SAMPLE_EVERY = 10  # keep every 10th control step (25 Hz) of a flight
_MM_SETTLE_SOLVES = 25  # slow-rate LP solves that let MM settle on a constant wrench


@dataclass(frozen=True)
class FlightJob:
    """One simulated trapezoid flight: axis, amplitude, ramps, hold, seed."""

    index: int
    axis: str
    amplitude_deg: float
    ramp_s: float
    hold_s: float
    seed: int


@dataclass
class Dataset:
    """Inputs u_d (n×6), targets Z* (n×2, in the provenance's nullspace basis), and where each
    row came from (flight index or −1)."""

    u_d: Vec
    Z: Vec
    source: Vec
    provenance: dict[str, Any] = field(default_factory=dict)

    def save(self, path: Path) -> None:
        """Write an npz with the provenance as a JSON string."""
        np.savez_compressed(
            path,
            u_d=self.u_d,
            Z=self.Z,
            source=self.source,
            provenance=np.array(json.dumps(self.provenance)),
        )


def load_dataset(path: Path) -> Dataset:
    """Read a dataset written by `Dataset.save`."""
    with np.load(path) as data:
        return Dataset(data["u_d"], data["Z"], data["source"], json.loads(str(data["provenance"])))


def flight_jobs(count: int, seed: int) -> list[FlightJob]:
    """Varied trapezoids like the paper's: roll or pitch, 5–45° either way, 2–8 s ramps."""
    rng = np.random.default_rng(seed)
    jobs = []
    for index in range(count):
        jobs.append(
            FlightJob(
                index=index,
                axis=("roll", "pitch")[index % 2],
                amplitude_deg=float(rng.uniform(5.0, 45.0) * rng.choice([-1.0, 1.0])),
                ramp_s=float(rng.uniform(2.0, 8.0)),
                hold_s=float(rng.uniform(2.0, 8.0)),
                seed=int(rng.integers(0, 2**31)),
            )
        )
    return jobs


def fly(job: FlightJob, vehicle: Vehicle, world: World | None = None) -> Vec:
    """The wrenches u_d the FC asked for during one flight in `world` (None: the ideal one),
    every 10th control step: in a world with sensors and wind they carry its noise."""
    profile = TrapezoidProfile(
        job.axis, math.radians(job.amplitude_deg), job.ramp_s, job.hold_s, job.ramp_s, 1.0
    )
    scenario = replace(
        get_scenario("pitch45"),
        name=f"train{job.index}",
        profile=profile,
        duration_s=profile.end_s + 2.0,
        motor_cap_kgf=vehicle.rotor.max_thrust_kgf,
    )
    wrenches: list[Vec] = []
    step = [0]

    def keep(sample: StepSample) -> None:
        if step[0] % _SAMPLE_EVERY == 0:
            wrenches.append(sample.u_d)
        step[0] += 1

    inprocess.run(scenario, vehicle, _FLIGHT_ALLOCATOR, job.seed, keep, world)
    return np.array(wrenches)


def envelope_wrenches(count: int, seed: int, vehicle: Vehicle, max_tilt_deg: float = 50.0) -> Vec:
    """Wrenches of the reachable envelope: any heading, roll/pitch up to max_tilt_deg, extra
    acceleration and moments, kept only where the exact min–max meets the design limit."""
    rng = np.random.default_rng(seed)
    eff = Effectiveness.from_geometry(vehicle.geometry)
    exact = make_allocator("mmx", eff, vehicle)
    limit = vehicle.design_unit_limit_n
    inp = AllocationInput(0.0, np.zeros(UNIT_COUNT), np.zeros(UNIT_COUNT), limit)
    mass, g = vehicle.body.mass_kg, vehicle.body.gravity_mps2
    kept: list[Vec] = []
    while len(kept) < count:
        tilt = math.radians(max_tilt_deg) * math.sqrt(rng.uniform())
        direction = rng.uniform(-math.pi, math.pi)
        R = euler_to_rot(tilt * math.cos(direction), tilt * math.sin(direction), 0.0)
        accel = rng.normal(0.0, 1.5, 3)
        force = mass * R.T @ (accel - np.array([0.0, 0.0, g]))
        moment = rng.normal(0.0, [0.6, 0.6, 0.3])
        u_d = np.concatenate([force, moment])
        if exact.allocate(u_d, inp).thrust_n.max() <= limit:
            kept.append(u_d)
    return np.array(kept)


def targets_for(u_d: Vec, target: str, vehicle: Vehicle) -> Vec:
    """Z* for each wrench: the exact min–max, or MM's LP settled on that wrench."""
    if target not in TARGETS:
        raise ValueError(f"target must be one of {', '.join(TARGETS)}, got {target!r}")
    eff = Effectiveness.from_geometry(vehicle.geometry)
    limit = vehicle.design_unit_limit_n
    hover = np.full(UNIT_COUNT, vehicle.body.mass_kg * vehicle.body.gravity_mps2 / UNIT_COUNT)
    allocator = make_allocator(target, eff, vehicle)
    period = 1.0 / vehicle.allocation.slow_rate_hz
    Z = np.empty((len(u_d), 2))
    for k, wrench in enumerate(u_d):
        solves = 1 if target == "mmx" else _MM_SETTLE_SOLVES
        allocator.reset()
        for s in range(solves):
            result = allocator.allocate(
                wrench, AllocationInput(s * period, np.zeros(UNIT_COUNT), hover, limit)
            )
        Z[k] = result.Z
    return Z


def _task(args: tuple[str, str, Any, str, World]) -> tuple[str, Any, Vec, Vec]:
    kind, vehicle_path, payload, target, world = args
    vehicle = load_vehicle(vehicle_path)
    if kind == "flight":
        u_d = fly(payload, vehicle, world)
        key: Any = payload.index
    else:
        count, seed = payload
        u_d = envelope_wrenches(count, seed, vehicle)
        key = seed
    return kind, key, u_d, targets_for(u_d, target, vehicle)


def generate(
    executor: Executor,
    vehicle_path: str,
    world: World,
    flights: int,
    envelope: int,
    target: str = "mmx",
    seed: int = 0,
    progress: Callable[[int, int], None] | None = None,
) -> Dataset:
    """Fly `flights` trapezoids in `world` and sample `envelope` wrenches on `executor` (a
    campaign's, `sweep.executors.campaign_executor`), then label them."""
    vehicle = load_vehicle(vehicle_path)
    chunk = 500
    chunks = [
        (min(chunk, envelope - start), seed * 7919 + start) for start in range(0, envelope, chunk)
    ]
    tasks: list[tuple[str, str, Any, str, World]] = [
        ("flight", vehicle_path, job, target, world) for job in flight_jobs(flights, seed)
    ] + [("envelope", vehicle_path, c, target, world) for c in chunks]
    results: list[tuple[str, Any, Vec, Vec]] = []
    futures = [executor.submit(_task, task) for task in tasks]
    for future in as_completed(futures):
        results.append(future.result())
        if progress is not None:
            progress(len(results), len(tasks))
    results.sort(key=lambda r: (r[0] != "flight", r[1]))
    u_d = np.concatenate([r[2] for r in results])
    Z = np.concatenate([r[3] for r in results])
    source = np.concatenate([np.full(len(r[2]), r[1] if r[0] == "flight" else -1) for r in results])
    provenance = {
        "vehicle": Path(vehicle.source).name,  # the file's name: a full path is this host's
        "vehicle_sha256": vehicle.sha256,
        "world": world.name,
        "world_sha256": world.sha256,
        "nullspace_basis": Effectiveness.from_geometry(vehicle.geometry).N_W.tolist(),
        "target": target,
        "seed": seed,
        "flights": flights,
        "flight_samples": int(np.sum(source >= 0)),
        "envelope_samples": int(np.sum(source < 0)),
        "flight_allocator": _FLIGHT_ALLOCATOR,
        "sample_every_control_steps": _SAMPLE_EVERY,
    }
    return Dataset(u_d, Z, source, provenance)


def print_progress(done: int, total: int) -> None:
    """A one-line progress bar on stderr."""
    width = 30
    filled = round(width * done / total)
    sys.stderr.write(f"\r  [{'#' * filled}{'.' * (width - filled)}] {done}/{total} tasks")
    if done == total:
        sys.stderr.write("\n")
    sys.stderr.flush()
