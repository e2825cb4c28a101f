"""MISSION_ITEM_REACHED, MISSION_CURRENT and CURRENT_MODE, built from the commander's records."""

from __future__ import annotations

from typing import Any

from ...link import mavlink
from ..commander.events import CommanderEvents, ModeReport
from ..navigator.mission import MissionProgress

__all__ = ["current_mode", "event_messages", "mission_current"]

M = mavlink


def current_mode(report: ModeReport) -> Any:
    """CURRENT_MODE: the mode flown and the one the user last asked for."""
    mode, intended = report.mode, report.intended
    return M.MAVLink_current_mode_message(
        mode.standard_mode, mode.custom_mode, intended.custom_mode
    )


def mission_current(progress: MissionProgress) -> Any:
    """MISSION_CURRENT: the item, the count, the state, and whether AUTO.MISSION flies it."""
    return M.MAVLink_mission_current_message(
        progress.seq, progress.count, int(progress.state), 1 if progress.flown else 2
    )


def event_messages(events: CommanderEvents) -> list[Any]:
    """The messages of `events`, for every GCS link: reached items, then the changed progress
    and modes."""
    msgs: list[Any] = [M.MAVLink_mission_item_reached_message(seq) for seq in events.reached]
    if events.mission is not None:
        msgs.append(mission_current(events.mission))
    if events.mode is not None:
        msgs.append(current_mode(events.mode))
    return msgs
