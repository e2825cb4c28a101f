"""One FC control step: nominal controller → allocator → unit sub-controllers → motor commands."""

from __future__ import annotations

import enum
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .allocators import ALL_HEALTHY, Allocation, AllocationInput, Allocator, make_allocator
from .controller import NominalController, WrenchCommand
from .effectiveness import UNIT_COUNT, Effectiveness
from .options import ControlOptions
from .state import Setpoint, VehicleEstimate
from .unit_controller import MotorCommands, UnitControllers
from .vehicle import Vehicle

__all__ = ["CoreStage", "FlightCore", "FlightOutput", "StageLap"]


class CoreStage(enum.IntEnum):
    """The parts of one control step a caller may time (the FC has the clock, not the core)."""

    CONTROLLER = 0  # nominal controller (eqs. 8, 10) and the unit sub-controllers (eqs. 13-16)
    ALLOCATOR = 1  # u_d -> F, the chosen method
    MIXER = 2  # rotor split, saturation policy and throttle (eqs. 17-18), units shut down


StageLap = Callable[[CoreStage], None]
"""Told the stage that just ended, as each ends (a stage may end more than once a step)."""


@dataclass(frozen=True)
class FlightOutput:
    """Everything one control step produced, for the actuators and for telemetry."""

    wrench: WrenchCommand
    allocation: Allocation
    motors: MotorCommands
    alloc_time_us: float


class FlightCore:
    """What runs on the flight-control board each control period; the allocator is swappable.

    `control` defaults to the paper's printed equations; the FC's parameters choose what flies."""

    def __init__(
        self,
        vehicle: Vehicle,
        allocator: str = "fd",
        control: ControlOptions = ControlOptions.PAPER,
    ) -> None:
        self.vehicle = vehicle
        self.eff = Effectiveness.from_geometry(vehicle.geometry)
        self.controller = NominalController(vehicle, control.rate_ff_gain)
        self.units = UnitControllers(vehicle, self.eff, control.mixer)
        self.allocator: Allocator = make_allocator(allocator, self.eff, vehicle)
        self._last_thrust_n = self._hover_unit_thrust_n()
        self.unit_healthy: tuple[bool, ...] = ALL_HEALTHY

    @property
    def dt_s(self) -> float:
        """Control period."""
        return 1.0 / self.vehicle.rates.control_hz

    def set_allocator(self, name: str) -> None:
        """Switch allocation method in flight: the controller's state and the thrust estimate
        carry over, and the new method starts from the old one's last allocation."""
        allocator = make_allocator(name, self.eff, self.vehicle)
        handover = self.allocator.handover()
        if handover is not None:
            allocator.take_over(handover)
        self.allocator = allocator

    def set_unit_health(self, healthy: tuple[bool, ...]) -> None:
        """Which units may fly: a unit with a failed rotor cannot balance its free hinge
        (torque l·(t1 − t2)), so it is shut down (both rotors) and allocated around."""
        if len(healthy) != len(ALL_HEALTHY):
            raise ValueError(f"unit health needs {len(ALL_HEALTHY)} flags, got {len(healthy)}")
        self.unit_healthy = tuple(bool(h) for h in healthy)

    def step(
        self, time_s: float, est: VehicleEstimate, sp: Setpoint, lap: StageLap | None = None
    ) -> FlightOutput:
        """Compute the eight rotor commands for one control period; `lap`, if given, is told
        each stage's end (controller, allocator, controller again, mixer)."""
        wrench = self.controller.update(est, sp, self.dt_s)
        if lap is not None:
            lap(CoreStage.CONTROLLER)
        inp = AllocationInput(
            time_s=time_s,
            tilt_rad=est.unit_tilt_rad,
            thrust_n=self._last_thrust_n,
            unit_limit_n=self.vehicle.unit_limit_n,
            unit_healthy=self.unit_healthy,
        )
        start_ns = time.perf_counter_ns()
        allocation = self.allocator.allocate(wrench.u_d, inp)
        alloc_time_us = (time.perf_counter_ns() - start_ns) / 1000.0
        self._last_thrust_n = allocation.thrust_n
        if lap is not None:
            lap(CoreStage.ALLOCATOR)
        unit_thrust, torque = self.units.torques(
            self.eff.unit_force_body(allocation.F),
            est.rates_body_rps,
            est.unit_tilt_rad,
            est.unit_rate_rps,
            self.dt_s,
        )
        if lap is not None:
            lap(CoreStage.CONTROLLER)
        motors = self.units.mix(unit_thrust, torque)
        if self.unit_healthy != ALL_HEALTHY:
            motors = _shut_down(motors, self.unit_healthy)
        if lap is not None:
            lap(CoreStage.MIXER)
        return FlightOutput(wrench, allocation, motors, alloc_time_us)

    def reset(self) -> None:
        """Start a new flight: integrators, allocator state, thrust estimate (unit health
        stays: a failed rotor does not mend on a new flight)."""
        self.controller.reset()
        self.units.reset()
        self.allocator.reset()
        self._last_thrust_n = self._hover_unit_thrust_n()

    def _hover_unit_thrust_n(self) -> np.ndarray:
        body = self.vehicle.body
        return np.full(UNIT_COUNT, body.mass_kg * body.gravity_mps2 / UNIT_COUNT)


def _shut_down(motors: MotorCommands, healthy: tuple[bool, ...]) -> MotorCommands:
    """Both rotors of every unit that is out at zero thrust and throttle."""
    running = np.repeat(np.array(healthy, dtype=float), 2)
    return MotorCommands(
        thrust_n=motors.thrust_n * running,
        throttle=motors.throttle * running,
        saturated=motors.saturated & running.astype(bool),
        unit_torque_nm=motors.unit_torque_nm * np.array(healthy, dtype=float),
    )
