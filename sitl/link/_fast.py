"""Decoding without pymavlink's per-message machinery, for the few messages of the hot paths.

A decoded message is a `Record`: the message's fields as attributes (arrays as lists), plus
the accessors the callers use. The checks are pymavlink's: CRC with the message's CRC_EXTRA,
MAVLink 2 payload truncation padded with zeros.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any

import fastcrc

from octogcs.dialect import mavlink

__all__ = ["FastDecoder", "Record", "fast_decoders"]

_crc = fastcrc.crc16.mcrf4xx
_HEADER = 10


class Record:
    """One decoded message: fields as attributes."""

    def __init__(self, msg_id: int, msg_type: str, source: tuple[int, int]) -> None:
        self._id = msg_id
        self._type = msg_type
        self._source = source

    def get_msgId(self) -> int:
        """The message id (pymavlink's accessor name)."""
        return self._id

    def get_type(self) -> str:
        """The message name."""
        return self._type

    def get_srcSystem(self) -> int:
        """Sender's system id."""
        return self._source[0]

    def get_srcComponent(self) -> int:
        """Sender's component id."""
        return self._source[1]


FastDecoder = Callable[[bytes], Record | None]


def _decoder(cls: Any) -> FastDecoder:
    fields: list[tuple[str, int, int]] = []  # name, start, length (0: scalar)
    at = 0
    for name, length in zip(cls.ordered_fieldnames, cls.array_lengths, strict=True):
        fields.append((name, at, length))
        at += max(length, 1)
    size, unpack, crc_extra = cls.unpacker.size, cls.unpacker.unpack, bytes((cls.crc_extra,))
    msg_id, msg_type = cls.id, cls.msgname

    def decode(frame: bytes) -> Record | None:
        length = frame[1]
        end = _HEADER + length
        if _crc(frame[1:end] + crc_extra) != frame[end] | frame[end + 1] << 8:
            return None
        payload = frame[_HEADER:end]
        if length < size:
            payload += bytes(size - length)
        values = unpack(payload[:size])
        record = Record(msg_id, msg_type, (frame[5], frame[6]))
        attributes = record.__dict__
        for name, start, count in fields:
            attributes[name] = values[start] if count == 0 else list(values[start : start + count])
        return record

    return decode


def fast_decoders(msg_ids: Iterable[int]) -> dict[int, FastDecoder]:
    """Decoders for these message ids."""
    return {msg_id: _decoder(mavlink.mavlink_map[msg_id]) for msg_id in msg_ids}
