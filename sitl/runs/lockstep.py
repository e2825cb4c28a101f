"""`octo scenario NAME --mavlink`: the scenario flown by the real physics and FC processes.

It starts both processes on loopback and scores every OCTO_CONTROL_STEP, decoded as a
StepSample, against the OCTO_GROUND_TRUTH the FC forwards with it, with the same
FlightMetrics as the in-process run, so both print the same JSON.
Without a log, its own client commands the flight: it streams an offboard position target,
queues the profile (MAV_CMD_USER_1, starting `start_s` after arming) and arms. With
`log_file`, the headless ground station `octogcs profile` commands it and records the MCAP
log, as a user's would.
"""

from __future__ import annotations

import math
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from firmware_model import AXES, Vehicle
from octogcs.host import child_env

from ..fc.params import REAL32
from ..link import MavClient, expect, is_control_step, mavlink
from ..physics.world import World, ideal_world
from ..processes.launcher import SitlProcesses, free_udp_port
from .inprocess import INITIAL_ATT_SIGMA_RAD, INITIAL_POS_SIGMA_M
from .metrics import FlightMetrics, lost_control
from .scenarios import Scenario
from .step import StepSample, TruthSample

__all__ = ["airborne_args", "run_mavlink"]

M = mavlink
_SETPOINT_PERIOD_S = 0.1
_SETUP_TIMEOUT_S = 20.0
_STEP_TIMEOUT_S = 5.0
_GCS_EXIT_TIMEOUT_S = 60.0
_DRAIN_S = 0.05  # the scorer's wake-ups during a flight


def run_mavlink(
    scenario: Scenario,
    vehicle: Vehicle,
    allocator: str,
    seed: int = 0,
    log_dir: Path | None = None,
    log_file: Path | None = None,
    world: World | None = None,
    params: Sequence[tuple[str, float]] = (),
    physics_core: str | None = None,
) -> dict[str, Any]:
    """Fly `scenario` in `world` through `octo physics` + `octo fc` (with `params` as its
    `--param`s); returns the `octo scenario` JSON.

    With `log_file`, `octogcs profile` flies it and records it there (pitch45/roll35 presets
    or the scenario's own profile). No world: the ideal one; `physics_core` None: the
    compiled core."""
    world = world or ideal_world()
    if scenario.motor_cap_kgf is not None:
        vehicle = vehicle.with_motor_cap(scenario.motor_cap_kgf)
    client = MavClient()
    physics_args, fc_args = airborne_args(
        vehicle, allocator, seed, scenario.hold_pos_ned_m, client.port
    )
    if physics_core is not None:
        physics_args += ["--physics-core", physics_core]
    for name, value in params:
        fc_args += ["--param", f"{name}={value:.17g}"]
    if scenario.gps_outage is not None:
        outage = scenario.gps_outage
        physics_args += ["--gps-outage", f"{outage.start_s:g},{outage.length_s:g}"]
    gcs_port = free_udp_port()
    if log_file is not None:
        fc_args += ["--udp-out", f"127.0.0.1:{gcs_port}"]
    gcs: subprocess.Popen[bytes] | None = None
    try:
        with SitlProcesses(physics_args, fc_args, log_dir=log_dir, world=world):
            if log_file is None:
                _prepare(client, scenario, vehicle)
            else:
                client.wait_heartbeat(_SETUP_TIMEOUT_S)
                client.stream_steps()  # the scorer's; octogcs asks for its own on its link
                gcs = subprocess.Popen(
                    _octogcs_profile(scenario, vehicle, allocator, log_file, gcs_port),
                    stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=child_env(),
                )  # fmt: skip
            flight = _fly(client, scenario, vehicle, arm=log_file is None)
            if gcs is not None:
                _wait_gcs(gcs)
        # Scored once the processes have stopped: scoring shares their CPUs, and would slow the
        # frames their end-of-run lines (the bench's per-frame figures) count.
        return _score(flight, scenario, vehicle, allocator, world, seed)
    finally:
        if gcs is not None and gcs.poll() is None:
            gcs.kill()
            gcs.wait()
        client.close()


def airborne_args(
    vehicle: Vehicle,
    allocator: str,
    seed: int,
    hold_pos_ned_m: tuple[float, float, float],
    client_port: int,
) -> tuple[list[str], list[str]]:
    """`octo physics` and `octo fc` arguments for a run that starts in trimmed hover at
    `hold_pos_ned_m` (the in-process runs' seeded offsets), at full lockstep speed, streaming
    to a client on `client_port`."""
    x, y, z = hold_pos_ned_m
    physics_args = [
        "--vehicle", vehicle.source, "--seed", str(seed), "--speed", "max", "--runs", "1",
        "--airborne", "--start", f"{x},{y},{z}",
        "--pos-sigma", str(INITIAL_POS_SIGMA_M),
        "--att-sigma", str(math.degrees(INITIAL_ATT_SIGMA_RAD)),
    ]  # fmt: skip
    fc_args = [
        "--vehicle", vehicle.source, "--allocator", allocator,
        "--udp-out", f"127.0.0.1:{client_port}",
    ]  # fmt: skip
    return physics_args, fc_args


def _octogcs_profile(
    scenario: Scenario, vehicle: Vehicle, allocator: str, log_file: Path, port: int
) -> list[str]:
    """The `octogcs profile` command line that flies `scenario` from its airborne start."""
    profile = scenario.profile
    if profile is None:
        raise ValueError(f"--log needs a scenario with a profile; {scenario.name!r} has none")
    x, y, z = scenario.hold_pos_ned_m
    return [
        sys.executable, "-m", "octogcs", "profile",
        "--axis", profile.axis, "--amplitude", f"{math.degrees(profile.amplitude_rad):g}",
        "--ramp", f"{profile.ramp_up_s:g}", "--hold", f"{profile.hold_s:g}",
        "--ramp-down", f"{profile.ramp_down_s:g}", "--start-delay", f"{profile.start_s:g}",
        "--offboard", f"{x},{y},{z}", "--allocator", allocator.upper(),
        "--motor-cap", f"{vehicle.limits.motor_thrust_cap_kgf:g}",
        "--settle", "0", "--then", "hold", "--record", str(log_file),
        "--connect", f"udpin:127.0.0.1:{port}", "--timeout", "300",
    ]  # fmt: skip


def _wait_gcs(gcs: subprocess.Popen[bytes]) -> None:
    """The ground station must finish its profile and close its log cleanly."""
    try:
        _, stderr = gcs.communicate(timeout=_GCS_EXIT_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        gcs.kill()
        raise RuntimeError("octogcs profile did not finish after the flight") from None
    if gcs.returncode != 0:
        reason = stderr.decode(errors="replace").strip().splitlines()
        raise RuntimeError(f"octogcs profile failed: {reason[-1] if reason else gcs.returncode}")


def _prepare(client: MavClient, scenario: Scenario, vehicle: Vehicle) -> None:
    client.wait_heartbeat(_SETUP_TIMEOUT_S)
    client.wait(lambda m: m.get_msgId() == M.MAVLINK_MSG_ID_HOME_POSITION, _SETUP_TIMEOUT_S, "home")
    echo = client.set_param("MOT_CAP_KGF", vehicle.limits.motor_thrust_cap_kgf, REAL32)
    if abs(echo.param_value - vehicle.limits.motor_thrust_cap_kgf) > 1e-6:
        raise RuntimeError(f"FC refused MOT_CAP_KGF: {client.statustext[-1:]}")
    # OCTO_CONTROL_STEP and its truth are all the scoring needs; the rest would only load the loop.
    client.stream_steps()
    for msg_id in _GCS_STREAMS:
        client.stream(msg_id, -1)
    for _ in range(3):
        client.send_position_target(scenario.hold_pos_ned_m)
        time.sleep(_SETPOINT_PERIOD_S)
    expect(client.command(M.MAV_CMD_DO_SET_MODE, M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED, 6, 0))
    profile = scenario.profile
    if profile is not None:
        ack = client.command(
            M.MAV_CMD_USER_1,
            AXES.index(profile.axis),
            math.degrees(profile.amplitude_rad),
            profile.ramp_up_s,
            profile.hold_s,
            profile.ramp_down_s,
            profile.start_s,
        )
        expect(ack, M.MAV_RESULT_IN_PROGRESS)
    client.send_position_target(scenario.hold_pos_ned_m)


def _fly(client: MavClient, scenario: Scenario, vehicle: Vehicle, arm: bool) -> _Datagrams:
    """Arm (unless the ground station does) and read the flight's datagrams until it is over.

    A scorer sharing the two CPUs would slow the flight it times, so during the flight it
    wakes only every _DRAIN_S and decodes the newest datagram, to see whether the flight is
    over; the steps are decoded and scored after it (`_score`), timed by their kernel arrival
    times."""
    dt = 1.0 / vehicle.rates.control_hz
    steps = round(scenario.duration_s * vehicle.rates.control_hz)
    if arm:
        client.send_command(M.MAV_CMD_COMPONENT_ARM_DISARM, 1)
    stream = _Datagrams(client)
    heard_wall = next_setpoint = time.monotonic()
    while True:
        now = time.monotonic()
        if now >= next_setpoint:
            client.send_position_target(scenario.hold_pos_ned_m)
            next_setpoint = now + _SETPOINT_PERIOD_S
        time.sleep(max(0.0, min(_DRAIN_S, next_setpoint - now)))
        new = stream.read()
        latest = next((found[-1] for i in reversed(new) if (found := stream.steps(i))), None)
        if latest is None:
            # Before the first step a ground station may still be starting up to arm it.
            waiting = stream.first_step() is None
            if time.monotonic() - heard_wall <= (_SETUP_TIMEOUT_S if waiting else _STEP_TIMEOUT_S):
                continue
            if waiting:
                stream.raise_no_steps()
            break  # the FC stopped stepping: the flight says how far it got
        heard_wall = time.monotonic()
        first = stream.first_step()
        assert first is not None  # `latest` is one
        if _lost(latest) or _step_index(latest, first, dt) >= steps - 1:
            break
    return stream


def _score(
    stream: _Datagrams,
    scenario: Scenario,
    vehicle: Vehicle,
    allocator: str,
    world: World,
    seed: int,
) -> dict[str, Any]:
    """The flight's scores (`octo scenario --json`) from its datagrams."""
    dt = 1.0 / vehicle.rates.control_hz
    steps = round(scenario.duration_s * vehicle.rates.control_hz)
    flown, arrivals = stream.flight(dt, steps)
    truths = stream.truths()
    metrics = FlightMetrics(scenario, vehicle, world.name)
    for index, msg in enumerate(flown):
        truth = truths.get(msg.time_usec)
        if truth is None:
            raise RuntimeError(f"no OCTO_GROUND_TRUTH for the control step at {msg.time_usec} us")
        if not metrics.add(index * dt, StepSample.from_message(msg), truth):
            break
    return metrics.report(allocator, seed, arrivals[-1] - arrivals[0])


class _Datagrams:
    """The flight's datagrams with their arrival times, each decoded once, when needed."""

    def __init__(self, client: MavClient) -> None:
        self.client = client
        self.received: list[tuple[float, bytes]] = []
        self._decoded: dict[int, list[Any]] = {}
        self._first: Any | None = None

    def read(self) -> range:
        """Take every datagram waiting; returns their indices."""
        first = len(self.received)
        self.received += self.client.drain()
        return range(first, len(self.received))

    def messages(self, index: int) -> list[Any]:
        """Datagram `index`'s messages."""
        msgs = self._decoded.get(index)
        if msgs is None:
            msgs = self._decoded[index] = self.client.decode(self.received[index][1])
        return msgs

    def steps(self, index: int) -> list[Any]:
        """Datagram `index`'s OCTO_CONTROL_STEPs."""
        return [msg for msg in self.messages(index) if is_control_step(msg)]

    def truths(self) -> dict[int, TruthSample]:
        """Every OCTO_GROUND_TRUTH received, by its time_usec (the step it goes with)."""
        return {
            msg.time_usec: TruthSample.from_message(msg)
            for index in range(len(self.received))
            for msg in self.messages(index)
            if msg.get_msgId() == M.MAVLINK_MSG_ID_OCTO_GROUND_TRUTH
        }

    def first_step(self) -> Any | None:
        """The first OCTO_CONTROL_STEP received (None while there is none)."""
        if self._first is None:
            found = (msgs for index in range(len(self.received)) if (msgs := self.steps(index)))
            self._first = next((msgs[0] for msgs in found), None)
        return self._first

    def flight(self, dt: float, steps: int) -> tuple[list[Any], list[float]]:
        """The control steps from the first to the last of the flight (or the first lost
        one), with their datagrams' arrival times; RuntimeError if the link lost any."""
        flown: list[Any] = []
        arrivals: list[float] = []
        for index, (arrival_s, _) in enumerate(self.received):
            for msg in self.steps(index):
                got = _step_index(msg, flown[0], dt) if flown else 0
                if got != len(flown):
                    raise RuntimeError(
                        f"control steps lost on the UDP link: got {got}, expected {len(flown)}"
                    )
                flown.append(msg)
                arrivals.append(arrival_s)
                if len(flown) == steps or _lost(msg):
                    return flown, arrivals
        raise RuntimeError(f"the flight ended after {len(flown)} of {steps} control steps")

    def raise_no_steps(self) -> None:
        """No control step came: the FC's answer to the arm command says why, if it refused."""
        for index in range(len(self.received)):
            for msg in self.messages(index):
                if (
                    msg.get_msgId() == M.MAVLINK_MSG_ID_COMMAND_ACK
                    and msg.command == M.MAV_CMD_COMPONENT_ARM_DISARM
                ):
                    expect(msg)
        raise TimeoutError(f"no OCTO_CONTROL_STEP within {_SETUP_TIMEOUT_S:g} s")


def _step_index(step: Any, first: Any, dt: float) -> int:
    """Which control step of the flight `step` is, counted from `first` (0)."""
    return round((step.time_usec - first.time_usec) * 1e-6 / dt)


def _lost(msg: Any) -> bool:
    """The vehicle is lost (non-finite, or as far off as FlightMetrics ends a run at)."""
    pos_err_m = math.dist(msg.pos_ned, msg.pos_sp_ned)
    dot = abs(sum(a * b for a, b in zip(msg.q, msg.q_sp, strict=True)))
    if not math.isfinite(pos_err_m + dot):
        return True
    return lost_control(pos_err_m, math.degrees(2.0 * math.acos(min(1.0, dot))))


_GCS_STREAMS = (
    M.MAVLINK_MSG_ID_ATTITUDE,
    M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION,
    M.MAVLINK_MSG_ID_ATTITUDE_TARGET,
    M.MAVLINK_MSG_ID_LOCAL_POSITION_NED,
    M.MAVLINK_MSG_ID_POSITION_TARGET_LOCAL_NED,
    M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT,
    M.MAVLINK_MSG_ID_GPS_RAW_INT,
    M.MAVLINK_MSG_ID_ACTUATOR_OUTPUT_STATUS,
)
