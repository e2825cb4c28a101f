"""The physics model of the vehicle, the world it flies in, its sensors and its process."""

from .model import STATE_SIZE, OctoPhysics, PhysicsTruth
from .sensors import SensorModel
from .world import WORLD_NAMES, World, WorldFileError, ideal_world, load_world

__all__ = [
    "STATE_SIZE",
    "WORLD_NAMES",
    "OctoPhysics",
    "PhysicsTruth",
    "SensorModel",
    "World",
    "WorldFileError",
    "ideal_world",
    "load_world",
]
