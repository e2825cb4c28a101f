"""One sweep task flown where the executor runs it: the perturbed plant, the nominal FC, and
a results row whatever happens (an exception becomes the row's error)."""

from __future__ import annotations

import dataclasses
import functools
import json
import os
import socket
import time
import traceback
from typing import Any

from firmware_model import Vehicle

from ..fc.control.params import control_assignments
from ..physics.world import World, load_world
from ..runs import inprocess
from ..runs.lockstep import run_mavlink
from ..runs.scenarios import Scenario, get_scenario
from ..runs.seeded import CONTROLS
from ..vehicle_file import load_vehicle
from .tasks import SweepTask

__all__ = ["TIMING_COLUMNS", "error_row", "fly_task", "is_success", "plant_of", "world_of"]

TIMING_COLUMNS = (
    "wall_s",
    "cpu_s",
    "flight_wall_s",
    "alloc_us_mean",
    "alloc_us_p99",
    "host",
    "pid",
    "finished_unix_s",
)
"""The columns that say when, where and how fast a task ran; every other one is a function of
the task key."""
_TIMING_SCORES = ("wall_time_s", "alloc_us")  # wall-clock readings inside the --json scores


def is_success(scores: dict[str, Any]) -> bool:
    """A flight succeeds when it ran to the end without diverging (metrics.DIVERGED_*)."""
    return not scores["diverged"] and scores["end_reason"] == "completed"


@functools.cache
def _vehicle(path: str | None) -> Vehicle:
    return load_vehicle(path)


@functools.cache
def _world(name: str) -> World:
    return load_world(name)


def world_of(task: SweepTask) -> World:
    """The task's world: the file's, with the mean wind speed and motor spread overridden."""
    world = _world(task.world)
    if world.sha256 != task.world_sha256:
        raise RuntimeError(f"world {task.world} changed since the sweep was planned")
    if task.wind_mps is not None:
        world = dataclasses.replace(
            world, wind=dataclasses.replace(world.wind, mean_speed_mps=task.wind_mps)
        )
    if task.motor_spread_pct is not None:
        actuators = dataclasses.replace(world.actuators, spread_frac=task.motor_spread_pct / 100)
        world = dataclasses.replace(world, actuators=actuators)
    return world


def plant_of(task: SweepTask, vehicle: Vehicle) -> Vehicle:
    """The true vehicle: mass and inertia scaled together (the same airframe, heavier or
    lighter), the CoG moved; the FC keeps `vehicle`."""
    scale = 1.0 + task.mass_pct / 100.0
    body = dataclasses.replace(
        vehicle.body,
        mass_kg=vehicle.body.mass_kg * scale,
        inertia_kgm2=tuple(j * scale for j in vehicle.body.inertia_kgm2),  # type: ignore[arg-type]
    )
    x, y, z = (c / 100.0 for c in task.cog_offset_cm)
    geometry = dataclasses.replace(vehicle.geometry, cog_offset_m=(x, y, z))
    return dataclasses.replace(vehicle, body=body, geometry=geometry)


def _scenario(task: SweepTask) -> Scenario:
    scenario = get_scenario(task.scenario)
    if task.amplitude_deg is not None:
        scenario = scenario.with_amplitude(task.amplitude_deg)
    if task.motor_cap_kgf is not None:
        scenario = dataclasses.replace(scenario, motor_cap_kgf=task.motor_cap_kgf)
    if task.duration_s is not None:
        if task.duration_s <= scenario.score_from_s:
            raise ValueError(f"{task.scenario} scores from {scenario.score_from_s:g} s on")
        scenario = dataclasses.replace(scenario, duration_s=task.duration_s)
    return scenario


def _scores(task: SweepTask) -> dict[str, Any]:
    vehicle = _vehicle(task.vehicle)
    if vehicle.sha256 != task.vehicle_sha256:
        raise RuntimeError(f"vehicle file {vehicle.source} changed since the sweep was planned")
    scenario, world = _scenario(task), world_of(task)
    if task.mode == "mavlink":  # the processes pick free ports: tasks on one host never meet
        params = control_assignments(CONTROLS[task.control])
        return run_mavlink(scenario, vehicle, task.allocator, task.seed, world=world, params=params)
    return inprocess.run(
        scenario,
        vehicle,
        task.allocator,
        task.seed,
        world=world,
        control=CONTROLS[task.control],
        plant=plant_of(task, vehicle),
    )


def error_row(task: SweepTask, exc: BaseException) -> dict[str, Any]:
    """The row of a task that raised: its inputs and the exception in one line."""
    frames = traceback.extract_tb(exc.__traceback__)
    where = f" ({os.path.basename(frames[-1].filename)}:{frames[-1].lineno})" if frames else ""
    error = f"{type(exc).__name__}: {exc}".splitlines()[0]
    return {"key": task.key, **task.params(), "status": "error", "error": error + where}


def fly_task(task: SweepTask) -> dict[str, Any]:
    """Fly one task and return its results row (inputs, scores, timing, host); never raises
    for the flight's own failures."""
    wall_start, cpu_start = time.perf_counter(), time.process_time()
    row: dict[str, Any] = {"key": task.key, **task.params()}
    try:
        scores = _scores(task)
    except Exception as exc:  # a failed flight is a result, not the sweep's end
        row = error_row(task, exc)
    else:
        alloc = scores["alloc_us"]
        row |= {
            "status": "ok",
            "success": is_success(scores),
            "diverged": scores["diverged"],
            "end_reason": scores["end_reason"],
            "peak_unit_thrust_kgf": max(scores["max_unit_thrust_kgf"]),
            "att_max_err_deg": max(scores["att_max_err_deg"]),
            "att_rmse_deg": max(scores["att_rmse_deg"]),
            "pos_rmse_m": max(scores["pos_rmse_m"]),
            "scores_json": json.dumps(
                {k: v for k, v in scores.items() if k not in _TIMING_SCORES}, sort_keys=True
            ),
            "flight_wall_s": scores["wall_time_s"],
            "alloc_us_mean": alloc["mean"],
            "alloc_us_p99": alloc["p99"],
        }
    row |= {
        "wall_s": time.perf_counter() - wall_start,
        "cpu_s": time.process_time() - cpu_start,
        "host": socket.gethostname(),
        "pid": os.getpid(),
        "finished_unix_s": time.time(),
    }
    return row
