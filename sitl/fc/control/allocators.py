"""The allocator registry as the FC names it: CA_METHOD values from the dialect's OCTO_ALLOCATOR
enum, and the default (MN, until it exists the best one built)."""

from __future__ import annotations

from firmware_model import ALLOCATORS

from ...link import mavlink

__all__ = ["ALLOCATOR_IDS", "ALLOCATOR_NAMES", "default_allocator"]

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


def default_allocator() -> str:
    """The FC's default allocator: MN (DESIGN.md), until it exists the best registered one."""
    return next(ALLOCATOR_NAMES[i] for i in _PREFERENCE if ALLOCATOR_NAMES[i] in ALLOCATORS)
