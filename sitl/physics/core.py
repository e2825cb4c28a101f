"""Which physics core integrates: the numba-compiled one, or the plain-Python reference.

The reference (model.py, sensors.py, hil.py) is the specification; the compiled core
(_compiled.py, _compiled_sensors.py, _compiled_hil.py) is tested equal to it. Without an
importable numba the reference runs, and says so once on stderr.
"""

from __future__ import annotations

import functools
import sys
from types import ModuleType

__all__ = [
    "PHYSICS_CORES",
    "compiled_hil_kernels",
    "compiled_kernels",
    "compiled_sensor_kernels",
    "resolve_core",
]

PHYSICS_CORES = ("compiled", "reference")
"""The `--physics-core` choices; `compiled` is the default."""


@functools.cache
def compiled_kernels() -> ModuleType | None:
    """The compiled core's module, or None (said once) when numba cannot be imported."""
    try:
        from . import _compiled
    except ImportError as error:
        print(
            f"octo: numba not importable ({error}); physics runs the plain-Python reference core",
            file=sys.stderr,
        )
        return None
    return _compiled


@functools.cache
def compiled_sensor_kernels() -> ModuleType | None:
    """The compiled sensors' module, or None when the compiled core is not importable."""
    if compiled_kernels() is None:
        return None
    from . import _compiled_sensors

    return _compiled_sensors


@functools.cache
def compiled_hil_kernels() -> ModuleType | None:
    """The compiled HIL framing's module, or None when the compiled core is not importable."""
    if compiled_kernels() is None:
        return None
    from . import _compiled_hil

    return _compiled_hil


def resolve_core(name: str | None = None) -> str:
    """The core that will run for a requested one (None: the default, compiled)."""
    if name is not None and name not in PHYSICS_CORES:
        raise ValueError(f"physics core must be one of {', '.join(PHYSICS_CORES)}, got {name!r}")
    if name == "reference":
        return "reference"
    return "compiled" if compiled_kernels() is not None else "reference"
