"""What the rigid-body model leaves out: the ground, and the stand that holds a vehicle at start.

Until the FC first arms, the simulator holds the vehicle where the run started (on the
ground, or in the air for scenarios that start in hover). After that the body flies freely;
touching the ground (NED z ≥ ground) stops it: velocity and rates zeroed, attitude levelled,
heading kept. It is the simplest contact that lets a vehicle sit, take off and land.
"""

from __future__ import annotations

import math

import numpy as np

from .model import _OM, _P, _Q, _V, _W, OctoPhysics

__all__ = ["rest_on_ground", "spin_down"]


def spin_down(physics: OctoPhysics) -> None:
    """Stop the rotors (a vehicle sitting disarmed)."""
    physics.state[_OM] = 0.0


def rest_on_ground(physics: OctoPhysics, ground_z_m: float = 0.0) -> bool:
    """Keep the body above the ground; True while it is in contact."""
    state = physics.state
    if state[_P][2] < ground_z_m or state[_V][2] < 0.0:
        return False
    w, x, y, z = state[_Q]
    yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
    state[2] = ground_z_m
    state[_V] = 0.0
    state[_W] = 0.0
    state[_Q] = np.array([math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0)])
    return True
