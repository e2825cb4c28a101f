"""Encoding and decoding without pymavlink's per-message machinery, for the hot paths' messages.

An encoder takes a message's constructor arguments and returns the frame pymavlink's
`pack` would, byte for byte (unsigned MAVLink 2: trailing zeros cut, CRC with CRC_EXTRA),
without building the message object. A decoded message is a `Record`: the message's fields
as attributes (arrays as lists), plus the accessors the callers use. The checks are
pymavlink's: CRC with the message's CRC_EXTRA, MAVLink 2 payload truncation padded with zeros.
"""

from __future__ import annotations

import inspect
import struct
from collections.abc import Callable, Iterable, Sequence
from typing import Any

import fastcrc

from octogcs.dialect import mavlink

__all__ = ["FastDecoder", "FastEncoder", "Record", "fast_decoders", "fast_encoder"]

_crc = fastcrc.crc16.mcrf4xx
_HEADER = 10
_MAGIC_V2 = b"\xfd"
_HEADER_AFTER_MAGIC = struct.Struct("<BBBBBBHB")  # len, incompat, compat, seq, sys, comp, id

FastEncoder = Callable[[int, int, int, Sequence[Any]], bytes]
"""(sequence number, system id, component id, constructor arguments) -> one unsigned frame."""


def fast_encoder(cls: Any) -> FastEncoder:
    """An encoder of this message class; arguments in its constructor's order, trailing
    ones with defaults (MAVLink 2 extensions) may be left out."""
    parameters = list(inspect.signature(cls.__init__).parameters.values())[1:]
    defaults = tuple(p.default for p in parameters)
    position = {name: index for index, name in enumerate(cls.fieldnames)}
    layout = [
        (position[name], length)
        for name, length in zip(cls.ordered_fieldnames, cls.array_lengths, strict=True)
    ]
    count, pack = len(defaults), cls.unpacker.pack
    crc_extra, msg_low, msg_high = bytes((cls.crc_extra,)), cls.id & 0xFFFF, cls.id >> 16
    header = _HEADER_AFTER_MAGIC.pack

    def encode(seq: int, system_id: int, component_id: int, args: Sequence[Any]) -> bytes:
        if len(args) < count:
            args = (*args, *defaults[len(args) :])
        values: list[Any] = []
        for index, length in layout:
            if length:
                values.extend(args[index][:length])  # pymavlink packs exactly `length` items
            else:
                values.append(args[index])
        payload = pack(*values).rstrip(b"\0") or b"\0"  # pymavlink keeps at least one byte
        body = header(len(payload), 0, 0, seq, system_id, component_id, msg_low, msg_high)
        body += payload
        return _MAGIC_V2 + body + _crc(body + crc_extra).to_bytes(2, "little")

    return encode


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
