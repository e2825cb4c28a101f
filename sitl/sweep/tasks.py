"""The tasks of a sweep: one deterministic flight each, keyed by a hash of everything that
decides its outcome (its parameters, the code, the vehicle and world files)."""

from __future__ import annotations

import hashlib
import itertools
import json
from dataclasses import asdict, dataclass
from typing import Any

from ..physics.world import load_world
from ..vehicle_file import load_vehicle
from .spec import SweepSpec
from .version import code_version

__all__ = ["SweepTask", "expand"]

_NAMES = {"world", "vehicle"}


@dataclass(frozen=True, order=True)
class SweepTask:
    """One flight; `None` keeps the scenario's (amplitude, motor cap) or the world's (wind,
    motor spread) own value. Mass, CoG and motor spread change the true vehicle only."""

    scenario: str
    allocator: str
    amplitude_deg: float | None
    seed: int
    world: str
    wind_mps: float | None
    mass_pct: float
    cog_offset_cm: tuple[float, float, float]
    motor_spread_pct: float | None
    motor_cap_kgf: float | None
    mode: str
    control: str
    duration_s: float | None
    vehicle: str | None  # a vehicle file path; None: the shipped one
    vehicle_sha256: str
    world_sha256: str
    code_version: str

    @property
    def key(self) -> str:
        """SHA-256 of the task's canonical JSON, less the file names (their hashes are in it):
        equal keys fly equal flights."""
        params = {k: v for k, v in self.params().items() if k not in _NAMES}
        text = json.dumps(params, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def params(self) -> dict[str, Any]:
        """The task as plain values: a results row's inputs."""
        params = asdict(self)
        params["cog_offset_cm"] = list(self.cog_offset_cm)
        return params

    def describe(self) -> str:
        """`pitch45 mm 35° seed 3`, for progress and error lines."""
        amplitude = "" if self.amplitude_deg is None else f" {self.amplitude_deg:g}°"
        return f"{self.scenario} {self.allocator}{amplitude} seed {self.seed}"


def expand(spec: SweepSpec) -> list[SweepTask]:
    """Every combination of the spec's axes, in a fixed order."""
    vehicle = load_vehicle(spec.vehicle)
    world = load_world(spec.world)
    version = code_version()
    combos = itertools.product(
        spec.scenarios,
        spec.allocators,
        spec.amplitude_deg,
        spec.seeds,
        spec.wind_mps,
        spec.mass_pct,
        spec.cog_offset_cm,
        spec.motor_spread_pct,
        spec.motor_cap_kgf,
    )
    return [
        SweepTask(
            scenario=scenario,
            allocator=allocator,
            amplitude_deg=amplitude,
            seed=seed,
            world=spec.world,
            wind_mps=wind,
            mass_pct=mass,
            cog_offset_cm=cog,
            motor_spread_pct=spread,
            motor_cap_kgf=cap,
            mode=spec.mode,
            control=spec.control,
            duration_s=spec.duration_s,
            vehicle=spec.vehicle,
            vehicle_sha256=vehicle.sha256,
            world_sha256=world.sha256,
            code_version=version,
        )
        for scenario, allocator, amplitude, seed, wind, mass, cog, spread, cap in combos
    ]
