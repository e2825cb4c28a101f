"""The vehicle file: every number of the airframe, rotors, limits, rates and gains, from TOML."""

from __future__ import annotations

import dataclasses
import hashlib
import math
import tomllib
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import FirmwareModelError

__all__ = [
    "KGF_N",
    "AllocationParams",
    "AttitudeGains",
    "BodyParams",
    "GeometryParams",
    "LimitParams",
    "PositionGains",
    "RateParams",
    "RotorParams",
    "UnitGains",
    "UnitParams",
    "Vehicle",
    "VehicleFileError",
    "default_vehicle_path",
    "parse_vehicle",
]

KGF_N = 9.80665
"""Newtons per kilogram-force (definition of the unit, not a vehicle number)."""

Vec3 = tuple[float, float, float]


class VehicleFileError(FirmwareModelError, ValueError):
    """A vehicle file that cannot be read or has a missing, unknown or out-of-range value."""


@dataclass(frozen=True)
class BodyParams:
    """Rigid-body mass properties (eqs. 4–5)."""

    mass_kg: float
    inertia_kgm2: Vec3
    gravity_mps2: float


@dataclass(frozen=True)
class GeometryParams:
    """Arm length L, joint height h (eq. 6) and lever half-length l (eq. 3); the CoG's offset
    from the joints' centre is zero unless a file sets it (a perturbed plant does)."""

    arm_length_m: float
    joint_height_m: float
    lever_half_length_m: float
    cog_offset_m: Vec3 = (0.0, 0.0, 0.0)  # body FRD; every r_i moves by −this


@dataclass(frozen=True)
class UnitParams:
    """One propulsion unit about its hinge: inertia J_a (eq. 1) and viscous friction."""

    hinge_inertia_kgm2: float
    hinge_friction_nms: float


@dataclass(frozen=True)
class RotorParams:
    """Rotor thrust/drag coefficients, speed lag, spin pattern and manufacturing spread."""

    max_thrust_kgf: float
    thrust_coefficient_n_s2: float
    drag_coefficient_nm_s2: float
    time_constant_s: float
    spin: tuple[float, ...]
    spread_frac: float

    @property
    def max_thrust_n(self) -> float:
        """Per-motor design thrust limit in newtons."""
        return self.max_thrust_kgf * KGF_N

    @property
    def max_speed_rps(self) -> float:
        """Rotor speed Ω_max at full throttle, from t_max = k_T Ω_max²."""
        return math.sqrt(self.max_thrust_n / self.thrust_coefficient_n_s2)


@dataclass(frozen=True)
class LimitParams:
    """FC-side limits; the per-motor cap may be below the design limit (paper §6.2)."""

    motor_thrust_cap_kgf: float


@dataclass(frozen=True)
class RateParams:
    """Physics integration rate and FC loop rate."""

    physics_hz: float
    control_hz: float


@dataclass(frozen=True)
class AllocationParams:
    """Settings of the optimising allocators: solve rate, bounds, weights, trust region."""

    slow_rate_hz: float
    nullspace_limit_n: float
    min_unit_thrust_kgf: float
    ns_tilt_limit_deg: float
    ns_thrust_margin_frac: float
    ns_tilt_weight: float
    ns_thrust_weight: float
    ns_slack_weight: float
    ns_nullspace_weight: float
    mm_trust_region_max_n: float
    mm_trust_region_min_n: float


@dataclass(frozen=True)
class PositionGains:
    """Position P and velocity PID of eq. 10, in acceleration units."""

    pos_kp: Vec3
    vel_kp: Vec3
    vel_ki: Vec3
    vel_kd: Vec3
    vel_i_limit_mps2: float


@dataclass(frozen=True)
class AttitudeGains:
    """SO(3) attitude P and body-rate PID of eq. 10, in angular-acceleration units."""

    att_kp: Vec3
    rate_kp: Vec3
    rate_ki: Vec3
    rate_kd: Vec3
    rate_i_limit_rps2: float


@dataclass(frozen=True)
class UnitGains:
    """Unit sub-controller: attitude P (eq. 15) and tilt-rate PID giving torque (eq. 16)."""

    att_kp: float
    rate_kp: float
    rate_ki: float
    rate_kd: float
    rate_i_limit_nm: float


@dataclass(frozen=True)
class Gains:
    """All controller gains."""

    position: PositionGains
    attitude: AttitudeGains
    unit: UnitGains


@dataclass(frozen=True)
class Vehicle:
    """A whole vehicle file, plus where it came from."""

    body: BodyParams
    geometry: GeometryParams
    unit: UnitParams
    rotor: RotorParams
    limits: LimitParams
    rates: RateParams
    allocation: AllocationParams
    gains: Gains
    source: str
    sha256: str

    @property
    def motor_limit_n(self) -> float:
        """The per-motor limit in force: the FC cap, never above the design limit."""
        return min(self.limits.motor_thrust_cap_kgf, self.rotor.max_thrust_kgf) * KGF_N

    @property
    def unit_limit_n(self) -> float:
        """Largest thrust one unit (two rotors) can give under the cap."""
        return 2.0 * self.motor_limit_n

    @property
    def design_unit_limit_n(self) -> float:
        """Largest thrust one unit can give at the rotors' design limit."""
        return 2.0 * self.rotor.max_thrust_n

    def with_motor_cap(self, cap_kgf: float) -> Vehicle:
        """The same vehicle with another FC per-motor cap (the paper's 1.4 kgf flight)."""
        if not 0.0 < cap_kgf <= self.rotor.max_thrust_kgf:
            raise VehicleFileError(
                f"motor cap {cap_kgf} kgf must be in (0, {self.rotor.max_thrust_kgf}] kgf"
            )
        return dataclasses.replace(self, limits=LimitParams(motor_thrust_cap_kgf=cap_kgf))


_POSITIVE = {
    "mass_kg",
    "gravity_mps2",
    "arm_length_m",
    "lever_half_length_m",
    "hinge_inertia_kgm2",
    "max_thrust_kgf",
    "thrust_coefficient_n_s2",
    "time_constant_s",
    "motor_thrust_cap_kgf",
    "physics_hz",
    "control_hz",
    "inertia_kgm2",
    "slow_rate_hz",
    "nullspace_limit_n",
    "ns_tilt_limit_deg",
    "mm_trust_region_max_n",
    "mm_trust_region_min_n",
}
_SIGNED = {"joint_height_m", "spin", "cog_offset_m"}
_T = typing.TypeVar("_T")


def default_vehicle_path() -> Path:
    """The shipped vehicle file."""
    return Path(__file__).with_name("vehicles") / "default.toml"


def parse_vehicle(raw: bytes, source: str) -> Vehicle:
    """Validate the bytes of a vehicle file; `source` names it in errors (reading is sitl's)."""
    file = Path(source)
    try:
        table = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise VehicleFileError(f"vehicle file {file} is not valid TOML: {exc}") from exc
    gains = _table(table, "gains", str(file))
    vehicle = Vehicle(
        body=_build(BodyParams, table, "body", file),
        geometry=_build(GeometryParams, table, "geometry", file),
        unit=_build(UnitParams, table, "unit", file),
        rotor=_build(RotorParams, table, "rotor", file),
        limits=_build(LimitParams, table, "limits", file),
        rates=_build(RateParams, table, "rates", file),
        allocation=_build(AllocationParams, table, "allocation", file),
        gains=Gains(
            position=_build(PositionGains, gains, "position", file, "gains."),
            attitude=_build(AttitudeGains, gains, "attitude", file, "gains."),
            unit=_build(UnitGains, gains, "unit", file, "gains."),
        ),
        source=str(file),
        sha256=hashlib.sha256(raw).hexdigest(),
    )
    sections = {"body", "geometry", "unit", "rotor", "limits", "rates", "allocation", "gains"}
    unknown = set(table) - sections
    if unknown:
        raise VehicleFileError(f"{file}: unknown section(s) {sorted(unknown)}")
    _check_consistency(vehicle, file)
    return vehicle


def _table(table: dict[str, Any], name: str, where: str) -> dict[str, Any]:
    value = table.get(name)
    if not isinstance(value, dict):
        raise VehicleFileError(f"{where}: missing section [{name}]")
    return value


def _build(cls: type[_T], table: dict[str, Any], name: str, file: Path, prefix: str = "") -> _T:
    section = _table(table, name, str(file))
    hints = typing.get_type_hints(cls)
    fields = dataclasses.fields(cls)  # type: ignore[arg-type]
    unknown = set(section) - {f.name for f in fields}
    if unknown:
        raise VehicleFileError(f"{file}: [{prefix}{name}] has unknown key(s) {sorted(unknown)}")
    values: dict[str, Any] = {}
    for field in fields:
        key = field.name
        if key not in section:
            if field.default is not dataclasses.MISSING:
                continue
            raise VehicleFileError(f"{file}: [{prefix}{name}] is missing {key}")
        where = f"{file}: [{prefix}{name}] {key}"
        values[key] = _coerce(section[key], hints[key], key, where)
    return cls(**values)


def _coerce(value: Any, hint: Any, key: str, where: str) -> Any:
    if hint is float:
        return _number(value, key, where)
    args = typing.get_args(hint)
    fixed_length = args[-1] is not Ellipsis
    if not isinstance(value, list) or (fixed_length and len(value) != len(args)):
        expected = f"a list of {len(args)} numbers" if fixed_length else "a list of numbers"
        raise VehicleFileError(f"{where} must be {expected}, got {value!r}")
    return tuple(_number(v, key, where) for v in value)


def _number(value: Any, key: str, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise VehicleFileError(f"{where} must be a number, got {value!r}")
    number = float(value)
    if not math.isfinite(number):
        raise VehicleFileError(f"{where} must be finite, got {value!r}")
    if key in _POSITIVE and number <= 0.0:
        raise VehicleFileError(f"{where} must be positive, got {value!r}")
    if key not in _SIGNED and number < 0.0:
        raise VehicleFileError(f"{where} must not be negative, got {value!r}")
    return number


def _check_consistency(vehicle: Vehicle, file: Path) -> None:
    spin = vehicle.rotor.spin
    if len(spin) != 8 or any(s not in (-1.0, 1.0) for s in spin):
        raise VehicleFileError(f"{file}: [rotor] spin must be eight values of +1 or -1")
    if vehicle.limits.motor_thrust_cap_kgf > vehicle.rotor.max_thrust_kgf:
        raise VehicleFileError(
            f"{file}: [limits] motor_thrust_cap_kgf {vehicle.limits.motor_thrust_cap_kgf} "
            f"exceeds the design limit {vehicle.rotor.max_thrust_kgf} kgf"
        )
    if vehicle.rates.physics_hz % vehicle.rates.control_hz != 0.0:
        raise VehicleFileError(f"{file}: [rates] physics_hz must be a whole multiple of control_hz")
    hover_share = vehicle.body.mass_kg * vehicle.body.gravity_mps2 / 8.0
    if hover_share >= vehicle.motor_limit_n:
        raise VehicleFileError(
            f"{file}: the vehicle cannot hover: {hover_share / KGF_N:.2f} kgf per motor "
            f"needed, {vehicle.motor_limit_n / KGF_N:.2f} kgf available"
        )
