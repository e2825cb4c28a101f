"""Signing timestamps kept across restarts, one per key, as the MAVLink signing spec asks.

The spec: store the timestamp at least once a minute and at exit, and start from the larger
of the stored value and the clock, so a restarted sender never reuses a timestamp. The value
stored also follows the newest frame accepted (pymavlink's signing state does), so a restarted
receiver refuses a frame captured before the restart: its timestamp is at most the stored one
(SignatureCheck's floor). Each key's entry is named by a SHA-256 of it, never the key, in
`signing-timestamps.json` under the user's state directory (`state_dir`).
"""

from __future__ import annotations

import contextlib
import fcntl
import hashlib
import json
import os
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from .signing import SignatureCheck, SigningKeyError, enable_signing

__all__ = ["SAVE_PERIOD_S", "STATE_DIR_ENV", "TimestampKeeper", "TimestampStore", "start_signing"]

STATE_DIR_ENV = "OCTOGCS_STATE_DIR"
SAVE_PERIOD_S = 10.0  # the spec asks for once a minute; a crash then forgets at most 10 s
_FILE = "signing-timestamps.json"
_ENTRY_SALT = b"octogcs signing timestamp\0"  # the entry names no other hash of the key


def state_dir() -> Path:
    """$OCTOGCS_STATE_DIR, else $XDG_STATE_HOME/octogcs, else ~/.local/state/octogcs."""
    override = os.environ.get(STATE_DIR_ENV)
    if override:
        return Path(override)
    xdg = os.environ.get("XDG_STATE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".local" / "state") / "octogcs"


class TimestampStore:
    """One key's stored signing timestamp (10 µs ticks since 2015), shared by every process
    that signs with the key on this machine: a save never lowers it."""

    def __init__(self, key: bytes, directory: Path | None = None) -> None:
        self.path = (directory or state_dir()) / _FILE
        self._entry = hashlib.sha256(_ENTRY_SALT + key).hexdigest()

    def load(self) -> int:
        """The stored timestamp, 0 when there is none (SigningKeyError when unreadable)."""
        try:
            with self._locked():
                return self._read().get(self._entry, 0)
        except OSError as exc:
            raise SigningKeyError(
                f"cannot keep signing timestamps in {self.path.parent}: {exc.strerror}; "
                f"set {STATE_DIR_ENV} to a writable directory"
            ) from None

    def save(self, ticks: int) -> None:
        """Store `ticks` unless a larger value is stored already (OSError when unwritable)."""
        with self._locked():
            table = self._read()
            if table.get(self._entry, 0) >= ticks:
                return
            table[self._entry] = ticks
            scratch = self.path.with_name(f".{_FILE}.{os.getpid()}")
            scratch.write_text(json.dumps(table, indent=0, sort_keys=True))
            os.replace(scratch, self.path)  # readers never see half a file

    @contextlib.contextmanager
    def _locked(self) -> Iterator[None]:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with (self.path.parent / f".{_FILE}.lock").open("a") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            yield

    def _read(self) -> dict[str, int]:
        try:
            table = json.loads(self.path.read_text())
        except FileNotFoundError:
            return {}
        except ValueError:
            raise SigningKeyError(
                f"signing timestamp file {self.path} is damaged: delete it "
                "(the next start then trusts the clock)"
            ) from None
        return {k: v for k, v in table.items() if isinstance(v, int)}


class TimestampKeeper:
    """Saves one sender's signing timestamp every SAVE_PERIOD_S (call `tick` often) and at
    `close`."""

    def __init__(self, signing: Any, store: TimestampStore) -> None:
        self._signing = signing
        self._store = store
        self._next_s = time.monotonic() + SAVE_PERIOD_S

    def tick(self, now_s: float) -> None:
        """Save when the period has passed; `now_s` is time.monotonic()."""
        if now_s >= self._next_s:
            self._next_s = now_s + SAVE_PERIOD_S
            self._save()

    def close(self) -> None:
        """The save at exit."""
        self._save()

    def _save(self) -> None:
        # A full disk must not stop a vehicle in flight; within this run the timestamp still
        # never goes back, and the save at exit tries again.
        with contextlib.suppress(OSError):
            self._store.save(int(self._signing.timestamp))


def start_signing(
    mav: Any, key: bytes, link_id: int, unsigned_ok: frozenset[int] = frozenset()
) -> tuple[SignatureCheck, TimestampKeeper]:
    """Sign what `mav` packs, from past the stored timestamp, and check what arrives against
    it; the keeper saves the timestamp from then on."""
    store = TimestampStore(key)
    floor_ticks = store.load()
    enable_signing(mav, key, link_id, floor_ticks)
    return SignatureCheck(mav.signing, unsigned_ok, floor_ticks), TimestampKeeper(
        mav.signing, store
    )
