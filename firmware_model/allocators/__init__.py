"""Allocation methods behind one interface, chosen by name (one registry line each)."""

from __future__ import annotations

from ..effectiveness import Effectiveness
from ..vehicle import Vehicle
from .base import (
    ALL_HEALTHY,
    Allocation,
    AllocationFlags,
    AllocationInput,
    Allocator,
    Handover,
)
from .fd import ForceDecomposition
from .mm import MinMaxChangeLP, MinMaxLP
from .mmx import ExactMinMax
from .mn import NeuralMinMax
from .ns import NullspaceQP

__all__ = [
    "ALLOCATORS",
    "ALL_HEALTHY",
    "Allocation",
    "AllocationFlags",
    "AllocationInput",
    "Allocator",
    "ExactMinMax",
    "ForceDecomposition",
    "Handover",
    "MinMaxChangeLP",
    "MinMaxLP",
    "NeuralMinMax",
    "NullspaceQP",
    "make_allocator",
]

ALLOCATORS: dict[str, type[Allocator]] = {
    ForceDecomposition.name: ForceDecomposition,
    NullspaceQP.name: NullspaceQP,
    MinMaxLP.name: MinMaxLP,
    ExactMinMax.name: ExactMinMax,
    NeuralMinMax.name: NeuralMinMax,
    MinMaxChangeLP.name: MinMaxChangeLP,
}


def make_allocator(name: str, effectiveness: Effectiveness, vehicle: Vehicle) -> Allocator:
    """Instantiate the allocator registered under `name`."""
    try:
        cls = ALLOCATORS[name]
    except KeyError:
        known = ", ".join(sorted(ALLOCATORS))
        raise ValueError(f"unknown allocator {name!r}; available: {known}") from None
    return cls(effectiveness, vehicle)
