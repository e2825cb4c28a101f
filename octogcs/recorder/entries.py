"""One conversion for every consumer: what the ground station hears, as log entries.

Each MAVLink message, GCS event and link report becomes entries (topic, schema, JSON bytes,
times). The MCAP recorder writes them and the live Foxglove view publishes them, so a log and
the live view carry the same topics, schemas and bytes.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from ..link import LinkStats
from ..model3d import shipped_urdf
from ..services import GcsEvent
from .foxglove import FOXGLOVE_SCHEMAS, ROBOT_TOPIC, TOPIC_SCHEMAS, FoxgloveBridge
from .schemas import TIME_SCHEMA as _TIME
from .schemas import json_bytes, message_json, message_schema, publish_time_ns

__all__ = [
    "EVENT_SCHEMA",
    "EVENT_TOPIC",
    "LINK_SCHEMA",
    "LINK_TOPIC",
    "LogEncoder",
    "LogEntry",
]

EVENT_TOPIC = "/gcs/event"
LINK_TOPIC = "/gcs/link"
EVENT_SCHEMA = {
    "title": "octogcs.Event",
    "description": "What the ground station did: commands sent, ACKs, profile phases",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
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
_OWN_SCHEMAS = {
    "octogcs.Event": json.dumps(EVENT_SCHEMA).encode(),
    "octogcs.LinkStats": json.dumps(LINK_SCHEMA).encode(),
}


@dataclass(frozen=True)
class LogEntry:
    """One message as logs and the live view carry it; `sequence` is the MAVLink one, or 0."""

    topic: str
    schema_name: str
    schema: bytes
    data: bytes
    log_time_ns: int
    publish_time_ns: int
    sequence: int = 0


def _json_entry(
    topic: str, schema_name: str, schema: bytes, data: dict[str, Any], time_ns: int
) -> LogEntry:
    return LogEntry(topic, schema_name, schema, json_bytes(data), time_ns, time_ns)


def _foxglove_entry(topic: str, data: dict[str, Any], time_ns: int) -> LogEntry:
    name = TOPIC_SCHEMAS[topic]
    return _json_entry(topic, name, FOXGLOVE_SCHEMAS[name], data, time_ns)


class LogEncoder:
    """Entries for MAVLink messages (with the Foxglove channels), GCS events and link stats.

    It keeps the bridge's state (the last position, the unit-frame rate limit): use one per
    recording or live view, fed in receive order.
    """

    def __init__(self, bridge: FoxgloveBridge | None = None) -> None:
        self._bridge = bridge or FoxgloveBridge()

    def mavlink(self, msg: Any, time_ns: int) -> Iterator[LogEntry]:
        """`/mavlink/<NAME>` with the message's fields, then any Foxglove messages it gives."""
        name = msg.get_type()
        yield LogEntry(
            f"/mavlink/{name}",
            f"mavlink.{name}",
            message_schema(type(msg)),
            message_json(msg),
            time_ns,
            publish_time_ns(msg, time_ns),
            msg.get_seq(),
        )
        for topic, data in self._bridge.convert(msg, time_ns):
            yield _foxglove_entry(topic, data, time_ns)

    def event(self, event: GcsEvent) -> LogEntry:
        """`/gcs/event`: one thing the ground station did."""
        data = {
            "timestamp": {"sec": event.time_ns // 10**9, "nsec": event.time_ns % 10**9},
            "kind": event.kind,
            "name": event.name,
            "fields": event.fields,
        }
        schema = "octogcs.Event"
        return _json_entry(EVENT_TOPIC, schema, _OWN_SCHEMAS[schema], data, event.time_ns)

    def link(self, stats: LinkStats, time_ns: int) -> LogEntry:
        """`/gcs/link`: the link's state and counters now."""
        data = {
            "state": stats.state.value,
            "received": stats.received,
            "dropped": stats.dropped,
            "rate_hz": stats.rate_hz,
        }
        schema = "octogcs.LinkStats"
        return _json_entry(LINK_TOPIC, schema, _OWN_SCHEMAS[schema], data, time_ns)

    def robot_description(self, time_ns: int) -> LogEntry:
        """`/robot_description`: the octocopter's URDF, for Foxglove's 3D panel."""
        return _foxglove_entry(ROBOT_TOPIC, {"data": shipped_urdf()}, time_ns)
