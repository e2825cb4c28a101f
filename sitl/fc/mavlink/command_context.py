"""What every command handler is handed: the command's seven parameters, checked as they are
read, with the commander, telemetry and the link the command came on."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...errors import SitlError
from ..commander.commander import Commander
from .streams import LinkStreams
from .telemetry import Telemetry

__all__ = ["CommandContext", "CommandParamError"]


class CommandParamError(SitlError):
    """A parameter a command cannot use: the command is DENIED with this message."""


@dataclass(frozen=True)
class CommandContext:
    """One COMMAND_LONG or COMMAND_INT as a handler reads it; `frame` is COMMAND_INT's (None:
    a COMMAND_LONG), `wall` the wall time it came at."""

    cmd: Commander
    params: list[float]  # param1..param7 (COMMAND_INT's x, y, z as floats), 0-based here
    wall: float
    tel: Telemetry
    link: LinkStreams
    frame: int | None = None

    def finite(self, index: int, what: str) -> float:
        """Parameter `index` (0-based), which must be finite."""
        value = self.params[index]
        if not math.isfinite(value):
            raise CommandParamError(f"{what} (param{index + 1}) must be finite, got {value:g}")
        return value

    def whole(self, index: int, what: str) -> int:
        """Parameter `index` (0-based), which must be a whole number."""
        value = self.finite(index, what)
        if value != math.floor(value):
            raise CommandParamError(
                f"{what} (param{index + 1}) must be a whole number, got {value:g}"
            )
        return int(value)
