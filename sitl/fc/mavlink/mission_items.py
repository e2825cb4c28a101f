"""Mission items on the wire: a MISSION_ITEM_INT (or float MISSION_ITEM) decoded and checked
as it is uploaded, and a stored item as MISSION_ITEM_INT for a download."""

from __future__ import annotations

import math
from typing import Any

from ...link import mavlink
from ..navigator.mission_items import (
    AMSL_FRAMES,
    MAX_ALT_M,
    POSITIONED,
    RELATIVE_FRAMES,
    SUPPORTED,
    MissionItem,
    MissionItemError,
    check_params,
)

__all__ = ["item_from_message", "item_message"]

M = mavlink


def item_from_message(msg: Any, expected_seq: int) -> MissionItem:
    """A MISSION_ITEM_INT (or a float MISSION_ITEM) checked for flying, else MissionItemError."""
    if msg.seq != expected_seq:
        raise MissionItemError(
            M.MAV_MISSION_INVALID_SEQUENCE, f"mission item {msg.seq} sent, {expected_seq} asked"
        )
    command, frame = int(msg.command), int(msg.frame)
    where = f"item {msg.seq}"
    if command not in SUPPORTED:
        raise MissionItemError(M.MAV_MISSION_UNSUPPORTED, f"{where}: command {command} unsupported")
    params = (float(msg.param1), float(msg.param2), float(msg.param3), float(msg.param4))
    integer = msg.get_msgId() == M.MAVLINK_MSG_ID_MISSION_ITEM_INT
    lat, lon, alt = math.nan, math.nan, float(msg.z)
    if command in POSITIONED:
        if frame not in RELATIVE_FRAMES | AMSL_FRAMES:
            raise MissionItemError(
                M.MAV_MISSION_UNSUPPORTED_FRAME, f"{where}: frame {frame} is not a global frame"
            )
        scale = 1e-7 if integer else 1.0  # MISSION_ITEM_INT: degrees × 1e7 in every global frame
        lat, lon = float(msg.x) * scale, float(msg.y) * scale
        if not (math.isfinite(lat) or math.isfinite(lon)):
            lat = lon = math.nan
        elif not -90.0 <= lat <= 90.0:
            raise MissionItemError(M.MAV_MISSION_INVALID_PARAM5_X, f"{where}: latitude {lat:g}")
        elif not -180.0 <= lon <= 180.0:
            raise MissionItemError(M.MAV_MISSION_INVALID_PARAM6_Y, f"{where}: longitude {lon:g}")
        if math.isfinite(alt) and abs(alt) > MAX_ALT_M:
            raise MissionItemError(M.MAV_MISSION_INVALID_PARAM7, f"{where}: altitude {alt:g} m")
    check_params(command, params, alt, where)
    return MissionItem(int(msg.seq), command, frame, params, lat, lon, alt, bool(msg.autocontinue))


def item_message(item: MissionItem, target: tuple[int, int], current: int) -> Any:
    """MISSION_ITEM_INT of a stored item, for a download, in the frame it was uploaded in."""
    x = y = 0
    if math.isfinite(item.lat_deg):
        x, y = round(item.lat_deg * 1e7), round(item.lon_deg * 1e7)
    return M.MAVLink_mission_item_int_message(
        target[0],
        target[1],
        item.seq,
        item.frame,
        item.command,
        int(item.seq == current),
        int(item.autocontinue),
        *item.params,
        x,
        y,
        item.alt_m,
        M.MAV_MISSION_TYPE_MISSION,
    )
