"""The compiled physics core: `OctoPhysics`'s RK4 frame (derivative, drag, ground) and its
truth in numba; the sensors' kernels are in _compiled_sensors.py.

Each kernel repeats the plain-Python reference in model.py expression by expression, in the
same operation order and without fastmath, so both cores compute the same floats; the tests
hold them to it. Every constant is packed once into one float array (`pack_constants`), a
frame's inputs and outputs live in another reused frame after frame, and a frame runs in place
on the state with preallocated work rows: nothing is allocated, and a call passes five arrays
(numba's dispatch costs about a microsecond per argument).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit

from .layout import MOTOR_THRUST, SPECIFIC_FORCE, STATE, UNIT_RATE, UNIT_THRUST
from .layout import WIND as _TRUTH_WIND

__all__ = [
    "DRAG",
    "FAILED",
    "FORCE",
    "FRAME_SIZE",
    "GROUND_Z",
    "STEPS",
    "SUPPORTED",
    "TOUCHING",
    "USE_GROUND",
    "WIND",
    "advance_frame",
    "pack_constants",
    "truth_into",
    "turbulence_step",
]

_Array = np.ndarray  # float64, C-contiguous: what every kernel takes

UNIT_FIELDS = 16
"""Per unit: k_T1, k_T2, k_Q1, k_Q2, s_i, r_i × s_i, r_i × e_z, a_i (as model.py's `_units`)."""

# The constants, packed once (`pack_constants`): a header, then the per-unit tables.
_N_UNITS, _DT, _AERO, _INV_MASS, _GRAVITY, _INV_HINGE_INERTIA, _HINGE_INERTIA = range(7)
_INV_TAU_UP, _INV_TAU_DOWN, _MAX_SPEED, _HINGE_FRICTION, _COULOMB = range(7, 12)
_INV_SMOOTHING, _LEVER, _ROTOR_DRAG, _BODY_DRAG = range(12, 16)
_J_DIAG = 16  # 3: the full body inertia's diagonal, as the gyroscopic term uses it
_J_INV = 19  # 3×3: the inverse of the body's inertia less the units' hinges
_HINGE_POS = 28  # units×3: r_i, where the drag model puts both rotors
# then units × UNIT_FIELDS

# One frame's inputs and outputs (`FRAME_SIZE` floats, reused frame after frame).
STEPS, GROUND_Z, USE_GROUND, TOUCHING, SUPPORTED = range(5)
_WIND0, _DRAG0, _FORCE0 = 5, 8, 14
WIND = slice(_WIND0, _WIND0 + 3)  # the wind held over the frame, NED
DRAG = slice(_DRAG0, _DRAG0 + 6)  # the last drag wrench (body force, moment)
FORCE = slice(_FORCE0, _FORCE0 + 3)  # the last derivative's body force
FAILED = 17  # one flag per rotor from here
FRAME_SIZE = FAILED + 8


def pack_constants(
    scalars: Sequence[float],
    J_diag: Sequence[float],
    J_body_inv: Sequence[Sequence[float]],
    hinge_pos_m: Sequence[Sequence[float]],
    units: Sequence[Sequence[float]],
) -> np.ndarray:
    """One float array of every constant: `scalars` in the header's order from _DT on."""
    header = [float(len(units)), *scalars]
    if len(header) != _J_DIAG or any(len(unit) != UNIT_FIELDS for unit in units):
        raise ValueError("the compiled core's constants do not match its layout")
    flat = [*header, *J_diag, *(v for row in J_body_inv for v in row)]
    flat += [v for row in hinge_pos_m for v in row] + [v for unit in units for v in unit]
    return np.array(flat, dtype=float)


@njit(cache=True)
def _drag(
    x: _Array, wind: _Array, pack_units: _Array, hinge_pos: _Array, rotor_drag: float,
    body_drag: float, out: _Array,
) -> None:  # fmt: skip
    """model.OctoPhysics._drag: body force and moment of rotor and body drag, into `out`."""
    wind_n, wind_e, wind_d = wind[0], wind[1], wind[2]
    ox, oy, oz = x[10], x[11], x[12]
    w, qx, qy, qz = x[6], x[7], x[8], x[9]
    rx_, ry_, rz_ = x[3] - wind_n, x[4] - wind_e, x[5] - wind_d
    vx = (
        (1 - 2 * (qy * qy + qz * qz)) * rx_
        + 2 * (qx * qy + w * qz) * ry_
        + 2 * (qx * qz - w * qy) * rz_
    )
    vy = (
        2 * (qx * qy - w * qz) * rx_
        + (1 - 2 * (qx * qx + qz * qz)) * ry_
        + 2 * (qy * qz + w * qx) * rz_
    )
    vz = (
        2 * (qx * qz + w * qy) * rx_
        + 2 * (qy * qz - w * qx) * ry_
        + (1 - 2 * (qx * qx + qy * qy)) * rz_
    )
    body = -body_drag * math.sqrt(vx * vx + vy * vy + vz * vz)
    fx, fy, fz = body * vx, body * vy, body * vz
    mx = my = mz = 0.0
    n_units = pack_units.shape[0]
    for i in range(n_units):
        rx, ry, rz = hinge_pos[i, 0], hinge_pos[i, 1], hinge_pos[i, 2]
        lx, ly, lz = pack_units[i, 4], pack_units[i, 5], pack_units[i, 6]
        sin_a, cos_a = math.sin(x[13 + i]), math.cos(x[13 + i])
        dx, dy, dz = sin_a * lx, sin_a * ly, sin_a * lz - cos_a
        ux = vx + oy * rz - oz * ry
        uy = vy + oz * rx - ox * rz
        uz = vz + ox * ry - oy * rx
        along = ux * dx + uy * dy + uz * dz
        om0 = 13 + 2 * n_units
        gain = -rotor_drag * (x[om0 + 2 * i] + x[om0 + 2 * i + 1])
        px = gain * (ux - along * dx)
        py = gain * (uy - along * dy)
        pz = gain * (uz - along * dz)
        fx, fy, fz = fx + px, fy + py, fz + pz
        mx += ry * pz - rz * py
        my += rz * px - rx * pz
        mz += rx * py - ry * px
    out[0], out[1], out[2], out[3], out[4], out[5] = fx, fy, fz, mx, my, mz


@njit(cache=True)
def _derivative(
    x: _Array, u: _Array, pack_units: _Array, J_diag: _Array, J_inv: _Array, s: _Array, aero: bool,
    drag: _Array, out: _Array, force: _Array,
) -> None:  # fmt: skip
    """model.OctoPhysics._derivative into `out`; the body force into `force`."""
    n_units = pack_units.shape[0]
    a0, ad0 = 13, 13 + n_units
    om0 = ad0 + n_units
    w, qx, qy, qz, ox, oy, oz = x[6], x[7], x[8], x[9], x[10], x[11], x[12]
    fx = fy = fz = mx = my = mz = 0.0
    fric_x = fric_y = fric_z = 0.0
    j0, j1, j2 = J_diag[0], J_diag[1], J_diag[2]
    hx, hy, hz = j0 * ox, j1 * oy, j2 * oz
    max_speed, inv_up, inv_down = s[_MAX_SPEED], s[_INV_TAU_UP], s[_INV_TAU_DOWN]
    coulomb, inv_smoothing = s[_COULOMB], s[_INV_SMOOTHING]
    hinge_friction, lever, hinge_inertia = s[_HINGE_FRICTION], s[_LEVER], s[_HINGE_INERTIA]
    for i in range(n_units):
        k1, k2, d1, d2 = pack_units[i, 0], pack_units[i, 1], pack_units[i, 2], pack_units[i, 3]
        lx, ly, lz = pack_units[i, 4], pack_units[i, 5], pack_units[i, 6]
        rsx, rsy, rsz = pack_units[i, 7], pack_units[i, 8], pack_units[i, 9]
        rzx, rzy, rzz = pack_units[i, 10], pack_units[i, 11], pack_units[i, 12]
        ax, ay, az = pack_units[i, 13], pack_units[i, 14], pack_units[i, 15]
        tilt, tilt_rate = x[a0 + i], x[ad0 + i]
        s1, s2 = x[om0 + 2 * i], x[om0 + 1 + 2 * i]
        t1 = k1 * s1 * s1
        t2 = k2 * s2 * s2
        drag_q = d1 * s1 * s1 + d2 * s2 * s2
        sin_a, cos_a = math.sin(tilt), math.cos(tilt)
        thrust = t1 + t2
        lat, vert = thrust * sin_a, thrust * cos_a
        fx += lat * lx
        fy += lat * ly
        fz += lat * lz - vert
        mx += lat * rsx - vert * rzx + drag_q * sin_a * lx
        my += lat * rsy - vert * rzy + drag_q * sin_a * ly
        mz += lat * rsz - vert * rzz + drag_q * (sin_a * lz - cos_a)
        friction = hinge_friction * tilt_rate
        if coulomb != 0.0:
            friction += coulomb * math.tanh(tilt_rate * inv_smoothing)
        out[ad0 + i] = lever * (t1 - t2) - friction  # the hinge torque, until ω̇ is known
        fric_x += friction * ax
        fric_y += friction * ay
        fric_z += friction * az
        spin_momentum = hinge_inertia * tilt_rate
        hx += spin_momentum * ax
        hy += spin_momentum * ay
        hz += spin_momentum * az
        e1 = u[2 * i] * max_speed - s1
        e2 = u[2 * i + 1] * max_speed - s2
        out[om0 + 2 * i] = e1 * (inv_up if e1 > 0.0 else inv_down)
        out[om0 + 2 * i + 1] = e2 * (inv_up if e2 > 0.0 else inv_down)
    if aero:
        fx, fy, fz = fx + drag[0], fy + drag[1], fz + drag[2]
        mx, my, mz = mx + drag[3], my + drag[4], mz + drag[5]
    force[0], force[1], force[2] = fx, fy, fz
    bx = mx + fric_x - (oy * hz - oz * hy)
    by = my + fric_y - (oz * hx - ox * hz)
    bz = mz + fric_z - (ox * hy - oy * hx)
    wdx = J_inv[0, 0] * bx + J_inv[0, 1] * by + J_inv[0, 2] * bz
    wdy = J_inv[1, 0] * bx + J_inv[1, 1] * by + J_inv[1, 2] * bz
    wdz = J_inv[2, 0] * bx + J_inv[2, 1] * by + J_inv[2, 2] * bz
    inv_hinge_inertia = s[_INV_HINGE_INERTIA]
    for i in range(n_units):
        ax, ay, az = pack_units[i, 13], pack_units[i, 14], pack_units[i, 15]
        torque = out[ad0 + i]
        out[a0 + i] = x[ad0 + i]
        out[ad0 + i] = torque * inv_hinge_inertia - (ax * wdx + ay * wdy + az * wdz)
    inv_m = s[_INV_MASS]
    out[0], out[1], out[2] = x[3], x[4], x[5]
    out[3] = (
        (1 - 2 * (qy * qy + qz * qz)) * fx
        + 2 * (qx * qy - w * qz) * fy
        + 2 * (qx * qz + w * qy) * fz
    ) * inv_m
    out[4] = (
        2 * (qx * qy + w * qz) * fx
        + (1 - 2 * (qx * qx + qz * qz)) * fy
        + 2 * (qy * qz - w * qx) * fz
    ) * inv_m
    out[5] = (
        2 * (qx * qz - w * qy) * fx
        + 2 * (qy * qz + w * qx) * fy
        + (1 - 2 * (qx * qx + qy * qy)) * fz
    ) * inv_m + s[_GRAVITY]
    out[6] = 0.5 * (-qx * ox - qy * oy - qz * oz)
    out[7] = 0.5 * (w * ox + qy * oz - qz * oy)
    out[8] = 0.5 * (w * oy - qx * oz + qz * ox)
    out[9] = 0.5 * (w * oz + qx * oy - qy * ox)
    out[10], out[11], out[12] = wdx, wdy, wdz


@njit(cache=True)
def _ground_contact(x: _Array, ground_z_m: float) -> bool:
    """model._ground_contact, in place."""
    if x[2] < ground_z_m or x[5] < 0.0:
        return False
    w, qx, qy, qz = x[6], x[7], x[8], x[9]
    yaw = math.atan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    x[2] = ground_z_m
    x[3] = x[4] = x[5] = 0.0
    x[10] = x[11] = x[12] = 0.0
    x[6], x[7], x[8], x[9] = math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0)
    return True


@njit(cache=True)
def advance_frame(x: _Array, throttle: _Array, consts: _Array, frame: _Array, work: _Array) -> None:
    """`frame[STEPS]` RK4 steps in place on `x` with the clipped throttles held (failed rotors
    at 0) and ground contact after each if asked; `work` (6, n) is scratch."""
    n = x.shape[0]
    n_units = int(consts[_N_UNITS])
    hinge_pos = consts[_HINGE_POS : _HINGE_POS + 3 * n_units].reshape((n_units, 3))
    units_at = _HINGE_POS + 3 * n_units
    pack_units = consts[units_at : units_at + UNIT_FIELDS * n_units].reshape((n_units, UNIT_FIELDS))
    J_diag = consts[_J_DIAG : _J_DIAG + 3]
    J_inv = consts[_J_INV : _J_INV + 9].reshape((3, 3))
    dt, aero = consts[_DT], consts[_AERO] != 0.0
    wind = frame[_WIND0 : _WIND0 + 3]
    drag = frame[_DRAG0 : _DRAG0 + 6]
    force = frame[_FORCE0 : _FORCE0 + 3]
    u = work[5]
    for r in range(throttle.shape[0]):
        v = throttle[r]
        if v != v or frame[FAILED + r] != 0.0:
            u[r] = 0.0
        else:
            clipped = v if v > 0.0 else 0.0  # max(0.0, v)
            u[r] = clipped if clipped < 1.0 else 1.0  # min(1.0, ·)
    k1, k2, k3, k4, tmp = work[0], work[1], work[2], work[3], work[4]
    half = 0.5 * dt
    sixth = dt / 6.0
    touching = False
    use_ground, ground_z_m = frame[USE_GROUND] != 0.0, frame[GROUND_Z]
    for _ in range(int(frame[STEPS])):
        if aero:
            _drag(x, wind, pack_units, hinge_pos, consts[_ROTOR_DRAG], consts[_BODY_DRAG], drag)
        _derivative(x, u, pack_units, J_diag, J_inv, consts, aero, drag, k1, force)
        for j in range(n):
            tmp[j] = x[j] + half * k1[j]
        _derivative(tmp, u, pack_units, J_diag, J_inv, consts, aero, drag, k2, force)
        for j in range(n):
            tmp[j] = x[j] + half * k2[j]
        _derivative(tmp, u, pack_units, J_diag, J_inv, consts, aero, drag, k3, force)
        for j in range(n):
            tmp[j] = x[j] + dt * k3[j]
        _derivative(tmp, u, pack_units, J_diag, J_inv, consts, aero, drag, k4, force)
        for j in range(n):
            x[j] = x[j] + sixth * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
        w, qx, qy, qz = x[6], x[7], x[8], x[9]
        norm = math.sqrt(w * w + qx * qx + qy * qy + qz * qz)
        if norm > 0.0:
            x[6], x[7], x[8], x[9] = w / norm, qx / norm, qy / norm, qz / norm
        if use_ground:
            touching = _ground_contact(x, ground_z_m)
    frame[TOUCHING] = 1.0 if touching else 0.0


@njit(cache=True)
def truth_into(x: _Array, consts: _Array, frame: _Array, out: _Array) -> None:
    """model.OctoPhysics.truth into the truth part of a frame's values (layout.py, all but
    the time): the state, rotor thrusts k_T Ω², unit thrusts, the specific force (−g e_z in
    body axes while supported, else the last body force / m), unit rates a_i·ω + α̇_i, wind."""
    n = x.shape[0]
    n_units = int(consts[_N_UNITS])
    om0 = 13 + 2 * n_units
    units_at = _HINGE_POS + 3 * n_units
    for j in range(n):
        out[STATE + j] = x[j]
    for i in range(n_units):
        for r in range(2):
            speed = x[om0 + 2 * i + r]
            out[MOTOR_THRUST + 2 * i + r] = consts[units_at + UNIT_FIELDS * i + r] * (speed * speed)
        out[UNIT_THRUST + i] = out[MOTOR_THRUST + 2 * i] + out[MOTOR_THRUST + 2 * i + 1]
        ax = consts[units_at + UNIT_FIELDS * i + 13]
        ay = consts[units_at + UNIT_FIELDS * i + 14]
        az = consts[units_at + UNIT_FIELDS * i + 15]
        out[UNIT_RATE + i] = ax * x[10] + ay * x[11] + az * x[12] + x[13 + n_units + i]
    at = SPECIFIC_FORCE
    if frame[SUPPORTED] != 0.0:
        w, qx, qy, qz = x[6], x[7], x[8], x[9]
        vz = -consts[_GRAVITY]
        out[at] = (
            (1 - 2 * (qy * qy + qz * qz)) * 0.0
            + 2 * (qx * qy + w * qz) * 0.0
            + 2 * (qx * qz - w * qy) * vz
        )
        out[at + 1] = (
            2 * (qx * qy - w * qz) * 0.0
            + (1 - 2 * (qx * qx + qz * qz)) * 0.0
            + 2 * (qy * qz + w * qx) * vz
        )
        out[at + 2] = (
            2 * (qx * qz + w * qy) * 0.0
            + 2 * (qy * qz - w * qx) * 0.0
            + (1 - 2 * (qx * qx + qy * qy)) * vz
        )
    else:
        inv_m = consts[_INV_MASS]
        out[at] = frame[_FORCE0] * inv_m
        out[at + 1] = frame[_FORCE0 + 1] * inv_m
        out[at + 2] = frame[_FORCE0 + 2] * inv_m
    for k in range(3):
        out[_TRUTH_WIND + k] = frame[_WIND0 + k]


_FT_M = 0.3048
_KT_MPS = 1852.0 / 3600.0
_SQRT3 = math.sqrt(3.0)


@njit(cache=True)
def _second_order(
    filt: _Array, at: int, sigma: float, length_m: float, speed_mps: float, dt_s: float,
    n1: float, n2: float,
) -> float:  # fmt: skip
    """wind._SecondOrder.step on filt[at], filt[at + 1] (x1, x2), started by filt[0]."""
    p = speed_mps / length_m
    if filt[0] == 0.0:
        filt[at] = sigma / (2.0 * p * p) * n1
        filt[at + 1] = sigma / (2.0 * p) * n2
    else:
        q = sigma * sigma / p
        e = math.exp(-p * dt_s)
        a = 2.0 * p
        ea = math.exp(-a * dt_s)
        i0 = (1.0 - ea) / a
        i1 = (i0 - dt_s * ea) / a
        i2 = (2.0 * i1 - dt_s * dt_s * ea) / a
        q11 = q * i2
        q12 = q * (i1 - p * i2)
        q22 = q * (i0 - 2.0 * p * i1 + p * p * i2)
        l11 = math.sqrt(q11)
        l21 = q12 / l11
        rest = q22 - l21 * l21
        l22 = math.sqrt(rest if rest > 0.0 else 0.0)  # max(0.0, ·)
        f11, f12 = e * (1.0 + p * dt_s), e * dt_s
        f21, f22 = -e * p * p * dt_s, e * (1.0 - p * dt_s)
        x1, x2 = filt[at], filt[at + 1]
        filt[at] = f11 * x1 + f12 * x2 + l11 * n1
        filt[at + 1] = f21 * x1 + f22 * x2 + l21 * n1 + l22 * n2
    return p * p * filt[at] + _SQRT3 * p * filt[at + 1]


@njit(cache=True)
def turbulence_step(
    filt: _Array, draws: _Array, row: int, height_m: float, w20_kt: float, speed_mps: float,
    dt_s: float, out: _Array,
) -> None:  # fmt: skip
    """wind.WindField.turbulence: the three Dryden filters (filt: started, u, v x1 x2, w x1 x2)
    one step on row `row` of their stream's draws (u one, v two, w two, in that order)."""
    h_ft = height_m / _FT_M
    h_ft = h_ft if h_ft > 10.0 else 10.0  # max(_MIN_HEIGHT_FT, ·)
    h_ft = h_ft if h_ft < 1000.0 else 1000.0  # min(_MAX_HEIGHT_FT, ·)
    base = 0.177 + 0.000823 * h_ft
    sigma_w = 0.1 * w20_kt * _KT_MPS
    length_u, length_w = h_ft / base**1.2 * _FT_M, h_ft * _FT_M
    sigma_u = sigma_w / base**0.4
    n = draws[row]
    if filt[0] == 0.0:
        filt[1] = sigma_u * n[0]
    else:
        decay = math.exp(-speed_mps * dt_s / length_u)
        gain = sigma_u * math.sqrt(1.0 - decay * decay)
        filt[1] = decay * filt[1] + gain * n[0]
    out[0] = filt[1]
    out[1] = _second_order(filt, 2, sigma_u, length_u, speed_mps, dt_s, n[1], n[2])
    out[2] = _second_order(filt, 4, sigma_w, length_w, speed_mps, dt_s, n[3], n[4])
    filt[0] = 1.0
