"""The MCAP recorder: every MAVLink message, Foxglove channels, metadata and GCS events.

A writer thread owns the file: the link thread only enqueues, so recording never slows
reception. Chunks are zstd-compressed and closed at least every `flush_period_s`, so a
killed recorder loses at most that much.
"""

from __future__ import annotations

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
from .entries import EVENT_SCHEMA, EVENT_TOPIC, LINK_TOPIC, LogEncoder, LogEntry
from .foxglove import FoxgloveBridge

__all__ = ["EVENT_SCHEMA", "EVENT_TOPIC", "LINK_TOPIC", "Recorder", "RecorderStats"]

PROFILE = "octogcs"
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
        self._encoder = LogEncoder(bridge)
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
        self._add(self._encoder.robot_description(time.time_ns()))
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
                self._add(self._encoder.event(item))
            elif isinstance(item, tuple) and item[0] == "metadata":
                self._writer.add_metadata(item[1], item[2])
            elif isinstance(item, tuple) and item[0] == "link":
                self._add(self._encoder.link(item[1], time.time_ns()))
            else:
                for entry in self._encoder.mavlink(*item):
                    self._add(entry)
        except Exception as exc:  # one bad message must not end the recording
            self._errors += 1
            self._last_error = repr(exc)

    def _add(self, entry: LogEntry) -> None:
        channel = self._channels.get(entry.topic)
        if channel is None:
            schema_id = self._schemas.get(entry.schema_name)
            if schema_id is None:
                schema_id = self._writer.register_schema(
                    entry.schema_name, "jsonschema", entry.schema
                )
                self._schemas[entry.schema_name] = schema_id
            channel = self._writer.register_channel(entry.topic, "json", schema_id)
            self._channels[entry.topic] = channel
        self._writer.add_message(
            channel, entry.log_time_ns, entry.data, entry.publish_time_ns, entry.sequence
        )
        self._messages += 1
