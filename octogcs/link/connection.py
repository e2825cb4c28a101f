"""One MAVLink 2 connection (pymavlink URL) read by a thread; listeners get every message.

With a signing key, everything sent is signed and only frames signed with the key reach the
listeners; the rest are counted (`LinkStats.rejected`) and `signing_problem` says why.
"""

from __future__ import annotations

import contextlib
import errno
import queue
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

from pymavlink import mavutil

from ..dialect import mavlink
from ..errors import OctoGcsError
from ..host import PortInUseError, port_in_use
from .exposure import listen_address
from .signing import SignatureCheck
from .signing_store import TimestampKeeper, start_signing
from .stats import LinkState, LinkStats, RateMeter, SequenceCounter

__all__ = [
    "GCS_COMPONENT_ID",
    "GCS_SYSTEM_ID",
    "HEARTBEAT_LOST_AFTER_S",
    "Link",
    "LinkError",
    "Listener",
]

GCS_SYSTEM_ID = 255
GCS_COMPONENT_ID = mavlink.MAV_COMP_ID_MISSIONPLANNER
Listener = Callable[[Any, int], None]
"""Called in the link thread with (message, receive time in ns since the Unix epoch)."""

_HEARTBEAT_PERIOD_S = 1.0
_RECONNECT_DELAY_S = 1.0
_POLL_S = 0.05
_SIGNING_LINK_ID = 1  # our one signing stream; the FC's is 0


HEARTBEAT_LOST_AFTER_S = 1.5
"""Heartbeat age at which the link is LOST: one 1 Hz heartbeat missed by half a period, so an
operator knows within 2 s (QGroundControl waits longer; a flight test cannot)."""


class LinkError(OctoGcsError, RuntimeError):
    """The link cannot do what was asked (not open, bad URL)."""


class Link:
    """Opens `url`, reads in a daemon thread, reconnects on errors, sends a GCS heartbeat."""

    def __init__(
        self,
        url: str,
        system_id: int = GCS_SYSTEM_ID,
        component_id: int = GCS_COMPONENT_ID,
        heartbeat_timeout_s: float = HEARTBEAT_LOST_AFTER_S,
        signing_key: bytes | None = None,
    ) -> None:
        self.url = url
        self.system_id = system_id
        self.component_id = component_id
        self.heartbeat_timeout_s = heartbeat_timeout_s
        self._conn: Any = None
        self._listeners: list[Listener] = []
        self._send_lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self._sequence = SequenceCounter()
        self._rate = RateMeter()
        self._received = 0
        self._reconnects = -1
        self._heartbeat_s: float | None = None
        self._error: str | None = None
        self.target: tuple[int, int] | None = None
        self._heard = threading.Event()
        # One packer for the life of the link: sequence numbers and signing timestamps go on
        # across reconnects (a timestamp must never repeat).
        self._packer = mavlink.MAVLink(None, srcSystem=system_id, srcComponent=component_id)
        self._check: SignatureCheck | None = None
        self._timestamps: TimestampKeeper | None = None
        if signing_key is not None:
            self._check, self._timestamps = start_signing(
                self._packer, signing_key, _SIGNING_LINK_ID
            )
        self._rejected = 0
        self._first_rejection: str | None = None
        self._saw_signed = False

    @property
    def signing(self) -> bool:
        """Whether this link signs what it sends and checks what it receives."""
        return self._check is not None

    # -- lifecycle ----------------------------------------------------------------------
    def start(self) -> Link:
        """Open now (a bad URL raises LinkError, a busy port PortInUseError) and start reading."""
        self._open()
        self._thread = threading.Thread(target=self._run, name="octogcs-link", daemon=True)
        self._thread.start()
        return self

    def stop(self) -> None:
        """Stop the thread, close the connection, save the signing timestamp."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
        self._close()
        if self._timestamps is not None:
            self._timestamps.close()

    def __enter__(self) -> Link:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    # -- listeners ----------------------------------------------------------------------
    def subscribe(self, listener: Listener) -> None:
        """Call `listener` for every message received from now on."""
        self._listeners = [*self._listeners, listener]

    def unsubscribe(self, listener: Listener) -> None:
        """Stop calling `listener`."""
        self._listeners = [item for item in self._listeners if item is not listener]

    @contextlib.contextmanager
    def collect(self, predicate: Callable[[Any], bool]) -> Iterator[queue.Queue[Any]]:
        """A queue that receives the messages matching `predicate` while the block runs."""
        inbox: queue.Queue[Any] = queue.Queue()

        def listener(msg: Any, _time_ns: int) -> None:
            if predicate(msg):
                inbox.put(msg)

        self.subscribe(listener)
        try:
            yield inbox
        finally:
            self.unsubscribe(listener)

    # -- state --------------------------------------------------------------------------
    def stats(self) -> LinkStats:
        """The link's state now."""
        now = time.monotonic()
        age = None if self._heartbeat_s is None else now - self._heartbeat_s
        if self._conn is None:
            state = LinkState.CONNECTING
        elif age is None:
            state = LinkState.WAITING
        elif age <= self.heartbeat_timeout_s:
            state = LinkState.CONNECTED
        else:
            state = LinkState.LOST
        return LinkStats(
            state=state,
            url=self.url,
            heartbeat_age_s=age,
            rate_hz=self._rate.rate_hz,
            received=self._received,
            dropped=self._sequence.dropped,
            reconnects=max(self._reconnects, 0),
            error=self._error,
            rejected=self._rejected,
        )

    def signing_problem(self) -> str | None:
        """Why this link and the vehicle disagree about signing, or None."""
        if self._check is None and self._saw_signed:
            return (
                "the vehicle signs its MAVLink messages and refuses unsigned commands: "
                "give its key with --signing-key-file"
            )
        if self._rejected and not self._heard.is_set():
            return (
                f"{self._rejected} frames failed the signature check (first: "
                f"{self._first_rejection}): a wrong key, or a vehicle that does not sign"
            )
        return None

    def wait_vehicle(self, timeout_s: float) -> bool:
        """Block until a vehicle heartbeat has been heard (True) or `timeout_s` passes."""
        return self._heard.wait(timeout_s)

    # -- sending ------------------------------------------------------------------------
    def send(self, msg: Any) -> None:
        """Send one message with our system and component ids (signed when signing)."""
        with self._send_lock:
            conn = self._conn
            if conn is None:
                raise LinkError(f"link {self.url} is not open")
            data = msg.pack(self._packer)
            self._packer.seq = (self._packer.seq + 1) % 256
            try:
                conn.write(data)
            except OSError as exc:
                self._error = f"send failed: {exc}"

    # -- the thread ---------------------------------------------------------------------
    def _open(self) -> None:
        try:
            conn = mavutil.mavlink_connection(
                self.url,
                source_system=self.system_id,
                source_component=self.component_id,
                autoreconnect=True,
            )
        except OSError as exc:
            address = listen_address(self.url)
            if exc.errno == errno.EADDRINUSE and address is not None:
                protocol, host, port = address
                raise port_in_use(protocol, host, int(port)) from None
            raise LinkError(f"cannot open {self.url}: {exc}") from exc
        except ValueError as exc:
            raise LinkError(f"cannot open {self.url}: {exc}") from exc
        except Exception as exc:  # pymavlink raises bare Exceptions for unknown URL forms
            raise LinkError(f"cannot open {self.url}: {exc}") from exc
        # The project dialect, MAVLink 2 only; pymavlink must not swap it on the first byte.
        conn.mav = mavlink.MAVLink(conn, srcSystem=self.system_id, srcComponent=self.component_id)
        conn.mav.robust_parsing = True
        conn.first_byte = False
        self._conn = conn
        self._reconnects += 1
        self._error = None

    def _close(self) -> None:
        with self._send_lock:
            conn, self._conn = self._conn, None
        if conn is not None:
            with contextlib.suppress(OSError):
                conn.close()

    def _run(self) -> None:
        next_heartbeat = 0.0
        while not self._stop.is_set():
            if self._conn is None:
                try:
                    self._open()
                except (LinkError, PortInUseError) as exc:
                    self._error = str(exc)
                    self._stop.wait(_RECONNECT_DELAY_S)
                    continue
            now = time.monotonic()
            if now >= next_heartbeat:
                next_heartbeat = now + _HEARTBEAT_PERIOD_S
                self._send_heartbeat()
                if self._timestamps is not None:
                    self._timestamps.tick(now)
            try:
                self._drain()
            except OSError as exc:
                self._error = f"link error: {exc}; reconnecting"
                self._close()
                self._stop.wait(_RECONNECT_DELAY_S)

    def _drain(self) -> None:
        conn = self._conn
        msg = conn.recv_msg()
        if msg is None:
            self._rate.roll(time.monotonic())
            conn.select(_POLL_S)
            return
        while msg is not None:
            self._dispatch(msg)
            msg = conn.recv_msg()

    def _dispatch(self, msg: Any) -> None:
        if isinstance(msg, mavlink.MAVLink_bad_data) or not self._signature_ok(msg):
            return
        time_ns = time.time_ns()
        now_s = time.monotonic()
        self._received += 1
        self._rate.tick(now_s)
        self._sequence.observe(msg.get_srcSystem(), msg.get_srcComponent(), msg.get_seq())
        if msg.get_msgId() == mavlink.MAVLINK_MSG_ID_HEARTBEAT and _is_vehicle(msg):
            if self.target is None:
                self.target = (msg.get_srcSystem(), msg.get_srcComponent())
            if self.target == (msg.get_srcSystem(), msg.get_srcComponent()):
                self._heartbeat_s = now_s
                self._heard.set()
        for listener in self._listeners:
            try:
                listener(msg, time_ns)
            except Exception as exc:  # one broken listener must not stop the link
                self._error = f"listener failed on {msg.get_type()}: {exc!r}"

    def _send_heartbeat(self) -> None:
        msg = mavlink.MAVLink_heartbeat_message(
            mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, mavlink.MAV_STATE_ACTIVE, 3
        )
        with contextlib.suppress(LinkError):
            self.send(msg)

    def _signature_ok(self, msg: Any) -> bool:
        """Whether `msg` may reach the listeners; without a key, notes a vehicle that signs."""
        frame = msg.get_msgbuf()
        if self._check is None:
            if frame[0] == mavlink.PROTOCOL_MARKER_V2 and frame[2] & mavlink.MAVLINK_IFLAG_SIGNED:
                self._saw_signed = True
            return True
        reason = self._check.verdict(frame, msg.get_msgId())
        if reason is None:
            return True
        self._rejected += 1
        if self._first_rejection is None:
            self._first_rejection = (
                f"{reason} {msg.get_type()} from {msg.get_srcSystem()}/{msg.get_srcComponent()}"
            )
        return False


def _is_vehicle(msg: Any) -> bool:
    return bool(msg.type != mavlink.MAV_TYPE_GCS and msg.autopilot != mavlink.MAV_AUTOPILOT_INVALID)
