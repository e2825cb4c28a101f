"""The live view: what the ground station hears, served to Foxglove over its WebSocket protocol.

Topics, schemas and JSON are the recorder's (one LogEncoder), `log_time` is the receive time as
in the logs. The link thread only enqueues; a thread of ours encodes and publishes, and drops
messages (counted) rather than slow reception when it falls behind.
"""

from __future__ import annotations

import contextlib
import queue
import sys
import threading
import time
from collections.abc import Callable, Iterator
from typing import Any

from ..errors import OctoGcsError
from ..link import LinkStats
from ..recorder import ROBOT_TOPIC, LogEncoder, LogEntry
from ..services import GcsEvent
from ..session import GcsSession
from .address import check_live_host, parse_address

__all__ = ["LiveView", "LiveViewError", "live_view"]

_QUEUE_LIMIT = 20_000  # about 40 s of the FC's stream at real time
_LINK_PERIOD_S = 0.5  # /gcs/link as often as the recorder writes it
_STOP = object()
_ROBOT = object()


class LiveViewError(OctoGcsError, RuntimeError):
    """The live view cannot start: the foxglove-sdk extra is missing, or the port is busy."""

    exit_code = 2  # the user installs the extra or picks another port: a usage error


def _sdk() -> Any:
    try:
        import foxglove
    except ImportError:
        raise LiveViewError(
            "the Foxglove live view needs foxglove-sdk: pip install 'octogcs[foxglove]'"
        ) from None
    return foxglove


class _Listener:
    """Sends the URDF again to whoever subscribes to it: the WebSocket protocol has no latch."""

    def __init__(self, request_robot: Callable[[], None]) -> None:
        self._request_robot = request_robot

    def on_subscribe(self, client: Any, channel: Any) -> None:
        if channel.topic == ROBOT_TOPIC:
            self._request_robot()


class LiveView:
    """A Foxglove WebSocket server on (host, port) fed by `attach(session)` until `stop()`."""

    def __init__(self, host: str, port: int) -> None:
        foxglove = _sdk()
        self._sdk = foxglove
        self._context = foxglove.Context()
        self._encoder = LogEncoder()
        self._channels: dict[str, Any] = {}
        self._queue: queue.Queue[Any] = queue.Queue(maxsize=_QUEUE_LIMIT)
        self._link_stats: Callable[[], LinkStats] | None = None
        self._session: GcsSession | None = None
        self.dropped = 0  # messages not served: the queue was full
        self.errors = 0  # messages that failed to encode or publish
        try:
            self._server = foxglove.start_server(
                name="octogcs",
                host=host,
                port=port,
                context=self._context,
                server_listener=_Listener(lambda: self._put(_ROBOT)),
            )
        except RuntimeError as exc:
            reason = str(exc).removeprefix("FoxgloveError: ")
            raise LiveViewError(f"cannot serve Foxglove on {host}:{port}: {reason}") from None
        self.host = host
        self.port: int = self._server.port
        self._publish(self._encoder.robot_description(time.time_ns()))  # advertised from the start
        self._thread = threading.Thread(target=self._run, name="octogcs-foxglove", daemon=True)
        self._thread.start()

    # -- producers (any thread) ----------------------------------------------------------
    def on_message(self, msg: Any, time_ns: int) -> None:
        """Queue one received MAVLink message (a Link listener)."""
        self._put((msg, time_ns))

    def on_event(self, event: GcsEvent) -> None:
        """Queue one ground-station event (an EventBus listener)."""
        self._put(event)

    def attach(self, session: GcsSession) -> None:
        """Serve what `session` hears and does from now on."""
        self._session = session
        self._link_stats = session.link.stats
        session.link.subscribe(self.on_message)
        session.events.subscribe(self.on_event)

    def stop(self) -> None:
        """Stop listening to the session, publish what is queued and close the server."""
        if self._session is not None:
            self._session.link.unsubscribe(self.on_message)
            self._session.events.unsubscribe(self.on_event)
        if self._thread.is_alive():
            self._queue.put(_STOP)
            self._thread.join()
        self._server.stop()

    def _put(self, item: Any) -> None:
        try:
            self._queue.put_nowait(item)
        except queue.Full:
            self.dropped += 1

    # -- the publishing thread -----------------------------------------------------------
    def _run(self) -> None:
        next_link = time.monotonic() + _LINK_PERIOD_S
        while True:
            try:
                item = self._queue.get(timeout=max(0.0, next_link - time.monotonic()))
            except queue.Empty:
                item = None
            if item is _STOP:
                return
            try:
                self._handle(item)
                if time.monotonic() >= next_link:
                    next_link = time.monotonic() + _LINK_PERIOD_S
                    if self._link_stats is not None:
                        self._publish(self._encoder.link(self._link_stats(), time.time_ns()))
            except Exception:  # one bad message must not end the live view
                self.errors += 1

    def _handle(self, item: Any) -> None:
        if item is None:
            return
        if item is _ROBOT:
            self._publish(self._encoder.robot_description(time.time_ns()))
        elif isinstance(item, GcsEvent):
            self._publish(self._encoder.event(item))
        else:
            for entry in self._encoder.mavlink(*item):
                self._publish(entry)

    def _publish(self, entry: LogEntry) -> None:
        channel = self._channels.get(entry.topic)
        if channel is None:
            schema = self._sdk.Schema(
                name=entry.schema_name, encoding="jsonschema", data=entry.schema
            )
            channel = self._sdk.Channel(
                entry.topic, schema=schema, message_encoding="json", context=self._context
            )
            self._channels[entry.topic] = channel
        channel.log(entry.data, log_time=entry.log_time_ns)


@contextlib.contextmanager
def live_view(address: str | None, allow_remote: bool) -> Iterator[LiveView | None]:
    """A live view on `address` ([HOST:]PORT) for the block, or None without an address.

    Raises LiveAddressError (a host beyond loopback without `allow_remote`) or LiveViewError.
    """
    if address is None:
        yield None
        return
    host, port = parse_address(address)
    check_live_host(host, allow_remote)
    view = LiveView(host, port)
    shown = f"[{host}]" if ":" in host else host
    print(f"octogcs: Foxglove live view on ws://{shown}:{view.port}", file=sys.stderr, flush=True)
    try:
        yield view
    finally:
        view.stop()
