"""A small scripted MAVLink vehicle for octogcs tests: streams state, answers params and commands.

Not a simulator: the attitude follows a sine, commands change flags at once, and a profile
"runs" for `profile_wall_s` seconds of wall time reporting progress. Refusals come as PX4's FC
sends them: a COMMAND_ACK DENIED followed by a STATUSTEXT with the reason.
"""

from __future__ import annotations

import math
import socket
import struct
import threading
import time
from dataclasses import dataclass, field
from typing import Any

from octogcs.dialect import mavlink

M = mavlink

PX4 = M.MAV_AUTOPILOT_PX4
_MODES = {"POSCTL": (3, 0), "TAKEOFF": (4, 2), "LOITER": (4, 3), "LAND": (4, 6)}


@dataclass
class FakeParam:
    name: str
    value: float
    param_type: int
    low: float
    high: float


def _wire(p: FakeParam) -> float:
    if p.param_type == M.MAV_PARAM_TYPE_INT32:
        return struct.unpack("<f", struct.pack("<i", int(p.value)))[0]
    return p.value


def _unwire(p: FakeParam, wire: float) -> float:
    if p.param_type == M.MAV_PARAM_TYPE_INT32:
        return float(struct.unpack("<i", struct.pack("<f", wire))[0])
    return float(struct.unpack("<f", struct.pack("<f", wire))[0])


@dataclass
class FakeVehicle:
    """Sends to 127.0.0.1:`gcs_port` from its own socket; answers whoever writes to it."""

    gcs_port: int
    stream_hz: float = 50.0
    profile_wall_s: float = 1.0
    skip_sequence_every: int = 0  # >0: skip one sequence number every N messages (drop test)
    refuse_profile: str | None = None  # a reason to refuse MAV_CMD_USER_1 with
    params: list[FakeParam] = field(
        default_factory=lambda: [
            FakeParam("CA_METHOD", 0, M.MAV_PARAM_TYPE_INT32, 0, 4),
            FakeParam("MOT_CAP_KGF", 1.7, M.MAV_PARAM_TYPE_REAL32, 1.2, 1.7),
            FakeParam("MIS_TAKEOFF_ALT", 2.5, M.MAV_PARAM_TYPE_REAL32, 0.5, 50.0),
        ]
    )

    def __post_init__(self) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(0.005)
        self.mav = M.MAVLink(None, srcSystem=1, srcComponent=1)
        self.mav.robust_parsing = True
        self.armed = False
        self.mode = "POSCTL"
        self.in_air = False
        self.profile_start: float | None = None
        self.profile_pct = -1
        self.sent = 0
        self.received: list[Any] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._t0 = time.monotonic()

    def start(self) -> FakeVehicle:
        self._thread.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        self._thread.join(timeout=2)
        self.sock.close()

    # -- sending ----------------------------------------------------------------------
    def send(self, msg: Any) -> None:
        data = msg.pack(self.mav)
        self.mav.seq = (self.mav.seq + 1) % 256
        self.sent += 1
        if self.skip_sequence_every and self.sent % self.skip_sequence_every == 0:
            self.mav.seq = (self.mav.seq + 1) % 256
        self.sock.sendto(data, ("127.0.0.1", self.gcs_port))

    def say(self, text: str, severity: int = M.MAV_SEVERITY_WARNING) -> None:
        self.send(M.MAVLink_statustext_message(severity, text.encode(), 0, 0))

    def ack(self, command: int, result: int, progress: int = 0) -> None:
        self.send(M.MAVLink_command_ack_message(command, result, progress, 0, 255, 190))

    def param_value(self, index: int) -> Any:
        p = self.params[index]
        return M.MAVLink_param_value_message(
            p.name.encode(), _wire(p), p.param_type, len(self.params), index
        )

    # -- the loop -----------------------------------------------------------------------
    def _run(self) -> None:
        period = 1.0 / self.stream_hz
        next_stream = next_beat = 0.0
        while not self._stop.is_set():
            now = time.monotonic()
            if now >= next_beat:
                next_beat = now + 0.2
                self._slow_stream()
            if now >= next_stream:
                next_stream = now + period
                self._fast_stream(now - self._t0)
                self._profile_tick(now)
            try:
                data, _addr = self.sock.recvfrom(4096)
            except (TimeoutError, BlockingIOError):
                continue
            except OSError:
                return
            for msg in self.mav.parse_buffer(data) or []:
                self.received.append(msg)
                self._handle(msg)

    def _slow_stream(self) -> None:
        main, sub = _MODES[self.mode]
        base = M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | (
            M.MAV_MODE_FLAG_SAFETY_ARMED if self.armed else 0
        )
        state = M.MAV_STATE_ACTIVE if self.armed else M.MAV_STATE_STANDBY
        self.send(
            M.MAVLink_heartbeat_message(
                M.MAV_TYPE_OCTOROTOR, PX4, base, main << 16 | sub << 24, state, 3
            )
        )
        prearm = M.MAV_SYS_STATUS_PREARM_CHECK
        self.send(
            M.MAVLink_sys_status_message(prearm, prearm, prearm, 0, 16800, -1, -1, 0, 0, 0, 0, 0, 0)
        )
        landed = M.MAV_LANDED_STATE_IN_AIR if self.in_air else M.MAV_LANDED_STATE_ON_GROUND
        self.send(M.MAVLink_extended_sys_state_message(0, landed))
        self.send(
            M.MAVLink_global_position_int_message(0, 473977420, 85455940, 488000, 2500, 0, 0, 0, 0)
        )

    def _fast_stream(self, t: float) -> None:
        roll = 0.2 * math.sin(2.0 * t)
        pitch = math.radians(20.0) if self.profile_start is not None else 0.0
        ms = int(t * 1000)
        self.send(M.MAVLink_attitude_message(ms, roll, pitch, 0.0, 0.0, 0.0, 0.0))
        cr, sr = math.cos(roll / 2), math.sin(roll / 2)
        cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
        q = [cr * cp, sr * cp, cr * sp, -sr * sp]
        self.send(M.MAVLink_attitude_quaternion_message(ms, *q, 0.0, 0.0, 0.0, [0.0] * 4))
        self.send(M.MAVLink_attitude_target_message(ms, 7, [1.0, 0.0, 0.0, 0.0], 0, 0, 0, 0.5))
        z = -2.5 if self.in_air else 0.0
        self.send(M.MAVLink_local_position_ned_message(ms, 0.01 * math.sin(t), 0.0, z, 0, 0, 0))
        self.send(
            M.MAVLink_position_target_local_ned_message(
                ms, 1, 0, 0.0, 0.0, z, 0, 0, 0, 0, 0, 0, 0, 0
            )
        )
        thrust = [8.0 + 9.0 * (i in (0, 1)) * (self.profile_start is not None) for i in range(8)]
        phase = M.OCTO_PROFILE_NONE if self.profile_start is None else M.OCTO_PROFILE_HOLD
        self.send(
            M.MAVLink_octo_control_step_message(
                int(t * 1e6),
                q,
                [0.0, 0.0, z],
                [1.0, 0, 0, 0],
                [0.0, 0.0, z],
                [0.0] * 6,
                [0.0, 0.0],
                [2.0] * 4,
                [0.1, 0.2, 0.3, 0.4],
                [0.1, 0.2, 0.3, 0.4],
                thrust,
                42.0,
                0,
                0b11 if max(thrust) > 16.6 else 0,
                0,
                phase,
            )
        )

    def _profile_tick(self, now: float) -> None:
        if self.profile_start is None:
            return
        done = (now - self.profile_start) / self.profile_wall_s
        pct = min(100, int(done * 100) // 10 * 10)
        if done >= 1.0:
            self.profile_start = None
            self.say("Profile pitch: done", M.MAV_SEVERITY_INFO)
            self.ack(M.MAV_CMD_USER_1, M.MAV_RESULT_ACCEPTED, 100)
        elif pct != self.profile_pct:
            self.profile_pct = pct
            self.ack(M.MAV_CMD_USER_1, M.MAV_RESULT_IN_PROGRESS, pct)

    # -- requests -----------------------------------------------------------------------
    def _handle(self, msg: Any) -> None:
        kind = msg.get_type()
        if kind == "PARAM_REQUEST_LIST":
            for index in range(len(self.params)):
                self.send(self.param_value(index))
        elif kind == "PARAM_REQUEST_READ":
            names = [p.name for p in self.params]
            index = (
                msg.param_index
                if msg.param_index >= 0
                else names.index(msg.param_id)
                if msg.param_id in names
                else -1
            )
            if index < 0:
                self.say(f"Unknown parameter {msg.param_id}")
            else:
                self.send(self.param_value(index))
        elif kind == "PARAM_SET":
            self._param_set(msg)
        elif kind == "COMMAND_LONG":
            self._command(msg)

    def _param_set(self, msg: Any) -> None:
        names = [p.name for p in self.params]
        if msg.param_id not in names:
            self.say(f"Unknown parameter {msg.param_id}")
            return
        index = names.index(msg.param_id)
        p = self.params[index]
        value = _unwire(p, msg.param_value)
        if not p.low <= value <= p.high:
            self.say(f"Param refused: {p.name}={value:g} outside [{p.low:g}, {p.high:g}]")
        else:
            p.value = value
        self.send(self.param_value(index))

    def _command(self, msg: Any) -> None:
        c = msg.command
        if c == M.MAV_CMD_COMPONENT_ARM_DISARM:
            self.armed = msg.param1 == 1.0
            if not self.armed:
                self.in_air = False
            self.ack(c, M.MAV_RESULT_ACCEPTED)
        elif c == M.MAV_CMD_NAV_TAKEOFF:
            if not self.armed:
                self.ack(c, M.MAV_RESULT_DENIED)
                self.say("arm first")
                return
            self.ack(c, M.MAV_RESULT_ACCEPTED)
            self.in_air, self.mode = True, "LOITER"
            self.say("Takeoff complete: holding", M.MAV_SEVERITY_INFO)
        elif c == M.MAV_CMD_NAV_LAND:
            self.ack(c, M.MAV_RESULT_ACCEPTED)
            self.in_air, self.armed, self.mode = False, False, "POSCTL"
        elif c == M.MAV_CMD_DO_SET_MODE:
            self.mode = "LOITER"
            self.ack(c, M.MAV_RESULT_ACCEPTED)
        elif c == M.MAV_CMD_USER_1:
            if self.refuse_profile or not self.in_air:
                self.ack(c, M.MAV_RESULT_DENIED)
                self.say(f"profile refused: {self.refuse_profile or 'take off first'}")
                return
            self.profile_start, self.profile_pct = time.monotonic(), -1
            self.ack(c, M.MAV_RESULT_IN_PROGRESS, 0)
        else:
            self.ack(c, M.MAV_RESULT_UNSUPPORTED)
