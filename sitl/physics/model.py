"""Rigid body with four passively hinged units and eight lagged rotors, integrated by RK4.

The equations, frames and simplifications are written out in docs/physics.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from types import ModuleType

import numpy as np

from firmware_model import ROTOR_COUNT, UNIT_COUNT, Effectiveness, Vehicle
from firmware_model.rotation import Vec

from . import layout
from ._rotation import to_body
from .core import compiled_kernels, resolve_core
from .layout import STATE_SIZE
from .noise import Stream, stream_rng
from .wind import WindField
from .world import World, ideal_world

__all__ = ["STATE_SIZE", "OctoPhysics", "PhysicsTruth"]

# State layout: p(3) v(3) q(4) ω(3) α(units) α̇(units) Ω(rotors); offsets as plain ints for
# the derivative's inner loop.
_A0 = 13
_AD0 = _A0 + UNIT_COUNT
_OM0 = _AD0 + UNIT_COUNT
_P, _V, _Q, _W, _A, _AD, _OM = (
    slice(0, 3),
    slice(3, 6),
    slice(6, 10),
    slice(10, _A0),
    slice(_A0, _AD0),
    slice(_AD0, _OM0),
    slice(_OM0, STATE_SIZE),
)
_E_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class _CompiledFrame:
    """The compiled core of one OctoPhysics: its kernel, packed constants and frame arrays."""

    kernels: ModuleType  # sitl.physics._compiled: the kernel and its frame layout
    consts: np.ndarray
    frame: np.ndarray  # the kernel's per-frame inputs and outputs, in the kernels' layout
    work: np.ndarray = field(default_factory=lambda: np.zeros((6, STATE_SIZE)))


@dataclass(frozen=True)
class PhysicsTruth:
    """The simulated vehicle's true state, as the sensors and the metrics see it."""

    time_s: float
    pos_ned_m: Vec
    vel_ned_mps: Vec
    q_wb: Vec
    rates_body_rps: Vec
    tilt_rad: Vec  # α_i
    tilt_rate_rps: Vec  # α̇_i, relative to the body
    unit_rate_rps: Vec  # each unit's inertial rate about its arm: a_i·ω + α̇_i
    motor_thrust_n: Vec  # eight rotor thrusts
    unit_thrust_n: Vec  # T_i = t_i1 + t_i2
    specific_force_body_mps2: Vec  # R^T(a − g e_z), what an ideal accelerometer reads
    wind_ned_mps: Vec  # the wind held over the last frame (mean + turbulence + gusts)

    @classmethod
    def from_values(cls, values: np.ndarray) -> PhysicsTruth:
        """The truth part of one frame's values (layout.py), every field a view into it."""
        state = values[layout.STATE : layout.STATE + STATE_SIZE]
        return cls(
            time_s=float(values[layout.TIME]),
            pos_ned_m=state[_P],
            vel_ned_mps=state[_V],
            q_wb=state[_Q],
            rates_body_rps=state[_W],
            tilt_rad=state[_A],
            tilt_rate_rps=state[_AD],
            unit_rate_rps=values[layout.UNIT_RATE : layout.UNIT_RATE + UNIT_COUNT],
            motor_thrust_n=values[layout.MOTOR_THRUST : layout.MOTOR_THRUST + ROTOR_COUNT],
            unit_thrust_n=values[layout.UNIT_THRUST : layout.UNIT_THRUST + UNIT_COUNT],
            specific_force_body_mps2=values[layout.SPECIFIC_FORCE : layout.SPECIFIC_FORCE + 3],
            wind_ned_mps=values[layout.WIND : layout.WIND + 3],
        )

    @property
    def finite(self) -> bool:
        """False once the integration has blown up."""
        return bool(np.all(np.isfinite(self.pos_ned_m)) and np.all(np.isfinite(self.q_wb)))


class OctoPhysics:
    """6-DoF body + four 1-DoF hinged units + eight first-order rotors; fixed-step RK4.

    The world adds wind and drag, asymmetric motor lag, a thrust spread and thrust-map error
    and hinge Coulomb friction; its new draws come from their own streams, so the `ideal`
    world flies bit for bit as before worlds. `core` picks who integrates a frame (core.py):
    the compiled kernels or this class's plain-Python reference, which computes the same."""

    def __init__(
        self,
        vehicle: Vehicle,
        seed: int = 0,
        world: World | None = None,
        core: str | None = None,
    ) -> None:
        world = world if world is not None else ideal_world()
        body, rotor, unit = vehicle.body, vehicle.rotor, vehicle.unit
        act, aero = world.actuators, world.aero
        eff = Effectiveness.from_geometry(vehicle.geometry)
        rng = np.random.default_rng(seed)
        spread_frac = act.spread_frac if act.spread_frac is not None else rotor.spread_frac
        spread = 1.0 + spread_frac * rng.standard_normal((2, ROTOR_COUNT))
        self.world = world
        self.dt_s = 1.0 / vehicle.rates.physics_hz
        self.mass_kg = body.mass_kg
        self.gravity_mps2 = body.gravity_mps2
        self.thrust_map_error_frac = 0.0  # true k_T = the file's × (1 + this)
        if act.thrust_map_error_max_frac > 0.0:
            limit = act.thrust_map_error_max_frac
            self.thrust_map_error_frac = float(
                stream_rng(seed, Stream.THRUST_MAP).uniform(-limit, limit)
            )
        true_k_thrust = rotor.thrust_coefficient_n_s2 * (1.0 + self.thrust_map_error_frac)
        self.k_thrust = true_k_thrust * spread[0]
        self.max_speed_rps = rotor.max_speed_rps
        self.arm = eff.arm_axis
        self.hinge_inertia = unit.hinge_inertia_kgm2
        # The body alone, without the units' inertia about their own hinges.
        J_body = np.diag(body.inertia_kgm2) - self.hinge_inertia * self.arm.T @ self.arm
        if np.any(np.linalg.eigvalsh(J_body) <= 0.0):
            raise ValueError("inertia must exceed the units' hinge inertia about every axis")
        # Plain floats for the derivative's inner loop: numpy's per-call cost dominates there.
        self._k_thrust = self.k_thrust.tolist()
        self._k_drag = (rotor.drag_coefficient_nm_s2 * spread[1] * np.array(rotor.spin)).tolist()
        self._k_drag_abs = [abs(k) for k in self._k_drag]
        self._lateral = [tuple(v) for v in eff.lateral_axis.tolist()]
        self._arm = [tuple(v) for v in self.arm.tolist()]
        self._r_cross_s = [tuple(v) for v in np.cross(eff.joint_pos_m, eff.lateral_axis).tolist()]
        self._r_cross_z = [tuple(v) for v in np.cross(eff.joint_pos_m, _E_Z).tolist()]
        self._J_diag = [float(v) for v in body.inertia_kgm2]
        # Per unit: both rotors' k_T and drag, then s_i, r_i × s_i, r_i × e_z, a_i.
        self._units = [
            (*self._k_thrust[2 * i : 2 * i + 2], *self._k_drag[2 * i : 2 * i + 2], *geometry)
            for i, geometry in enumerate(
                zip(self._lateral, self._r_cross_s, self._r_cross_z, self._arm, strict=True)
            )
        ]
        self._J_body_inv = [tuple(row) for row in np.linalg.inv(J_body).tolist()]
        self._inv_mass = 1.0 / body.mass_kg
        self._inv_hinge_inertia = 1.0 / self.hinge_inertia
        tau_up = act.time_constant_up_s or rotor.time_constant_s
        tau_down = act.time_constant_down_s or rotor.time_constant_s
        self._inv_tau_up, self._inv_tau_down = 1.0 / tau_up, 1.0 / tau_down
        self._max_speed = rotor.max_speed_rps
        self._hinge_friction = unit.hinge_friction_nms
        self._coulomb_nm = act.hinge_coulomb_friction_nm
        self._inv_coulomb_smoothing = 1.0 / act.hinge_coulomb_smoothing_rps
        # Drag: per unit its hinge position r_i (where the model puts both rotors) and s_i.
        self._rotor_drag = aero.rotor_drag_n_per_radps_mps
        self._body_drag = 0.5 * aero.air_density_kgpm3 * aero.body_drag_area_m2
        self._aero = self._rotor_drag > 0.0 or self._body_drag > 0.0
        self._drag_wrench = (0.0,) * 6
        self._drag_geometry = [
            (tuple(r), lateral)
            for r, lateral in zip(eff.joint_pos_m.tolist(), self._lateral, strict=True)
        ]
        self.core = resolve_core(core)
        wind = WindField(world.wind, seed, compiled=self.core == "compiled")
        self._wind_field = wind if wind.active else None
        self._wind = [0.0, 0.0, 0.0]
        self._force_body = (0.0, 0.0, 0.0)  # Σ body forces of the last derivative evaluation
        self._supported = False  # resting on something: the accelerometer reads the reaction
        self._lever_m = vehicle.geometry.lever_half_length_m
        self.initial_perturbation = rng.standard_normal(6)
        self.time_s = 0.0
        self.state = np.zeros(STATE_SIZE)
        self.failed_rotors: frozenset[int] = frozenset()
        self._compiled = self._pack() if self.core == "compiled" else None

    def _pack(self) -> _CompiledFrame:
        """The compiled core's constants, packed once from the reference's own."""
        kernels = compiled_kernels()
        assert kernels is not None  # resolve_core chose "compiled"
        scalars = [
            self.dt_s,
            float(self._aero),
            self._inv_mass,
            self.gravity_mps2,
            self._inv_hinge_inertia,
            self.hinge_inertia,
            self._inv_tau_up,
            self._inv_tau_down,
            self._max_speed,
            self._hinge_friction,
            self._coulomb_nm,
            self._inv_coulomb_smoothing,
            self._lever_m,
            self._rotor_drag,
            self._body_drag,
        ]
        units = [[v for part in unit for v in np.ravel(part).tolist()] for unit in self._units]
        consts = kernels.pack_constants(
            scalars, self._J_diag, self._J_body_inv, [r for r, _ in self._drag_geometry], units
        )
        return _CompiledFrame(kernels, consts, np.zeros(kernels.FRAME_SIZE))

    def reset_hover(
        self, pos_ned_m: Vec, pos_sigma_m: float = 0.0, att_sigma_rad: float = 0.0
    ) -> None:
        """Start in trimmed hover at a position, displaced by the seed's perturbation."""
        offset = self.initial_perturbation
        self.time_s = 0.0
        self.state = np.zeros(STATE_SIZE)
        self.state[_P] = np.asarray(pos_ned_m, dtype=float) + pos_sigma_m * offset[:3]
        half = 0.5 * att_sigma_rad * offset[3:]
        q = np.array([1.0, half[0], half[1], half[2]])
        self.state[_Q] = q / np.linalg.norm(q)
        hover_thrust_n = self.mass_kg * self.gravity_mps2 / ROTOR_COUNT
        self.state[_OM] = np.sqrt(hover_thrust_n / self.k_thrust)
        self._supported = False
        x = self.state.tolist()
        if self._aero:
            self._drag_wrench = self._drag(x)
        self._derivative(x, self.hover_throttle().tolist())  # sets the accelerometer's force
        if self._compiled is not None:  # which the compiled core keeps in its frame
            self._compiled.frame[self._compiled.kernels.FORCE] = self._force_body

    def hover_throttle(self) -> Vec:
        """The throttles that hold the trimmed hover of `reset_hover`."""
        throttle: Vec = self.state[_OM] / self.max_speed_rps
        return throttle

    def spin_down(self) -> None:
        """Stop the rotors (a vehicle sitting disarmed, held up by whatever it sits on)."""
        self.state[_OM] = 0.0
        self._supported = True

    def rest_on_ground(self, ground_z_m: float = 0.0) -> bool:
        """Contact with flat ground (see `_ground_contact`); True while in contact."""
        x = self.state.tolist()
        touching = _ground_contact(x, ground_z_m)
        if touching:
            self.state = np.array(x)
        self._supported = touching
        return touching

    def fail_rotor(self, rotor: int, failed: bool = True) -> None:
        """Stop rotor `rotor` (0-based, unit-major): its speed decays to 0 with the rotor lag
        whatever its command, until it is restored (failed=False)."""
        if not 0 <= rotor < ROTOR_COUNT:
            raise ValueError(f"rotor index must be 0..{ROTOR_COUNT - 1}, got {rotor}")
        rotors = set(self.failed_rotors)
        if failed:
            rotors.add(rotor)
        else:
            rotors.discard(rotor)
        self.failed_rotors = frozenset(rotors)
        if self._compiled is not None:
            self._compiled.frame[self._compiled.kernels.FAILED + rotor] = failed

    def hold(self, steps: int) -> None:
        """Let `steps` periods pass with the vehicle held as it is (on its stand, before the FC
        first arms): time moves, the state does not, and the stand's reaction is felt (the
        accelerometer reads −g e_z, whatever the rotors and the wind push)."""
        self._supported = True
        for _ in range(steps):
            self.time_s += self.dt_s

    def step(self, throttle: Vec) -> None:
        """Advance one physics period with the throttles held (zero-order hold)."""
        self.advance(throttle, 1)

    def advance(self, throttle: Vec, steps: int, ground_z_m: float | None = None) -> None:
        """Advance `steps` physics periods with the throttles held, with ground contact after
        each when a ground height is given; the reference keeps the state in plain floats in
        between, the compiled core advances the `state` array in place."""
        if self._compiled is not None:
            self._advance_compiled(self._compiled, throttle, steps, ground_z_m)
            return
        u = [min(1.0, max(0.0, v)) if v == v else 0.0 for v in np.asarray(throttle).tolist()]
        if self.failed_rotors:  # a failed rotor answers no command (once a frame, not per step)
            for rotor in self.failed_rotors:
                u[rotor] = 0.0
        x = self.state.tolist()
        if self._wind_field is not None:  # held over the frame
            self._wind = self._wind_field.sample(self.time_s, -x[2], steps * self.dt_s)
        touching = False
        for _ in range(steps):
            x = self._rk4(x, u)
            if ground_z_m is not None:
                touching = _ground_contact(x, ground_z_m)
            self.time_s += self.dt_s
        self._supported = touching
        self.state = np.array(x)

    def _advance_compiled(
        self, compiled: _CompiledFrame, throttle: Vec, steps: int, ground_z_m: float | None
    ) -> None:
        """`advance` by the compiled kernel, in place on the state: the same floats."""
        frame, kernels = compiled.frame, compiled.kernels
        if self._wind_field is not None:
            height_m = -float(self.state[2])
            self._wind = self._wind_field.sample(self.time_s, height_m, steps * self.dt_s)
            frame[kernels.WIND] = self._wind
        frame[kernels.STEPS] = steps
        frame[kernels.GROUND_Z] = 0.0 if ground_z_m is None else ground_z_m
        frame[kernels.USE_GROUND] = ground_z_m is not None
        kernels.advance_frame(
            self.state, np.asarray(throttle, dtype=float), compiled.consts, frame, compiled.work
        )
        for _ in range(steps):
            self.time_s += self.dt_s
        self._supported = bool(frame[kernels.TOUCHING])

    def _rk4(self, x: list[float], u: list[float]) -> list[float]:
        """One classical Runge–Kutta step of `dt_s`, the quaternion renormalised."""
        dt = self.dt_s
        half = 0.5 * dt
        if self._aero:  # drag changes over seconds: held over the step, evaluated once
            self._drag_wrench = self._drag(x)
        k1 = self._derivative(x, u)
        k2 = self._derivative([a + half * b for a, b in zip(x, k1, strict=True)], u)
        k3 = self._derivative([a + half * b for a, b in zip(x, k2, strict=True)], u)
        k4 = self._derivative([a + dt * b for a, b in zip(x, k3, strict=True)], u)
        sixth = dt / 6.0
        new = [
            a + sixth * (b1 + 2.0 * b2 + 2.0 * b3 + b4)
            for a, b1, b2, b3, b4 in zip(x, k1, k2, k3, k4, strict=True)
        ]
        w, qx, qy, qz = new[6:10]
        norm = math.sqrt(w * w + qx * qx + qy * qy + qz * qz)
        if norm > 0.0:
            new[6:10] = [w / norm, qx / norm, qy / norm, qz / norm]
        return new

    def _drag(self, x: list[float]) -> tuple[float, float, float, float, float, float]:
        """Body force and moment of drag on the air-relative velocity: per unit −k_rd(Ω1 + Ω2)v⊥
        at its hinge (Gazebo's rotor drag, v⊥ ⊥ the thrust axis d_i), and −½ρC_dA|v|v."""
        wind_n, wind_e, wind_d = self._wind
        ox, oy, oz = x[10:13]
        vx, vy, vz = to_body(x[6:10], (x[3] - wind_n, x[4] - wind_e, x[5] - wind_d))
        body = -self._body_drag * math.sqrt(vx * vx + vy * vy + vz * vz)
        fx, fy, fz = body * vx, body * vy, body * vz
        mx = my = mz = 0.0
        k_drag = self._rotor_drag
        for i, ((rx, ry, rz), (lx, ly, lz)) in enumerate(self._drag_geometry):
            sin_a, cos_a = math.sin(x[_A0 + i]), math.cos(x[_A0 + i])
            dx, dy, dz = sin_a * lx, sin_a * ly, sin_a * lz - cos_a
            # the air-relative velocity at the hinge, v + ω × r_i, less its part along d_i
            ux = vx + oy * rz - oz * ry
            uy = vy + oz * rx - ox * rz
            uz = vz + ox * ry - oy * rx
            along = ux * dx + uy * dy + uz * dz
            gain = -k_drag * (x[_OM0 + 2 * i] + x[_OM0 + 2 * i + 1])
            px = gain * (ux - along * dx)
            py = gain * (uy - along * dy)
            pz = gain * (uz - along * dz)
            fx, fy, fz = fx + px, fy + py, fz + pz
            mx += ry * pz - rz * py
            my += rz * px - rx * pz
            mz += rx * py - ry * px
        return fx, fy, fz, mx, my, mz

    def shaft_power_w(self) -> float:
        """Σ k_Q Ω³: the mechanical power the eight motors deliver (drag torque k_Q Ω² at Ω)."""
        omega = self.state[_OM].tolist()
        return sum(k * w * w * w for k, w in zip(self._k_drag_abs, omega, strict=True))

    def truth(self) -> PhysicsTruth:
        """The current true state."""
        values = np.empty(layout.TRUTH_SIZE)
        self.truth_into(values)
        return PhysicsTruth.from_values(values)

    def truth_into(self, values: np.ndarray) -> None:
        """The current true state into the truth part of one frame's values (layout.py)."""
        values[layout.TIME] = self.time_s
        if self._compiled is not None:
            self._compiled.kernels.truth_into(*self.truth_kernel_args(), values)
            return
        x = self.state
        values[layout.STATE : layout.STATE + STATE_SIZE] = x
        motor_thrust = self.k_thrust * x[_OM] ** 2
        values[layout.MOTOR_THRUST : layout.MOTOR_THRUST + ROTOR_COUNT] = motor_thrust
        values[layout.UNIT_THRUST : layout.UNIT_THRUST + UNIT_COUNT] = (
            motor_thrust[0::2] + motor_thrust[1::2]
        )
        if self._supported:  # at rest on the ground the reaction cancels gravity: −g e_z
            specific_force = to_body(x[_Q].tolist(), (0.0, 0.0, -self.gravity_mps2))
        else:
            specific_force = [f * self._inv_mass for f in self._force_body]
        values[layout.SPECIFIC_FORCE : layout.SPECIFIC_FORCE + 3] = specific_force
        wx, wy, wz = x[_W].tolist()
        values[layout.UNIT_RATE : layout.UNIT_RATE + UNIT_COUNT] = [
            ax * wx + ay * wy + az * wz + rate  # a_i·ω + α̇_i, in the kernel's order
            for (ax, ay, az), rate in zip(self._arm, x[_AD].tolist(), strict=True)
        ]
        values[layout.WIND : layout.WIND + 3] = self._wind

    def truth_kernel_args(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The compiled core's state, constants and frame, the frame's support flag current:
        what its kernels that read the truth take first (truth_into, sample_frame)."""
        compiled = self._compiled
        if compiled is None:
            raise ValueError("the reference physics core has no compiled kernels")
        compiled.frame[compiled.kernels.SUPPORTED] = self._supported
        return self.state, compiled.consts, compiled.frame

    def _derivative(self, x: list[float], throttle: list[float]) -> list[float]:
        """ẋ for the state layout above; plain floats, as numpy's per-call cost dominates here."""
        w, qx, qy, qz, ox, oy, oz = x[6:13]
        fx = fy = fz = mx = my = mz = 0.0
        fric_x = fric_y = fric_z = 0.0
        j0, j1, j2 = self._J_diag
        hx, hy, hz = j0 * ox, j1 * oy, j2 * oz
        hinge_torque = []
        speed_dot = []
        max_speed, inv_up, inv_down = self._max_speed, self._inv_tau_up, self._inv_tau_down
        coulomb, inv_smoothing = self._coulomb_nm, self._inv_coulomb_smoothing
        hinge_friction, lever, hinge_inertia = (
            self._hinge_friction,
            self._lever_m,
            self.hinge_inertia,
        )
        for i, (k1, k2, d1, d2, lateral, r_cross_s, r_cross_z, arm) in enumerate(self._units):
            tilt, tilt_rate = x[_A0 + i], x[_AD0 + i]
            s1, s2 = x[_OM0 + 2 * i], x[_OM0 + 1 + 2 * i]
            t1 = k1 * s1 * s1
            t2 = k2 * s2 * s2
            drag = d1 * s1 * s1 + d2 * s2 * s2
            sin_a, cos_a = math.sin(tilt), math.cos(tilt)
            thrust = t1 + t2
            lat, vert = thrust * sin_a, thrust * cos_a
            lx, ly, lz = lateral
            rsx, rsy, rsz = r_cross_s
            rzx, rzy, rzz = r_cross_z
            # f_i = lat·s_i − vert·e_z; r_i × f_i; drag torque along d_i = sin α s_i − cos α e_z.
            fx += lat * lx
            fy += lat * ly
            fz += lat * lz - vert
            mx += lat * rsx - vert * rzx + drag * sin_a * lx
            my += lat * rsy - vert * rzy + drag * sin_a * ly
            mz += lat * rsz - vert * rzz + drag * (sin_a * lz - cos_a)
            friction = hinge_friction * tilt_rate
            if coulomb:
                friction += coulomb * math.tanh(tilt_rate * inv_smoothing)
            hinge_torque.append(lever * (t1 - t2) - friction)
            ax, ay, az = arm
            fric_x += friction * ax
            fric_y += friction * ay
            fric_z += friction * az
            spin_momentum = hinge_inertia * tilt_rate
            hx += spin_momentum * ax
            hy += spin_momentum * ay
            hz += spin_momentum * az
            e1 = throttle[2 * i] * max_speed - s1
            e2 = throttle[2 * i + 1] * max_speed - s2
            speed_dot.append(e1 * (inv_up if e1 > 0.0 else inv_down))
            speed_dot.append(e2 * (inv_up if e2 > 0.0 else inv_down))
        if self._aero:
            dfx, dfy, dfz, dmx, dmy, dmz = self._drag_wrench
            fx, fy, fz = fx + dfx, fy + dfy, fz + dfz
            mx, my, mz = mx + dmx, my + dmy, mz + dmz
        self._force_body = (fx, fy, fz)
        # J_body ω̇ = Σ r_i × f_i + drag + friction reaction − ω × H
        bx = mx + fric_x - (oy * hz - oz * hy)
        by = my + fric_y - (oz * hx - ox * hz)
        bz = mz + fric_z - (ox * hy - oy * hx)
        (j00, j01, j02), (j10, j11, j12), (j20, j21, j22) = self._J_body_inv
        wdx = j00 * bx + j01 * by + j02 * bz
        wdy = j10 * bx + j11 * by + j12 * bz
        wdz = j20 * bx + j21 * by + j22 * bz
        inv_hinge_inertia = self._inv_hinge_inertia
        tilt_acc = [
            torque * inv_hinge_inertia - (ax * wdx + ay * wdy + az * wdz)
            for torque, (ax, ay, az) in zip(hinge_torque, self._arm, strict=True)
        ]
        # Acceleration: R f / m + g e_z, with R from q.
        inv_m = self._inv_mass
        ax_w = (
            (1 - 2 * (qy * qy + qz * qz)) * fx
            + 2 * (qx * qy - w * qz) * fy
            + 2 * (qx * qz + w * qy) * fz
        ) * inv_m
        ay_w = (
            2 * (qx * qy + w * qz) * fx
            + (1 - 2 * (qx * qx + qz * qz)) * fy
            + 2 * (qy * qz - w * qx) * fz
        ) * inv_m
        az_w = (
            2 * (qx * qz - w * qy) * fx
            + 2 * (qy * qz + w * qx) * fy
            + (1 - 2 * (qx * qx + qy * qy)) * fz
        ) * inv_m + self.gravity_mps2
        return [
            x[3],
            x[4],
            x[5],
            ax_w,
            ay_w,
            az_w,
            0.5 * (-qx * ox - qy * oy - qz * oz),
            0.5 * (w * ox + qy * oz - qz * oy),
            0.5 * (w * oy - qx * oz + qz * ox),
            0.5 * (w * oz + qx * oy - qy * ox),
            wdx,
            wdy,
            wdz,
            *x[_AD0:_OM0],
            *tilt_acc,
            *speed_dot,
        ]


def _ground_contact(x: list[float], ground_z_m: float) -> bool:
    """Flat ground: at or below it while not climbing, the body stops there, level at its
    heading (the simplest contact that lets a vehicle sit, take off and land)."""
    if x[2] < ground_z_m or x[5] < 0.0:
        return False
    w, qx, qy, qz = x[6:10]
    yaw = math.atan2(2.0 * (w * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz))
    x[2] = ground_z_m
    x[3:6] = [0.0, 0.0, 0.0]
    x[10:13] = [0.0, 0.0, 0.0]
    x[6:10] = [math.cos(yaw / 2.0), 0.0, 0.0, math.sin(yaw / 2.0)]
    return True
