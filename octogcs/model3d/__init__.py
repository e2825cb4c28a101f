"""The vehicle in 3D: the shipped octocopter URDF and the unit hinges `/tf` moves."""

from .urdf import (
    BODY_FRAME,
    UNIT_COUNT,
    FrameGeometry,
    UnitJoint,
    octocopter_urdf,
    shipped_unit_joints,
    shipped_urdf,
    unit_joints,
)

__all__ = [
    "BODY_FRAME",
    "UNIT_COUNT",
    "FrameGeometry",
    "UnitJoint",
    "octocopter_urdf",
    "shipped_unit_joints",
    "shipped_urdf",
    "unit_joints",
]
