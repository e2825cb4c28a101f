"""The MAVLink mission protocol on the vehicle's side: upload, download, clear, set current.

An upload is asked for item by item (MISSION_REQUEST_INT) and checked as it comes; the stored
mission changes only when the last item is in and good (PX4 keeps the old one otherwise). A
repeated MISSION_COUNT restarts the upload, a repeated item is asked past, and a last item sent
again after the final MISSION_ACK (which was lost) gets that ACK again. Geofence and rally point
lists are empty here: their count is 0, an empty upload is accepted, a non-empty one refused.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ...link import mavlink
from ..commander.commander import Commander
from ..navigator.mission_items import MissionItem, MissionItemError
from .links import Origin
from .mission_items import item_from_message, item_message
from .progress_streams import mission_current

__all__ = ["MAX_MISSION_ITEMS", "MissionTransfer"]

M = mavlink
MAX_MISSION_ITEMS = 500
"""The most items an upload may have (PX4 stores about as many on its SD card's dataman)."""
_TRANSFER_TIMEOUT_S = 5.0  # an upload silent this long (wall time) is abandoned
_KNOWN_TYPES = frozenset(
    {
        M.MAV_MISSION_TYPE_MISSION,
        M.MAV_MISSION_TYPE_FENCE,
        M.MAV_MISSION_TYPE_RALLY,
        M.MAV_MISSION_TYPE_ALL,
    }
)


@dataclass
class _Upload:
    """An upload under way: from whom, how many items, the ones checked so far."""

    peer: tuple[int, int]
    count: int
    items: list[MissionItem]
    heard_wall: float


class MissionTransfer:
    """Answers the mission messages of one FC; `say` sends a STATUSTEXT, `drop` counts a
    message dropped for its content (with why)."""

    def __init__(
        self,
        commander: Commander,
        say: Callable[[int, str], None],
        drop: Callable[[Any, float, str], None],
    ) -> None:
        self.cmd = commander
        self.say = say
        self.drop = drop
        self._upload: _Upload | None = None
        self._finished: tuple[tuple[int, int], int] | None = None  # peer and count of the last

    def handlers(self) -> dict[int, Callable[[Any, float, Origin], None]]:
        """The message ids this answers, with their handlers."""
        return {
            M.MAVLINK_MSG_ID_MISSION_COUNT: self._count,
            M.MAVLINK_MSG_ID_MISSION_ITEM_INT: self._item,
            M.MAVLINK_MSG_ID_MISSION_ITEM: self._item,
            M.MAVLINK_MSG_ID_MISSION_REQUEST_LIST: self._request_list,
            M.MAVLINK_MSG_ID_MISSION_REQUEST_INT: self._request,
            M.MAVLINK_MSG_ID_MISSION_REQUEST: self._request,
            M.MAVLINK_MSG_ID_MISSION_CLEAR_ALL: self._clear,
            M.MAVLINK_MSG_ID_MISSION_SET_CURRENT: self._set_current,
            M.MAVLINK_MSG_ID_MISSION_ACK: self._ack_received,
        }

    # -- replies ----------------------------------------------------------------------------
    def _known_type(self, msg: Any, wall: float, origin: Origin) -> bool:
        """An unknown mission type is answered MISSION_ACK UNSUPPORTED and counted."""
        if msg.mission_type in _KNOWN_TYPES:
            return True
        self.drop(msg, wall, f"unknown mission type {msg.mission_type}")
        self._ack(msg, M.MAV_MISSION_UNSUPPORTED, origin)
        return False

    @staticmethod
    def _ack(msg: Any, result: int, origin: Origin, mission_type: int | None = None) -> None:
        kind = msg.mission_type if mission_type is None else mission_type
        origin.send(
            M.MAVLink_mission_ack_message(msg.get_srcSystem(), msg.get_srcComponent(), result, kind)
        )

    def _refuse(self, msg: Any, result: int, reason: str, origin: Origin) -> None:
        """MISSION_ACK with an error, and the reason as STATUSTEXT."""
        self.say(M.MAV_SEVERITY_WARNING, f"Mission refused: {reason}")
        self._ack(msg, result, origin)

    # -- upload ---------------------------------------------------------------------------
    def _count(self, msg: Any, wall: float, origin: Origin) -> None:
        if not self._known_type(msg, wall, origin):
            return
        if msg.mission_type != M.MAV_MISSION_TYPE_MISSION:
            if msg.count == 0:
                self._ack(msg, M.MAV_MISSION_ACCEPTED, origin)
            else:
                self._refuse(
                    msg, M.MAV_MISSION_UNSUPPORTED, "no geofence or rally points here", origin
                )
            return
        refusal = self.cmd.mission_upload_refusal()
        if refusal is not None:
            self._refuse(msg, M.MAV_MISSION_DENIED, refusal, origin)
            return
        if msg.count > MAX_MISSION_ITEMS:
            self._refuse(
                msg, M.MAV_MISSION_NO_SPACE, f"{msg.count} items (max {MAX_MISSION_ITEMS})", origin
            )
            return
        peer = (msg.get_srcSystem(), msg.get_srcComponent())
        self._upload = None
        if msg.count == 0:
            self.cmd.replace_mission(())
            self._finished = (peer, 0)
            self._ack(msg, M.MAV_MISSION_ACCEPTED, origin)
            return
        self._upload = _Upload(peer, msg.count, [], wall)
        self._finished = None
        self._ask(peer, 0, origin)

    @staticmethod
    def _ask(peer: tuple[int, int], seq: int, origin: Origin) -> None:
        origin.send(M.MAVLink_mission_request_int_message(*peer, seq, M.MAV_MISSION_TYPE_MISSION))

    def _item(self, msg: Any, wall: float, origin: Origin) -> None:
        if msg.mission_type != M.MAV_MISSION_TYPE_MISSION:
            self._known_type(msg, wall, origin)
            return
        peer = (msg.get_srcSystem(), msg.get_srcComponent())
        upload = self._upload
        if upload is not None and wall - upload.heard_wall > _TRANSFER_TIMEOUT_S:
            self._upload = upload = None  # abandoned by its peer
        if upload is None or upload.peer != peer:
            if self._finished == (peer, msg.seq + 1):  # our final ACK was lost: send it again
                self._ack(msg, M.MAV_MISSION_ACCEPTED, origin)
            else:
                self.drop(msg, wall, "a mission item outside an upload")
            return
        upload.heard_wall = wall
        expected = len(upload.items)
        if msg.seq < expected:  # a repeat (our request crossed it): ask for the next again
            self._ask(peer, expected, origin)
            return
        try:
            upload.items.append(item_from_message(msg, expected))
        except MissionItemError as exc:
            self._upload = None
            self._refuse(msg, exc.result, str(exc), origin)
            return
        if len(upload.items) < upload.count:
            self._ask(peer, len(upload.items), origin)
            return
        self._upload = None
        self._finished = (peer, upload.count)
        self.cmd.replace_mission(tuple(upload.items))
        self._ack(msg, M.MAV_MISSION_ACCEPTED, origin)
        self.say(M.MAV_SEVERITY_INFO, f"Mission uploaded: {upload.count} items")

    # -- download, clear, set current -----------------------------------------------------------
    def _request_list(self, msg: Any, wall: float, origin: Origin) -> None:
        if not self._known_type(msg, wall, origin):
            return
        mission = msg.mission_type == M.MAV_MISSION_TYPE_MISSION
        count = len(self.cmd.mission_items()) if mission else 0
        origin.send(
            M.MAVLink_mission_count_message(
                msg.get_srcSystem(), msg.get_srcComponent(), count, msg.mission_type
            )
        )

    def _request(self, msg: Any, wall: float, origin: Origin) -> None:
        if not self._known_type(msg, wall, origin):
            return
        items = self.cmd.mission_items() if msg.mission_type == M.MAV_MISSION_TYPE_MISSION else ()
        if not 0 <= msg.seq < len(items):
            self._refuse(msg, M.MAV_MISSION_INVALID_SEQUENCE, f"no item {msg.seq} to send", origin)
            return
        peer = (msg.get_srcSystem(), msg.get_srcComponent())
        reply = item_message(items[msg.seq], peer, self.cmd.mission_seq())
        if msg.get_msgId() == M.MAVLINK_MSG_ID_MISSION_REQUEST:
            reply = _float_item(reply)
        origin.send(reply)

    def _clear(self, msg: Any, wall: float, origin: Origin) -> None:
        if not self._known_type(msg, wall, origin):
            return
        if msg.mission_type in (M.MAV_MISSION_TYPE_MISSION, M.MAV_MISSION_TYPE_ALL):
            refusal = self.cmd.mission_upload_refusal()
            if refusal is not None:
                self._refuse(msg, M.MAV_MISSION_DENIED, refusal, origin)
                return
            self._upload = None
            self.cmd.replace_mission(())
        self._ack(msg, M.MAV_MISSION_ACCEPTED, origin)

    def _set_current(self, msg: Any, wall: float, origin: Origin) -> None:
        """MISSION_SET_CURRENT (deprecated for DO_SET_MISSION_CURRENT): MISSION_CURRENT answers."""
        reason = self.cmd.set_mission_current(msg.seq)
        if reason is not None:
            self.say(M.MAV_SEVERITY_WARNING, f"Mission: {reason}")
            return
        origin.send(mission_current(self.cmd.mission_progress()))

    def _ack_received(self, msg: Any, wall: float, origin: Origin) -> None:
        """A peer's MISSION_ACK: a download is over, or the peer gave up an upload."""
        upload = self._upload
        if upload is not None and upload.peer == (msg.get_srcSystem(), msg.get_srcComponent()):
            self._upload = None  # the peer cancelled (MAV_MISSION_OPERATION_CANCELLED) or erred


def _float_item(item: Any) -> Any:
    """The float MISSION_ITEM of a MISSION_ITEM_INT, for a peer that asks with MISSION_REQUEST."""
    return M.MAVLink_mission_item_message(
        item.target_system,
        item.target_component,
        item.seq,
        item.frame,
        item.command,
        item.current,
        item.autocontinue,
        item.param1,
        item.param2,
        item.param3,
        item.param4,
        item.x * 1e-7,
        item.y * 1e-7,
        item.z,
        item.mission_type,
    )
