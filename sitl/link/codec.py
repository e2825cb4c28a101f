"""Pack and parse MAVLink 2 with the project dialect, counting what is dropped."""

from __future__ import annotations

from typing import Any

from octogcs.dialect import mavlink

__all__ = ["Codec", "mavlink"]

_MAVLINK2_MAGIC = 0xFD


class Codec:
    """One system/component's sender and one stream's parser; bad and MAVLink 1 frames dropped."""

    def __init__(self, system_id: int, component_id: int) -> None:
        self.mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.mav.robust_parsing = True
        self.dropped = 0

    def pack(self, msg: Any) -> bytes:
        """Encode one message with the next sequence number."""
        data: bytes = msg.pack(self.mav)
        self.mav.seq = (self.mav.seq + 1) % 256
        return data

    def parse(self, data: bytes) -> list[Any]:
        """Decode every whole frame in `data` (partial frames wait for the next call)."""
        try:
            msgs = self.mav.parse_buffer(data) or []
        except (mavlink.MAVError, IndexError, ValueError):
            # robust_parsing already turns most damage into bad-data messages; this is the rest.
            self.mav.buf, self.mav.buf_index = bytearray(), 0
            self.dropped += 1
            return []
        good = []
        for msg in msgs:
            if isinstance(msg, mavlink.MAVLink_bad_data) or msg.get_msgbuf()[0] != _MAVLINK2_MAGIC:
                self.dropped += 1
            else:
                good.append(msg)
        return good
