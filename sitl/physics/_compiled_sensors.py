"""The compiled sensors: `SensorModel`'s measurement of a frame's truth in numba, and the
truth and measurement of a frame in one call (what the lockstep's physics does every frame).

The kernels repeat sensors.py's and noise.py's reference expression by expression, on the same
blocks of draws, so both compute the same floats (tests/sitl/test_physics_core.py). A
SensorModel's whole state is one float array (`pack_sensors`) stepped in place; a frame's
values (layout.py) are the kernels' input and output.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit

from ._compiled import truth_into
from .layout import (
    ACCEL,
    BARO,
    GPS_3D_FIX,
    GPS_FIX,
    GPS_POS,
    GPS_VEL,
    GYRO,
    MAG,
    MEASURED,
    SPECIFIC_FORCE,
    STATE,
    STREAM_AXES,
    STREAM_START,
    TILT,
    UNIT_GYRO,
    UNIT_RATE,
)

__all__ = [
    "GPS_FAILED",
    "REFILL",
    "ROW",
    "measure_into",
    "pack_sensors",
    "sample_frame",
]

_Array = np.ndarray  # float64, C-contiguous: what every kernel takes

# A SensorModel's state (`pack_sensors`): a header, per-stream and per-axis tables, two delay
# rings. The kernel steps it in place; `REFILL` flags the streams whose block of draws is used.
_FRAME_INDEX, _GPS_EVERY, GPS_FAILED, _GPS_DELAY, _UNIT_DELAY, REFILL = range(6)
_FIELD = 6  # 3: the earth's field, NED
_STREAMS = len(STREAM_AXES)
_AXES = sum(STREAM_AXES)
ROW = 9  # per stream: the next row of its block of draws
_ACTIVE = ROW + _STREAMS  # per stream: 1 if it has any error (else it draws nothing)
_DECAY = _ACTIVE + _STREAMS  # per stream: exp(−Δt/τ)
_BIAS = _DECAY + _STREAMS  # per axis from here: the bias, the walk σ_b·√Δt, the white σ_w
_WALK = _BIAS + _AXES
_WHITE = _WALK + _AXES
_RINGS = _WHITE + _AXES  # the GNSS ring (position, velocity), then the units' (tilt, rate)
_FIRST_GPS_STREAM = 6  # GNSS position and velocity step only in a frame with a fix


def pack_sensors(
    field_ned_gauss: Sequence[float],
    gps_every: int,
    gps_delay_frames: int,
    unit_delay_frames: int,
    streams: Sequence[tuple[bool, float, Sequence[float], Sequence[float], Sequence[float]]],
) -> np.ndarray:
    """One SensorModel's state: per stream (in STREAM_AXES' order) whether it is active, its
    decay and per axis its turn-on bias, walk and white σ; the rings empty."""
    if len(streams) != _STREAMS:
        raise ValueError("the compiled sensors' streams do not match their layout")
    header = [0.0, float(gps_every), 0.0, float(gps_delay_frames), float(unit_delay_frames), 0.0]
    header += [float(v) for v in field_ned_gauss]
    rows = [0.0] * _STREAMS
    active = [float(stream[0]) for stream in streams]
    decay = [stream[1] for stream in streams]
    bias, walk, white = ([float(v) for stream in streams for v in stream[k]] for k in (2, 3, 4))
    rings = [0.0] * ((gps_delay_frames + 1) * 6 + (unit_delay_frames + 1) * 2 * STREAM_AXES[2])
    return np.array(header + rows + active + decay + bias + walk + white + rings)


@njit(cache=True)
def _delayed(ring: _Array, count: float, delay: int, values: _Array) -> None:
    """noise.DelayLine.push of `values` on a ring of delay + 1 rows (`count` pushed before),
    replaced by the value pushed `delay` pushes ago (the first one until then)."""
    n, width = int(count), values.shape[0]
    push = (n % (delay + 1)) * width
    for k in range(width):
        ring[push + k] = values[k]
    take = 0 if n < delay else ((n - delay) % (delay + 1)) * width
    for k in range(width):
        values[k] = ring[take + k]


@njit(cache=True)
def measure_into(sensor: _Array, draws: _Array, out: _Array) -> None:
    """sensors.SensorModel.measure from the truth part of `out` into its measured part
    (layout.py), `sensor` stepped in place: the delays, the earth's field in body axes, then
    each active stream's e = b + σ_w n with b = b·decay + σ_b√Δt n' on its next row of draws."""
    frame_index = sensor[_FRAME_INDEX]
    gps_every = int(sensor[_GPS_EVERY])
    gps_delay, unit_delay = int(sensor[_GPS_DELAY]), int(sensor[_UNIT_DELAY])
    n_units = STREAM_AXES[2]
    units_at = _RINGS + (gps_delay + 1) * 6
    gps_ring = sensor[_RINGS:units_at]
    unit_ring = sensor[units_at : units_at + (unit_delay + 1) * 2 * n_units]
    # The values before noise, in the measured part: IMU, the delayed units and GNSS, mag, baro.
    for k in range(3):
        out[ACCEL + k] = out[SPECIFIC_FORCE + k]
        out[GYRO + k] = out[STATE + 10 + k]
    for i in range(n_units):
        out[TILT + i] = out[STATE + 13 + i]
        out[UNIT_GYRO + i] = out[UNIT_RATE + i]
    _delayed(unit_ring, frame_index, unit_delay, out[TILT : TILT + 2 * n_units])
    for k in range(3):
        out[GPS_POS + k] = out[STATE + k]
        out[GPS_VEL + k] = out[STATE + 3 + k]
    _delayed(gps_ring, frame_index, gps_delay, out[GPS_POS : GPS_POS + 6])
    w, x, y, z = out[STATE + 6], out[STATE + 7], out[STATE + 8], out[STATE + 9]
    vx, vy, vz = sensor[_FIELD], sensor[_FIELD + 1], sensor[_FIELD + 2]
    out[MAG] = (1 - 2 * (y * y + z * z)) * vx + 2 * (x * y + w * z) * vy + 2 * (x * z - w * y) * vz
    out[MAG + 1] = (
        2 * (x * y - w * z) * vx + (1 - 2 * (x * x + z * z)) * vy + 2 * (y * z + w * x) * vz
    )
    out[MAG + 2] = (
        2 * (x * z + w * y) * vx + 2 * (y * z - w * x) * vy + (1 - 2 * (x * x + y * y)) * vz
    )
    out[BARO] = -out[STATE + 2]
    has_fix = int(frame_index) % gps_every == 0 and sensor[GPS_FAILED] == 0.0
    sensor[_FRAME_INDEX] = frame_index + 1.0
    refill = 0
    for s in range(len(STREAM_AXES)):
        if s >= _FIRST_GPS_STREAM and not has_fix:
            continue
        if sensor[_ACTIVE + s] == 0.0:
            continue
        axes, start = STREAM_AXES[s], STREAM_START[s]
        row = int(sensor[ROW + s])
        decay = sensor[_DECAY + s]
        for i in range(axes):
            a = start + i
            bias = sensor[_BIAS + a] * decay + sensor[_WALK + a] * draws[row, 2 * start + i]
            sensor[_BIAS + a] = bias
            out[MEASURED + a] = out[MEASURED + a] + (
                bias + sensor[_WHITE + a] * draws[row, 2 * start + axes + i]
            )
        row += 1
        sensor[ROW + s] = row
        if row == draws.shape[0]:
            refill |= 1 << s
    sensor[REFILL] = refill
    if has_fix:
        out[GPS_FIX] = GPS_3D_FIX
    else:
        out[GPS_FIX] = 0.0
        for k in range(6):
            out[GPS_POS + k] = math.nan


@njit(cache=True)
def sample_frame(
    x: _Array, consts: _Array, frame: _Array, sensor: _Array, draws: _Array, out: _Array
) -> None:
    """truth_into, then measure_into: a frame's truth and measurements in one call."""
    truth_into(x, consts, frame, out)
    measure_into(sensor, draws, out)
