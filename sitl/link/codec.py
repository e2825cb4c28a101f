"""Pack and parse MAVLink 2 with the project dialect, counting what is dropped.

The parser frames the stream itself (find 0xFD, take the length from the header) and hands
whole frames to pymavlink's decode: its byte-at-a-time parser costs more than the decoding
on the lockstep link. MAVLink 1 frames and damaged bytes are skipped and counted.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from octogcs.dialect import mavlink

from ._fast import fast_decoders

__all__ = ["Codec", "mavlink"]

_MAGIC_V2 = 0xFD
_HEADER_AND_CRC = 12  # magic, 9 header bytes, 2 CRC bytes
_SIGNATURE = 13
_SIGNED = 0x01


class Codec:
    """One system/component's sender and one stream's parser.

    Messages in `fast` are decoded into plain records (see `_fast`), the rest by pymavlink.
    """

    def __init__(self, system_id: int, component_id: int, fast: Iterable[int] = ()) -> None:
        self.mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.dropped = 0
        self._pending = b""
        self._fast = fast_decoders(fast)

    def pack(self, msg: Any) -> bytes:
        """Encode one message with the next sequence number."""
        data: bytes = msg.pack(self.mav)
        self.mav.seq = (self.mav.seq + 1) % 256
        return data

    def parse(self, data: bytes) -> list[Any]:
        """Decode every whole frame in `data` (a partial frame waits for the next call)."""
        buf = self._pending + data if self._pending else data
        msgs: list[Any] = []
        at = 0
        size = len(buf)
        while True:
            start = buf.find(_MAGIC_V2, at)
            if start < 0:
                if at < size:
                    self.dropped += 1
                self._pending = b""
                return msgs
            if start > at:
                self.dropped += 1  # bytes that are no MAVLink 2 frame (MAVLink 1, noise)
            if size - start < _HEADER_AND_CRC:
                self._pending = buf[start:]
                return msgs
            length = _HEADER_AND_CRC + buf[start + 1]
            if buf[start + 2] & _SIGNED:
                length += _SIGNATURE
            if size - start < length:
                self._pending = buf[start:]
                return msgs
            frame = buf[start : start + length]
            msg_id = frame[7] | frame[8] << 8 | frame[9] << 16
            fast = self._fast.get(msg_id) if not frame[2] & _SIGNED else None
            try:
                msg = fast(frame) if fast is not None else self.mav.decode(bytearray(frame))
            except (mavlink.MAVError, IndexError, ValueError):
                msg = None
            if msg is None:
                self.dropped += 1
                at = start + 1  # resynchronise on the next magic byte
            else:
                msgs.append(msg)
                at = start + length
