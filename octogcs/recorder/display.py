"""Plot-ready display topics: attitude against its setpoint in degrees, units in kgf and degrees.

What the TUI shows, for Foxglove's plots (degrees and kgf are the edge's units): from each
OCTO_CONTROL_STEP, and the per-motor cap from the MOT_CAP_KGF parameter when it is known.
"""

from __future__ import annotations

import json
import math
from typing import Any

from ..vehicle import KGF_N
from ..vehicle._rotation import quat_to_euler
from .schemas import TIME_SCHEMA as _TIME

__all__ = ["ATTITUDE_TOPIC", "DISPLAY_SCHEMAS", "UNITS_TOPIC", "attitude", "units"]

ATTITUDE_TOPIC = "/vehicle/attitude"
UNITS_TOPIC = "/vehicle/units"
_NUMBER = {"type": ["number", "null"]}
_ANGLES = ("roll", "pitch", "yaw")
_ATTITUDE = {
    "title": "octogcs.Attitude",
    "description": "Estimated attitude and its setpoint, Euler ZYX, degrees (OCTO_CONTROL_STEP)",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        **{f"{axis}_deg": _NUMBER for axis in _ANGLES},
        **{f"{axis}_sp_deg": _NUMBER for axis in _ANGLES},
    },
    "required": ["timestamp", *(f"{a}_deg" for a in _ANGLES), *(f"{a}_sp_deg" for a in _ANGLES)],
}
_UNIT_FIELDS = {
    "thrust_kgf": "measured: the sum of its two rotors",
    "thrust_sp_kgf": "allocated T_i",
    "tilt_deg": "measured tilt about its arm",
    "tilt_sp_deg": "allocated tilt α_i",
}
_UNITS = {
    "title": "octogcs.Units",
    "description": "The four units (OCTO_CONTROL_STEP) and their limit, twice MOT_CAP_KGF",
    "type": "object",
    "properties": {
        "timestamp": _TIME,
        "limit_kgf": {**_NUMBER, "description": "null until the parameter is known"},
        "units": {
            "type": "array",
            "minItems": 4,
            "maxItems": 4,
            "items": {
                "type": "object",
                "properties": {
                    name: {**_NUMBER, "description": text} for name, text in _UNIT_FIELDS.items()
                },
                "required": list(_UNIT_FIELDS),
            },
        },
    },
    "required": ["timestamp", "limit_kgf", "units"],
}
DISPLAY_SCHEMAS = {
    schema["title"]: json.dumps(schema, separators=(",", ":")).encode()
    for schema in (_ATTITUDE, _UNITS)
}


def attitude(stamp: dict[str, int], step: Any) -> dict[str, Any]:
    """`/vehicle/attitude` from one OCTO_CONTROL_STEP."""
    message: dict[str, Any] = {"timestamp": stamp}
    for suffix, q in (("deg", step.q), ("sp_deg", step.q_sp)):
        for axis, angle_rad in zip(_ANGLES, quat_to_euler(q), strict=True):
            message[f"{axis}_{suffix}"] = math.degrees(angle_rad)
    return message


def units(stamp: dict[str, int], step: Any, motor_cap_kgf: float | None) -> dict[str, Any]:
    """`/vehicle/units` from one OCTO_CONTROL_STEP and the per-motor cap, if known."""
    rotors_n = step.motor_thrust
    return {
        "timestamp": stamp,
        "limit_kgf": None if motor_cap_kgf is None else 2.0 * motor_cap_kgf,
        "units": [
            {
                "thrust_kgf": (rotors_n[2 * i] + rotors_n[2 * i + 1]) / KGF_N,
                "thrust_sp_kgf": step.thrust_sp[i] / KGF_N,
                "tilt_deg": math.degrees(step.tilt[i]),
                "tilt_sp_deg": math.degrees(step.tilt_sp[i]),
            }
            for i in range(4)
        ],
    }
