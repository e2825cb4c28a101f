"""The physics model of the vehicle (and, with the MAVLink issue, its process)."""

from .model import STATE_SIZE, OctoPhysics, PhysicsTruth

__all__ = ["STATE_SIZE", "OctoPhysics", "PhysicsTruth"]
