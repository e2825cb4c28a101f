"""The one allocator interface: u_d (and the measured unit state) in, unit thrust and tilt out."""

from __future__ import annotations

import enum
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..effectiveness import UNIT_COUNT, Effectiveness, peak_unit_thrust_n, unit_thrust_and_tilt
from ..rotation import Vec
from ..vehicle import Vehicle

__all__ = [
    "ALL_HEALTHY",
    "Allocation",
    "AllocationFlags",
    "AllocationInput",
    "Allocator",
    "Handover",
]

_MIN_DEFINED_THRUST_N = 1e-3
"""Below this unit thrust the tilt atan2(Fs, Fc) is undefined: the unit keeps its tilt."""


class AllocationFlags(enum.IntFlag):
    """Conditions an allocator reports; the FC forwards them to the ground station."""

    NONE = 0
    UNIT_SATURATED = 1  # some unit's thrust exceeds twice the per-motor limit
    INFEASIBLE = 2  # no allocation within the limits meets u_d; the best one was returned
    DEGENERATE = 4  # some unit's thrust ≈ 0: its tilt was held at the measured value
    FALLBACK = 8  # the allocator's own method failed or was rejected; a fallback answered
    NOT_CONVERGED = 16  # an iterative solver stopped before its tolerance
    INVALID_INPUT = 32  # u_d was not finite: the last finite u_d was used
    UNIT_OUT = 64  # a unit is shut down: the allocation spans the healthy units only


ALL_HEALTHY: tuple[bool, ...] = (True,) * UNIT_COUNT
_WRENCH_TOL = 1e-6
"""Relative residual ‖W F − u_d‖ / ‖u_d‖ above which the healthy units cannot meet u_d."""


@dataclass(frozen=True)
class AllocationInput:
    """What an allocator may read besides u_d: time, measured tilts, last unit thrusts, and
    which units may be used (a unit with a failed rotor cannot balance its hinge: it is out)."""

    time_s: float
    tilt_rad: Vec  # α_i measured by the unit sub-controllers
    thrust_n: Vec  # T_i last commanded (the linearisation point of eqs. 27–29)
    unit_limit_n: float  # largest thrust one unit can give: twice the per-motor limit
    unit_healthy: tuple[bool, ...] = ALL_HEALTHY  # False: the unit is shut down


@dataclass(frozen=True)
class Allocation:
    """An allocator's answer: F = W⁺u_d + N_W Z, and each unit's thrust T_i and tilt α_i."""

    F: Vec  # [Fs1, Fc1, …, Fs4, Fc4], N
    Z: Vec  # nullspace coordinates, N
    thrust_n: Vec  # T_i
    tilt_rad: Vec  # α_i
    flags: AllocationFlags


@dataclass(frozen=True)
class Handover:
    """What a method leaves its successor on a switch in flight, as PX4's control_allocator
    hands actuator_sp on: the last finite u_d and the last allocation made from it."""

    u_d: Vec  # [F_B; M_B], the last finite wrench the method was given
    allocation: Allocation


class Allocator(ABC):
    """Base of every allocation method: validates u_d and turns F into unit setpoints."""

    name: ClassVar[str]
    description: ClassVar[str]

    def __init__(self, effectiveness: Effectiveness, vehicle: Vehicle) -> None:
        self.eff = effectiveness
        self.vehicle = vehicle
        self.notice: str | None = None  # why the method cannot run as designed here, to say once
        self._last_u_d = np.zeros(6)
        self._last_allocation: Allocation | None = None
        self._healthy_pinv: dict[tuple[bool, ...], Vec] = {}

    def allocate(self, u_d: Vec, inp: AllocationInput) -> Allocation:
        """Share the wrench u_d = [F_B; M_B] out among the healthy units."""
        flags = AllocationFlags.NONE
        if all(map(math.isfinite, u_d.tolist())):  # plain floats: a fifth of numpy's cost
            self._last_u_d = np.array(u_d, dtype=float)
        else:
            flags |= AllocationFlags.INVALID_INPUT
        if inp.unit_healthy == ALL_HEALTHY:
            F, Z, solve_flags = self._solve(self._last_u_d, inp)
        else:
            F, Z, solve_flags = self._solve_units_out(self._last_u_d, inp)
        self._last_allocation = self._finish(F, Z, inp, flags | solve_flags)
        return self._last_allocation

    def reset(self) -> None:
        """Forget internal state (warm starts, slow-rate terms) before a new flight."""
        self._last_u_d = np.zeros(6)
        self._last_allocation = None

    def handover(self) -> Handover | None:
        """This method's last finite u_d and answer, for the method replacing it (None: it has
        not allocated since its last reset)."""
        if self._last_allocation is None:
            return None
        return Handover(self._last_u_d.copy(), self._last_allocation)

    def take_over(self, handover: Handover) -> None:
        """Start from the previous method's state: its last finite u_d stands in for a
        non-finite one. FD, MMX and MN keep nothing else between steps (MN's counters count its
        own calls); NS and MM seed their warm start from the previous allocation."""
        self._last_u_d = np.array(handover.u_d, dtype=float)

    def _solve_units_out(self, u_d: Vec, inp: AllocationInput) -> tuple[Vec, Vec, AllocationFlags]:
        """F = W_h⁺ u_d over the healthy units' columns of W, zero on the units that are out.

        With one unit out W_h is 6×6: if invertible, the allocation is unique and there is no
        nullspace left to optimise, so every method gives this answer. With more out, W_h⁺ is
        the least-squares best and u_d is not met (INFEASIBLE).
        """
        pinv = self._healthy_pinv.get(inp.unit_healthy)
        if pinv is None:
            columns = np.repeat(np.array(inp.unit_healthy, dtype=float), 2)
            pinv = np.linalg.pinv(self.eff.W * columns) * columns[:, None]
            self._healthy_pinv[inp.unit_healthy] = pinv
        F = pinv @ u_d
        flags = AllocationFlags.UNIT_OUT
        residual = float(np.linalg.norm(self.eff.W @ F - u_d))
        peak = float(peak_unit_thrust_n(F))
        if residual > _WRENCH_TOL * max(1.0, float(np.linalg.norm(u_d))):
            flags |= AllocationFlags.INFEASIBLE
        if peak > inp.unit_limit_n:
            flags |= AllocationFlags.INFEASIBLE
        return F, np.zeros(2), flags

    @abstractmethod
    def _solve(self, u_d: Vec, inp: AllocationInput) -> tuple[Vec, Vec, AllocationFlags]:
        """Return F, Z and any flags for a finite u_d."""

    def _finish(self, F: Vec, Z: Vec, inp: AllocationInput, flags: AllocationFlags) -> Allocation:
        thrust, tilt = unit_thrust_and_tilt(F)
        values = thrust.tolist()  # the tests on plain floats: each numpy call costs more here
        if any(t < _MIN_DEFINED_THRUST_N for t in values):
            undefined = thrust < _MIN_DEFINED_THRUST_N
            tilt = np.where(undefined, inp.tilt_rad, tilt)
            if (undefined & np.array(inp.unit_healthy)).any():  # a unit out has no thrust
                flags |= AllocationFlags.DEGENERATE
        limit = inp.unit_limit_n
        if any(t > limit for t in values):
            flags |= AllocationFlags.UNIT_SATURATED
        return Allocation(F=F, Z=Z, thrust_n=thrust, tilt_rad=tilt, flags=flags)
