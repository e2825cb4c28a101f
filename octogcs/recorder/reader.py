"""Read octogcs logs, finished or not: whole chunks survive a killed recorder.

A file that is no MCAP log at all (empty, other bytes) raises LogFileError at once; damage
further in ends the reading quietly, or with LogFileError saying where when `strict`.
"""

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

from ..errors import OctoGcsError

__all__ = ["LogFileError", "LogRecord", "iter_log", "iter_raw", "read_metadata"]

_MAGIC = b"\x89MCAP0\r\n"
_RECORD_LIMIT_BYTES = 64 << 20  # octogcs chunks are a few MB: a larger length is damage


class LogFileError(OctoGcsError, ValueError):
    """A file that cannot be read as an octogcs log, saying what is wrong with it."""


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


def iter_raw(
    path: Path | str, strict: bool = False
) -> Iterator[Schema | Channel | Message | Metadata]:
    """Schemas, channels, messages and metadata in file order, up to the first damage.

    Damage is a half-written tail (a killed recorder) or corrupt bytes (chunk CRCs are
    checked); `strict` raises LogFileError there instead of stopping.
    """
    with _open(path) as stream:
        magic = stream.read(len(_MAGIC))
        if not magic:
            raise LogFileError(f"{path} is empty")
        if magic != _MAGIC:
            raise LogFileError(f"{path} is not an MCAP file")
        stream.seek(0)
        reader = StreamReader(stream, validate_crcs=True, record_size_limit=_RECORD_LIMIT_BYTES)
        try:
            for record in reader.records:
                if isinstance(record, Schema | Channel | Message | Metadata):
                    yield record
        except Exception as exc:  # damaged bytes fail the parser many ways (zstd, struct, …)
            if strict:
                raise LogFileError(
                    f"{path} is truncated or corrupt near byte {stream.tell()}: "
                    "`octogcs recover` keeps what is whole"
                ) from exc


def iter_log(
    path: Path | str, topics: set[str] | None = None, strict: bool = False
) -> Iterator[LogRecord]:
    """Decoded messages in file order; a file without its summary is read up to the damage.

    A message that is no JSON object, or on a channel never declared, is no octogcs record:
    LogFileError.
    """
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    for record in iter_raw(path, strict):
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Message):
            channel = channels.get(record.channel_id)
            if channel is None:
                raise LogFileError(
                    f"{path}: a message on channel {record.channel_id}, never declared"
                )
            if topics is not None and channel.topic not in topics:
                continue
            schema = schemas.get(channel.schema_id)
            yield LogRecord(
                channel.topic,
                schema.name if schema else "",
                record.log_time,
                record.publish_time,
                _json_object(path, channel.topic, record.data),
            )


def _json_object(path: Path | str, topic: str, data: bytes) -> dict[str, Any]:
    try:
        value = json.loads(data)
    except ValueError:  # not UTF-8, or not JSON
        value = None
    if not isinstance(value, dict):
        raise LogFileError(f"{path}: {topic} holds no JSON objects: not an octogcs log")
    return value


def read_metadata(path: Path | str) -> dict[str, dict[str, str]]:
    """Every metadata record by name (finished files through the index, others by scanning)."""
    try:
        with _open(path) as stream:
            return {m.name: dict(m.metadata) for m in make_reader(stream).iter_metadata()}
    except (McapError, struct.error, EOFError, ValueError):
        return {r.name: dict(r.metadata) for r in iter_raw(path) if isinstance(r, Metadata)}
