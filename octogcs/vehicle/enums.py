"""Readable names for dialect enum values (`NAV_TAKEOFF` for MAV_CMD 22)."""

from __future__ import annotations

from typing import Any

from ..dialect import mavlink

__all__ = ["enum_label", "enum_members"]


def enum_members(enum: str, prefix: str | None = None) -> dict[int, str]:
    """Every entry of `enum` (ENUM_END left out) by value, names without `prefix`."""
    strip = f"{enum}_" if prefix is None else prefix
    entries: dict[int, Any] = dict(mavlink.enums.get(enum, {}))
    return {
        value: str(entry.name).removeprefix(strip)
        for value, entry in sorted(entries.items())
        if not str(entry.name).endswith("_ENUM_END")
    }


def enum_label(enum: str, value: int, prefix: str | None = None) -> str:
    """The entry's name without `prefix` (default: the enum's name and `_`); else the number."""
    return enum_members(enum, prefix).get(value, str(value))
