"""`octo physics`: OctoPhysics behind PX4's simulator API, in lockstep with the FC.

The simulator listens; the FC connects. Each frame sends the HIL messages of the current
state (HIL_SENSOR id 0 last, as it drives the FC's clock) and waits for the
HIL_ACTUATOR_CONTROLS carrying the same time_usec; only then does physics step. A missing
reply is resent after `reply_timeout_s` and reported, so a stalled FC never deadlocks
silently. A new connection starts a new run from the initial state.
"""

from __future__ import annotations

import gc
import math
import select
import sys
import time
from dataclasses import dataclass, field
from typing import Any, TextIO

import numpy as np

from firmware_model import ROTOR_COUNT, Vehicle

from ..geo import DEFAULT_HOME, GeoOrigin
from ..link import Codec, Endpoint, TcpStream, listen_tcp, mavlink, wait_readable
from ..processes.schedstat import SchedSample, sched_sample
from .battery import LipoPack
from .hil import HilEncoder, battery_status
from .model import OctoPhysics
from .sensors import GpsOutage, SensorModel
from .warmup import warm_up
from .world import World, ideal_world

__all__ = ["SIM_COMPONENT_ID", "PhysicsConfig", "PhysicsServer"]

SIM_COMPONENT_ID = 51  # the simulator's component id on the HIL link (the FC ignores ids there)
_SAFETY_ARMED = 128
_LOCKSTEP_FLAG = 1
_STOPPED = np.zeros(ROTOR_COUNT)
_GROUND_Z_M = 0.0
_FAILURE_INSTANCES = {  # MAV_CMD_INJECT_FAILURE units simulated here: their highest instance
    mavlink.FAILURE_UNIT_SYSTEM_MOTOR: ROTOR_COUNT,
    mavlink.FAILURE_UNIT_SENSOR_GPS: 1,
}
_BATTERY_HZ = 10.0  # BATTERY_STATUS to the FC: a power module's rate (PX4's ADC battery: 10 Hz)
_COMPILE_NOTE_S = 2.0  # a warm-up longer than loading cached kernels takes: say it compiled
_REPLY_SPIN_S = 0.002  # the FC replies within a control step's compute time: poll that long


@dataclass(frozen=True)
class PhysicsConfig:
    """Everything `octo physics` takes from its flags."""

    vehicle: Vehicle
    listen: Endpoint
    seed: int = 0
    speed: float = math.inf  # sim seconds per wall second; inf: as fast as lockstep allows
    start_pos_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    airborne: bool = False  # start in trimmed hover at start_pos (scenarios) instead of landed
    pos_sigma_m: float = 0.0
    att_sigma_rad: float = 0.0
    sensor_hz: float | None = None  # None: the vehicle's control rate
    gps_hz: float | None = None  # None: the world's GNSS rate
    reply_timeout_s: float = 1.0  # wall time before a frame is resent
    duration_s: float | None = None  # end each run after this much sim time
    runs: int | None = None  # serve this many connections, then exit (None: forever)
    home: GeoOrigin = DEFAULT_HOME
    world: World = field(default_factory=ideal_world)  # sensors, wind, drag, actuators
    truth_to_fc: bool = (
        True  # False (--no-truth): HIL_STATE_QUATERNION and OCTO_UNIT_STATE withheld
    )
    gps_outage: GpsOutage | None = None  # in sim time from the first arming
    physics_core: str | None = None  # core.PHYSICS_CORES; None: the compiled one


@dataclass
class RunStats:
    """What one run did, for the exit line and the benchmark."""

    frames: int = 0
    resends: int = 0
    sim_time_s: float = 0.0
    wall_time_s: float = 0.0
    final_pos_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0)  # where the run left it
    ended: str = ""
    lockstep_wait_s: float = 0.0  # since the first armed frame, like the next two
    flying_frames: int = 0
    flying_wall_s: float = 0.0
    sched: SchedSample | None = None  # CPU and run-queue time while flying


class PhysicsServer:
    """Accepts FC connections one at a time and flies one run per connection."""

    def __init__(self, config: PhysicsConfig, log: TextIO = sys.stderr) -> None:
        self.config = config
        self.log = log
        self.server = listen_tcp(config.listen)
        self.port = self.server.getsockname()[1]
        sensor_hz = config.sensor_hz or config.vehicle.rates.control_hz
        substeps = config.vehicle.rates.physics_hz / sensor_hz
        if substeps < 1 or abs(substeps - round(substeps)) > 1e-9:
            raise ValueError(
                f"--sensor-hz {sensor_hz:g} must divide the physics rate "
                f"{config.vehicle.rates.physics_hz:g} Hz"
            )
        self.substeps = round(substeps)
        self.frame_dt_s = 1.0 / sensor_hz
        self.ignored_commands = 0  # COMMAND_LONGs from the FC that are no motor failure

    def serve(self) -> list[RunStats]:
        """Serve runs until `runs` are done (or forever); returns their stats."""
        done: list[RunStats] = []
        host = self.config.listen.host
        started = time.perf_counter()
        if warm_up(self.config.vehicle, self.config.physics_core):
            spent_s = time.perf_counter() - started
            if spent_s > _COMPILE_NOTE_S:  # a fresh clone: numba compiled, later starts load
                self._say(f"compiled the physics kernels in {spent_s:.1f} s (cached from now on)")
        self._say(f"listening on tcpin:{host}:{self.port} (the FC connects with --sim)")
        gc.freeze()  # startup's objects out of the collector's view: no 10 ms full collections
        try:
            while self.config.runs is None or len(done) < self.config.runs:
                readable, _, _ = select.select([self.server], [], [], 0.5)
                if not readable:
                    continue
                sock, peer = self.server.accept()
                world = self.config.world
                self._say(f"FC connected from {peer[0]}:{peer[1]}: new run in world {world.name}")
                codec = Codec(
                    1, SIM_COMPONENT_ID, fast=(mavlink.MAVLINK_MSG_ID_HIL_ACTUATOR_CONTROLS,)
                )
                stats = self.run(TcpStream(sock, codec))
                done.append(stats)
        finally:
            self.server.close()
        return done

    def run(self, stream: TcpStream) -> RunStats:
        """One lockstep run over a connected FC."""
        cfg = self.config
        physics = OctoPhysics(cfg.vehicle, cfg.seed, cfg.world, cfg.physics_core)
        physics.reset_hover(np.array(cfg.start_pos_ned_m), cfg.pos_sigma_m, cfg.att_sigma_rad)
        if not cfg.airborne:
            physics.spin_down()
        sensors = SensorModel(
            cfg.world, cfg.vehicle, cfg.seed, self.frame_dt_s, cfg.gps_hz, physics.core
        )
        hil = HilEncoder(cfg.home, cfg.vehicle.body.gravity_mps2, cfg.truth_to_fc, physics.core)
        pack = LipoPack(cfg.world.battery)
        battery_every = max(1, round(1.0 / (_BATTERY_HZ * self.frame_dt_s)))
        stats = RunStats()
        held = True  # on the stand until the FC first arms
        flying_from: float | None = None
        armed_at_s = 0.0
        outage_on = False
        sched_from: SchedSample | None = None
        wall_start = time.perf_counter()
        frame = 0
        sender = stream.codec.main_sender
        try:
            while True:
                if cfg.duration_s is not None and physics.time_s >= cfg.duration_s - 1e-9:
                    stats.ended = "duration reached"
                    break
                # BATTERY_STATUS goes ahead of HIL_SENSOR, which closes the frame.
                battery = battery_status(pack.reading) if frame % battery_every == 0 else None
                payload = hil.encode(sensors.sample(physics), sender, battery)
                time_us = round(physics.time_s * 1e6)
                reply = self._exchange(stream, payload, time_us, stats, physics, sensors)
                if reply is None:
                    stats.ended = "FC disconnected"
                    break
                armed = bool(reply.mode & _SAFETY_ARMED)
                throttle = reply.controls[:ROTOR_COUNT]  # advance() clips, NaN to 0
                if held and armed:
                    armed_at_s = physics.time_s
                    flying_from = time.perf_counter()
                    sched_from = sched_sample()
                    stats.lockstep_wait_s = 0.0
                held = held and not armed
                if not held:
                    stats.flying_frames += 1
                    outage_on = self._scheduled_outage(sensors, physics, armed_at_s, outage_on)
                if held:
                    physics.hold(self.substeps)
                else:
                    physics.advance(throttle if armed else _STOPPED, self.substeps, _GROUND_Z_M)
                pack.draw(physics.shaft_power_w(), self.frame_dt_s)
                frame += 1
                stats.frames = frame
                if math.isfinite(cfg.speed):
                    ahead_s = physics.time_s / cfg.speed - (time.perf_counter() - wall_start)
                    if ahead_s > 0.0:
                        time.sleep(ahead_s)
        except KeyboardInterrupt:
            stats.ended = "stopped"
            raise
        finally:
            stream.close()
            stats.sim_time_s = physics.time_s
            north, east, down = physics.truth().pos_ned_m.tolist()
            stats.final_pos_ned_m = (north, east, down)
            stats.wall_time_s = time.perf_counter() - wall_start
            if flying_from is not None:
                stats.flying_wall_s = time.perf_counter() - flying_from
            now = sched_sample()
            if sched_from is not None and now is not None:
                stats.sched = now - sched_from
            self._report(stats)
        return stats

    def _scheduled_outage(
        self, sensors: SensorModel, physics: OctoPhysics, armed_at_s: float, was_on: bool
    ) -> bool:
        """--gps-outage: silence the receiver over its window (at its edges only, so a failure
        the FC injects is not undone); returns whether the window is on."""
        outage = self.config.gps_outage
        on = outage is not None and outage.covers(physics.time_s - armed_at_s)
        if on != was_on:
            sensors.gps_failed = on
            edge = "began" if on else "ended"
            self._say(f"scheduled GPS outage {edge} at t={physics.time_s:.3f} s")
        return on

    def _report(self, stats: RunStats) -> None:
        line = (
            f"run ended ({stats.ended}): {stats.sim_time_s:.3f} s simulated in "
            f"{stats.wall_time_s:.3f} s, {stats.frames} frames, {stats.resends} resent"
        )
        if stats.flying_frames:
            per_frame_us = 1e6 / stats.flying_frames
            line += (
                f"; armed: {stats.flying_wall_s * per_frame_us:.0f} us a frame, of which "
                f"{stats.lockstep_wait_s * per_frame_us:.0f} us waiting for the FC's reply"
            )
            if stats.sched is not None:
                line += (
                    f"; physics on a CPU {stats.sched.cpu_s * per_frame_us:.0f} us, waiting "
                    f"for one {stats.sched.runqueue_s * per_frame_us:.0f} us a frame"
                )
        self._say(line)
        north, east, down = stats.final_pos_ned_m
        self._say(f"true position at the end {north:.3f}, {east:.3f}, {down:.3f} m (NED)")

    def _exchange(
        self,
        stream: TcpStream,
        payload: bytes,
        time_us: int,
        stats: RunStats,
        physics: OctoPhysics,
        sensors: SensorModel,
    ) -> Any | None:
        """Send a frame and wait for its actuator reply, resending on timeout; a failure the
        FC forwards (COMMAND_LONG, sent before its reply) applies to this frame's step."""
        waited_from = time.perf_counter()  # the send counts: loopback may run the FC in it
        stream.send(payload)
        deadline = time.perf_counter() + self.config.reply_timeout_s
        while not stream.closed:
            timeout = deadline - time.perf_counter()
            if timeout <= 0.0:
                stats.resends += 1
                self._say(f"no actuator reply for t={time_us / 1e6:.3f} s; resending the frame")
                stream.send(payload)
                deadline = time.perf_counter() + self.config.reply_timeout_s
                continue
            if not wait_readable([stream], _REPLY_SPIN_S, timeout):
                continue
            for msg in stream.receive():
                if (
                    msg.get_msgId() == mavlink.MAVLINK_MSG_ID_HIL_ACTUATOR_CONTROLS
                    and msg.time_usec == time_us
                ):
                    stats.lockstep_wait_s += time.perf_counter() - waited_from
                    return msg
                if msg.get_msgId() == mavlink.MAVLINK_MSG_ID_COMMAND_LONG:
                    self._on_command(msg, physics, sensors)
        return None

    def _on_command(self, msg: Any, physics: OctoPhysics, sensors: SensorModel) -> None:
        """MAV_CMD_INJECT_FAILURE from the FC, OFF or OK: a motor (instance 1..8, 0 for all)
        or the GPS receiver (instance 0 or 1, there is one)."""
        unit, instances = msg.param1, _FAILURE_INSTANCES.get(msg.param1, 0)
        if (
            msg.command != mavlink.MAV_CMD_INJECT_FAILURE
            or instances == 0
            or msg.param2 not in (mavlink.FAILURE_TYPE_OK, mavlink.FAILURE_TYPE_OFF)
            or msg.param3 not in range(instances + 1)  # NaN and fractions are not in it
        ):
            self.ignored_commands += 1
            if self.ignored_commands == 1:  # once: a flood must not flood the log too
                self._say(f"ignored command {msg.command} from the FC (only motor or GPS failures)")
            return
        failed = msg.param2 == mavlink.FAILURE_TYPE_OFF
        instance = int(msg.param3)
        if unit == mavlink.FAILURE_UNIT_SENSOR_GPS:
            sensors.gps_failed = failed
            which = "GPS"
        else:
            for rotor in range(ROTOR_COUNT) if instance == 0 else (instance - 1,):
                physics.fail_rotor(rotor, failed)
            which = "every motor" if instance == 0 else f"motor {instance}"
        self._say(f"{which} {'failed' if failed else 'restored'} at t={physics.time_s:.3f} s")

    def _say(self, text: str) -> None:
        self.log.write(f"octo physics: {text}\n")
        self.log.flush()
