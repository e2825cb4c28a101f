"""Control's parameters: the allocator (CA_METHOD, live), the motor cap, the control rate, the
feed-forward and mixer choices and the gains, defaulting to the vehicle file; `vehicle_from`
and `control_from` turn the current values back into what FlightCore is built from."""

from __future__ import annotations

import dataclasses
import math

from firmware_model import KGF_N, ROTOR_COUNT, ControlOptions, MixerPolicy, Vehicle

from ..params import INT32, REAL32, Applies, ParamSpec, ParamStore
from .allocators import ALLOCATOR_IDS, ALLOCATOR_NAMES, default_allocator

__all__ = [
    "control_assignments",
    "control_from",
    "control_params",
    "control_specs",
    "core_specs",
    "default_control",
    "gain_specs",
    "vehicle_from",
]

_AXES_XYZ = ("X", "Y", "Z")
_AXES_RPY = ("R", "P", "Y")


def core_specs(vehicle: Vehicle) -> list[ParamSpec]:
    """CA_METHOD (switched live), the motor cap and the control rate (rebuilt on arming)."""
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
            applies=Applies.AT_ONCE,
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
    ]


def control_specs() -> list[ParamSpec]:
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


def gain_specs(vehicle: Vehicle) -> list[ParamSpec]:
    """The position, attitude and unit gains of the vehicle file, one parameter per axis."""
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


def control_from(store: ParamStore) -> ControlOptions:
    """The feed-forward and mixer choices the store's AC_RATE_FF and UC_MIX_SAT make."""
    return ControlOptions(store["AC_RATE_FF"], MixerPolicy(int(store["UC_MIX_SAT"])))


def control_assignments(options: ControlOptions) -> list[tuple[str, float]]:
    """The AC_RATE_FF and UC_MIX_SAT values that fly `options` (as `--param`s)."""
    return [("AC_RATE_FF", options.rate_ff_gain), ("UC_MIX_SAT", float(options.mixer))]


def control_params() -> ParamStore:
    """A store of AC_RATE_FF and UC_MIX_SAT alone, at their defaults, for in-process runs."""
    return ParamStore(control_specs(), lambda _spec, _value: None)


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
