"""The pilot's actions: arm, disarm, take off, land, hold, mode and allocator changes."""

from __future__ import annotations

from ..dialect import mavlink
from ..vehicle import custom_mode_of, enum_members
from .commands import CommandOutcome, CommandService
from .params import ParamService

__all__ = ["ALLOCATORS", "FORCE_DISARM", "VehicleActions"]

ALLOCATORS = tuple(enum_members("OCTO_ALLOCATOR").values())
"""OCTO_ALLOCATOR names in value order (the FC parameter CA_METHOD), from the dialect."""
FORCE_DISARM = 21196.0
"""COMPONENT_ARM_DISARM param2 that disarms in flight (PX4's magic number)."""


class VehicleActions:
    """One method per action; each raises CommandError/ParamError with the vehicle's reason."""

    def __init__(self, commands: CommandService, params: ParamService) -> None:
        self.commands = commands
        self.params = params

    def arm(self) -> CommandOutcome:
        """COMPONENT_ARM_DISARM 1."""
        return self.commands.send(mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 1.0)

    def disarm(self, force: bool = False) -> CommandOutcome:
        """COMPONENT_ARM_DISARM 0 (forced: also in flight)."""
        return self.commands.send(
            mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0.0, FORCE_DISARM if force else 0.0
        )

    def takeoff(self, height_m: float | None = None) -> CommandOutcome:
        """NAV_TAKEOFF; without a height the vehicle's default (MIS_TAKEOFF_ALT)."""
        nan = float("nan")
        altitude = nan if height_m is None else height_m
        return self.commands.send(
            mavlink.MAV_CMD_NAV_TAKEOFF, 0.0, 0.0, 0.0, nan, nan, nan, altitude
        )

    def land(self) -> CommandOutcome:
        """NAV_LAND where the vehicle is."""
        nan = float("nan")
        return self.commands.send(mavlink.MAV_CMD_NAV_LAND, 0.0, 0.0, 0.0, nan, nan, nan, nan)

    def set_mode(self, name: str) -> CommandOutcome:
        """DO_SET_MODE with PX4's (main, sub) for `name`."""
        main, sub = custom_mode_of(name)
        flags = float(mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED)
        return self.commands.send(mavlink.MAV_CMD_DO_SET_MODE, flags, float(main), float(sub))

    def hold(self) -> CommandOutcome:
        """Hold position (AUTO.LOITER)."""
        return self.set_mode("LOITER")

    def set_allocator(self, name: str) -> None:
        """CA_METHOD = the allocator's OCTO_ALLOCATOR value (the FC switches live)."""
        upper = name.upper()
        if upper not in ALLOCATORS:
            raise ValueError(f"unknown allocator {name!r}; choose from {', '.join(ALLOCATORS)}")
        self.params.set("CA_METHOD", float(ALLOCATORS.index(upper)))
