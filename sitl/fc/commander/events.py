"""What the commander hands on for every GCS link as it happens: items reached, the mission's
progress and the modes, as frozen records (fc/mavlink turns them into messages)."""

from __future__ import annotations

from dataclasses import dataclass

from ..navigator.mission import MissionProgress
from ..topics.modes import FlightMode

__all__ = ["CommanderEvents", "ModeReport"]


@dataclass(frozen=True)
class ModeReport:
    """CURRENT_MODE's facts: the mode flown and the one a user last asked for."""

    mode: FlightMode
    intended: FlightMode


@dataclass(frozen=True)
class CommanderEvents:
    """What changed since the last take, in the order it goes out."""

    reached: tuple[int, ...]  # mission items reached, in order (MISSION_ITEM_REACHED)
    mission: MissionProgress | None  # the mission's progress, when it changed
    mode: ModeReport | None  # the modes, when they changed since last reported
