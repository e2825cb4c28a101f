"""The FC's parameter store and its wire encoding: name (<= 16 chars), type, default, range.

Each package declares its own parameters (`ParamSpec`, with when a change `Applies`); the table
that joins them in PARAM_VALUE order is `param_table`. Integers travel in PARAM_VALUE with
PX4's byte-wise encoding (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE).
"""

from __future__ import annotations

import enum
import math
import struct
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..link import mavlink

__all__ = [
    "INT32",
    "REAL32",
    "Applies",
    "ParamSpec",
    "ParamStore",
    "Validator",
    "decode_value",
    "encode_value",
]

REAL32 = mavlink.MAV_PARAM_TYPE_REAL32
INT32 = mavlink.MAV_PARAM_TYPE_INT32


class Applies(enum.Enum):
    """When a change takes effect, which decides whether it may be made armed."""

    DISARMED = "changes only disarmed; its owner reads it anew (the controller on arming)"
    LIVE = "read where it is used, at every use: may change in flight"
    AT_ONCE = "its owner switches to it as it is set, in flight too"


@dataclass(frozen=True)
class ParamSpec:
    """One parameter; `gain` is the (group, field, index) it sets in the vehicle's gains,
    `applies` when a change takes effect."""

    name: str
    type: int  # MAV_PARAM_TYPE_REAL32 or _INT32
    default: float
    min: float
    max: float
    unit: str
    description: str
    gain: tuple[str, str, int | None] | None = None
    applies: Applies = Applies.DISARMED

    def __post_init__(self) -> None:
        if len(self.name) > 16:
            raise ValueError(f"parameter name {self.name!r} is longer than 16 characters")


def encode_value(spec: ParamSpec, value: float) -> float:
    """The float PARAM_VALUE carries: REAL32 as is, INT32 byte-wise (PX4's encoding)."""
    if spec.type == INT32:
        result: float = struct.unpack("<f", struct.pack("<i", int(value)))[0]
        return result
    return float(value)


def decode_value(spec: ParamSpec, wire: float) -> float:
    """Inverse of encode_value."""
    if spec.type == INT32:
        return float(struct.unpack("<i", struct.pack("<f", wire))[0])
    # The shortest decimal that rounds to the same float32: a GCS's 1.4 stays 1.4, not 1.39999998.
    return float(str(np.float32(wire)))


Validator = Callable[[ParamSpec, float], str | None]


class ParamStore:
    """Values by name and index; a set is checked against range, type and `validate`."""

    def __init__(self, specs: list[ParamSpec], validate: Validator) -> None:
        self.specs = specs
        self.index = {spec.name: i for i, spec in enumerate(specs)}
        self.values = {spec.name: float(spec.default) for spec in specs}
        self.validate = validate
        self.generation = 0  # counts accepted changes: a reader rebuilds what depends on them

    def __getitem__(self, name: str) -> float:
        return self.values[name]

    def spec(self, name: str) -> ParamSpec | None:
        """The spec of a name (None when unknown)."""
        i = self.index.get(name)
        return None if i is None else self.specs[i]

    def set(self, name: str, wire_value: float, wire_type: int) -> str | None:
        """Apply a PARAM_SET; returns None when accepted, else why it was refused."""
        spec = self.spec(name)
        if spec is None:
            return f"unknown parameter {name}"
        if wire_type != spec.type:
            return f"{name} is {_type_name(spec.type)}, not {_type_name(wire_type)}"
        return self.assign(name, decode_value(spec, wire_value))

    def assign(self, name: str, value: float) -> str | None:
        """Set a value (a startup `--param`, or a decoded PARAM_SET); None when accepted, else
        why it was refused."""
        spec = self.spec(name)
        if spec is None:
            return f"unknown parameter {name}"
        if spec.type == INT32 and value != int(value):
            return f"{name} is an integer, not {value:g}"
        if not math.isfinite(value) or not spec.min <= value <= spec.max:
            return f"{name}={value:g} outside [{spec.min:g}, {spec.max:g}] {spec.unit}".rstrip()
        reason = self.validate(spec, value)
        if reason is None:
            self.values[name] = value
            self.generation += 1
        return reason


def _type_name(param_type: int) -> str:
    return {REAL32: "REAL32", INT32: "INT32"}.get(param_type, f"type {param_type}")
