"""PX4's custom-mode encoding (main << 16 | sub << 24), which the FC uses in its HEARTBEAT."""

from __future__ import annotations

__all__ = ["PX4_MODES", "custom_mode_of", "mode_name"]

PX4_MODES: dict[str, tuple[int, int]] = {
    "MANUAL": (1, 0),
    "ALTCTL": (2, 0),
    "POSCTL": (3, 0),
    "AUTO": (4, 0),
    "TAKEOFF": (4, 2),
    "LOITER": (4, 3),
    "MISSION": (4, 4),
    "RTL": (4, 5),
    "LAND": (4, 6),
    "ACRO": (5, 0),
    "OFFBOARD": (6, 0),
    "STABILIZED": (7, 0),
}
"""Mode name → (main mode, sub mode), as PX4 and MAVSDK number them."""

_BY_VALUE = {value: name for name, value in PX4_MODES.items()}


def mode_name(custom_mode: int) -> str:
    """The PX4 mode a HEARTBEAT.custom_mode names (`MODE main.sub` when unknown)."""
    main, sub = (custom_mode >> 16) & 0xFF, (custom_mode >> 24) & 0xFF
    return _BY_VALUE.get((main, sub), f"MODE {main}.{sub}")


def custom_mode_of(name: str) -> tuple[int, int]:
    """(main, sub) for DO_SET_MODE; a ValueError lists the known names."""
    try:
        return PX4_MODES[name.upper()]
    except KeyError:
        raise ValueError(f"unknown mode {name!r}; known: {', '.join(PX4_MODES)}") from None
