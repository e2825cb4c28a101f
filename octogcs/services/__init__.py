"""Services on top of the link and the vehicle model: commands, parameters, profile, recording."""

from .actions import ALLOCATORS, VehicleActions
from .commands import CommandError, CommandOutcome, CommandService, command_name
from .events import EventBus, GcsEvent
from .params import ParamError, ParamService, read_param_file, write_param_file
from .profile import PRESETS, ProfileCommander, ProfileError, ProfileSpec
from .streams import StreamRequests

__all__ = [
    "ALLOCATORS",
    "PRESETS",
    "CommandError",
    "CommandOutcome",
    "CommandService",
    "EventBus",
    "GcsEvent",
    "ParamError",
    "ParamService",
    "ProfileCommander",
    "ProfileError",
    "ProfileSpec",
    "StreamRequests",
    "VehicleActions",
    "command_name",
    "read_param_file",
    "write_param_file",
]
