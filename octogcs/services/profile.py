"""The trapezoid-profile commander: get the vehicle airborne, run MAV_CMD_USER_1, land or hold."""

from __future__ import annotations

import math
import queue
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

from ..dialect import mavlink
from ..errors import OctoGcsError
from ..vehicle import PROFILE_COMMAND, enum_label
from .actions import VehicleActions
from .commands import CommandError, result_name
from .events import EventBus
from .params import ParamError
from .setpoints import PositionStreamer

__all__ = [
    "AXES",
    "PRESETS",
    "PRESET_MOTOR_CAP_KGF",
    "ProfileCommander",
    "ProfileError",
    "ProfileSpec",
]

AXES = ("roll", "pitch", "yaw")
_ACK = mavlink.MAVLINK_MSG_ID_COMMAND_ACK
_STEP = mavlink.MAVLINK_MSG_ID_OCTO_CONTROL_STEP
_POLL_S = 0.1


class ProfileError(OctoGcsError, RuntimeError):
    """The profile run failed; the message says why in one line."""


@dataclass(frozen=True)
class ProfileSpec:
    """Ramp up to `amplitude_deg` about `axis`, hold, ramp back (MAV_CMD_USER_1 params 1–6)."""

    axis: str
    amplitude_deg: float
    ramp_up_s: float
    hold_s: float
    ramp_down_s: float
    start_delay_s: float = 0.0

    def __post_init__(self) -> None:
        if self.axis not in AXES:
            raise ValueError(f"axis must be one of {', '.join(AXES)}, got {self.axis!r}")
        for name in ("amplitude_deg", "ramp_up_s", "hold_s", "ramp_down_s", "start_delay_s"):
            if not math.isfinite(getattr(self, name)):
                raise ValueError(f"{name} must be a finite number")
        if not -90.0 < self.amplitude_deg < 90.0:
            raise ValueError(f"amplitude must be within ±90°, got {self.amplitude_deg:g}")
        for name in ("ramp_up_s", "hold_s", "ramp_down_s", "start_delay_s"):
            if getattr(self, name) < 0.0:
                raise ValueError(f"{name} must be >= 0 s, got {getattr(self, name):g}")

    @property
    def duration_s(self) -> float:
        """Start delay plus the three phases."""
        return self.start_delay_s + self.ramp_up_s + self.hold_s + self.ramp_down_s

    def command_params(self) -> tuple[float, ...]:
        """The seven COMMAND_LONG params."""
        return (
            float(AXES.index(self.axis)),
            self.amplitude_deg,
            self.ramp_up_s,
            self.hold_s,
            self.ramp_down_s,
            self.start_delay_s,
            0.0,
        )


PRESETS: dict[str, ProfileSpec] = {
    "pitch45": ProfileSpec("pitch", 45.0, 5.0, 12.0, 5.0),
    "roll35": ProfileSpec("roll", 35.0, 5.0, 10.0, 5.0),
}
"""The paper's two scenarios (§6.1 simulation, §6.2 flight test)."""
PRESET_MOTOR_CAP_KGF: dict[str, float] = {"pitch45": 1.7, "roll35": 1.4}
"""The per-motor cap each scenario flies with (MOT_CAP_KGF): 1.7 kgf, and 1.4 kgf for roll35."""

Progress = Callable[[str], None]


class ProfileCommander:
    """Runs one profile end to end, reporting each step through `say`."""

    def __init__(
        self, actions: VehicleActions, events: EventBus | None = None, say: Progress = print
    ) -> None:
        self.actions = actions
        self.link = actions.commands.link
        self.model = actions.commands.model
        self.events = events or actions.commands.events
        self.say = say

    def run(
        self,
        spec: ProfileSpec,
        *,
        allocator: str | None = None,
        then: str = "land",
        settle_s: float = 0.0,
        timeout_s: float = 120.0,
        offboard_hold_ned_m: tuple[float, float, float] | None = None,
        motor_cap_kgf: float | None = None,
    ) -> None:
        """Wait, set the allocator, get airborne, fly `spec`, settle, then land or hold.

        With `offboard_hold_ned_m` (a vehicle that starts airborne, as the scenarios do):
        stream that position, switch to OFFBOARD, queue the profile, then arm.
        """
        if then not in ("land", "hold"):
            raise ValueError(f"then must be land or hold, got {then!r}")
        deadline = time.monotonic() + timeout_s
        if not self.link.wait_vehicle(timeout_s):
            raise ProfileError(f"no vehicle heartbeat on {self.link.url} within {timeout_s:g} s")
        try:
            if allocator is not None:
                self.actions.set_allocator(allocator)
                self.say(f"allocator {allocator.upper()}")
            if motor_cap_kgf is not None:
                self.actions.params.set("MOT_CAP_KGF", motor_cap_kgf)
                self.say(f"motor cap {motor_cap_kgf:g} kgf")
            if offboard_hold_ned_m is None:
                self._airborne(deadline)
                self._fly(spec, deadline, arm_after=False)
                self._sleep(settle_s, deadline)
            else:
                with PositionStreamer(self.link, offboard_hold_ned_m):
                    self.actions.set_mode("OFFBOARD")
                    self.say("offboard")
                    self._fly(spec, deadline, arm_after=True)
                    self._sleep(settle_s, deadline)
            if then == "land":
                self.actions.land()
                self.say("landing")
                self._wait(lambda: not self.model.status.armed, deadline, "landing and disarm")
                self.say("landed")
        except (CommandError, ParamError) as exc:
            raise ProfileError(str(exc)) from exc

    def _airborne(self, deadline: float) -> None:
        status = self.model.status
        if status.armed and status.landed == "IN_AIR" and status.mode in ("LOITER", "POSCTL"):
            return
        if not status.armed:
            self._wait(lambda: self.model.status.prearm_ok is not False, deadline, "pre-arm OK")
            self.actions.arm()
            self.say("armed")
        self.actions.takeoff()
        self.say("taking off")
        self._wait(
            lambda: self.model.status.mode == "LOITER" and self.model.status.landed == "IN_AIR",
            deadline,
            "takeoff to finish",
        )
        self.say("holding position")

    def _fly(self, spec: ProfileSpec, deadline: float, arm_after: bool) -> None:
        def wanted(msg: Any) -> bool:
            msg_id = msg.get_msgId()
            return bool(msg_id == _STEP or (msg_id == _ACK and msg.command == PROFILE_COMMAND))

        with self.link.collect(wanted) as inbox:
            self.actions.commands.send(PROFILE_COMMAND, *spec.command_params())
            self.events.emit("profile", "start", **asdict(spec))
            self.say(
                f"profile {spec.axis} {spec.amplitude_deg:g}° ramp {spec.ramp_up_s:g} s, "
                f"hold {spec.hold_s:g} s, ramp down {spec.ramp_down_s:g} s"
            )
            if arm_after:
                self.actions.arm()
                self.say("armed")
            self._follow(inbox, deadline)

    def _follow(self, inbox: queue.Queue[Any], deadline: float) -> None:
        phase: int | None = None
        last_pct = -1
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                self.events.emit("profile", "timeout")
                raise ProfileError("profile did not finish before the timeout")
            try:
                msg = inbox.get(timeout=min(left, 1.0))
            except queue.Empty:
                continue
            if msg.get_msgId() == _STEP:
                if msg.profile_phase != phase:
                    phase = msg.profile_phase
                    name = _phase_name(phase)
                    self.events.emit("profile", "phase", phase=name, time_usec=msg.time_usec)
                continue
            if msg.result == mavlink.MAV_RESULT_IN_PROGRESS:
                if msg.progress != last_pct:
                    last_pct = msg.progress
                    self.events.emit("profile", "progress", progress_pct=msg.progress)
                    self.say(f"profile {msg.progress}%")
                continue
            result = result_name(msg.result)
            self.events.emit("profile", "end", result=result)
            if msg.result != mavlink.MAV_RESULT_ACCEPTED:
                log = self.model.snapshot().log
                reason = log[-1].text if log else "no reason given"
                raise ProfileError(f"profile ended {result}: {reason}")
            self.say("profile done")
            return

    def _wait(self, ready: Callable[[], bool], deadline: float, what: str) -> None:
        while not ready():
            if time.monotonic() >= deadline:
                raise ProfileError(f"timed out waiting for {what}")
            time.sleep(_POLL_S)

    def _sleep(self, seconds: float, deadline: float) -> None:
        if seconds <= 0.0:
            return
        end = time.monotonic() + seconds
        if end > deadline:
            raise ProfileError("timed out while settling")
        time.sleep(seconds)


def _phase_name(phase: int) -> str:
    return enum_label("OCTO_PROFILE_PHASE", phase, "OCTO_PROFILE_").lower()
