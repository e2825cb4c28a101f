"""Parameter values on the wire: PARAM_VALUE's float holds integers byte-wise or cast."""

from __future__ import annotations

import enum
import struct
from dataclasses import dataclass

from ..dialect import mavlink

__all__ = ["ParamEncoding", "ParamValue", "decode_param", "encode_param"]

_INT_FORMATS = {
    mavlink.MAV_PARAM_TYPE_UINT8: "<B",
    mavlink.MAV_PARAM_TYPE_INT8: "<b",
    mavlink.MAV_PARAM_TYPE_UINT16: "<H",
    mavlink.MAV_PARAM_TYPE_INT16: "<h",
    mavlink.MAV_PARAM_TYPE_UINT32: "<I",
    mavlink.MAV_PARAM_TYPE_INT32: "<i",
}


class ParamEncoding(enum.Enum):
    """MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE (PX4) or _C_CAST (ArduPilot)."""

    BYTEWISE = "bytewise"
    C_CAST = "c_cast"


@dataclass(frozen=True)
class ParamValue:
    """One parameter as the vehicle reported it."""

    name: str
    value: float
    param_type: int
    index: int

    @property
    def is_integer(self) -> bool:
        """Whether the type is one of the integer types."""
        return self.param_type in _INT_FORMATS

    def text(self) -> str:
        """The value as a user reads it."""
        return str(int(self.value)) if self.is_integer else f"{self.value:.6g}"


def decode_param(wire: float, param_type: int, encoding: ParamEncoding) -> float:
    """The value a PARAM_VALUE float carries."""
    fmt = _INT_FORMATS.get(param_type)
    if fmt is None or encoding is ParamEncoding.C_CAST:
        return float(wire)
    raw = struct.pack("<f", wire)
    size = struct.calcsize(fmt)
    return float(struct.unpack(fmt, raw[:size])[0])


def encode_param(value: float, param_type: int, encoding: ParamEncoding) -> float:
    """The float to put in PARAM_SET for `value`."""
    fmt = _INT_FORMATS.get(param_type)
    if fmt is None:
        return float(value)
    if value != int(value):
        raise ValueError(f"{value:g} is not an integer")
    if encoding is ParamEncoding.C_CAST:
        return float(int(value))
    try:
        packed = struct.pack(fmt, int(value)).ljust(4, b"\0")
    except struct.error:
        raise ValueError(f"{int(value)} does not fit the parameter's integer type") from None
    result: float = struct.unpack("<f", packed)[0]
    return result
