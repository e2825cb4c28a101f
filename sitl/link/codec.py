"""Pack and parse MAVLink 2 with the project dialect, counting what is dropped or rejected.

The parser frames the stream itself (find 0xFD, take the length from the header) and hands
whole frames to pymavlink's decode: its byte-at-a-time parser costs more than the decoding
on the lockstep link. MAVLink 1 frames and damaged bytes are skipped and counted.

With a signing key every packed frame is signed, and a frame is accepted only after its CRC
and then its signature and timestamp check out (octogcs.link.signing); without one, parsing
costs one test per frame more than it did before signing existed.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Sequence
from typing import Any

from octogcs.dialect import mavlink
from octogcs.link.signing import SignatureCheck
from octogcs.link.signing_store import TimestampKeeper, start_signing

from ._fast import FastEncoder, fast_decoders, fast_encoder

__all__ = ["Codec", "Outgoing", "Sender", "mavlink"]

Outgoing = tuple[type, Sequence[Any]]
"""A message to send, as its class and constructor arguments (`encode` takes them)."""

_MAGIC_V2 = 0xFD
_HEADER_AND_CRC = 12  # magic, 9 header bytes, 2 CRC bytes
_SIGNATURE = 13
_SIGNED = 0x01
_LINK_ID = 0  # one signing stream for everything this codec sends


class Sender:
    """Packs messages with its own sequence numbers: a receiver counts a skipped number as a
    lost packet, so each link numbers only what it sends (as each PX4 instance does)."""

    def __init__(self, mav: Any) -> None:
        self.mav = mav

    @property
    def sequence(self) -> int:
        """The sequence number the next frame gets (an encoder outside this class that frames
        several messages takes its numbers from here and sets the next one)."""
        return int(self.mav.seq)

    @sequence.setter
    def sequence(self, value: int) -> None:
        self.mav.seq = value % 256

    @property
    def ids(self) -> tuple[int, int]:
        """The system and component id the frames carry."""
        return self.mav.srcSystem, self.mav.srcComponent

    @property
    def signing(self) -> bool:
        """Whether frames go out signed (then only `pack` and `encode` may frame them)."""
        return bool(self.mav.signing.sign_outgoing)

    def pack(self, msg: Any) -> bytes:
        """Encode one message with the next sequence number (signed when signing)."""
        data: bytes = msg.pack(self.mav)
        self.mav.seq = (self.mav.seq + 1) % 256
        return data

    def encode(self, cls: type, args: Sequence[Any]) -> bytes:
        """Encode the message `cls(*args)` with the next sequence number, the same bytes as
        `pack`, without building the message (the hot paths' frames); signed frames go
        through `pack`."""
        mav = self.mav
        if self.signing:
            return self.pack(cls(*args))
        data = _encoder(cls)(mav.seq, mav.srcSystem, mav.srcComponent, args)
        mav.seq = (mav.seq + 1) % 256
        return data


@functools.cache
def _encoder(cls: type) -> FastEncoder:
    """One fast encoder per message class, built at its first use."""
    return fast_encoder(cls)


class Codec:
    """One system/component's sender and one stream's parser.

    Messages in `fast` are decoded into plain records (see `_fast`), the rest by pymavlink.
    With `signing_key`, frames that fail the signature check are not returned: they are
    counted in `rejected`, and the first is described in `first_rejection`; ids in
    `unsigned_ok` may arrive unsigned.
    """

    def __init__(
        self,
        system_id: int,
        component_id: int,
        fast: Iterable[int] = (),
        signing_key: bytes | None = None,
        unsigned_ok: frozenset[int] = frozenset(),
    ) -> None:
        self.mav = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self.dropped = 0
        self.rejected = 0
        self.first_rejection: str | None = None
        self._pending = b""
        self._fast = fast_decoders(fast)
        self._decoder = self.mav
        self._check: SignatureCheck | None = None
        self.timestamps: TimestampKeeper | None = None  # the owner ticks and closes it
        if signing_key is not None:
            self._check, self.timestamps = start_signing(
                self.mav, signing_key, _LINK_ID, unsigned_ok
            )
            # pymavlink would check signatures itself in decode once `mav` has a key.
            self._decoder = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self._sender = Sender(self.mav)

    @property
    def signing(self) -> bool:
        """Whether frames are signed and checked."""
        return self._check is not None

    @property
    def main_sender(self) -> Sender:
        """The sender whose sequence numbers `pack` and `encode` use."""
        return self._sender

    def pack(self, msg: Any) -> bytes:
        """Encode one message with the next sequence number (signed when signing)."""
        return self._sender.pack(msg)

    def sender(self) -> Sender:
        """A sender with its own sequence numbers and this codec's ids and signing state (one
        signature timestamp for all, so it never repeats)."""
        mav = mavlink.MAVLink(
            None, srcSystem=self.mav.srcSystem, srcComponent=self.mav.srcComponent
        )
        mav.signing = self.mav.signing
        return Sender(mav)

    def encode(self, cls: type, args: Sequence[Any]) -> bytes:
        """Sender.encode with this codec's sequence numbers."""
        return self._sender.encode(cls, args)

    def parse(self, data: bytes, datagram: bool = False) -> list[Any]:
        """Decode every whole frame in `data`. On a stream a partial frame waits for the next
        call; in a datagram (frames never span datagrams) it is damage, skipped and counted."""
        buf = self._pending + data if self._pending and not datagram else data
        msgs: list[Any] = []
        check = self._check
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
            length = _HEADER_AND_CRC
            if size - start >= _HEADER_AND_CRC:
                length += buf[start + 1] + (_SIGNATURE if buf[start + 2] & _SIGNED else 0)
            if size - start < length:
                if datagram:  # a bogus length must not hide the frames after it
                    self.dropped += 1
                    at = buf.find(_MAGIC_V2, start + 1)
                    if at < 0:
                        self._pending = b""
                        return msgs
                    continue
                self._pending = buf[start:]
                return msgs
            frame = buf[start : start + length]
            msg_id = frame[7] | frame[8] << 8 | frame[9] << 16
            fast = self._fast.get(msg_id) if not frame[2] & _SIGNED else None
            try:
                msg = fast(frame) if fast is not None else self._decoder.decode(bytearray(frame))
            except (mavlink.MAVError, IndexError, ValueError):
                msg = None
            if msg is None:
                self.dropped += 1
                at = start + 1  # resynchronise on the next magic byte
                continue
            at = start + length
            if check is not None:
                reason = check.verdict(frame, msg_id)
                if reason is not None:
                    self._reject(reason, msg)
                    continue
            msgs.append(msg)

    def _reject(self, reason: str, msg: Any) -> None:
        self.rejected += 1
        if self.first_rejection is None:
            self.first_rejection = (
                f"{reason} {msg.get_type()} from {msg.get_srcSystem()}/{msg.get_srcComponent()}"
            )
