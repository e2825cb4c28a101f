"""What hovering with one unit shut down takes, whatever the allocator: the units-out bound."""

from __future__ import annotations

import math

import numpy as np

from .effectiveness import ROTOR_COUNT, Effectiveness, peak_unit_thrust_n
from .vehicle import Vehicle

__all__ = ["least_peak_unit_thrust_n"]


def least_peak_unit_thrust_n(vehicle: Vehicle, unit_out: int, directions: int = 4000) -> float:
    """Smallest largest-unit thrust that holds the weight with `unit_out` (0-based) shut down,
    over every body attitude (a Fibonacci sphere of weight directions), moments zero.

    With one unit out W over the other three is square, so the allocation is unique and this
    is what any allocator needs to hover."""
    eff = Effectiveness.from_geometry(vehicle.geometry)
    columns = [c for c in range(ROTOR_COUNT) if c // 2 != unit_out]
    W_inv = np.linalg.inv(eff.W[:, columns])
    k = np.arange(directions) + 0.5
    polar = np.arccos(1.0 - 2.0 * k / directions)
    azimuth = math.pi * (1.0 + math.sqrt(5.0)) * k
    d = np.column_stack(
        [np.sin(polar) * np.cos(azimuth), np.sin(polar) * np.sin(azimuth), np.cos(polar)]
    )
    weight = vehicle.body.mass_kg * vehicle.body.gravity_mps2
    F_healthy = np.hstack([weight * d, np.zeros((directions, 3))]) @ W_inv.T
    return float(np.min(peak_unit_thrust_n(F_healthy)))
