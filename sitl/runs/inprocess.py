"""Physics + sensors + FC + allocator in one process, stepped as fast as the CPU allows."""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from firmware_model import (
    ControlOptions,
    Estimator,
    FlightCore,
    Setpoint,
    Vehicle,
    VehicleEstimate,
)
from firmware_model.rotation import Vec
from firmware_model.sensing import SensorFrame

from ..fc.control.params import default_control
from ..fc.estimation.estimator import Readiness, estimator_params
from ..fc.estimation.params import GPS_REQUIRED_S
from ..physics import OctoPhysics, PhysicsTruth
from ..physics.sensors import SensorModel
from ..physics.world import World, ideal_world
from .metrics import FlightMetrics
from .scenarios import Scenario
from .step import StepSample, TruthSample

__all__ = [
    "ALIGN_TIMEOUT_S",
    "INITIAL_ATT_SIGMA_RAD",
    "INITIAL_POS_SIGMA_M",
    "ideal_estimate",
    "run",
]

INITIAL_POS_SIGMA_M = 0.02
"""1-sigma of the seeded initial position offset from the hover point (an assumption)."""
INITIAL_ATT_SIGMA_RAD = math.radians(0.5)
"""1-sigma of the seeded initial attitude offset, per axis (an assumption)."""
ALIGN_TIMEOUT_S = 30.0
"""Longest the vehicle waits on its stand for the estimator to be ready to fly."""


def ideal_estimate(truth: PhysicsTruth) -> VehicleEstimate:
    """The FC's state estimate taken straight from the truth (an ideal estimator)."""
    return VehicleEstimate(
        pos_ned_m=truth.pos_ned_m,
        vel_ned_mps=truth.vel_ned_mps,
        q_wb=truth.q_wb,
        rates_body_rps=truth.rates_body_rps,
        unit_tilt_rad=truth.tilt_rad,
        unit_rate_rps=truth.unit_rate_rps,
    )


def run(
    scenario: Scenario,
    vehicle: Vehicle,
    allocator: str,
    seed: int = 0,
    observer: Callable[[StepSample], None] | None = None,
    world: World | None = None,
    sensed: Callable[[SensorFrame], None] | None = None,
    control: ControlOptions | None = None,
    plant: Vehicle | None = None,
    physics_core: str | None = None,
    commanded: Callable[[Vec], None] | None = None,
) -> dict[str, Any]:
    """Fly `scenario` in `world` (None: the ideal one) and return the scores of `octo
    scenario --json`; `observer` sees each step as the FC would send it, `sensed` each
    sensor frame the estimator flies on (none with the world's truth estimator); `control`
    None flies the FC's default feed-forward and mixer policy; `plant` is the true vehicle the
    physics and sensors fly (None: the FC's `vehicle`), so a perturbed airframe meets a
    nominal controller; `physics_core` picks the physics core (None: the compiled one when
    numba imports, see sitl/physics/core.py); `commanded` sees each step's throttles as the
    physics gets them (`octo bench physics`).

    With the world's estimator the FC flies on its sensors only: the vehicle waits on its
    stand at the start, the physics held, until the estimator is ready, as the MAVLink run's
    FC waits for home before arming; the flight's clock starts then."""
    world = world or ideal_world()
    plant = plant or vehicle
    if scenario.motor_cap_kgf is not None:
        vehicle = vehicle.with_motor_cap(scenario.motor_cap_kgf)
    core = FlightCore(vehicle, allocator, control or default_control())
    if core.allocator.notice is not None:
        print(f"octo: warning: {core.allocator.notice}", file=sys.stderr)
    physics = OctoPhysics(plant, seed, world, physics_core)
    hold_pos = np.array(scenario.hold_pos_ned_m)
    physics.reset_hover(hold_pos, INITIAL_POS_SIGMA_M, INITIAL_ATT_SIGMA_RAD)
    control_dt = core.dt_s
    substeps = round(vehicle.rates.physics_hz / vehicle.rates.control_hz)
    sensing: tuple[SensorModel, Estimator] | None = None
    if world.estimator != "truth":
        sensors = SensorModel(world, plant, seed, control_dt, core=physics.core)
        estimator = Estimator(estimator_params(world.fc_params), vehicle)
        required_s = world.fc_params.get("EKF2_REQ_GPS_H", GPS_REQUIRED_S)
        _align(physics, sensors, estimator, Readiness(required_s), substeps)
        sensing = sensors, estimator
    start_s = physics.time_s
    metrics = FlightMetrics(scenario, vehicle, world.name)
    profile = scenario.profile
    steps = round(scenario.duration_s * vehicle.rates.control_hz)
    dead_reckoning_steps = 0
    outage = scenario.gps_outage
    wall_start = time.perf_counter()
    for k in range(steps):
        time_s = k * control_dt
        if sensing is None:
            truth = physics.truth()
            estimate = ideal_estimate(truth)
        else:
            sensors, estimator = sensing
            sensors.gps_failed = outage is not None and outage.covers(time_s)
            values = sensors.sample(physics)
            truth, frame = values.truth(), values.measured()
            if sensed is not None:
                sensed(frame)
            estimate = estimator.update(frame)
            dead_reckoning_steps += estimator.status.dead_reckoning
        if profile is None:
            setpoint = Setpoint(hold_pos, np.eye(3))
        else:
            setpoint = Setpoint(hold_pos, profile.attitude(time_s), profile.body_rates(time_s))
        output = core.step(time_s, estimate, setpoint)
        phase = profile.phase(time_s) if profile is not None else None
        sample = StepSample.of_step(truth, estimate, setpoint, output, core.allocator.name, phase)
        if observer is not None:
            observer(sample)
        if not metrics.add(truth.time_s - start_s, sample, TruthSample.of_truth(truth)):
            break
        if commanded is not None:
            commanded(output.motors.throttle)
        physics.advance(output.motors.throttle, substeps)
    wall_time_s = time.perf_counter() - wall_start
    if sensing is None:
        return metrics.report(allocator, seed, wall_time_s)
    status = sensing[1].status
    dead_reckoning_s = dead_reckoning_steps * control_dt
    return metrics.report(allocator, seed, wall_time_s, dead_reckoning_s, status.att_accuracy_rad)


def _align(
    physics: OctoPhysics,
    sensors: SensorModel,
    estimator: Estimator,
    readiness: Readiness,
    substeps: int,
) -> None:
    """Feed the estimator the held vehicle's sensors until it is ready to fly, as the FC
    process sets home (and so allows arming) only then."""
    while not readiness.update(physics.time_s, estimator):
        if physics.time_s > ALIGN_TIMEOUT_S:
            raise RuntimeError(f"the estimator was not ready to fly after {ALIGN_TIMEOUT_S:g} s")
        estimator.update(sensors.sample(physics).measured())
        physics.hold(substeps)
