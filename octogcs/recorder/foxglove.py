"""Foxglove well-known schemas (JSON) and the converters that fill them from MAVLink.

`/vehicle/pose` (PoseInFrame) and `/tf` (FrameTransform: ENU world → local NED → body FRD →
four units at their hinge angles) come from the attitude, position and unit tilts;
`/vehicle/fix` (LocationFix) from GLOBAL_POSITION_INT; `/log` (Log) from STATUSTEXT;
`/robot_description` (std_msgs/String, as Foxglove's URDF layer reads it) holds the URDF;
`/vehicle/attitude` and `/vehicle/units` are plot-ready (display.py).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from typing import Any

from ..dialect import mavlink
from ..model3d import BODY_FRAME, shipped_unit_joints
from . import display
from .schemas import TIME_SCHEMA as _TIME

__all__ = ["FOXGLOVE_SCHEMAS", "ROBOT_TOPIC", "TOPIC_SCHEMAS", "FoxgloveBridge"]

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
    "std_msgs/String": _object(
        "std_msgs/String", {"data": {"type": "string", "description": "the URDF (XML)"}}, ["data"]
    ),
    **display.DISPLAY_SCHEMAS,
}

ROBOT_TOPIC = "/robot_description"
"""Foxglove's 3D panel draws the URDF found on this topic, by name, with no set-up."""

TOPIC_SCHEMAS = {
    "/vehicle/pose": "foxglove.PoseInFrame",
    "/tf": "foxglove.FrameTransform",
    "/vehicle/fix": "foxglove.LocationFix",
    "/log": "foxglove.Log",
    ROBOT_TOPIC: "std_msgs/String",
    display.ATTITUDE_TOPIC: "octogcs.Attitude",
    display.UNITS_TOPIC: "octogcs.Units",
}

# MAV_SEVERITY 0..7 (EMERGENCY..DEBUG) to foxglove.LogLevel (FATAL 5 .. DEBUG 1).
_LOG_LEVELS = (5, 5, 5, 4, 3, 2, 2, 1)
_ENU_FROM_NED = {"x": math.sqrt(0.5), "y": math.sqrt(0.5), "z": 0.0, "w": 0.0}
_UNIT_UPDATE_NS = 20_000_000  # unit frames and plots at most 50 Hz: enough to watch, small files


def _stamp(time_ns: int) -> dict[str, int]:
    return {"sec": time_ns // 1_000_000_000, "nsec": time_ns % 1_000_000_000}


def _quat(q: list[float] | tuple[float, ...]) -> dict[str, float]:
    w, x, y, z = q
    return {"x": x, "y": y, "z": z, "w": w}


def _vec(x: float, y: float, z: float) -> dict[str, float]:
    return {"x": x, "y": y, "z": z}


class FoxgloveBridge:
    """Turns MAVLink messages into (topic, Foxglove JSON dict) pairs."""

    def __init__(self) -> None:
        self._joints = shipped_unit_joints()
        self._pos_ned_m = (0.0, 0.0, 0.0)
        self._last_units_ns = 0
        self._motor_cap_kgf: float | None = None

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
                yield display.ATTITUDE_TOPIC, display.attitude(_stamp(time_ns), msg)
                yield display.UNITS_TOPIC, display.units(_stamp(time_ns), msg, self._motor_cap_kgf)
        elif msg_id == mavlink.MAVLINK_MSG_ID_PARAM_VALUE:
            if msg.param_id == "MOT_CAP_KGF":
                self._motor_cap_kgf = float(msg.param_value)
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
        yield "/tf", _transform(stamp, "local_ned", BODY_FRAME, position, _quat(q))

    def _units(self, time_ns: int, tilt_rad: list[float]) -> Iterator[tuple[str, dict[str, Any]]]:
        """Each unit's frame at its hinge, turned by its measured tilt about the hinge axis."""
        stamp = _stamp(time_ns)
        for joint, tilt in zip(self._joints, tilt_rad, strict=True):
            ax, ay, az = joint.axis
            sin_half = math.sin(tilt / 2.0)
            rotation = {"x": ax * sin_half, "y": ay * sin_half, "z": az * sin_half}
            rotation["w"] = math.cos(tilt / 2.0)
            translation = _vec(*joint.origin_m)
            yield "/tf", _transform(stamp, BODY_FRAME, joint.frame, translation, rotation)

    def _fix(self, time_ns: int, msg: Any) -> dict[str, Any]:
        return {
            "timestamp": _stamp(time_ns),
            "frame_id": BODY_FRAME,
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
