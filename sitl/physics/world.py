"""The world file: sensor noise, wind, aerodynamics and actuator imperfections, from TOML.

A world is everything about a flight that is not the vehicle: `ideal` is the noise-free,
windless world of the first simulator; `calm` and `outdoor` add the facts of docs/physics.md
("Realistic world"). Every number lives in the file, with its source.
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import math
import tomllib
import typing
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from ..errors import SitlError
from ..shipped import shipped_or_path

__all__ = [
    "WORLD_NAMES",
    "ActuatorParams",
    "AeroParams",
    "BaroParams",
    "BatteryParams",
    "GpsParams",
    "ImuParams",
    "MagParams",
    "UnitSensorParams",
    "WindParams",
    "World",
    "WorldFileError",
    "ideal_world",
    "load_world",
    "world_path",
]

WORLD_NAMES = ("ideal", "calm", "outdoor")
"""The worlds shipped in sitl/physics/worlds/."""

Estimator = Literal["truth", "ekf"]
_ESTIMATORS = typing.get_args(Estimator)
_WORLDS_DIR = Path(__file__).with_name("worlds")


class WorldFileError(SitlError, ValueError):
    """A world file that cannot be read or has a missing, unknown or out-of-range value."""


@dataclass(frozen=True)
class ImuParams:
    """Body IMU: white noise by density, Gauss–Markov bias walk, seeded Gaussian turn-on bias."""

    gyro_noise_density_rps_rthz: float
    gyro_bias_walk_rps2_rthz: float
    gyro_bias_tau_s: float
    gyro_turn_on_bias_sigma_rps: float
    accel_noise_density_mps2_rthz: float
    accel_bias_walk_mps3_rthz: float
    accel_bias_tau_s: float
    accel_turn_on_bias_sigma_mps2: float


@dataclass(frozen=True)
class MagParams:
    """Magnetometer: the earth's field, white noise by density and a slow Gauss–Markov bias."""

    field_ned_gauss: tuple[float, float, float]
    noise_density_gauss_rthz: float
    bias_walk_gauss_ps_rthz: float
    bias_tau_s: float
    turn_on_bias_sigma_gauss: float


@dataclass(frozen=True)
class BaroParams:
    """Barometric height: white noise per sample plus a slow Gauss–Markov drift."""

    noise_m: float
    drift_walk_mps_rthz: float
    drift_tau_s: float


@dataclass(frozen=True)
class GpsParams:
    """GNSS fixes at `rate_hz`, `latency_s` old, with white and random-walk errors."""

    rate_hz: float
    latency_s: float
    horizontal_noise_m: float
    vertical_noise_m: float
    horizontal_walk_mps_rthz: float
    vertical_walk_mps_rthz: float
    walk_tau_s: float
    horizontal_vel_noise_mps: float
    vertical_vel_noise_mps: float


@dataclass(frozen=True)
class UnitSensorParams:
    """Each unit sub-controller's IMU: tilt (white + constant bias) and rate, both delayed."""

    tilt_noise_deg: float
    tilt_bias_sigma_deg: float
    latency_s: float
    gyro_noise_density_rps_rthz: float
    gyro_bias_walk_rps2_rthz: float
    gyro_bias_tau_s: float
    gyro_turn_on_bias_sigma_rps: float


@dataclass(frozen=True)
class WindParams:
    """Mean wind, Dryden turbulence (MIL-F-8785C low altitude) and 1-cosine gusts."""

    mean_speed_mps: float
    mean_from_deg: float  # the bearing it blows from, clockwise from north
    turbulence_w20_kt: float  # wind at 20 ft: 15 / 30 / 45 kt light / moderate / severe; 0: none
    frozen_field_min_speed_mps: float  # the speed carrying the frozen field when the mean is lower
    gust_amplitude_mps: float  # 0: no gusts
    gust_duration_s: float
    gust_mean_interval_s: float  # seeded exponential intervals between gust starts


@dataclass(frozen=True)
class AeroParams:
    """Drag on the air-relative velocity: per-rotor drag −k_rd Ω v⊥ and body drag ½ρC_dA|v|v."""

    air_density_kgpm3: float
    rotor_drag_n_per_radps_mps: float  # k_rd
    body_drag_area_m2: float  # C_d·A


@dataclass(frozen=True)
class ActuatorParams:
    """Motor lag up and down, thrust spread, thrust-map error and hinge Coulomb friction."""

    thrust_map_error_max_frac: float  # true k_T = the file's × (1 + e), e seeded uniform in ±max
    hinge_coulomb_friction_nm: float
    hinge_coulomb_smoothing_rps: float  # tanh(α̇/ε) regularises the sign for RK4
    time_constant_up_s: float | None = None  # None (key left out): the vehicle's time_constant_s
    time_constant_down_s: float | None = None
    spread_frac: float | None = None  # None: the vehicle's spread_frac


@dataclass(frozen=True)
class BatteryParams:
    """The LiPo pack and what draws on it: cells in series, capacity (0: an ideal source that
    never drains), internal resistance, motor-and-ESC efficiency, the avionics' current."""

    cells: float  # a whole number of cells in series
    capacity_mah: float  # 0: ideal, the voltage stays at the initial charge's
    internal_resistance_ohm: float  # the whole pack's, wiring and connectors included
    drive_efficiency_frac: float  # shaft power / electrical power of motor and ESC, in (0, 1]
    avionics_current_a: float  # FC, receivers, sensors: drawn armed or not
    initial_charge_frac: float  # state of charge at the start of a run, in (0, 1]


@dataclass(frozen=True)
class World:
    """Everything about a flight that is not the vehicle; `estimator` is the FC's EKF_TYPE."""

    name: str
    source: str
    sha256: str
    estimator: Estimator
    imu: ImuParams
    mag: MagParams
    baro: BaroParams
    gps: GpsParams
    unit_sensor: UnitSensorParams
    wind: WindParams
    aero: AeroParams
    actuators: ActuatorParams
    battery: BatteryParams
    fc_params: dict[str, float] = dataclasses.field(default_factory=dict)
    """FC parameters an operator would set for this world's sensors ([fc_params]), e.g. an RTK
    receiver's EKF2_GPS_P_NOISE; the FC checks them at startup."""


_SECTIONS: dict[str, type[Any]] = {
    "imu": ImuParams,
    "mag": MagParams,
    "baro": BaroParams,
    "gps": GpsParams,
    "unit_sensor": UnitSensorParams,
    "wind": WindParams,
    "aero": AeroParams,
    "actuators": ActuatorParams,
    "battery": BatteryParams,
}
_POSITIVE = {
    "gyro_bias_tau_s",
    "accel_bias_tau_s",
    "bias_tau_s",
    "drift_tau_s",
    "rate_hz",
    "walk_tau_s",
    "frozen_field_min_speed_mps",
    "gust_duration_s",
    "gust_mean_interval_s",
    "air_density_kgpm3",
    "hinge_coulomb_smoothing_rps",
    "time_constant_up_s",
    "time_constant_down_s",
}
_BELOW_ONE = {"thrust_map_error_max_frac", "spread_frac"}
_FRACTION = {"drive_efficiency_frac", "initial_charge_frac"}
_WHOLE_POSITIVE = {"cells"}
_SIGNED = {"field_ned_gauss"}


def world_path(name_or_path: str) -> Path:
    """A bare name is a shipped world (sitl/physics/worlds/NAME.toml); anything else a path."""
    return shipped_or_path(name_or_path, _WORLDS_DIR)


def load_world(name_or_path: str) -> World:
    """Read and validate a world file; every problem is a one-line WorldFileError."""
    file = world_path(name_or_path)
    try:
        raw = file.read_bytes()
    except OSError as exc:
        shipped = ", ".join(WORLD_NAMES)
        raise WorldFileError(
            f"cannot read world file {file}: {exc.strerror} (shipped worlds: {shipped})"
        ) from exc
    try:
        table = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise WorldFileError(f"world file {file} is not valid TOML: {exc}") from exc
    unknown = set(table) - set(_SECTIONS) - {"estimator", "fc_params"}
    if unknown:
        raise WorldFileError(f"{file}: unknown key(s) or section(s) {sorted(unknown)}")
    estimator = table.get("estimator")
    if estimator not in _ESTIMATORS:
        raise WorldFileError(f"{file}: estimator must be one of {_ESTIMATORS}, got {estimator!r}")
    estimator = typing.cast(Estimator, estimator)
    sections = {name: _build(cls, table, name, file) for name, cls in _SECTIONS.items()}
    world = World(
        name=file.stem,
        source=str(file),
        sha256=hashlib.sha256(raw).hexdigest(),
        estimator=estimator,
        **sections,
        fc_params=_fc_params(table.get("fc_params", {}), file),
    )
    if world.wind.mean_from_deg >= 360.0:
        raise WorldFileError(f"{file}: [wind] mean_from_deg must be below 360")
    return world


@functools.cache
def ideal_world() -> World:
    """The shipped `ideal` world, read once: the default of the physics and its server."""
    return load_world("ideal")


def _fc_params(section: Any, file: Path) -> dict[str, float]:
    """[fc_params]: parameter names (as the FC spells them) and numbers."""
    if not isinstance(section, dict):
        raise WorldFileError(f"{file}: [fc_params] must be a table of NAME = number")
    params: dict[str, float] = {}
    for name, value in section.items():
        if not (name.isupper() and len(name) <= 16):
            raise WorldFileError(f"{file}: [fc_params] {name!r} is not an FC parameter name")
        params[name] = _number(value, name, f"{file}: [fc_params] {name}")
    return params


def _build(cls: type[Any], table: dict[str, Any], name: str, file: Path) -> Any:
    section = table.get(name)
    if not isinstance(section, dict):
        raise WorldFileError(f"{file}: missing section [{name}]")
    fields = dataclasses.fields(cls)
    hints = typing.get_type_hints(cls)
    unknown = set(section) - {f.name for f in fields}
    if unknown:
        raise WorldFileError(f"{file}: [{name}] has unknown key(s) {sorted(unknown)}")
    values: dict[str, Any] = {}
    for field in fields:
        if field.name not in section:
            if field.default is dataclasses.MISSING:
                raise WorldFileError(f"{file}: [{name}] is missing {field.name}")
            continue
        where = f"{file}: [{name}] {field.name}"
        value = section[field.name]
        if typing.get_origin(hints[field.name]) is tuple:
            if not isinstance(value, list) or len(value) != 3:
                raise WorldFileError(f"{where} must be a list of 3 numbers, got {value!r}")
            values[field.name] = tuple(_number(v, field.name, where) for v in value)
        else:
            values[field.name] = _number(value, field.name, where)
    return cls(**values)


def _number(value: Any, key: str, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise WorldFileError(f"{where} must be a number, got {value!r}")
    number = float(value)
    allowed, rule = _rule(key)
    if not (math.isfinite(number) and allowed(number)):
        raise WorldFileError(f"{where} must be {rule}, got {value!r}")
    return number


def _rule(key: str) -> tuple[Callable[[float], bool], str]:
    """The range a key's value must lie in, and how to say it."""
    if key in _SIGNED:
        return (lambda _: True), "finite"
    if key in _POSITIVE:
        return (lambda v: v > 0.0), "positive and finite"
    if key in _BELOW_ONE:
        return (lambda v: 0.0 <= v < 1.0), "in [0, 1)"
    if key in _FRACTION:
        return (lambda v: 0.0 < v <= 1.0), "in (0, 1]"
    if key in _WHOLE_POSITIVE:
        return (lambda v: v >= 1.0 and v == math.floor(v)), "a whole number >= 1"
    return (lambda v: v >= 0.0), "finite and not negative"
