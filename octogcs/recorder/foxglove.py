"""Foxglove well-known schemas (JSON) and the converters that fill them from MAVLink.

`/vehicle/pose` (PoseInFrame) and `/tf` (FrameTransform: ENU world → local NED → body FRD →
four units) come from the attitude and position; `/vehicle/fix` (LocationFix) from
GLOBAL_POSITION_INT; `/log` (Log) from STATUSTEXT.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from ..dialect import mavlink

__all__ = ["FOXGLOVE_SCHEMAS", "TOPIC_SCHEMAS", "FoxgloveBridge", "UnitGeometry"]

_TIME = {
    "type": "object",
    "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999},
    },
    "required": ["sec", "nsec"],
}
_VECTOR3 = {
    "type": "object",
    "properties": {axis: {"type": "number"} for axis in "xyz"},
    "required": ["x", "y", "z"],
}
_QUATERNION = {
    "type": "object",
    "properties": {axis: {"type": "number"} for axis in "xyzw"},
    "required": ["x", "y", "z", "w"],
}


def _object(title: str, properties: dict[str, Any], required: list[str]) -> bytes:
    schema = {"title": title, "type": "object", "properties": properties, "required": required}
    return json.dumps(schema, separators=(",", ":")).encode()


FOXGLOVE_SCHEMAS: dict[str, bytes] = {
    "foxglove.PoseInFrame": _object(
        "foxglove.PoseInFrame",
        {
            "timestamp": _TIME,
            "frame_id": {"type": "string"},
            "pose": {
                "type": "object",
                "properties": {"position": _VECTOR3, "orientation": _QUATERNION},
                "required": ["position", "orientation"],
            },
        },
        ["timestamp", "frame_id", "pose"],
    ),
    "foxglove.FrameTransform": _object(
        "foxglove.FrameTransform",
        {
            "timestamp": _TIME,
            "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"},
            "translation": _VECTOR3,
            "rotation": _QUATERNION,
        },
        ["timestamp", "parent_frame_id", "child_frame_id", "translation", "rotation"],
    ),
    "foxglove.LocationFix": _object(
        "foxglove.LocationFix",
        {
            "timestamp": _TIME,
            "frame_id": {"type": "string"},
            "latitude": {"type": "number", "description": "degrees"},
            "longitude": {"type": "number", "description": "degrees"},
            "altitude": {"type": "number", "description": "metres"},
            "position_covariance": {
                "type": "array",
                "items": {"type": "number"},
                "minItems": 9,
                "maxItems": 9,
            },
            "position_covariance_type": {"type": "integer", "minimum": 0, "maximum": 3},
        },
        [
            "timestamp",
            "frame_id",
            "latitude",
            "longitude",
            "altitude",
            "position_covariance",
            "position_covariance_type",
        ],
    ),
    "foxglove.Log": _object(
        "foxglove.Log",
        {
            "timestamp": _TIME,
            "level": {"type": "integer", "minimum": 0, "maximum": 5},
            "message": {"type": "string"},
            "name": {"type": "string"},
            "file": {"type": "string"},
            "line": {"type": "integer", "minimum": 0},
        },
        ["timestamp", "level", "message", "name", "file", "line"],
    ),
}

TOPIC_SCHEMAS = {
    "/vehicle/pose": "foxglove.PoseInFrame",
    "/tf": "foxglove.FrameTransform",
    "/vehicle/fix": "foxglove.LocationFix",
    "/log": "foxglove.Log",
}

# MAV_SEVERITY 0..7 (EMERGENCY..DEBUG) to foxglove.LogLevel (FATAL 5 .. DEBUG 1).
_LOG_LEVELS = (5, 5, 5, 4, 3, 2, 2, 1)
_ENU_FROM_NED = {"x": math.sqrt(0.5), "y": math.sqrt(0.5), "z": 0.0, "w": 0.0}
_UNIT_UPDATE_NS = 20_000_000  # unit frames at most 50 Hz: enough to watch, small files


@dataclass(frozen=True)
class UnitGeometry:
    """Where the four unit frames sit for display: arm length L and joint height h (metres).

    Display only (nothing is computed from it); the defaults are the project vehicle's.
    """

    arm_length_m: float = 0.35
    joint_height_m: float = 0.05


def _stamp(time_ns: int) -> dict[str, int]:
    return {"sec": time_ns // 1_000_000_000, "nsec": time_ns % 1_000_000_000}


def _quat(q: list[float] | tuple[float, ...]) -> dict[str, float]:
    w, x, y, z = q
    return {"x": x, "y": y, "z": z, "w": w}


def _vec(x: float, y: float, z: float) -> dict[str, float]:
    return {"x": x, "y": y, "z": z}


class FoxgloveBridge:
    """Turns MAVLink messages into (topic, Foxglove JSON dict) pairs."""

    def __init__(self, geometry: UnitGeometry | None = None) -> None:
        self.geometry = geometry or UnitGeometry()
        self._pos_ned_m = (0.0, 0.0, 0.0)
        self._last_units_ns = 0

    def convert(self, msg: Any, time_ns: int) -> Iterator[tuple[str, dict[str, Any]]]:
        """Zero or more Foxglove messages for one MAVLink message."""
        msg_id = msg.get_msgId()
        if msg_id == mavlink.MAVLINK_MSG_ID_LOCAL_POSITION_NED:
            self._pos_ned_m = (msg.x, msg.y, msg.z)
        elif msg_id == mavlink.MAVLINK_MSG_ID_ATTITUDE_QUATERNION:
            yield from self._pose(time_ns, (msg.q1, msg.q2, msg.q3, msg.q4))
        elif msg_id == mavlink.MAVLINK_MSG_ID_OCTO_CONTROL_STEP:
            if time_ns - self._last_units_ns >= _UNIT_UPDATE_NS:
                self._last_units_ns = time_ns
                yield from self._units(time_ns, msg.tilt)
        elif msg_id == mavlink.MAVLINK_MSG_ID_GLOBAL_POSITION_INT:
            yield "/vehicle/fix", self._fix(time_ns, msg)
        elif msg_id == mavlink.MAVLINK_MSG_ID_STATUSTEXT:
            yield "/log", self._log(time_ns, msg)

    def _pose(self, time_ns: int, q: tuple[float, ...]) -> Iterator[tuple[str, dict[str, Any]]]:
        stamp = _stamp(time_ns)
        position = _vec(*self._pos_ned_m)
        yield (
            "/vehicle/pose",
            {
                "timestamp": stamp,
                "frame_id": "local_ned",
                "pose": {"position": position, "orientation": _quat(q)},
            },
        )
        yield "/tf", _transform(stamp, "world", "local_ned", _vec(0, 0, 0), _ENU_FROM_NED)
        yield "/tf", _transform(stamp, "local_ned", "body", position, _quat(q))

    def _units(self, time_ns: int, tilt_rad: list[float]) -> Iterator[tuple[str, dict[str, Any]]]:
        stamp = _stamp(time_ns)
        length, height = self.geometry.arm_length_m, self.geometry.joint_height_m
        for index, tilt in enumerate(tilt_rad, start=1):
            # Unit i's arm points along [cos(πi/2), sin(πi/2), 0]; it tilts right-handed about it.
            angle = math.pi / 2.0 * index
            ax, ay = round(math.cos(angle), 12), round(math.sin(angle), 12)
            half = tilt / 2.0
            rotation = {
                "x": ax * math.sin(half),
                "y": ay * math.sin(half),
                "z": 0.0,
                "w": math.cos(half),
            }
            translation = _vec(length * ax, length * ay, height)
            yield "/tf", _transform(stamp, "body", f"unit_{index}", translation, rotation)

    def _fix(self, time_ns: int, msg: Any) -> dict[str, Any]:
        return {
            "timestamp": _stamp(time_ns),
            "frame_id": "body",
            "latitude": msg.lat / 1e7,
            "longitude": msg.lon / 1e7,
            "altitude": msg.alt / 1000.0,
            "position_covariance": [0.0] * 9,
            "position_covariance_type": 0,
        }

    def _log(self, time_ns: int, msg: Any) -> dict[str, Any]:
        severity = min(max(int(msg.severity), 0), 7)
        return {
            "timestamp": _stamp(time_ns),
            "level": _LOG_LEVELS[severity],
            "message": str(msg.text),
            "name": f"system {msg.get_srcSystem()} component {msg.get_srcComponent()}",
            "file": "",
            "line": 0,
        }


def _transform(
    stamp: dict[str, int],
    parent: str,
    child: str,
    translation: dict[str, float],
    rotation: dict[str, float],
) -> dict[str, Any]:
    return {
        "timestamp": stamp,
        "parent_frame_id": parent,
        "child_frame_id": child,
        "translation": translation,
        "rotation": rotation,
    }
