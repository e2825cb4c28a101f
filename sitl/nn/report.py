"""How well MN does: its peak unit thrust against the exact min–max's, in and out of its box."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from firmware_model import (
    UNIT_COUNT,
    AllocationInput,
    Effectiveness,
    Vehicle,
    make_allocator,
    peak_unit_thrust_n,
)
from firmware_model.allocators.mn import MlpWeights, NeuralMinMax
from firmware_model.rotation import Vec, euler_to_rot

__all__ = ["evaluate", "outside_box_wrenches"]


def evaluate(weights: MlpWeights, u_d: Vec, vehicle: Vehicle) -> dict[str, Any]:
    """Peak-thrust excess over MMX of the raw network and of guarded MN, and the guard's rate."""
    eff = Effectiveness.from_geometry(vehicle.geometry)
    exact = make_allocator("mmx", eff, vehicle)
    guarded = NeuralMinMax(eff, vehicle, weights)
    zeros = np.zeros(UNIT_COUNT)
    inp = AllocationInput(0.0, zeros, zeros, vehicle.design_unit_limit_n)
    raw_excess, guarded_excess, inside = [], [], 0
    for wrench in u_d:
        best = exact.allocate(wrench, inp).thrust_n.max()
        x = weights.normalise(wrench)
        inside += weights.inside(x)
        F = eff.W_pinv @ wrench + eff.N_W @ guarded.network_z(x)
        raw_excess.append(peak_unit_thrust_n(F) / best - 1.0)
        guarded_excess.append(guarded.allocate(wrench, inp).thrust_n.max() / best - 1.0)
    raw, safe = np.array(raw_excess), np.array(guarded_excess)
    return {
        "samples": len(u_d),
        "inside_training_box_frac": round(inside / max(len(u_d), 1), 4),
        "network_peak_excess_mean_pct": round(100 * float(raw.mean()), 3),
        "network_peak_excess_p99_pct": round(100 * float(np.percentile(raw, 99)), 3),
        "mn_peak_excess_mean_pct": round(100 * float(safe.mean()), 3),
        "mn_peak_excess_p99_pct": round(100 * float(np.percentile(safe, 99)), 3),
        "mn_peak_excess_max_pct": round(100 * float(safe.max()), 3),
        "guard_fired_frac": round(guarded.fallbacks / max(guarded.calls, 1), 4),
    }


def outside_box_wrenches(count: int, seed: int, vehicle: Vehicle) -> Vec:
    """Still hovers at 50–75° of tilt in any direction: beyond the envelope MN was trained on."""
    rng = np.random.default_rng(seed)
    mass, g = vehicle.body.mass_kg, vehicle.body.gravity_mps2
    wrenches = []
    for _ in range(count):
        tilt = math.radians(rng.uniform(50.0, 75.0))
        direction = rng.uniform(-math.pi, math.pi)
        R = euler_to_rot(tilt * math.cos(direction), tilt * math.sin(direction), 0.0)
        force = -mass * R.T @ np.array([0.0, 0.0, g])
        wrenches.append(np.concatenate([force, rng.normal(0.0, [0.6, 0.6, 0.3])]))
    return np.array(wrenches)
