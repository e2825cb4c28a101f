"""The FC's parameter table: name (≤ 16 chars), type, default, min, max, unit, description.

Gains, the motor cap and the control rate default to the vehicle file; `vehicle_from` turns
the current values back into a Vehicle for FlightCore. Integers travel in PARAM_VALUE with
PX4's byte-wise encoding (MAV_PROTOCOL_CAPABILITY_PARAM_ENCODE_BYTEWISE).
"""

from __future__ import annotations

import dataclasses
import math
import struct
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from firmware_model import (
    ALLOCATORS,
    KGF_N,
    ROTOR_COUNT,
    ControlOptions,
    EstimatorParams,
    MixerPolicy,
    Vehicle,
)
from firmware_model.estimator.params import ESTIMATOR_PARAMETERS

from ..link import mavlink

__all__ = [
    "ALLOCATOR_IDS",
    "ALLOCATOR_NAMES",
    "EKF_TYPES",
    "GPS_REQUIRED_S",
    "ParamSpec",
    "ParamStore",
    "control_assignments",
    "control_from",
    "control_params",
    "decode_value",
    "default_allocator",
    "default_control",
    "encode_value",
    "param_table",
    "vehicle_from",
]

REAL32 = mavlink.MAV_PARAM_TYPE_REAL32
INT32 = mavlink.MAV_PARAM_TYPE_INT32
_ALLOCATOR_PREFIX = "OCTO_ALLOCATOR_"
ALLOCATOR_IDS: dict[str, int] = {
    entry.name.removeprefix(_ALLOCATOR_PREFIX).lower(): value
    for value, entry in sorted(mavlink.enums["OCTO_ALLOCATOR"].items())
    if not entry.name.endswith("_ENUM_END")
}
"""CA_METHOD value of each allocator name, from the dialect's OCTO_ALLOCATOR enum."""
ALLOCATOR_NAMES: dict[int, str] = {value: name for name, value in ALLOCATOR_IDS.items()}
"""The allocator name of each CA_METHOD value."""
_PREFERENCE = (
    mavlink.OCTO_ALLOCATOR_MN,
    mavlink.OCTO_ALLOCATOR_MMX,
    mavlink.OCTO_ALLOCATOR_MM,
    mavlink.OCTO_ALLOCATOR_NS,
    mavlink.OCTO_ALLOCATOR_FD,
)  # DESIGN.md: MN by default, else the best one built
EKF_TYPES: dict[str, int] = {"ekf": 1, "truth": 10}
"""EKF_TYPE values: the FC's own estimator, or the simulator's truth (10, as ArduPilot's
AHRS_EKF_TYPE for SITL)."""
GPS_REQUIRED_S = 10.0
"""EKF2_REQ_GPS_H's default: unbroken GPS aiding before home and arming (PX4's default)."""
_AXES_XYZ = ("X", "Y", "Z")
_AXES_RPY = ("R", "P", "Y")


@dataclass(frozen=True)
class ParamSpec:
    """One parameter; `gain` is the (group, field, index) it sets in the vehicle's gains."""

    name: str
    type: int  # MAV_PARAM_TYPE_REAL32 or _INT32
    default: float
    min: float
    max: float
    unit: str
    description: str
    gain: tuple[str, str, int | None] | None = None

    def __post_init__(self) -> None:
        if len(self.name) > 16:
            raise ValueError(f"parameter name {self.name!r} is longer than 16 characters")


def default_allocator() -> str:
    """The FC's default allocator: MN (DESIGN.md), until it exists the best registered one."""
    return next(ALLOCATOR_NAMES[i] for i in _PREFERENCE if ALLOCATOR_NAMES[i] in ALLOCATORS)


def _gain_specs(vehicle: Vehicle) -> list[ParamSpec]:
    gains = vehicle.gains
    specs: list[ParamSpec] = []
    layout = [
        ("position", "pos_kp", "PC_POS_P", _AXES_XYZ, "1/s", "position P"),
        ("position", "vel_kp", "PC_VEL_P", _AXES_XYZ, "1/s", "velocity P"),
        ("position", "vel_ki", "PC_VEL_I", _AXES_XYZ, "1/s^2", "velocity I"),
        ("position", "vel_kd", "PC_VEL_D", _AXES_XYZ, "", "velocity D"),
        ("position", "vel_i_limit_mps2", "PC_VEL_I_LIM", None, "m/s^2", "velocity I clamp"),
        ("attitude", "att_kp", "AC_ATT_P", _AXES_RPY, "1/s", "attitude P"),
        ("attitude", "rate_kp", "AC_RATE_P", _AXES_RPY, "1/s", "body-rate P"),
        ("attitude", "rate_ki", "AC_RATE_I", _AXES_RPY, "1/s^2", "body-rate I"),
        ("attitude", "rate_kd", "AC_RATE_D", _AXES_RPY, "", "body-rate D"),
        ("attitude", "rate_i_limit_rps2", "AC_RATE_I_LIM", None, "rad/s^2", "rate I clamp"),
        ("unit", "att_kp", "UC_ATT_P", None, "1/s", "unit tilt P (eq. 15)"),
        ("unit", "rate_kp", "UC_RATE_P", None, "N.m.s/rad", "unit tilt-rate P (eq. 16)"),
        ("unit", "rate_ki", "UC_RATE_I", None, "N.m/rad", "unit tilt-rate I (eq. 16)"),
        ("unit", "rate_kd", "UC_RATE_D", None, "N.m.s^2/rad", "unit tilt-rate D (eq. 16)"),
        ("unit", "rate_i_limit_nm", "UC_RATE_I_LIM", None, "N.m", "unit tilt-rate I clamp"),
    ]
    for group, field, name, axes, unit, what in layout:
        value = getattr(getattr(gains, group), field)
        for index, axis in enumerate(axes) if axes else [(None, "")]:
            default = float(value if index is None else value[index])
            specs.append(
                ParamSpec(
                    name=f"{name}_{axis}" if axis else name,
                    type=REAL32,
                    default=default,
                    min=0.0,
                    max=max(10.0 * default, 1.0),
                    unit=unit,
                    description=f"{what}{' ' + axis if axis else ''} (vehicle file gains.{group})",
                    gain=(group, field, index),
                )
            )
    return specs


def param_table(vehicle: Vehicle) -> list[ParamSpec]:
    """Every FC parameter, in PARAM_VALUE index order."""
    from .battery_params import battery_specs  # these build on ParamSpec, defined here
    from .nav_params import nav_specs

    hover_kgf = vehicle.body.mass_kg * vehicle.body.gravity_mps2 / ROTOR_COUNT / KGF_N
    control_hz = vehicle.rates.control_hz
    return [
        ParamSpec(
            "CA_METHOD",
            INT32,
            ALLOCATOR_IDS[default_allocator()],
            0,
            max(ALLOCATOR_IDS.values()),
            "",
            "allocator (OCTO_ALLOCATOR): "
            + ", ".join(f"{value} {name.upper()}" for value, name in ALLOCATOR_NAMES.items())
            + "; built ones only",
        ),
        ParamSpec(
            "MOT_CAP_KGF",
            REAL32,
            vehicle.limits.motor_thrust_cap_kgf,
            math.ceil(hover_kgf * 100.0) / 100.0,
            vehicle.rotor.max_thrust_kgf,
            "kgf",
            "per-motor thrust cap (min: hover share of one motor; max: design limit)",
        ),
        ParamSpec(
            "CTRL_RATE_HZ",
            INT32,
            control_hz,
            10,
            control_hz,
            "Hz",
            "control loop rate; must divide the simulator's sensor rate",
        ),
        ParamSpec("MIS_TAKEOFF_ALT", REAL32, 2.5, 0.5, 50.0, "m", "takeoff height above home"),
        ParamSpec("MPC_TKO_SPEED", REAL32, 1.0, 0.2, 3.0, "m/s", "takeoff climb rate"),
        ParamSpec("MPC_LAND_SPEED", REAL32, 0.7, 0.2, 2.0, "m/s", "landing descent rate"),
        ParamSpec(
            "COM_OF_LOSS_T",
            REAL32,
            0.5,
            0.1,
            60.0,
            "s",
            "offboard setpoint loss timeout (wall time): 0.5 s is the 2 Hz floor",
        ),
        ParamSpec(
            "COM_OBL_ACT",
            INT32,
            0,
            0,
            1,
            "",
            "offboard loss action: 0 hold, 1 hold then land after COM_FAIL_ACT_T",
        ),
        ParamSpec(
            "COM_DL_LOSS_T", REAL32, 10.0, 1.0, 300.0, "s", "GCS link loss timeout (wall time)"
        ),
        ParamSpec(
            "NAV_DLL_ACT",
            INT32,
            0,
            0,
            3,
            "",
            "GCS link loss action (PX4's): 0 none, 1 hold, 2 return (RTL), 3 hold then land",
        ),
        ParamSpec(
            "COM_FAIL_ACT_T",
            REAL32,
            5.0,
            0.0,
            25.0,
            "s",
            "failsafe landing delay (wall time): hold this long, then land (as PX4)",
        ),
        ParamSpec(
            "COM_SIM_LOSS_T",
            REAL32,
            2.0,  # a closed connection is seen at once; this is for a stalled simulator
            0.1,
            5.0,
            "s",
            "simulator silence timeout (wall time); then failsafe: disarm and wait",
        ),
        *nav_specs(),
        *battery_specs(),
        *_estimator_specs(),
        *_control_specs(),
        *_gain_specs(vehicle),
    ]


def _control_specs() -> list[ParamSpec]:
    """The control choices the paper leaves open (firmware_model.options); 0 is the paper's."""
    return [
        ParamSpec(
            "AC_RATE_FF",
            REAL32,
            1.0,  # a ramp otherwise lags by rate/K_R (2.3° on roll35): docs/vehicle.md
            0.0,
            1.0,
            "",
            "share of the profile's body rate fed forward to the rate loop (0: eq. 10, paper)",
        ),
        ParamSpec(
            "UC_MIX_SAT",
            INT32,
            MixerPolicy.TILT,  # clipping both rotors of a unit zeroes its hinge torque
            min(MixerPolicy),
            max(MixerPolicy),
            "",
            "unit mixer at the motor cap: 0 clip each rotor (paper), 1 tilt priority (keep "
            "t1-t2, move t1+t2)",
        ),
    ]


def _estimator_specs() -> list[ParamSpec]:
    """EKF_TYPE, the EKF2 readiness time, and every EKF2-style parameter of the estimator."""
    defaults = EstimatorParams()
    return [
        ParamSpec(
            "EKF_TYPE",
            INT32,
            EKF_TYPES["ekf"],
            min(EKF_TYPES.values()),
            max(EKF_TYPES.values()),
            "",
            "state estimate: " + ", ".join(f"{v} {n}" for n, v in EKF_TYPES.items()),
        ),
        ParamSpec(
            "EKF2_REQ_GPS_H",
            REAL32,
            GPS_REQUIRED_S,
            0.1,
            100.0,
            "s",
            "GPS must have been fused this long, unbroken, before home is set and arming allowed",
        ),
        *(
            ParamSpec(
                name,
                REAL32,
                float(getattr(defaults, spec.field)),
                spec.min_value,
                spec.max_value,
                "",
                spec.description,
            )
            for name, spec in ESTIMATOR_PARAMETERS.items()
        ),
    ]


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


def control_from(store: ParamStore) -> ControlOptions:
    """The feed-forward and mixer choices the store's AC_RATE_FF and UC_MIX_SAT make."""
    return ControlOptions(store["AC_RATE_FF"], MixerPolicy(int(store["UC_MIX_SAT"])))


def control_assignments(options: ControlOptions) -> list[tuple[str, float]]:
    """The AC_RATE_FF and UC_MIX_SAT values that fly `options` (as `--param`s)."""
    return [("AC_RATE_FF", options.rate_ff_gain), ("UC_MIX_SAT", float(options.mixer))]


def control_params() -> ParamStore:
    """A store of AC_RATE_FF and UC_MIX_SAT alone, at their defaults, for in-process runs."""
    return ParamStore(_control_specs(), lambda _spec, _value: None)


def default_control() -> ControlOptions:
    """What the FC flies with AC_RATE_FF and UC_MIX_SAT at their defaults."""
    return control_from(control_params())


def vehicle_from(base: Vehicle, store: ParamStore) -> Vehicle:
    """The vehicle with the store's gains, cap and control rate."""
    groups = {
        "position": base.gains.position,
        "attitude": base.gains.attitude,
        "unit": base.gains.unit,
    }
    updates: dict[str, dict[str, object]] = {name: {} for name in groups}
    for spec in store.specs:
        if spec.gain is None:
            continue
        group, field, index = spec.gain
        value = store[spec.name]
        if index is None:
            updates[group][field] = value
        else:
            current = updates[group].get(field, getattr(groups[group], field))
            as_list = list(current)  # type: ignore[call-overload]
            as_list[index] = value
            updates[group][field] = tuple(as_list)
    gains = dataclasses.replace(
        base.gains,
        **{name: dataclasses.replace(groups[name], **fields) for name, fields in updates.items()},
    )
    vehicle = dataclasses.replace(
        base,
        gains=gains,
        rates=dataclasses.replace(base.rates, control_hz=store["CTRL_RATE_HZ"]),
    )
    return vehicle.with_motor_cap(store["MOT_CAP_KGF"])
