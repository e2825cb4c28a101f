"""The message intervals this ground station asks of the vehicle, asked again until confirmed.

A PX4 vehicle keeps intervals per link and forgets them when it restarts, so each wanted
interval is sent (SET_MESSAGE_INTERVAL) and checked (GET_MESSAGE_INTERVAL → MESSAGE_INTERVAL)
at each vehicle heartbeat until confirmed, checked again every RECHECK_S, and sent again
when a check disagrees or the vehicle was silent (a restart).
Several owners may want one stream: the shortest interval wins; released, it goes off.
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable
from typing import Any, Protocol

from ..dialect import mavlink
from ..link import LinkError

__all__ = ["OFF", "RECHECK_S", "StreamRequests"]

M = mavlink
OFF = -1
"""The interval that turns a stream off."""
RECHECK_S = 10.0
"""How often a confirmed interval is checked again (a vehicle restarted in a blink forgets it)."""
_SILENT_S = 3.0  # a vehicle heartbeat after this much silence: it may have restarted
_TRIES = 5  # asks per stream before giving up (a vehicle without the stream denies it)


class _Link(Protocol):
    target: tuple[int, int] | None

    def subscribe(self, listener: Callable[[Any, int], None]) -> None: ...

    def send(self, msg: Any) -> None: ...


class StreamRequests:
    """Wanted intervals per message id and owner; a listener on the link keeps them asked."""

    def __init__(self, link: _Link, clock: Callable[[], float] = time.monotonic) -> None:
        self.link = link
        self._clock = clock
        self._lock = threading.Lock()
        self._claims: dict[int, dict[str, int]] = {}  # msg id → owner → interval (µs)
        self._confirmed: set[int] = set()
        self._tries: dict[int, int] = {}
        self._checked_s: dict[int, float] = {}
        self._heartbeat_s: float | None = None
        link.subscribe(self.on_message)

    def want(self, owner: str, msg_id: int, interval_us: int) -> None:
        """`owner` wants `msg_id` every `interval_us` (> 0); asked now if a vehicle is known."""
        if interval_us <= 0:
            raise ValueError(f"interval must be > 0 us, got {interval_us}")
        with self._lock:
            self._claims.setdefault(msg_id, {})[owner] = interval_us
            self._changed(msg_id)
            self._ask()

    def release(self, owner: str) -> None:
        """`owner` no longer wants anything; streams nobody wants are turned off."""
        with self._lock:
            for msg_id, owners in self._claims.items():
                if owners.pop(owner, None) is not None:
                    self._changed(msg_id)
            self._ask()

    def interval_us(self, msg_id: int) -> int:
        """The interval asked for `msg_id`: the shortest wanted, OFF when nobody wants it."""
        with self._lock:
            return self._wanted(msg_id)

    def confirmed(self, msg_id: int) -> bool:
        """Whether the vehicle has said it streams `msg_id` as asked (on, or off)."""
        with self._lock:
            return msg_id in self._confirmed

    def on_message(self, msg: Any, _time_ns: int) -> None:
        """Link listener: vehicle heartbeats drive the asking, MESSAGE_INTERVAL confirms."""
        target = self.link.target
        if target is None or (msg.get_srcSystem(), msg.get_srcComponent()) != target:
            return
        msg_id = msg.get_msgId()
        with self._lock:
            if msg_id == M.MAVLINK_MSG_ID_HEARTBEAT:
                now = self._clock()
                if self._heartbeat_s is not None and now - self._heartbeat_s > _SILENT_S:
                    for stream in self._claims:
                        self._changed(stream)  # a restarted vehicle has forgotten them
                self._heartbeat_s = now
                self._ask()
            elif msg_id == M.MAVLINK_MSG_ID_MESSAGE_INTERVAL and msg.message_id in self._claims:
                wanted = self._wanted(msg.message_id)
                if (msg.interval_us > 0) == (wanted > 0):  # 0: not available, so not on
                    self._confirmed.add(msg.message_id)
                    self._checked_s[msg.message_id] = self._clock()
                elif msg.message_id in self._confirmed:
                    self._changed(msg.message_id)  # forgotten: asked again at the next beat

    def _wanted(self, msg_id: int) -> int:
        return min(self._claims.get(msg_id, {}).values(), default=OFF)

    def _changed(self, msg_id: int) -> None:
        self._confirmed.discard(msg_id)
        self._tries[msg_id] = 0

    def _ask(self) -> None:
        """SET then GET_MESSAGE_INTERVAL for each stream not yet confirmed, GET alone for a
        confirmed one due its check (lock held)."""
        target = self.link.target
        if target is None:
            return
        now = self._clock()
        for msg_id in self._claims:
            if msg_id in self._confirmed:
                if now - self._checked_s.get(msg_id, now) >= RECHECK_S:
                    self._checked_s[msg_id] = now
                    self._send(target, M.MAV_CMD_GET_MESSAGE_INTERVAL, msg_id, 0)
            elif self._tries[msg_id] < _TRIES:
                self._tries[msg_id] += 1
                self._send(target, M.MAV_CMD_SET_MESSAGE_INTERVAL, msg_id, self._wanted(msg_id))
                self._send(target, M.MAV_CMD_GET_MESSAGE_INTERVAL, msg_id, 0)

    def _send(self, target: tuple[int, int], command: int, msg_id: int, value: int) -> None:
        with contextlib.suppress(LinkError):  # closed for a reconnect: asked again
            self.link.send(
                M.MAVLink_command_long_message(*target, command, 0, msg_id, value, 0, 0, 0, 0, 0)
            )
