"""MAVLink 2 message signing (mavlink.io/en/guide/message_signing.html): key files and checks.

One module for both ends, so the FC and the ground station read a key file the same way and
judge a frame by the same rules. Outgoing frames are signed by pymavlink (`enable_signing`);
incoming ones are checked here rather than by pymavlink's `check_signature`, which moves a
stream's timestamp before it has verified the signature, so one forged frame with a far
future timestamp would lock the real sender out.

Key file: 64 hex digits (the 32-byte key, `0x` allowed before them), or else one line of
printable ASCII, at least 8 characters and not all hex digits, taken as a passphrase and
hashed with SHA-256 as MAVProxy's `signing setup` does. Surrounding whitespace and the final
newline do not count. No error message ever quotes the file's content.
"""

from __future__ import annotations

import hashlib
import hmac
import string
import time
from pathlib import Path
from typing import Any

from ..dialect import mavlink
from ..errors import OctoGcsError

__all__ = [
    "KEY_BYTES",
    "SignatureCheck",
    "SigningKeyError",
    "enable_signing",
    "load_signing_key",
    "timestamp_now",
]

KEY_BYTES = 32
_EPOCH_2015_S = 1420070400  # signing timestamps count 10 µs units from 2015-01-01 GMT
_TICKS_PER_S = 100_000
_NEW_STREAM_LAG = 60 * _TICKS_PER_S  # a new stream may be at most a minute behind us
_SIGNATURE_BYTES = 13  # link id, 48-bit timestamp, 48-bit signature
_MIN_PASSPHRASE = 8
_PRINTABLE = set(string.printable) - set("\t\n\r\x0b\x0c")


class SigningKeyError(OctoGcsError, ValueError):
    """A signing key file that cannot be used; the message names the file, never its content."""


def load_signing_key(path: Path | str) -> bytes:
    """The 32-byte key a key file holds (hex key or passphrase, see the module docstring)."""
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise SigningKeyError(f"cannot read signing key file {path}: {exc.strerror}") from None
    try:
        text = raw.decode("ascii").strip()
    except UnicodeDecodeError:
        raise SigningKeyError(
            f"signing key file {path} is not ASCII text: "
            "write 64 hex digits or a passphrase of printable ASCII"
        ) from None
    digits = text.removeprefix("0x")
    if digits and all(c in string.hexdigits for c in digits):
        if len(digits) != 2 * KEY_BYTES:  # a mistyped key must not pass for a passphrase
            raise SigningKeyError(
                f"signing key file {path} holds {len(digits)} hex digits: a key has {2 * KEY_BYTES}"
            )
        return bytes.fromhex(digits)
    if not text:
        raise SigningKeyError(f"signing key file {path} is empty")
    if not set(text) <= _PRINTABLE:
        raise SigningKeyError(
            f"signing key file {path} must hold one line: 64 hex digits or a passphrase"
        )
    if len(text) < _MIN_PASSPHRASE:
        raise SigningKeyError(
            f"signing key file {path}: a passphrase needs at least {_MIN_PASSPHRASE} characters"
        )
    return hashlib.sha256(text.encode("ascii")).digest()


def timestamp_now() -> int:
    """Now as a signing timestamp: 10 µs units since 2015-01-01 GMT."""
    return int((max(time.time(), _EPOCH_2015_S) - _EPOCH_2015_S) * _TICKS_PER_S)


def enable_signing(mav: Any, key: bytes, link_id: int, floor_ticks: int = 0) -> None:
    """Make a pymavlink `MAVLink` sign every frame it packs with `key` on `link_id`.

    The timestamp starts at the wall clock or just past `floor_ticks` (the stored one, see
    signing_store), whichever is later, and never goes back.
    """
    if len(key) != KEY_BYTES:
        raise SigningKeyError(f"a signing key has {KEY_BYTES} bytes, not {len(key)}")
    mav.signing.secret_key = key
    mav.signing.sign_outgoing = True
    mav.signing.link_id = link_id
    mav.signing.timestamp = max(mav.signing.timestamp, timestamp_now(), floor_ticks + 1)


class SignatureCheck:
    """Accepts a frame signed with our key and newer than the last one of its stream.

    A stream is (link id, system id, component id), as the spec says. `signing` is the
    pymavlink signing state of our sender: its timestamp is ours, and it follows the
    newest accepted frame. Frames whose id is in `unsigned_ok` may come unsigned. No frame
    at or before `floor_ticks` is taken: the stored timestamp of an earlier run, which may
    have accepted it already (a replay across a restart).
    """

    def __init__(
        self, signing: Any, unsigned_ok: frozenset[int] = frozenset(), floor_ticks: int = 0
    ) -> None:
        if signing.secret_key is None:
            raise SigningKeyError("signing is not enabled on this sender")
        self._signing = signing
        self._streams: dict[tuple[int, int, int], int] = {}
        self.unsigned_ok = unsigned_ok
        self.floor_ticks = floor_ticks

    def verdict(self, frame: bytes | bytearray, msg_id: int) -> str | None:
        """None when `frame` (a whole frame with a valid CRC) is acceptable, else why not."""
        if frame[0] != mavlink.PROTOCOL_MARKER_V2 or not frame[2] & mavlink.MAVLINK_IFLAG_SIGNED:
            return None if msg_id in self.unsigned_ok else "unsigned"
        block = frame[-_SIGNATURE_BYTES:]
        digest = hashlib.sha256(self._signing.secret_key + bytes(frame[:-6])).digest()[:6]
        if not hmac.compare_digest(digest, bytes(block[7:])):
            return "wrongly signed"
        stream = (block[0], frame[5], frame[6])
        stamp = int.from_bytes(block[1:7], "little")
        last = self._streams.get(stream)
        if last is None and stamp <= self.floor_ticks:
            return "replayed (signed before this process started)"
        if last is None and stamp + _NEW_STREAM_LAG < self._signing.timestamp:
            return "signed too long ago"
        if last is not None and stamp <= last:
            return "replayed (timestamp not newer)"
        self._streams[stream] = stamp
        self._signing.timestamp = max(self._signing.timestamp, stamp)
        return None
