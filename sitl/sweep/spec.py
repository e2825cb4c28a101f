"""The sweep spec (TOML): which world, vehicle and mode, and the axes a campaign crosses."""

from __future__ import annotations

import hashlib
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from firmware_model import ALLOCATORS

from ..errors import SitlError
from ..runs.scenarios import SCENARIOS
from ..runs.seeded import CONTROLS
from ..shipped import shipped_or_path

__all__ = ["MODES", "SweepSpec", "SweepSpecError", "load_spec", "spec_path"]

MODES = ("inprocess", "mavlink")
"""How each flight runs: in the worker's own process, or through `octo physics` + `octo fc`."""
_SPECS_DIR = Path(__file__).parent.parent / "sweeps"
_TOP_KEYS = {"description", "mode", "world", "vehicle", "control", "duration_s", "axes"}
_AXES = {
    "allocators",
    "scenarios",
    "amplitude_deg",
    "seeds",
    "wind_mps",
    "mass_pct",
    "cog_offset_cm",
    "motor_spread_pct",
    "motor_cap_kgf",
}
_PLANT_AXES = ("wind_mps", "mass_pct", "cog_offset_cm", "motor_spread_pct")


class SweepSpecError(SitlError, ValueError):
    """A sweep spec that cannot be read or names a missing, unknown or out-of-range value."""

    exit_code = 2


@dataclass(frozen=True)
class SweepSpec:
    """A parsed spec: one value list per axis; `None` in a list keeps the scenario's or the
    world's own value (amplitude, wind, motor spread, motor cap)."""

    source: str
    sha256: str
    description: str
    mode: str
    world: str  # a shipped world's name or a path
    vehicle: str | None  # a path; None: the shipped vehicle
    control: str  # a CONTROLS name
    duration_s: float | None  # every flight cut (or stretched) to this; None: each scenario's
    allocators: tuple[str, ...]
    scenarios: tuple[str, ...]
    amplitude_deg: tuple[float | None, ...]
    seeds: tuple[int, ...]
    wind_mps: tuple[float | None, ...]
    mass_pct: tuple[float, ...]
    cog_offset_cm: tuple[tuple[float, float, float], ...]
    motor_spread_pct: tuple[float | None, ...]
    motor_cap_kgf: tuple[float | None, ...]


def spec_path(name_or_path: str) -> Path:
    """A bare name is a shipped spec (sitl/sweeps/NAME.toml); anything else a path."""
    return shipped_or_path(name_or_path, _SPECS_DIR)


def load_spec(name_or_path: str) -> SweepSpec:
    """Read and check a spec; every problem is a one-line SweepSpecError."""
    file = spec_path(name_or_path)
    try:
        raw = file.read_bytes()
    except OSError as exc:
        shipped = ", ".join(sorted(p.stem for p in _SPECS_DIR.glob("*.toml")))
        raise SweepSpecError(
            f"cannot read sweep spec {file}: {exc.strerror} (shipped specs: {shipped})"
        ) from exc
    try:
        table = tomllib.loads(raw.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise SweepSpecError(f"sweep spec {file} is not valid TOML: {exc}") from exc
    return _parse(table, str(file), hashlib.sha256(raw).hexdigest())


def _parse(table: dict[str, Any], where: str, sha256: str) -> SweepSpec:
    unknown = set(table) - _TOP_KEYS
    if unknown:
        raise SweepSpecError(f"{where}: unknown key(s) {sorted(unknown)}")
    axes = table.get("axes")
    if not isinstance(axes, dict):
        raise SweepSpecError(f"{where}: missing section [axes]")
    unknown = set(axes) - _AXES
    if unknown:
        raise SweepSpecError(f"{where}: [axes] has unknown key(s) {sorted(unknown)}")
    mode = _choice(table.get("mode", "inprocess"), MODES, f"{where}: mode")
    spec = SweepSpec(
        source=where,
        sha256=sha256,
        description=_text(table.get("description", ""), f"{where}: description"),
        mode=mode,
        world=_text(table.get("world", "ideal"), f"{where}: world"),
        vehicle=None if "vehicle" not in table else _text(table["vehicle"], f"{where}: vehicle"),
        control=_choice(table.get("control", "fc"), tuple(CONTROLS), f"{where}: control"),
        duration_s=_duration(table.get("duration_s"), f"{where}: duration_s"),
        allocators=_names(axes, "allocators", tuple(sorted(ALLOCATORS)), where),
        scenarios=_names(axes, "scenarios", tuple(SCENARIOS), where),
        amplitude_deg=_numbers(axes, "amplitude_deg", where, low=0.0, high=90.0),
        seeds=_seeds(axes.get("seeds", 1), f"{where}: [axes] seeds"),
        wind_mps=_numbers(axes, "wind_mps", where, low=0.0, high=30.0),
        mass_pct=_numbers(axes, "mass_pct", where, low=-50.0, high=100.0, default=0.0),
        cog_offset_cm=_vectors(axes, "cog_offset_cm", where),
        motor_spread_pct=_numbers(axes, "motor_spread_pct", where, low=0.0, high=20.0),
        motor_cap_kgf=_numbers(axes, "motor_cap_kgf", where, low=0.0, high=10.0),
    )
    if spec.amplitude_deg != (None,):
        flat = [s for s in spec.scenarios if SCENARIOS[s].profile is None]
        if flat:
            raise SweepSpecError(f"{where}: amplitude_deg needs profiled scenarios, not {flat}")
    if mode == "mavlink":
        nominal = ((None,), (0.0,), ((0.0, 0.0, 0.0),))
        varied = [a for a in _PLANT_AXES if getattr(spec, a) not in nominal]
        if varied:
            raise SweepSpecError(
                f"{where}: mode mavlink flies the vehicle and world files as they are; "
                f"{', '.join(varied)} need mode inprocess"
            )
    return spec


def _duration(value: Any, where: str) -> float | None:
    if value is None:
        return None
    duration_s = _number(value, where)
    if not 0.0 < duration_s <= 3600.0:
        raise SweepSpecError(f"{where} must be in (0, 3600] s, got {value!r}")
    return duration_s


def _text(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise SweepSpecError(f"{where} must be a string, got {value!r}")
    return value


def _choice(value: Any, known: tuple[str, ...], where: str) -> str:
    if value not in known:
        raise SweepSpecError(f"{where} must be one of {', '.join(known)}, got {value!r}")
    return str(value)


def _names(axes: dict[str, Any], key: str, known: tuple[str, ...], where: str) -> tuple[str, ...]:
    """A list of names, or "all"."""
    value = axes.get(key)
    if value == "all":
        return known
    if not isinstance(value, list) or not value:
        raise SweepSpecError(f'{where}: [axes] {key} must be "all" or a non-empty list of names')
    for name in value:
        _choice(name, known, f"{where}: [axes] {key}")
    return tuple(dict.fromkeys(value))


def _numbers(
    axes: dict[str, Any],
    key: str,
    where: str,
    low: float,
    high: float,
    default: float | None = None,
) -> tuple[Any, ...]:
    """A list of numbers, or a range {from, to, step} with both ends included; absent: the
    one `default`."""
    where = f"{where}: [axes] {key}"
    if key not in axes:
        return (default,)
    value = axes[key]
    values = _range(value, where) if isinstance(value, dict) else value
    if not isinstance(values, list) or not values:
        raise SweepSpecError(f"{where} must be a non-empty list or a {{from, to, step}} range")
    numbers = tuple(_number(v, where) for v in values)
    for number in numbers:
        if not low <= number <= high:
            raise SweepSpecError(f"{where}: {number:g} is outside [{low:g}, {high:g}]")
    if len(set(numbers)) != len(numbers):
        raise SweepSpecError(f"{where} repeats a value")
    return numbers


def _range(value: dict[str, Any], where: str) -> list[float]:
    if set(value) != {"from", "to", "step"}:
        raise SweepSpecError(f"{where}: a range needs exactly from, to and step")
    start, stop, step = (_number(value[k], where) for k in ("from", "to", "step"))
    if step <= 0.0 or stop < start:
        raise SweepSpecError(f"{where}: a range needs step > 0 and to >= from")
    count = math.floor((stop - start) / step + 1e-9) + 1
    return [round(start + i * step, 9) for i in range(count)]


def _number(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise SweepSpecError(f"{where}: {value!r} is not a finite number")
    return float(value)


def _seeds(value: Any, where: str) -> tuple[int, ...]:
    """A count N (seeds 0 … N−1), a list, or a range {from, to} with both ends included."""
    if isinstance(value, dict):
        if set(value) != {"from", "to"}:
            raise SweepSpecError(f"{where}: a seed range needs exactly from and to")
        value = list(range(_seed(value["from"], where), _seed(value["to"], where) + 1))
    elif not isinstance(value, list):
        count = _seed(value, where)
        if count < 1:
            raise SweepSpecError(f"{where}: a seed count must be at least 1")
        value = list(range(count))
    seeds = tuple(_seed(v, where) for v in value)
    if not seeds or len(set(seeds)) != len(seeds):
        raise SweepSpecError(f"{where} must be a count, a range or a list without repeats")
    return seeds


def _seed(value: Any, where: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise SweepSpecError(f"{where}: {value!r} is not a whole number >= 0")
    return value


def _vectors(axes: dict[str, Any], key: str, where: str) -> tuple[tuple[float, float, float], ...]:
    """A list of [x, y, z] offsets in body FRD."""
    where = f"{where}: [axes] {key}"
    value = axes.get(key, [[0.0, 0.0, 0.0]])
    if not isinstance(value, list) or not value:
        raise SweepSpecError(f"{where} must be a non-empty list of [x, y, z]")
    vectors = []
    for item in value:
        if not isinstance(item, list) or len(item) != 3:
            raise SweepSpecError(f"{where}: {item!r} is not [x, y, z]")
        x, y, z = (_number(v, where) for v in item)
        if math.hypot(x, y, z) > 10.0:
            raise SweepSpecError(f"{where}: {item!r} is more than 10 cm from the centre")
        vectors.append((x, y, z))
    return tuple(vectors)
