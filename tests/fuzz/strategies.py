"""Hypothesis strategies for hostile MAVLink: messages with hostile values, and broken bytes."""

from __future__ import annotations

from typing import Any

from hypothesis import strategies as st

from sitl.link import mavlink

__all__ = [
    "COMMANDS",
    "GCS_MESSAGE_IDS",
    "broken_bytes",
    "gcs_message",
    "hostile_floats",
    "hostile_message",
]

M = mavlink
NAN, INF = float("nan"), float("inf")
_SPECIAL_FLOATS = [NAN, INF, -INF, 0.0, -0.0, 1.0, -1.0, 0.5, 21196.0, 1e30, -1e30, 3.4e38, 1e-45]
_INT_RANGES = {
    "uint8_t": (0, 0xFF),
    "int8_t": (-0x80, 0x7F),
    "uint16_t": (0, 0xFFFF),
    "int16_t": (-0x8000, 0x7FFF),
    "uint32_t": (0, 0xFFFFFFFF),
    "int32_t": (-0x80000000, 0x7FFFFFFF),
    "uint64_t": (0, 0xFFFFFFFFFFFFFFFF),
    "int64_t": (-0x8000000000000000, 0x7FFFFFFFFFFFFFFF),
}
GCS_MESSAGE_IDS = (
    M.MAVLINK_MSG_ID_HEARTBEAT,
    M.MAVLINK_MSG_ID_PARAM_REQUEST_LIST,
    M.MAVLINK_MSG_ID_PARAM_REQUEST_READ,
    M.MAVLINK_MSG_ID_PARAM_SET,
    M.MAVLINK_MSG_ID_COMMAND_LONG,
    M.MAVLINK_MSG_ID_COMMAND_INT,
    M.MAVLINK_MSG_ID_SET_MODE,
    M.MAVLINK_MSG_ID_MISSION_REQUEST_LIST,
    M.MAVLINK_MSG_ID_MISSION_COUNT,
    M.MAVLINK_MSG_ID_MISSION_CLEAR_ALL,
    M.MAVLINK_MSG_ID_TIMESYNC,
    M.MAVLINK_MSG_ID_PING,
    M.MAVLINK_MSG_ID_SET_ATTITUDE_TARGET,
    M.MAVLINK_MSG_ID_SET_POSITION_TARGET_LOCAL_NED,
    M.MAVLINK_MSG_ID_FILE_TRANSFER_PROTOCOL,
)
"""Every message id the FC's GcsHandler dispatches."""

COMMANDS = (
    M.MAV_CMD_COMPONENT_ARM_DISARM,
    M.MAV_CMD_NAV_TAKEOFF,
    M.MAV_CMD_NAV_LAND,
    M.MAV_CMD_DO_SET_MODE,
    M.MAV_CMD_REQUEST_MESSAGE,
    M.MAV_CMD_SET_MESSAGE_INTERVAL,
    M.MAV_CMD_GET_MESSAGE_INTERVAL,
    M.MAV_CMD_USER_1,
    M.MAV_CMD_INJECT_FAILURE,
    M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES,
    M.MAV_CMD_GET_HOME_POSITION,
)
"""Every command the FC handles."""

_PARAM_NAMES = [b"MOT_CAP_KGF", b"CA_METHOD", b"CTRL_RATE_HZ", b"MPC_TKO_SPEED", b"AC_ATT_P_R"]


def hostile_floats() -> st.SearchStrategy[float]:
    """float32 values, the edges (NaN, ±inf, huge, tiny, negative) often."""
    return st.one_of(st.sampled_from(_SPECIAL_FLOATS), st.floats(width=32))


def _ints(lo: int, hi: int) -> st.SearchStrategy[int]:
    edges = [v for v in (lo, hi, 0, 1, hi - 1, 255, 256) if lo <= v <= hi]
    return st.one_of(st.sampled_from(edges), st.integers(lo, hi))


def _field(name: str, kind: str, length: int) -> st.SearchStrategy[Any]:
    if kind == "char":
        named = st.sampled_from(_PARAM_NAMES) if name == "param_id" else st.nothing()
        return st.one_of(named, st.binary(max_size=length))
    if name == "target_system":
        return st.sampled_from([0, 1, 1, 1, 2, 42, 255])  # mostly us, often someone else
    if name == "command":
        return st.one_of(st.sampled_from(COMMANDS), _ints(0, 0xFFFF))
    if name in ("mission_type", "coordinate_frame"):
        return st.one_of(st.sampled_from([0, 1, 2, 255]), _ints(0, 0xFF))
    if name == "tc1":
        return st.one_of(st.just(0), _ints(*_INT_RANGES["int64_t"]))
    scalar = hostile_floats() if kind in ("float", "double") else _ints(*_INT_RANGES[kind])
    return scalar if length == 0 else st.lists(scalar, min_size=length, max_size=length)


def hostile_message(msg_id: int) -> st.SearchStrategy[Any]:
    """A well-formed message of `msg_id` with hostile field values."""
    cls = M.mavlink_map[msg_id]
    lengths = dict(zip(cls.ordered_fieldnames, cls.array_lengths, strict=True))
    fields = [
        _field(name, kind, lengths[name])
        for name, kind in zip(cls.fieldnames, cls.fieldtypes, strict=True)
    ]
    return st.tuples(*fields).map(lambda values: cls(*values))


def gcs_message() -> st.SearchStrategy[Any]:
    """Any message the FC's GCS handler dispatches, with hostile values."""
    return st.one_of(*(hostile_message(msg_id) for msg_id in GCS_MESSAGE_IDS))


@st.composite
def broken_bytes(draw: st.DrawFn, frame: bytes) -> bytes:
    """`frame` broken one way: random bytes, truncated, bad CRC, unknown id, MAVLink 1, signed."""
    how = draw(
        st.sampled_from(["random", "truncated", "bad-crc", "unknown-id", "mavlink1", "signed"])
    )
    data = bytearray(frame)
    if how == "random":
        return draw(st.binary(min_size=1, max_size=300))
    if how == "truncated":
        return bytes(data[: draw(st.integers(1, len(data) - 1))])
    if how == "bad-crc":
        at = draw(st.integers(1, len(data) - 1))
        data[at] ^= draw(st.integers(1, 255))
        return bytes(data)
    if how == "unknown-id":
        data[7:10] = draw(st.sampled_from([b"\xff\xff\xff", b"\x39\x30\x00", b"\x00\x00\x01"]))
        return bytes(data)
    if how == "mavlink1":
        data[0] = 0xFE
        return bytes(data)
    data[2] |= 0x01  # "signed", with a signature of garbage
    return bytes(data) + draw(st.binary(min_size=13, max_size=13))
