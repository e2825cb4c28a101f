"""Shared frame of NS and MM: Z solved at a slow rate, F = W⁺u_d + N_W Z at every control step."""

from __future__ import annotations

from abc import abstractmethod

import numpy as np

from ..effectiveness import Effectiveness, unit_thrust_and_tilt
from ..rotation import Vec
from ..vehicle import KGF_N, Vehicle
from .base import AllocationFlags, AllocationInput, Allocator, Handover

__all__ = ["Linearisation", "SlowNullspaceAllocator"]


class Linearisation:
    """The point (α0, T0) of eqs. 27–29 and the per-unit directions it defines.

    d_i = [sin α0_i, cos α0_i] is ∂F_i/∂T_i and T0_i e_i with e_i = [cos α0_i, −sin α0_i] is
    ∂F_i/∂α_i, so the linearised G(α, T) is G0 + G_α Δα + G_T ΔT with G0_i = T0_i d_i.
    """

    __slots__ = ("G0", "d", "e", "thrust_n", "tilt_rad")

    def __init__(self, tilt_rad: Vec, thrust_n: Vec) -> None:
        self.tilt_rad = tilt_rad
        self.thrust_n = thrust_n
        self.d = np.column_stack([np.sin(tilt_rad), np.cos(tilt_rad)])
        self.e = np.column_stack([np.cos(tilt_rad), -np.sin(tilt_rad)])
        self.G0 = (thrust_n[:, None] * self.d).reshape(-1)


class SlowNullspaceAllocator(Allocator):
    """Holds Z between slow solves; linearises each solve at its own previous answer.

    Linearising at the allocator's own last (α, T) makes successive solves a sequential
    LP/QP that converges on a steady wrench; the measured tilt lags the command and would
    tie the optimisation to the tilt loop's dynamics.
    """

    def __init__(self, effectiveness: Effectiveness, vehicle: Vehicle) -> None:
        super().__init__(effectiveness, vehicle)
        params = vehicle.allocation
        self.period_s = 1.0 / params.slow_rate_hz
        self.nullspace_limit_n = params.nullspace_limit_n
        self.min_thrust_n = params.min_unit_thrust_kgf * KGF_N
        self.blocks = effectiveness.unit_blocks
        self.Z = np.zeros(2)
        self._next_solve_s: float | None = None
        self._last: tuple[Vec, Vec] | None = None
        self._flags = AllocationFlags.NONE

    def reset(self) -> None:
        """Forget Z, the schedule and the linearisation point."""
        super().reset()
        self.Z = np.zeros(2)
        self._next_solve_s = None
        self._last = None
        self._flags = AllocationFlags.NONE

    def take_over(self, handover: Handover) -> None:
        """Hold the previous method's Z and linearise the first solve, due at once, at its
        (α, T): the step bound of MM and the warm start of NS start where the vehicle is."""
        super().take_over(handover)
        previous = handover.allocation
        if previous.flags & AllocationFlags.UNIT_OUT:
            return  # a three-unit answer has no nullspace state for the four-unit problem
        self.Z = np.array(previous.Z, dtype=float)
        self._last = (previous.tilt_rad, previous.thrust_n)

    def _solve(self, u_d: Vec, inp: AllocationInput) -> tuple[Vec, Vec, AllocationFlags]:
        p = self.eff.W_pinv @ u_d
        if self._next_solve_s is None or inp.time_s >= self._next_solve_s - 1e-9:
            tilt, thrust = self._last if self._last is not None else (inp.tilt_rad, inp.thrust_n)
            point = Linearisation(tilt, np.maximum(thrust, self.min_thrust_n))
            self.Z, self._flags = self._solve_nullspace(p, point, inp)
            start = inp.time_s if self._next_solve_s is None else self._next_solve_s
            self._next_solve_s = start + self.period_s
        F = p + self.eff.N_W @ self.Z
        thrust, tilt = unit_thrust_and_tilt(F)
        self._last = (tilt, thrust)
        return F, self.Z, self._flags

    def _solve_units_out(self, u_d: Vec, inp: AllocationInput) -> tuple[Vec, Vec, AllocationFlags]:
        """No nullspace is left on three units; Z and the linearisation restart when all are
        back, as they belong to the four-unit problem."""
        self.Z = np.zeros(2)
        self._next_solve_s = None
        self._last = None
        return super()._solve_units_out(u_d, inp)

    @abstractmethod
    def _solve_nullspace(
        self, p: Vec, point: Linearisation, inp: AllocationInput
    ) -> tuple[Vec, AllocationFlags]:
        """New Z (and flags) for the particular solution p = W⁺u_d, linearised at `point`."""
