"""MCAP recording: MAVLink as JSON with generated schemas, Foxglove channels, recovery."""

from .foxglove import FOXGLOVE_SCHEMAS, TOPIC_SCHEMAS, FoxgloveBridge, UnitGeometry
from .reader import LogRecord, iter_log, iter_raw, read_metadata
from .recover import RecoverReport, recover
from .schemas import message_json, message_schema, publish_time_ns
from .writer import EVENT_TOPIC, LINK_TOPIC, Recorder, RecorderStats

__all__ = [
    "EVENT_TOPIC",
    "FOXGLOVE_SCHEMAS",
    "LINK_TOPIC",
    "TOPIC_SCHEMAS",
    "FoxgloveBridge",
    "LogRecord",
    "Recorder",
    "RecorderStats",
    "RecoverReport",
    "UnitGeometry",
    "iter_log",
    "iter_raw",
    "message_json",
    "message_schema",
    "publish_time_ns",
    "read_metadata",
    "recover",
]
