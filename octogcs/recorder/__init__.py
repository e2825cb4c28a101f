"""MCAP recording: MAVLink as JSON with generated schemas, Foxglove channels, recovery."""

from .entries import LogEncoder, LogEntry
from .foxglove import FOXGLOVE_SCHEMAS, ROBOT_TOPIC, TOPIC_SCHEMAS, FoxgloveBridge
from .reader import LogRecord, iter_log, iter_raw, read_metadata
from .recover import RecoverReport, recover
from .schemas import message_json, message_schema, publish_time_ns
from .writer import EVENT_TOPIC, LINK_TOPIC, Recorder, RecorderStats

__all__ = [
    "EVENT_TOPIC",
    "FOXGLOVE_SCHEMAS",
    "LINK_TOPIC",
    "ROBOT_TOPIC",
    "TOPIC_SCHEMAS",
    "FoxgloveBridge",
    "LogEncoder",
    "LogEntry",
    "LogRecord",
    "Recorder",
    "RecorderStats",
    "RecoverReport",
    "iter_log",
    "iter_raw",
    "message_json",
    "message_schema",
    "publish_time_ns",
    "read_metadata",
    "recover",
]
