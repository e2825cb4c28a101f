"""Vehicle model: plain dataclasses fed by MAVLink messages, read by services and front ends."""

from .enums import enum_label, enum_members
from .model import KGF_N, MAV_RESULT_CANCELLED, PROFILE_COMMAND, VehicleModel
from .modes import PX4_MODES, custom_mode_of, mode_name
from .params import ParamEncoding, ParamValue, decode_param, encode_param
from .state import (
    AllocationState,
    AttitudeState,
    GlobalPosition,
    LogLine,
    PositionState,
    ProfileProgress,
    StatusState,
    VehicleSnapshot,
)
from .unit_trace import UnitTrace

__all__ = [
    "KGF_N",
    "MAV_RESULT_CANCELLED",
    "PROFILE_COMMAND",
    "PX4_MODES",
    "AllocationState",
    "AttitudeState",
    "GlobalPosition",
    "LogLine",
    "ParamEncoding",
    "ParamValue",
    "PositionState",
    "ProfileProgress",
    "StatusState",
    "UnitTrace",
    "VehicleModel",
    "VehicleSnapshot",
    "custom_mode_of",
    "decode_param",
    "encode_param",
    "enum_label",
    "enum_members",
    "mode_name",
]
