"""An injected failure as the commander hands it on for the simulator, which makes it happen
(the simulator link turns it into MAV_CMD_INJECT_FAILURE)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["FailureOrder"]


@dataclass(frozen=True)
class FailureOrder:
    """One failure to inject (or end), as MAV_CMD_INJECT_FAILURE names it."""

    unit: int  # FAILURE_UNIT_*: the motors or the GPS
    failed: bool  # off; False: restored
    instance: int  # 0: every one of the unit; else the 1-based motor
