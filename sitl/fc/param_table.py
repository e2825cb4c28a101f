"""Every FC parameter in one table, joined from the packages that own them in PARAM_VALUE
index order (a wire contract: a GCS caches by index), and the checks across packages."""

from __future__ import annotations

from firmware_model import ALLOCATORS, Vehicle

from .commander.battery_params import battery_specs
from .commander.params import failsafe_specs
from .control.allocators import ALLOCATOR_NAMES
from .control.params import control_specs, core_specs, gain_specs
from .estimation.params import EKF_TYPES, estimator_specs
from .navigator.params import nav_specs, takeoff_specs
from .params import ParamSpec, Validator

__all__ = ["param_table", "param_validator"]


def param_table(vehicle: Vehicle) -> list[ParamSpec]:
    """Every FC parameter, in PARAM_VALUE index order."""
    return [
        *core_specs(vehicle),
        *takeoff_specs(),
        *failsafe_specs(),
        *nav_specs(),
        *battery_specs(),
        *estimator_specs(),
        *control_specs(),
        *gain_specs(vehicle),
    ]


def param_validator(vehicle: Vehicle) -> Validator:
    """What a range alone cannot check: an allocator built in, a known EKF_TYPE, a
    COM_LOW_BAT_ACT PX4 uses, a control rate that divides the vehicle's."""
    control_hz = vehicle.rates.control_hz

    def validate(spec: ParamSpec, value: float) -> str | None:
        if spec.name == "CA_METHOD":
            name = ALLOCATOR_NAMES[int(value)]
            if name not in ALLOCATORS:
                return f"allocator {name} is not built into this FC yet"
        if spec.name == "EKF_TYPE" and value not in EKF_TYPES.values():
            return "EKF_TYPE must be " + " or ".join(f"{v} ({n})" for n, v in EKF_TYPES.items())
        if spec.name == "COM_LOW_BAT_ACT" and value == 1:
            return "COM_LOW_BAT_ACT 1 is not used (as in PX4): 0 warn, 2 land, 3 return"
        if spec.name == "CTRL_RATE_HZ" and control_hz % value:
            return f"CTRL_RATE_HZ must divide {control_hz:g} Hz"
        return None

    return validate
