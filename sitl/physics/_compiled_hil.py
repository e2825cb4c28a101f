"""The lockstep's frame of HIL messages encoded in one numba call: hil.py's messages from a
frame's values, packed as the link's fast encoder packs them (MAVLink 2, unsigned, trailing
zeros cut, CRC with CRC_EXTRA).

The kernel repeats hil.py's field expressions one by one (the same libm calls, the same
round-half-even), so both give the same bytes (tests/sitl/test_hil_frame.py). A value the
reference could not encode (a non-finite state, a number out of its field's range) makes the
kernel give up (-1): the reference then runs, and fails as it always did.
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np
from numba import njit

from octogcs.dialect import mavlink

from ..geo import (
    EARTH_RADIUS_M,
    ISA_EXPONENT,
    ISA_K_PER_M,
    ISA_LAPSE_C_PER_M,
    ISA_SEA_LEVEL_C,
    SEA_LEVEL_HPA,
)
from .hil import CM_PER_M, GPS_DOP_CENTI, GPS_SATELLITES, INT16_MAX, UINT16_MAX
from .layout import (
    ACCEL,
    BARO,
    GPS_FIX,
    GPS_POS,
    GPS_VEL,
    GYRO,
    MAG,
    MOTOR_THRUST,
    SPECIFIC_FORCE,
    STATE,
    TILT,
    TIME,
    UNIT_GYRO,
    UNIT_RATE,
    WIND,
)

__all__ = ["BUFFER_BYTES", "MESSAGES", "Tables", "frame_constants", "pack_frame", "tables"]

MESSAGES = (
    mavlink.MAVLink_hil_state_quaternion_message,
    mavlink.MAVLink_octo_unit_state_message,
    mavlink.MAVLink_octo_unit_sensor_message,
    mavlink.MAVLink_hil_gps_message,
    mavlink.MAVLink_hil_sensor_message,
)
"""A frame's messages in the order they are sent (hil.py); the kernel's message numbers."""
_STATE_QUATERNION, _UNIT_STATE, _UNIT_SENSOR, _GPS, _SENSOR = range(len(MESSAGES))

# Field kinds: how a value is written (struct's format characters).
_KINDS = "QqIiHhBbfd"
_SIZES = (8, 8, 4, 4, 2, 2, 1, 1, 4, 8)
_LOW = (0.0, -(2.0**63), 0.0, -(2.0**31), 0.0, -(2.0**15), 0.0, -128.0)
# The 64-bit kinds' largest doubles below 2**64 and 2**63 (2**64 - 1 rounds up to 2**64).
_HIGH = (2.0**64 - 2048, 2.0**63 - 1024, 2.0**32 - 1, 2.0**31 - 1, 65535.0, 32767.0, 255.0, 127.0)
_FLOAT32, _FLOAT64 = 8, 9
_VALUE_COUNTS = (19, 30, 9, 15, 16)
"""What the kernel fills per message (arrays flattened): a field added to one of them in the
dialect must be added to the kernel too, or `tables` refuses to start."""
_MAX_VALUES = max(_VALUE_COUNTS)
_HEADER = 10
_CRC = 2
BUFFER_BYTES = sum(_HEADER + cls.unpacker.size + _CRC for cls in MESSAGES)
"""Enough for one frame's messages, each at its full length."""

Tables = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
"""Per message: wire slot → value index, wire slot kinds, slots' range, and (id, CRC_EXTRA)."""


def _wire(cls: Any) -> tuple[list[int], list[int]]:
    """The message's payload in wire order: for each slot, the index of its value among the
    constructor's arguments (arrays flattened) and its kind."""
    lengths = dict(zip(cls.ordered_fieldnames, cls.array_lengths, strict=True))
    start, at = {}, 0
    for name in cls.fieldnames:
        start[name], at = at, at + max(lengths[name], 1)
    kinds = [
        _KINDS.index(kind)
        for count, kind in re.findall(r"(\d*)([a-zA-Z])", cls.unpacker.format)
        for _ in range(int(count or 1))
    ]
    sources = [
        start[name] + i for name in cls.ordered_fieldnames for i in range(max(lengths[name], 1))
    ]
    if len(sources) != len(kinds):
        raise ValueError(f"{cls.msgname}: wire layout not understood")
    return sources, kinds


def tables() -> Tables:
    """The kernel's description of MESSAGES, from the dialect."""
    sources: list[int] = []
    kinds: list[int] = []
    bounds = [0]
    for cls, count in zip(MESSAGES, _VALUE_COUNTS, strict=True):
        message_sources, message_kinds = _wire(cls)
        if len(message_sources) != count:
            raise ValueError(
                f"{cls.msgname} has {len(message_sources)} values in the dialect, the HIL "
                f"kernel fills {count}: update sitl/physics/_compiled_hil.py"
            )
        sources += message_sources
        kinds += message_kinds
        bounds.append(len(sources))
    ids = [(cls.id, cls.crc_extra) for cls in MESSAGES]
    return (
        np.array(sources, dtype=np.int64),
        np.array(kinds, dtype=np.int64),
        np.array(bounds, dtype=np.int64),
        np.array(ids, dtype=np.int64),
    )


def frame_constants(
    lat_deg: float,
    lon_deg: float,
    alt_m: float,
    east_m_per_rad: float,
    milli_g_per_mps2: float,
    sensor_fields: int,
    with_truth: bool,
) -> np.ndarray:
    """What the kernel needs besides the frame: the origin (as GeoOrigin.to_global uses it),
    1000/g, HIL_SENSOR's fields_updated, whether the truth messages go."""
    return np.array(
        [lat_deg, lon_deg, alt_m, east_m_per_rad, milli_g_per_mps2, sensor_fields, with_truth],
        dtype=np.float64,
    )


@njit(cache=True)
def _rounded(value: float, low: float, high: float) -> float:
    """round(value) clipped to [low, high]; NaN for a non-finite value (round() raises)."""
    if not math.isfinite(value):
        return math.nan
    return max(low, min(high, np.rint(value)))


@njit(cache=True)
def _int16(value: float) -> float:
    return _rounded(value, -float(INT16_MAX), float(INT16_MAX))


@njit(cache=True)
def _state_quaternion(v: np.ndarray, c: np.ndarray, time_us: float, out: np.ndarray) -> None:
    """HIL_STATE_QUATERNION's arguments, as HilEncoder._truth."""
    north, east, down = v[STATE], v[STATE + 1], v[STATE + 2]
    vn, ve, vd = v[STATE + 3], v[STATE + 4], v[STATE + 5]
    out[0] = time_us
    out[1:8] = v[STATE + 6 : STATE + 13]
    out[8] = np.rint((c[0] + math.degrees(north / EARTH_RADIUS_M)) * 1e7)
    out[9] = np.rint((c[1] + math.degrees(east / c[3])) * 1e7)
    out[10] = np.rint((c[2] - down) * 1000.0)
    out[11] = _int16(vn * CM_PER_M)
    out[12] = _int16(ve * CM_PER_M)
    out[13] = _int16(vd * CM_PER_M)
    out[14] = 0.0
    out[15] = _rounded(math.sqrt(vn * vn + ve * ve) * CM_PER_M, -math.inf, float(UINT16_MAX))
    for axis in range(3):
        out[16 + axis] = _int16(v[SPECIFIC_FORCE + axis] * c[4])


@njit(cache=True)
def _unit_state(v: np.ndarray, time_us: float, out: np.ndarray) -> None:
    """OCTO_UNIT_STATE's arguments: tilts and their rates, unit rates, thrusts, p, v, wind."""
    out[0] = time_us
    out[1:9] = v[STATE + 13 : STATE + 21]
    out[9:13] = v[UNIT_RATE : UNIT_RATE + 4]
    out[13:21] = v[MOTOR_THRUST : MOTOR_THRUST + 8]
    out[21:27] = v[STATE : STATE + 6]
    out[27:30] = v[WIND : WIND + 3]


@njit(cache=True)
def _gps(v: np.ndarray, c: np.ndarray, time_us: float, out: np.ndarray) -> None:
    """HIL_GPS's arguments, as HilEncoder._gps."""
    vn, ve, vd = v[GPS_VEL], v[GPS_VEL + 1], v[GPS_VEL + 2]
    ground_speed = math.sqrt(vn * vn + ve * ve)
    out[0] = time_us
    out[1] = v[GPS_FIX]
    out[2] = np.rint((c[0] + math.degrees(v[GPS_POS] / EARTH_RADIUS_M)) * 1e7)
    out[3] = np.rint((c[1] + math.degrees(v[GPS_POS + 1] / c[3])) * 1e7)
    out[4] = np.rint((c[2] - v[GPS_POS + 2]) * 1000.0)
    out[5] = out[6] = GPS_DOP_CENTI
    out[7] = _rounded(ground_speed * CM_PER_M, -math.inf, float(UINT16_MAX))
    out[8] = _int16(vn * CM_PER_M)
    out[9] = _int16(ve * CM_PER_M)
    out[10] = _int16(vd * CM_PER_M)
    course = math.degrees(math.atan2(ve, vn)) % 360.0
    out[11] = np.rint(course * 100.0) % 36000.0 if ground_speed > 0.1 else float(UINT16_MAX)
    out[12] = GPS_SATELLITES
    out[13] = out[14] = 0.0


@njit(cache=True)
def _sensor(v: np.ndarray, c: np.ndarray, time_us: float, out: np.ndarray) -> bool:
    """HIL_SENSOR's arguments, as HilEncoder._sensor (geo.isa_pressure_hpa inlined); False
    above the ISA troposphere's formula, where the reference's power is complex."""
    pressure_alt = c[2] + v[BARO]
    out[0] = time_us
    out[1:4] = v[ACCEL : ACCEL + 3]
    out[4:7] = v[GYRO : GYRO + 3]
    out[7:10] = v[MAG : MAG + 3]
    base = 1.0 - ISA_K_PER_M * pressure_alt
    if base < 0.0:
        return False
    out[10] = SEA_LEVEL_HPA * base**ISA_EXPONENT
    out[11] = 0.0
    out[12] = pressure_alt
    out[13] = ISA_SEA_LEVEL_C - ISA_LAPSE_C_PER_M * pressure_alt
    out[14] = c[5]
    out[15] = 0.0
    return True


@njit(cache=True)
def _put(
    values: np.ndarray,
    kinds: np.ndarray,
    out: np.ndarray,
    at: int,
    one32: np.ndarray,
    one64: np.ndarray,
) -> int:
    """The values in wire order and kind, little-endian, from `at`; the end, or -1 if a value
    does not fit its kind (struct would raise). `one32`, `one64`: one-float scratch arrays."""
    for slot in range(values.size):
        value, kind = values[slot], kinds[slot]
        if kind == _FLOAT32:
            one32[0] = value
            if math.isinf(one32[0]) and not math.isinf(value):
                return -1
            raw = one32.view(np.uint8)
        elif kind == _FLOAT64:
            one64[0] = value
            raw = one64.view(np.uint8)
        else:
            if not (_LOW[kind] <= value <= _HIGH[kind]) or value != math.floor(value):
                return -1  # NaN included: round() of it raises in the reference
            whole = np.uint64(value) if value >= 2.0**63 else np.uint64(np.int64(value))
            for byte in range(_SIZES[kind]):
                out[at + byte] = np.uint8((whole >> np.uint64(8 * byte)) & np.uint64(0xFF))
            at += _SIZES[kind]
            continue
        out[at : at + raw.size] = raw
        at += raw.size
    return at


@njit(cache=True)
def _crc(data: np.ndarray, extra: int) -> int:
    """MAVLink's CRC-16/MCRF4XX of the bytes and then CRC_EXTRA."""
    crc = 0xFFFF
    for i in range(data.size + 1):
        byte = data[i] if i < data.size else extra
        tmp = (byte ^ crc) & 0xFF
        tmp = (tmp ^ (tmp << 4)) & 0xFF
        crc = ((crc >> 8) ^ (tmp << 8) ^ (tmp << 3) ^ (tmp >> 4)) & 0xFFFF
    return crc


@njit(cache=True)
def pack_frame(
    v: np.ndarray,
    constants: np.ndarray,
    sources: np.ndarray,
    kinds: np.ndarray,
    bounds: np.ndarray,
    ids: np.ndarray,
    seq: int,
    system_id: int,
    component_id: int,
    skip_before_sensor: int,
    out: np.ndarray,
) -> tuple[int, int, int]:
    """The frame's messages into `out`: (bytes, where HIL_SENSOR starts, messages), or
    (-1, 0, 0) when the reference must encode it. Sequence numbers run from `seq`, with
    `skip_before_sensor` left free before HIL_SENSOR (for a message the caller inserts)."""
    values = np.zeros(_MAX_VALUES)
    wire = np.zeros(_MAX_VALUES)
    one32 = np.empty(1, np.float32)
    one64 = np.empty(1, np.float64)
    time_us = np.rint(v[TIME] * 1e6)
    at = sensor_at = count = 0
    for message in range(len(bounds) - 1):
        if message <= _UNIT_STATE and constants[6] == 0.0:
            continue  # the truth messages (the first two), withheld
        if message == _GPS and v[GPS_FIX] == 0.0:
            continue
        if message == _STATE_QUATERNION:
            _state_quaternion(v, constants, time_us, values)
        elif message == _UNIT_STATE:
            _unit_state(v, time_us, values)
        elif message == _UNIT_SENSOR:
            values[0] = time_us
            values[1:5] = v[TILT : TILT + 4]
            values[5:9] = v[UNIT_GYRO : UNIT_GYRO + 4]
        elif message == _GPS:
            _gps(v, constants, time_us, values)
        else:
            if not _sensor(v, constants, time_us, values):
                return -1, 0, 0
            sensor_at = at
            count += skip_before_sensor
        first, last = bounds[message], bounds[message + 1]
        for slot in range(first, last):
            wire[slot - first] = values[sources[slot]]
        end = _put(wire[: last - first], kinds[first:last], out, at + _HEADER, one32, one64)
        if end < 0:
            return -1, 0, 0
        while end > at + _HEADER + 1 and out[end - 1] == 0:
            end -= 1  # MAVLink 2 cuts trailing zeros, keeping one byte
        msg_id = ids[message, 0]
        out[at] = 0xFD
        out[at + 1] = end - at - _HEADER
        out[at + 2] = out[at + 3] = 0
        out[at + 4] = (seq + count) % 256
        out[at + 5] = system_id
        out[at + 6] = component_id
        out[at + 7] = msg_id & 0xFF
        out[at + 8] = (msg_id >> 8) & 0xFF
        out[at + 9] = msg_id >> 16
        crc = _crc(out[at + 1 : end], ids[message, 1])
        out[end] = crc & 0xFF
        out[end + 1] = crc >> 8
        at = end + _CRC
        count += 1
    return at, sensor_at, count
