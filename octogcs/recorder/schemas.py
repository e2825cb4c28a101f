"""JSON Schemas generated from pymavlink message definitions, and messages encoded to match."""

from __future__ import annotations

import json
import math
from functools import cache
from typing import Any

__all__ = [
    "HEADER_KEY",
    "TIME_SCHEMA",
    "json_bytes",
    "message_json",
    "message_schema",
    "publish_time_ns",
]

HEADER_KEY = "_header"
"""Each message's JSON also carries its MAVLink header (system, component, sequence)."""

TIME_SCHEMA = {
    "type": "object",
    "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999},
    },
    "required": ["sec", "nsec"],
}
"""A timestamp as Foxglove's schemas write it: whole seconds and nanoseconds."""

_INT_RANGES = {
    "int8_t": (-(2**7), 2**7 - 1),
    "uint8_t": (0, 2**8 - 1),
    "int16_t": (-(2**15), 2**15 - 1),
    "uint16_t": (0, 2**16 - 1),
    "int32_t": (-(2**31), 2**31 - 1),
    "uint32_t": (0, 2**32 - 1),
    "int64_t": (-(2**63), 2**63 - 1),
    "uint64_t": (0, 2**64 - 1),
}
_FLOATS = ("float", "double")
_HEADER_SCHEMA = {
    "type": "object",
    "description": "MAVLink header of the received frame",
    "properties": {
        "system_id": {"type": "integer", "minimum": 0, "maximum": 255},
        "component_id": {"type": "integer", "minimum": 0, "maximum": 255},
        "sequence": {"type": "integer", "minimum": 0, "maximum": 255},
    },
    "required": ["system_id", "component_id", "sequence"],
}


def _base_type(field_type: str) -> str:
    return field_type.split("_mavlink_version")[0]


def _scalar_schema(field_type: str) -> dict[str, Any]:
    if field_type in _FLOATS:
        return {"type": ["number", "null"]}  # NaN and ±inf are written as null
    low, high = _INT_RANGES[field_type]
    return {"type": "integer", "minimum": low, "maximum": high}


def _field_schema(msg_class: type, name: str, field_type: str, length: int) -> dict[str, Any]:
    notes = [f"MAVLink {field_type}{f'[{length}]' if length else ''}"]
    if unit := msg_class.fieldunits_by_name.get(name):  # type: ignore[attr-defined]
        notes.append(f"units: {unit}")
    if enum := msg_class.fieldenums_by_name.get(name):  # type: ignore[attr-defined]
        notes.append(f"enum: {enum}")
    if display := msg_class.fielddisplays_by_name.get(name):  # type: ignore[attr-defined]
        notes.append(f"display: {display}")
    description = "; ".join(notes)
    if field_type == "char":
        return {"type": "string", "maxLength": max(length, 1), "description": description}
    item = _scalar_schema(field_type)
    if length:
        return {
            "type": "array",
            "items": item,
            "minItems": length,
            "maxItems": length,
            "description": description,
        }
    return {**item, "description": description}


@cache
def message_schema(msg_class: type) -> bytes:
    """The JSON Schema (draft 2020-12) of one MAVLink message class, as bytes."""
    names: list[str] = msg_class.fieldnames  # type: ignore[attr-defined]
    types = dict(zip(names, msg_class.fieldtypes, strict=True))  # type: ignore[attr-defined]
    lengths = dict(
        zip(msg_class.ordered_fieldnames, msg_class.array_lengths, strict=True)  # type: ignore[attr-defined]
    )
    properties = {
        name: _field_schema(msg_class, name, _base_type(types[name]), lengths[name])
        for name in names
    }
    properties[HEADER_KEY] = _HEADER_SCHEMA
    schema = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": f"mavlink.{msg_class.msgname}",  # type: ignore[attr-defined]
        "description": f"MAVLink message {msg_class.msgname} (id {msg_class.id})",  # type: ignore[attr-defined]
        "type": "object",
        "properties": properties,
        "required": [*names, HEADER_KEY],
        "additionalProperties": False,
    }
    return json.dumps(schema, separators=(",", ":")).encode()


def _clean(value: Any) -> Any:
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, list | tuple):
        return [_clean(item) for item in value]
    if isinstance(value, dict):
        return {key: _clean(item) for key, item in value.items()}
    if isinstance(value, bytes | bytearray):
        return list(value)
    return value


def json_bytes(data: dict[str, Any]) -> bytes:
    """Compact, strict JSON: NaN and ±inf become null, bytes become lists of integers."""
    try:
        text = json.dumps(data, separators=(",", ":"), allow_nan=False)
    except (ValueError, TypeError):  # NaN, inf or bytes somewhere: the slow, careful path
        text = json.dumps(_clean(data), separators=(",", ":"), allow_nan=False)
    return text.encode()


def message_json(msg: Any) -> bytes:
    """The message's fields (names as in MAVLink) plus its header, as compact JSON."""
    fields = {name: getattr(msg, name) for name in msg.fieldnames}
    fields[HEADER_KEY] = {
        "system_id": msg.get_srcSystem(),
        "component_id": msg.get_srcComponent(),
        "sequence": msg.get_seq(),
    }
    return json_bytes(fields)


def publish_time_ns(msg: Any, log_time_ns: int) -> int:
    """From time_usec or time_boot_ms when the message has one, else the receive time."""
    fields = msg.fieldnames
    if "time_usec" in fields:
        return int(msg.time_usec) * 1000
    if "time_boot_ms" in fields:
        return int(msg.time_boot_ms) * 1_000_000
    return log_time_ns
