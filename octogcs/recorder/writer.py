"""The MCAP recorder: every MAVLink message, Foxglove channels, metadata and GCS events.

A writer thread owns the file: the link thread only enqueues, so recording never slows
reception. Chunks are zstd-compressed and closed at least every `flush_period_s`, so a
killed recorder loses at most that much.
"""

from __future__ import annotations

import json
import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from mcap.writer import CompressionType, Writer

from ..link import LinkStats
from ..services import GcsEvent
from .foxglove import FOXGLOVE_SCHEMAS, TOPIC_SCHEMAS, FoxgloveBridge
from .schemas import json_bytes, message_json, message_schema, publish_time_ns

__all__ = ["EVENT_SCHEMA", "EVENT_TOPIC", "LINK_TOPIC", "Recorder", "RecorderStats"]

PROFILE = "octogcs"
EVENT_TOPIC = "/gcs/event"
LINK_TOPIC = "/gcs/link"
EVENT_SCHEMA = {
    "title": "octogcs.Event",
    "description": "What the ground station did: commands sent, ACKs, profile phases",
    "type": "object",
    "properties": {
        "timestamp": {
            "type": "object",
            "properties": {
                "sec": {"type": "integer", "minimum": 0},
                "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999},
            },
            "required": ["sec", "nsec"],
        },
        "kind": {"type": "string", "description": "command, ack, param or profile"},
        "name": {"type": "string"},
        "fields": {"type": "object"},
    },
    "required": ["timestamp", "kind", "name", "fields"],
}
LINK_SCHEMA = {
    "title": "octogcs.LinkStats",
    "description": "The ground station's link, at every flush",
    "type": "object",
    "properties": {
        "state": {"type": "string"},
        "received": {"type": "integer", "minimum": 0},
        "dropped": {"type": "integer", "minimum": 0, "description": "from sequence gaps"},
        "rate_hz": {"type": "number", "description": "units: Hz"},
    },
    "required": ["state", "received", "dropped", "rate_hz"],
}
_FLUSH_PERIOD_S = 0.5
_STOP = object()


@dataclass(frozen=True)
class RecorderStats:
    """How much has been written."""

    path: str
    messages: int
    queued: int
    errors: int
    last_error: str | None


class Recorder:
    """Records to `path` until `stop()`; feed it with `on_message` (a Link listener)."""

    def __init__(
        self,
        path: Path,
        metadata: dict[str, str] | None = None,
        flush_period_s: float = _FLUSH_PERIOD_S,
        bridge: FoxgloveBridge | None = None,
        link_stats: Callable[[], LinkStats] | None = None,
    ) -> None:
        self.path = Path(path)
        self._link_stats = link_stats
        self.flush_period_s = flush_period_s
        self._bridge = bridge or FoxgloveBridge()
        self._queue: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._channels: dict[str, int] = {}
        self._schemas: dict[str, int] = {}
        self._messages = 0
        self._errors = 0
        self._last_error: str | None = None
        try:
            self._file: IO[bytes] = self.path.open("wb")
        except OSError as exc:
            raise OSError(f"cannot record to {self.path}: {exc.strerror}") from exc
        self._writer = Writer(self._file, compression=CompressionType.ZSTD)
        self._writer.start(profile=PROFILE, library="octogcs")
        if metadata:
            self._writer.add_metadata("octogcs", metadata)
        self._writer.flush()
        self._thread = threading.Thread(target=self._run, name="octogcs-recorder", daemon=True)
        self._thread.start()

    # -- producers (any thread) ----------------------------------------------------------
    def on_message(self, msg: Any, time_ns: int) -> None:
        """Queue one received MAVLink message."""
        self._queue.put((msg, time_ns))

    def on_event(self, event: GcsEvent) -> None:
        """Queue one ground-station event (an EventBus listener)."""
        self._queue.put(event)

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """Queue a metadata record (e.g. the parameters once fetched)."""
        self._queue.put(("metadata", name, data))

    def stats(self) -> RecorderStats:
        """Counts so far."""
        return RecorderStats(
            str(self.path), self._messages, self._queue.qsize(), self._errors, self._last_error
        )

    def stop(self) -> RecorderStats:
        """Write what is queued, the summary and the footer; close the file."""
        if self._thread.is_alive():
            self._queue.put(_STOP)
            self._thread.join()
        return self.stats()

    # -- the writer thread ---------------------------------------------------------------
    def _run(self) -> None:
        next_flush = time.monotonic() + self.flush_period_s
        try:
            while True:
                try:
                    item = self._queue.get(timeout=max(0.0, next_flush - time.monotonic()))
                except queue.Empty:
                    item = None
                if item is _STOP:
                    break
                if item is not None:
                    self._write(item)
                if time.monotonic() >= next_flush:
                    if self._link_stats is not None:
                        self._write(("link", self._link_stats()))
                    self._writer.flush()
                    next_flush = time.monotonic() + self.flush_period_s
        finally:
            self._writer.finish()
            self._file.close()

    def _write(self, item: Any) -> None:
        try:
            if isinstance(item, GcsEvent):
                self._write_event(item)
            elif isinstance(item, tuple) and item[0] == "metadata":
                self._writer.add_metadata(item[1], item[2])
            elif isinstance(item, tuple) and item[0] == "link":
                self._write_link(item[1])
            else:
                self._write_mavlink(*item)
        except Exception as exc:  # one bad message must not end the recording
            self._errors += 1
            self._last_error = repr(exc)

    def _channel(self, topic: str, schema_name: str, schema: bytes) -> int:
        channel = self._channels.get(topic)
        if channel is None:
            schema_id = self._schemas.get(schema_name)
            if schema_id is None:
                schema_id = self._writer.register_schema(schema_name, "jsonschema", schema)
                self._schemas[schema_name] = schema_id
            channel = self._writer.register_channel(topic, "json", schema_id)
            self._channels[topic] = channel
        return channel

    def _write_mavlink(self, msg: Any, time_ns: int) -> None:
        name = msg.get_type()
        channel = self._channel(f"/mavlink/{name}", f"mavlink.{name}", message_schema(type(msg)))
        self._writer.add_message(
            channel, time_ns, message_json(msg), publish_time_ns(msg, time_ns), msg.get_seq()
        )
        self._messages += 1
        for topic, data in self._bridge.convert(msg, time_ns):
            self._write_json(topic, TOPIC_SCHEMAS[topic], FOXGLOVE_SCHEMAS, data, time_ns)

    def _write_json(
        self, topic: str, schema_name: str, schemas: dict[str, bytes], data: Any, time_ns: int
    ) -> None:
        channel = self._channel(topic, schema_name, schemas[schema_name])
        self._writer.add_message(channel, time_ns, json_bytes(data), time_ns)
        self._messages += 1

    def _write_event(self, event: GcsEvent) -> None:
        data = {
            "timestamp": {"sec": event.time_ns // 10**9, "nsec": event.time_ns % 10**9},
            "kind": event.kind,
            "name": event.name,
            "fields": event.fields,
        }
        self._write_json(EVENT_TOPIC, "octogcs.Event", _OWN_SCHEMAS, data, event.time_ns)

    def _write_link(self, stats: LinkStats) -> None:
        data = {
            "state": stats.state.value,
            "received": stats.received,
            "dropped": stats.dropped,
            "rate_hz": stats.rate_hz,
        }
        self._write_json(LINK_TOPIC, "octogcs.LinkStats", _OWN_SCHEMAS, data, time.time_ns())


_OWN_SCHEMAS = {
    "octogcs.Event": json.dumps(EVENT_SCHEMA).encode(),
    "octogcs.LinkStats": json.dumps(LINK_SCHEMA).encode(),
}
