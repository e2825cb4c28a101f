"""The FC's sensors in one world: each frame of truth measured with seeded noise, bias, latency.

IMU, magnetometer and barometer deliver every frame, GNSS every `frame_hz / gps_hz` frames; the
GNSS fix and the unit IMUs are delayed by whole frames. An injected GNSS failure (`gps_failed`)
silences the receiver, as PX4 SITL's `failure gps off` does. In the `ideal` world every error
is zero and every measured value is the truth itself. Equations and values: docs/physics.md.
The compiled core keeps the whole model's state in one array and measures a frame in one kernel
call (_compiled_sensors.measure_into), on the same draws as the reference's Python: the same values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import ModuleType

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

from . import layout
from ._rotation import to_body
from .core import compiled_sensor_kernels, resolve_core
from .frame import FrameValues, measured_from, write_measured, write_truth
from .layout import GPS_3D_FIX
from .model import OctoPhysics, PhysicsTruth
from .noise import BLOCK_FRAMES, DelayLine, SensorNoise, Stream, per_sample_sigma, stream_rng
from .world import World

__all__ = ["GPS_3D_FIX", "GpsOutage", "SensorModel"]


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
        self._gyro = SensorNoise(
            stream_rng(seed, Stream.GYRO),
            dt,
            [per_sample_sigma(imu.gyro_noise_density_rps_rthz, dt)] * 3,
            [imu.gyro_bias_walk_rps2_rthz] * 3,
            imu.gyro_bias_tau_s,
            imu.gyro_turn_on_bias_sigma_rps,
        )
        self._accel = SensorNoise(
            stream_rng(seed, Stream.ACCEL),
            dt,
            [per_sample_sigma(imu.accel_noise_density_mps2_rthz, dt)] * 3,
            [imu.accel_bias_walk_mps3_rthz] * 3,
            imu.accel_bias_tau_s,
            imu.accel_turn_on_bias_sigma_mps2,
        )
        self._mag = SensorNoise(
            stream_rng(seed, Stream.MAG),
            dt,
            [per_sample_sigma(mag.noise_density_gauss_rthz, dt)] * 3,
            [mag.bias_walk_gauss_ps_rthz] * 3,
            mag.bias_tau_s,
            mag.turn_on_bias_sigma_gauss,
        )
        self._baro = SensorNoise(
            stream_rng(seed, Stream.BARO),
            dt,
            [baro.noise_m],
            [baro.drift_walk_mps_rthz],
            baro.drift_tau_s,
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
        )
        vel_h, vel_v = gps.horizontal_vel_noise_mps, gps.vertical_vel_noise_mps
        self._gps_vel = SensorNoise(
            stream_rng(seed, Stream.GPS_VELOCITY),
            gps_dt,
            [vel_h, vel_h, vel_v],
        )
        gps_delay_frames = round(gps.latency_s / dt)
        self._gps_delay: DelayLine[tuple[Vec, Vec]] = DelayLine(gps_delay_frames)
        self._tilt = SensorNoise(
            stream_rng(seed, Stream.UNIT_TILT),
            dt,
            [math.radians(unit.tilt_noise_deg)] * UNIT_COUNT,
            turn_on_sigma=math.radians(unit.tilt_bias_sigma_deg),
        )
        self._unit_gyro = SensorNoise(
            stream_rng(seed, Stream.UNIT_GYRO),
            dt,
            [per_sample_sigma(unit.gyro_noise_density_rps_rthz, dt)] * UNIT_COUNT,
            [unit.gyro_bias_walk_rps2_rthz] * UNIT_COUNT,
            unit.gyro_bias_tau_s,
            unit.gyro_turn_on_bias_sigma_rps,
        )
        unit_delay_frames = round(unit.latency_s / dt)
        self._unit_delay: DelayLine[tuple[Vec, Vec]] = DelayLine(unit_delay_frames)
        self._frame = 0
        self._gps_failed = False
        kernels = compiled_sensor_kernels() if resolve_core(core) == "compiled" else None
        self._kernels = kernels
        if kernels is not None:
            streams = self._streams()
            self._state = kernels.pack_sensors(
                self.field_ned_gauss,
                self.gps_every,
                gps_delay_frames,
                unit_delay_frames,
                [(n.active, n.decay, n.bias, n.walk, n.white) for n in streams],
            )
            self._draws = np.zeros((BLOCK_FRAMES, 2 * sum(layout.STREAM_AXES)))
            for index, noise in enumerate(streams):
                self._refill(index, noise)

    def _streams(self) -> tuple[SensorNoise, ...]:
        """The noise sources in layout.STREAM_AXES' order."""
        return (
            self._accel,
            self._gyro,
            self._tilt,
            self._unit_gyro,
            self._mag,
            self._baro,
            self._gps_pos,
            self._gps_vel,
        )

    def _refill(self, index: int, noise: SensorNoise) -> None:
        """Stream `index`'s next block of draws into its columns (an inactive one draws none)."""
        if not noise.active:
            return
        start = 2 * layout.STREAM_START[index]
        self._draws[:, start : start + 2 * noise.axes] = noise.block()
        assert self._kernels is not None
        self._state[self._kernels.ROW + index] = 0.0

    @property
    def gps_failed(self) -> bool:
        """An injected failure: no fix is delivered while it lasts."""
        return self._gps_failed

    @gps_failed.setter
    def gps_failed(self, failed: bool) -> None:
        self._gps_failed = failed
        if self._kernels is not None:
            self._state[self._kernels.GPS_FAILED] = failed

    def sample(self, physics: OctoPhysics) -> FrameValues:
        """This frame's truth and its measurements (once per frame, in order: the delays count
        frames); with the compiled core on both sides from one kernel call."""
        values = np.empty(layout.SIZE)
        kernels = self._kernels
        if kernels is None:
            physics.truth_into(values)
            write_measured(values, self._measure(PhysicsTruth.from_values(values)))
            return FrameValues(values)
        if physics.core == "compiled":
            values[layout.TIME] = physics.time_s  # the one field the kernel does not write
            kernels.sample_frame(*physics.truth_kernel_args(), self._state, self._draws, values)
        else:  # the reference physics, measured by the compiled sensors
            physics.truth_into(values)
            kernels.measure_into(self._state, self._draws, values)
        self._after_kernel(kernels)
        return FrameValues(values)

    def measure(self, truth: PhysicsTruth) -> SensorFrame:
        """This frame's measurements of a given truth (once per frame, in order: the delays
        count frames)."""
        kernels = self._kernels
        if kernels is None:
            return self._measure(truth)
        values = np.empty(layout.SIZE)
        write_truth(values, truth)
        kernels.measure_into(self._state, self._draws, values)
        self._after_kernel(kernels)
        return measured_from(values)

    def _after_kernel(self, kernels: ModuleType) -> None:
        """Refill the blocks of draws the kernel has used up."""
        used = int(self._state[kernels.REFILL])
        if used:
            for index, noise in enumerate(self._streams()):
                if used >> index & 1:
                    self._refill(index, noise)

    def _measure(self, truth: PhysicsTruth) -> SensorFrame:
        """`measure` in plain Python: the reference."""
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
