"""The FC's sensors in one world: each frame of truth measured with seeded noise, bias, latency.

IMU, magnetometer and barometer deliver every frame, GNSS every `frame_hz / gps_hz` frames; the
GNSS fix and the unit IMUs are delayed by whole frames. An injected GNSS failure (`gps_failed`)
silences the receiver, as PX4 SITL's `failure gps off` does. In the `ideal` world every error
is zero and every measured value is the truth itself. Equations and values: docs/physics.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from firmware_model import UNIT_COUNT, Vehicle
from firmware_model.rotation import Vec
from firmware_model.sensing import (
    BaroSample,
    GpsSample,
    ImuSample,
    MagSample,
    SensorFrame,
    UnitSample,
)

from ._rotation import to_body
from .core import resolve_core
from .model import PhysicsTruth
from .noise import DelayLine, SensorNoise, Stream, per_sample_sigma, stream_rng
from .world import World

__all__ = ["GPS_3D_FIX", "GpsOutage", "SensorModel"]

GPS_3D_FIX = 3


@dataclass(frozen=True)
class GpsOutage:
    """A scheduled loss of every GNSS fix (an urban canyon, a bridge), in flight time."""

    start_s: float
    length_s: float

    def covers(self, flight_s: float) -> bool:
        """Whether the receiver is silent `flight_s` into the flight."""
        return self.start_s <= flight_s < self.start_s + self.length_s


class SensorModel:
    """Measures one run's truth frame by frame; `seed` draws biases and noise (own streams).
    A frame is a whole number of the vehicle's physics steps: the truth exists only there.
    `core` as OctoPhysics's: who steps the noise (the same values)."""

    def __init__(
        self,
        world: World,
        vehicle: Vehicle,
        seed: int,
        frame_dt_s: float,
        gps_hz: float | None = None,
        core: str | None = None,
    ) -> None:
        imu, mag, baro, gps, unit = world.imu, world.mag, world.baro, world.gps, world.unit_sensor
        dt = frame_dt_s
        steps = dt * vehicle.rates.physics_hz
        if steps < 1.0 - 1e-9 or abs(steps - round(steps)) > 1e-6:
            raise ValueError(f"a sensor frame of {dt:g} s is no whole number of physics steps")
        self.field_ned_gauss = list(mag.field_ned_gauss)
        compiled = resolve_core(core) == "compiled"
        self._gyro = SensorNoise(
            stream_rng(seed, Stream.GYRO),
            dt,
            [per_sample_sigma(imu.gyro_noise_density_rps_rthz, dt)] * 3,
            [imu.gyro_bias_walk_rps2_rthz] * 3,
            imu.gyro_bias_tau_s,
            imu.gyro_turn_on_bias_sigma_rps,
            compiled=compiled,
        )
        self._accel = SensorNoise(
            stream_rng(seed, Stream.ACCEL),
            dt,
            [per_sample_sigma(imu.accel_noise_density_mps2_rthz, dt)] * 3,
            [imu.accel_bias_walk_mps3_rthz] * 3,
            imu.accel_bias_tau_s,
            imu.accel_turn_on_bias_sigma_mps2,
            compiled=compiled,
        )
        self._mag = SensorNoise(
            stream_rng(seed, Stream.MAG),
            dt,
            [per_sample_sigma(mag.noise_density_gauss_rthz, dt)] * 3,
            [mag.bias_walk_gauss_ps_rthz] * 3,
            mag.bias_tau_s,
            mag.turn_on_bias_sigma_gauss,
            compiled=compiled,
        )
        self._baro = SensorNoise(
            stream_rng(seed, Stream.BARO),
            dt,
            [baro.noise_m],
            [baro.drift_walk_mps_rthz],
            baro.drift_tau_s,
            compiled=compiled,
        )
        self.gps_every = max(1, round(1.0 / (dt * (gps_hz or gps.rate_hz))))
        gps_dt = self.gps_every * dt
        horizontal, vertical = gps.horizontal_noise_m, gps.vertical_noise_m
        walk_h, walk_v = gps.horizontal_walk_mps_rthz, gps.vertical_walk_mps_rthz
        self._gps_pos = SensorNoise(
            stream_rng(seed, Stream.GPS_POSITION),
            gps_dt,
            [horizontal, horizontal, vertical],
            [walk_h, walk_h, walk_v],
            gps.walk_tau_s,
            compiled=compiled,
        )
        vel_h, vel_v = gps.horizontal_vel_noise_mps, gps.vertical_vel_noise_mps
        self._gps_vel = SensorNoise(
            stream_rng(seed, Stream.GPS_VELOCITY),
            gps_dt,
            [vel_h, vel_h, vel_v],
            compiled=compiled,
        )
        self._gps_delay: DelayLine[tuple[Vec, Vec]] = DelayLine(round(gps.latency_s / dt))
        self._tilt = SensorNoise(
            stream_rng(seed, Stream.UNIT_TILT),
            dt,
            [math.radians(unit.tilt_noise_deg)] * UNIT_COUNT,
            turn_on_sigma=math.radians(unit.tilt_bias_sigma_deg),
            compiled=compiled,
        )
        self._unit_gyro = SensorNoise(
            stream_rng(seed, Stream.UNIT_GYRO),
            dt,
            [per_sample_sigma(unit.gyro_noise_density_rps_rthz, dt)] * UNIT_COUNT,
            [unit.gyro_bias_walk_rps2_rthz] * UNIT_COUNT,
            unit.gyro_bias_tau_s,
            unit.gyro_turn_on_bias_sigma_rps,
            compiled=compiled,
        )
        self._unit_delay: DelayLine[tuple[Vec, Vec]] = DelayLine(round(unit.latency_s / dt))
        self._frame = 0
        self.gps_failed = False  # an injected failure: no fix is delivered while it lasts

    def measure(self, truth: PhysicsTruth) -> SensorFrame:
        """This frame's measurements (call once per frame, in order: the delays count frames)."""
        gps_pos, gps_vel = self._gps_delay.push((truth.pos_ned_m, truth.vel_ned_mps))
        tilt, unit_rate = self._unit_delay.push((truth.tilt_rad, truth.unit_rate_rps))
        gps = None
        if self._frame % self.gps_every == 0 and not self.gps_failed:
            gps = GpsSample(self._gps_pos.add(gps_pos), self._gps_vel.add(gps_vel), GPS_3D_FIX)
        self._frame += 1
        field_body = np.array(to_body(truth.q_wb.tolist(), self.field_ned_gauss))
        return SensorFrame(
            time_s=truth.time_s,
            imu=ImuSample(
                accel_body_mps2=self._accel.add(truth.specific_force_body_mps2),
                gyro_body_rps=self._gyro.add(truth.rates_body_rps),
            ),
            units=UnitSample(
                tilt_rad=self._tilt.add(tilt), rate_rps=self._unit_gyro.add(unit_rate)
            ),
            mag=MagSample(field_body_gauss=self._mag.add(field_body)),
            baro=BaroSample(height_m=float(self._baro.add(-truth.pos_ned_m[2:])[0])),
            gps=gps,
        )
