"""`octo fc`: the flight controller process — sim link, GCS links, one select() loop.

The FC connects to the simulator (retrying every 0.5 s), answers every HIL_SENSOR id 0 with
one HIL_ACTUATOR_CONTROLS before anything else, then does its ground-station work while
physics integrates. It never exits on simulator loss: it reports it and waits for a new run.
"""

from __future__ import annotations

import gc
import sys
import time
from typing import Any, TextIO

import numpy as np

from firmware_model import CoreStage, VehicleEstimate

from ..geo import DEFAULT_HOME, origin_from_fix
from ..link import (
    Codec,
    TcpStream,
    UdpLink,
    connect_tcp,
    local_bind_for,
    mavlink,
    wait_readable,
)
from ..processes.schedstat import SchedSample, sched_sample
from .commander.battery import FcBattery
from .commander.commander import Commander
from .config import FcConfig, startup_params
from .estimation.estimator import FcEstimation
from .mavlink.gcs import GcsHandler
from .mavlink.links import GcsLink, GcsLinks, StepBuilders
from .mavlink.progress_streams import event_messages
from .mavlink.reporter import GcsReporter
from .mavlink.sensor_streams import BARO_FIELDS
from .mavlink.telemetry import Telemetry
from .simulator.sim_link import SIM_MESSAGES, actuator_reply, failure_command
from .simulator.truth import SimTruth
from .stages import DECODE, ENCODE, ESTIMATOR, TELEMETRY, StageTimes
from .topics.home import HomePosition
from .topics.status import FcStatus

__all__ = ["FlightController"]

M = mavlink
_RECONNECT_S = 0.5
_MAX_SELECT_S = 0.02
_FLUSH_S = 0.01  # GCS output goes out in datagrams at most this old: fewer wake-ups
_CHORES_S = 0.002  # link checks, failsafes and wall-time streams run at most this often
_FRAME_SPIN_S = 0.001  # poll for the next frame while frames follow replies this closely
# With a key, only these may come unsigned (as ArduPilot): a GCS heartbeat feeds the GCS-loss
# failsafe and a parameter request answers with a burst, so neither is taken from a stranger.
_UNSIGNED_OK = frozenset({M.MAVLINK_MSG_ID_RADIO_STATUS})


class FlightController:
    """Wires the commander to the simulator and ground-station sockets."""

    def __init__(self, config: FcConfig, log: TextIO = sys.stderr) -> None:
        self.config = config
        self.log = log
        self.codec = Codec(
            config.system_id,
            config.component_id,
            signing_key=config.signing_key,
            unsigned_ok=_UNSIGNED_OK,
        )
        self.reporter = GcsReporter(log)
        self.params = startup_params(config)
        sockets = [UdpLink(local_bind_for(out), out, self.codec) for out in config.outputs] + [
            UdpLink(inp, None, self.codec) for inp in config.inputs
        ]
        self.links = GcsLinks(sockets, self.codec)
        self.commander = Commander(config.vehicle, self.params, self.reporter)
        self.stages = StageTimes()
        self.commander.time_stages(self.stages.lap)
        self.truth = SimTruth()
        self.estimation = FcEstimation(config.vehicle, self.params, self.reporter, DEFAULT_HOME)
        self.status = FcStatus()
        self.battery = FcBattery(self.params, self.reporter)
        self.telemetry = Telemetry(self.commander, self.status, config.system_id, self.battery)
        # The step streams of a control step, each built only when a link is due; truth (for
        # scoring and logs) is that of the frame the step answered.
        self._step_builders: StepBuilders = {
            M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP: self.telemetry.control_step_args,
            M.MAVLINK_MSG_ID_OCTO_GROUND_TRUTH: lambda: self.truth.ground_truth(
                self._last_frame_us
            ),
        }
        self.gcs = GcsHandler(
            self.commander, self.params, self.telemetry, self.links.broadcast, config.system_id
        )
        self.reporter.gcs = self.gcs
        self.sim: TcpStream | None = None
        self._next_connect_wall = 0.0
        self._next_flush_wall = 0.0
        self._next_chores_wall = 0.0
        self._last_frame_wall = 0.0
        self._last_frame_us = -1
        self._replied_wall: float | None = None
        self._spin_s = 0.0
        self._silent = False
        self._actuator = b""
        self.frames = 0
        self._run_frames = 0  # armed frames of this run
        self._sched_from: SchedSample | None = None
        self._told_rejected = False
        self._sim_dropped_before = 0  # dropped on the simulator links of earlier runs
        self.setup_signing_refused = 0

    def _flush(self, wall: float) -> None:
        if wall >= self._next_flush_wall:
            self._next_flush_wall = wall + _FLUSH_S
            self.links.flush()

    def run(self, duration_s: float | None = None) -> None:
        """Serve until the wall-time duration ends (None: until interrupted)."""
        end = None if duration_s is None else time.monotonic() + duration_s
        gc.freeze()  # startup's objects out of the collector's view: no 10 ms full collections
        self._say(
            f"system {self.config.system_id}, streaming to "
            + ", ".join(link.udp.name for link in self.links)
            + ("; MAVLink signing on" if self.codec.signing else "")
        )
        try:
            while end is None or time.monotonic() < end:
                self._once()
        finally:
            self._report_cpu()
            if self.codec.timestamps is not None:
                self.codec.timestamps.close()
            self.links.close()
            if self.sim is not None:
                self.sim.close()

    def _once(self) -> None:
        wall = time.monotonic()
        self._drop_sim_if_closed()
        if self.sim is None and wall >= self._next_connect_wall:
            self._connect(wall)
        sim = self.sim
        sockets = [link.udp for link in self.links]
        readable: list[Any] = sockets if sim is None else [*sockets, sim]
        spin_s = self._spin_s if sim is not None else 0.0
        ready = wait_readable(readable, spin_s, _MAX_SELECT_S)
        for source in ready:
            if source is sim:
                self.stages.start()  # decoding is the first stage of the frame
                self._on_sim(sim.receive(), time.monotonic())
                self._drop_sim_if_closed()  # EOF or a failed reply: never select on it again
            else:
                self._on_gcs(source.receive(), time.monotonic(), self.links.by_socket(source))
        wall = time.monotonic()
        if wall < self._next_chores_wall:
            return  # in lockstep this loop turns thousands of times a second
        self._next_chores_wall = wall + _CHORES_S
        self.stages.start()  # the chores are telemetry's, counted with the frames'
        self._check_sim(wall)
        self.commander.wall_tick(wall, self.gcs.last_heard_wall)
        if self.codec.timestamps is not None:
            self.codec.timestamps.tick(wall)
        sim_dropped = self._sim_dropped_before + (self.sim.codec.dropped if self.sim else 0)
        self.status.dropped = (
            self.codec.dropped
            + self.codec.rejected
            + self.setup_signing_refused
            + self.gcs.rejected
            + sim_dropped
        )
        summary = self.telemetry.drop_summary(wall)
        if summary is not None:
            self.links.broadcast(summary)
        for msg in event_messages(self.commander.take_events()):  # as they happen
            self.links.broadcast(msg)
        self.links.send_due(wall, self.telemetry.builders)
        self._flush(wall)
        self.stages.lap(TELEMETRY)

    # -- the ground-station links -----------------------------------------------------------
    def _on_gcs(self, msgs: list[Any], wall: float, origin: GcsLink) -> None:
        """Hand accepted messages to the handler; say once that frames are being rejected."""
        for msg in msgs:
            if msg.get_msgId() == M.MAVLINK_MSG_ID_SETUP_SIGNING:
                self._refuse_setup_signing()
            else:
                self.gcs.handle(msg, wall, origin)
        if self.codec.rejected and not self._told_rejected:
            self._told_rejected = True
            self.reporter.say(
                M.MAV_SEVERITY_WARNING,
                f"Signing: rejected {self.codec.first_rejection}; "
                "more are counted in SYS_STATUS drops",
            )

    def _refuse_setup_signing(self) -> None:
        """SETUP_SIGNING must never cross an insecure link, and UDP is one: the key is a file."""
        self.setup_signing_refused += 1
        if self.setup_signing_refused == 1:
            self.reporter.say(
                M.MAV_SEVERITY_WARNING,
                "SETUP_SIGNING refused on UDP: the key comes from --signing-key-file",
            )

    # -- the simulator link ---------------------------------------------------------------
    def _connect(self, wall: float) -> None:
        """One attempt; a connection is a new run on a fresh stream and codec."""
        self._next_connect_wall = wall + _RECONNECT_S
        sock = connect_tcp(self.config.sim, timeout_s=0.2)
        if sock is None:
            return
        codec = Codec(self.config.system_id, self.config.component_id, fast=SIM_MESSAGES)
        self.sim = TcpStream(sock, codec)
        self.truth.reset()  # nothing of the previous run is this run's state
        self.estimation.reset()
        self.battery.reset()
        self.status.gps = self.status.estimator = None
        self.status.sensor = self.status.baro = None
        self._actuator = b""
        self._last_frame_wall = time.monotonic()
        self._last_frame_us = -1
        self._replied_wall, self._spin_s = None, 0.0
        self._silent = False
        self._run_frames = 0
        self._sched_from = None
        self.stages.reset()
        self.commander.simulator_connected(keep_home=False)
        self.reporter.say(M.MAV_SEVERITY_INFO, f"Simulator connected ({self.config.sim})")

    def _drop_sim_if_closed(self) -> None:
        """A closed stream (EOF, reset, failed send) is dropped and reported at once.

        Every path that closes the simulator stream leads here before the next select(),
        so the loop never hands a closed socket (fileno -1) to select().
        """
        sim = self.sim
        if sim is None or not sim.closed:
            return
        self.sim = None
        self._sim_dropped_before += sim.codec.dropped  # the count goes on across runs
        self.status.sim_fresh = False
        self._silent = False
        self._next_connect_wall = time.monotonic()  # a restarted physics is found at once
        self.commander.simulator_lost("connection closed")

    def _check_sim(self, wall: float) -> None:
        self._drop_sim_if_closed()
        if self.sim is None:
            self.status.sim_fresh = False
            return
        silent_s = wall - self._last_frame_wall
        self.status.sim_fresh = silent_s <= self.params["COM_SIM_LOSS_T"]
        if not self.status.sim_fresh and not self._silent:
            self._silent = True
            self.commander.simulator_lost(f"silent for {silent_s:.1f} s")

    def _on_sim(self, msgs: list[Any], wall: float) -> None:
        for msg in msgs:
            msg_id = msg.get_msgId()
            if msg_id == M.MAVLINK_MSG_ID_HIL_STATE_QUATERNION:
                self.truth.on_state(msg)
            elif msg_id == M.MAVLINK_MSG_ID_OCTO_UNIT_STATE:
                self.truth.on_units(msg)
                self.status.motor_thrust_n = np.array(msg.motor_thrust)  # ESC telemetry
            elif msg_id == M.MAVLINK_MSG_ID_OCTO_UNIT_SENSOR:
                self.estimation.decoder.on_units(msg)
            elif msg_id == M.MAVLINK_MSG_ID_HIL_GPS:
                self.estimation.decoder.on_gps(msg)
                self.status.gps = msg
            elif msg_id == M.MAVLINK_MSG_ID_BATTERY_STATUS:
                self.battery.on_reading(msg, self.commander.sim_time_s, self.commander)
            elif msg_id == M.MAVLINK_MSG_ID_HIL_SENSOR and msg.id == 0:
                self._on_frame(msg, wall)
            elif msg_id == M.MAVLINK_MSG_ID_UNKNOWN:
                sim = self.sim
                if sim is not None:
                    sim.codec.dropped += 1  # an id outside the dialect: noise on this link

    def _find_home(self, est: VehicleEstimate) -> None:
        """Home is where the vehicle is when its position is first known: at the first 3D fix
        with truth, once the estimator is ready to fly with the EKF (its origin is the FC's)."""
        gps = self.status.gps
        if self.commander.home() is not None:
            return
        north, east, down = (float(v) for v in est.pos_ned_m)
        if self.estimation.active:
            if not self.estimation.ready:
                return
            origin = self.estimation.origin
        else:
            if gps is None or gps.fix_type < 3:
                return
            origin = origin_from_fix(
                gps.lat / 1e7, gps.lon / 1e7, gps.alt / 1000.0, north, east, down
            )
        self.commander.home_found(HomePosition(origin, (north, east, down)))
        self.reporter.say(M.MAV_SEVERITY_INFO, "Home position set")
        gps_origin = self.telemetry.gps_global_origin()
        if gps_origin is not None:  # as PX4 when its EKF sets the origin
            self.links.broadcast(gps_origin)

    def _on_frame(self, sensor: Any, wall: float) -> None:
        """One HIL_SENSOR closes a frame: estimate, control, reply, then telemetry."""
        assert self.sim is not None
        stages = self.stages
        stages.counting = self.commander.armed
        stages.lap(DECODE)
        time_us = sensor.time_usec
        self._last_frame_wall = wall
        # Lockstep at full speed: the next frame follows the reply within physics' step time.
        replied = self._replied_wall
        self._spin_s = (
            _FRAME_SPIN_S if replied is not None and wall - replied < _FRAME_SPIN_S else 0.0
        )
        if self._silent:
            self._silent = False
            self.commander.simulator_resumed()
            self.reporter.say(M.MAV_SEVERITY_INFO, "Simulator data resumed")
        if time_us == self._last_frame_us:  # a resent frame: same answer, no second step
            self.sim.send(self._actuator)
            return
        if time_us < self._last_frame_us:  # the physics restarted on this stream
            self.commander.simulator_connected(keep_home=True)
        self._last_frame_us = time_us
        self.status.sensor = sensor
        if sensor.fields_updated & BARO_FIELDS == BARO_FIELDS:
            self.status.baro = sensor
        estimating = self.estimation.active
        if estimating:
            est = self.estimation.update(sensor)
            self.commander.estimator_fit(self.estimation.ready)
        else:
            est = self.truth.estimate(time_us)
            self.commander.estimator_fit(True)
        stages.lap(ESTIMATOR)
        if est is None:
            throttle = self.commander.snapshot.throttle  # no state for this frame: hold, reply
        else:
            throttle = self.commander.on_estimate(time_us / 1e6, est)
        stages.lap(CoreStage.CONTROLLER)  # what the commander does around FlightCore
        self._actuator = actuator_reply(
            self.sim.codec, time_us, throttle.tolist(), self.commander.armed
        )
        orders = self.commander.take_failure_orders()
        if orders:  # an injected failure reaches the physics ahead of this frame's reply
            self.sim.send(b"".join(self.sim.codec.pack(failure_command(o)) for o in orders))
        self.sim.send(self._actuator)
        stages.lap(ENCODE)  # the reply, encoded and sent
        self._replied_wall = time.monotonic()
        # What the reply does not need waits for it: the physics steps meanwhile.
        self.status.estimator = self.estimation.status if estimating else None
        if estimating:
            self.estimation.tell_changes()
        if est is not None:
            self._find_home(est)
        self.frames += 1
        if self.commander.armed:
            if self._sched_from is None:
                self._sched_from = sched_sample()  # count from the first armed frame
            self._run_frames += 1
        if self.links.wants_steps and self.commander.snapshot.stepped:
            self.links.send_steps(time_us, self._step_builders)
        stages.lap(TELEMETRY)
        if stages.counting:
            stages.frames += 1

    def _report_cpu(self) -> None:
        """Frames of the current run, with CPU and run-queue time per frame, and the armed
        frames' time by stage (for the bench)."""
        stages = self.stages.report()
        if stages is not None:
            self._say(stages)
        now = sched_sample()
        if now is None or self._sched_from is None or not self._run_frames:
            return
        used = now - self._sched_from
        per_frame_us = 1e6 / self._run_frames
        self._say(
            f"{self._run_frames} frames this run; FC on a CPU {used.cpu_s * per_frame_us:.0f} us, "
            f"waiting for one {used.runqueue_s * per_frame_us:.0f} us a frame"
        )

    def _say(self, text: str) -> None:
        self.log.write(f"octo fc: {text}\n")
        self.log.flush()
