"""Read octogcs logs, finished or not: whole chunks survive a killed recorder."""

from __future__ import annotations

import json
import struct
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.exceptions import McapError
from mcap.reader import make_reader
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

__all__ = ["LogRecord", "iter_log", "iter_raw", "read_metadata"]


@dataclass(frozen=True)
class LogRecord:
    """One message with its channel's topic, its schema name and the decoded JSON."""

    topic: str
    schema_name: str
    log_time_ns: int
    publish_time_ns: int
    data: dict[str, Any]


def _open(path: Path | str) -> Any:
    try:
        return Path(path).open("rb")
    except OSError as exc:
        raise OSError(f"cannot read {path}: {exc.strerror}") from exc


def iter_raw(path: Path | str) -> Iterator[Schema | Channel | Message | Metadata]:
    """Schemas, channels, messages and metadata in file order, up to the first damage."""
    with _open(path) as stream:
        reader = StreamReader(stream, skip_magic=False)
        try:
            for record in reader.records:
                if isinstance(record, Schema | Channel | Message | Metadata):
                    yield record
        except (McapError, struct.error, EOFError, ValueError, KeyError):
            return  # the unfinished tail: an open chunk or a half-written record


def iter_log(path: Path | str, topics: set[str] | None = None) -> Iterator[LogRecord]:
    """Decoded messages in file order; a file without its summary is read up to the damage."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    for record in iter_raw(path):
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Message):
            channel = channels[record.channel_id]
            if topics is not None and channel.topic not in topics:
                continue
            schema = schemas.get(channel.schema_id)
            yield LogRecord(
                channel.topic,
                schema.name if schema else "",
                record.log_time,
                record.publish_time,
                json.loads(record.data),
            )


def read_metadata(path: Path | str) -> dict[str, dict[str, str]]:
    """Every metadata record by name (finished files through the index, others by scanning)."""
    try:
        with _open(path) as stream:
            return {m.name: dict(m.metadata) for m in make_reader(stream).iter_metadata()}
    except (McapError, struct.error, EOFError, ValueError):
        return {r.name: dict(r.metadata) for r in iter_raw(path) if isinstance(r, Metadata)}
