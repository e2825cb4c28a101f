"""Compile the physics kernels before a lockstep starts, so none compiles inside one.

numba compiles a kernel at its first call (or loads it from its cache). Inside the lockstep a
first compile stalls one frame for seconds: on a fresh clone the FC then fails safe on a
silent simulator. One throwaway frame in a windy world with sensors reaches every kernel.
"""

from __future__ import annotations

import numpy as np

from firmware_model import ROTOR_COUNT, Vehicle

from ..geo import DEFAULT_HOME
from ..link import Codec
from .core import resolve_core
from .hil import HilEncoder
from .model import OctoPhysics
from .sensors import SensorModel
from .world import load_world

__all__ = ["warm_up"]

_WORLD = "outdoor"  # wind, drag and sensor noise: the kernels every world may call


def warm_up(vehicle: Vehicle, core: str | None = None) -> bool:
    """Run one frame of `vehicle` (truth and sensors, sampled and measured, wind, RK4 steps
    with ground contact, its HIL messages framed) on the compiled core, with the argument
    types a run passes; False when the core is the reference, which has nothing to compile."""
    if resolve_core(core) != "compiled":
        return False
    world = load_world(_WORLD)
    physics = OctoPhysics(vehicle, 0, world, "compiled")
    physics.reset_hover(np.zeros(3), 0.0, 0.0)
    sensors = SensorModel(world, vehicle, 0, 1.0 / vehicle.rates.control_hz, core="compiled")
    frame = sensors.sample(physics)
    sensors.measure(physics.truth())
    hil = HilEncoder(DEFAULT_HOME, vehicle.body.gravity_mps2, core="compiled")
    hil.encode(frame, Codec(1, 1).main_sender)
    substeps = round(vehicle.rates.physics_hz / vehicle.rates.control_hz)
    physics.advance(np.full(ROTOR_COUNT, 0.5), substeps, ground_z_m=0.0)
    return True


if __name__ == "__main__":
    # `python -m sitl.physics.warmup`: fill numba's cache once, before parallel test workers
    # and the processes they start would each compile the same kernels (`make test`).
    from ..vehicle_file import load_vehicle

    warm_up(load_vehicle())
