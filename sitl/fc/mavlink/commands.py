"""COMMAND_LONG / COMMAND_INT: each answered by one COMMAND_ACK (UNSUPPORTED for the rest).

Every parameter a handler reads is checked before use: a non-finite value, a fraction where a
whole number is meant, or a value outside what the command takes is DENIED with a reason.
Parameters a command does not read are ignored, whatever they hold (peers send NaN there).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from firmware_model import AXES, ROTOR_COUNT, TrapezoidProfile

from ...link import mavlink
from ..commander.commander import Commander
from .command_context import CommandContext, CommandParamError
from .guided import GuidedCommandError, change_speed, condition_yaw, reposition_target
from .modes import available_modes, mode_from_custom, mode_from_standard
from .streams import OFF, LinkStreams
from .telemetry import Telemetry

__all__ = ["CommandResult", "handle_command"]

M = mavlink
_FORCE_MAGIC = 21196
_MAX_PROFILE_S = 600.0  # per phase and for the start delay: longer is no test a user means
_MAX_YAW_AMPLITUDE_DEG = 360.0
_MAX_INTERVAL_US = 2**31 - 1  # MESSAGE_INTERVAL.interval_us is an int32
_MAX_MESSAGE_ID = 2**16 - 1  # MESSAGE_INTERVAL.message_id is a uint16


@dataclass(frozen=True)
class CommandResult:
    """MAV_RESULT plus, when refused, why (sent as STATUSTEXT)."""

    result: int
    reason: str | None = None
    reply: tuple[Any, ...] = ()  # sent after the ACK, on the link that asked


def _from(reason: str | None) -> CommandResult:
    if reason is None:
        return CommandResult(M.MAV_RESULT_ACCEPTED)
    return CommandResult(M.MAV_RESULT_DENIED, reason)


def _arm(c: CommandContext) -> CommandResult:
    if c.params[0] == 1.0:
        reason = c.cmd.arm()
        return (
            CommandResult(M.MAV_RESULT_ACCEPTED)
            if reason is None
            else _denied(f"Arming denied: {reason}")
        )
    if c.params[0] == 0.0:
        return _from(c.cmd.disarm(force=c.params[1] == _FORCE_MAGIC))
    return _denied(f"ARM_DISARM param1 must be 0 or 1, got {c.params[0]:g}")


def _denied(reason: str) -> CommandResult:
    return CommandResult(M.MAV_RESULT_DENIED, reason)


def _takeoff(c: CommandContext) -> CommandResult:
    # param7 is AMSL in PX4; MAVProxy sends a height. Above home's altitude it is AMSL.
    # NaN or 0 asks for MIS_TAKEOFF_ALT.
    altitude = c.params[6]
    if math.isnan(altitude) or altitude == 0.0:
        return _from(c.cmd.takeoff(None))
    c.finite(6, "takeoff altitude")
    home = c.cmd.home()
    home_alt = home.origin.alt_m if home is not None else 0.0
    height = altitude - home_alt if altitude > home_alt else altitude
    if height < 0.0:
        return _denied(f"takeoff altitude {altitude:g} m is below home")
    return _from(c.cmd.takeoff(height))


def _land(c: CommandContext) -> CommandResult:
    return _from(c.cmd.land())


def _set_mode(c: CommandContext) -> CommandResult:
    if not c.whole(0, "base mode") & M.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED:
        return _denied("DO_SET_MODE needs MAV_MODE_FLAG_CUSTOM_MODE_ENABLED (PX4 modes)")
    main, sub = c.whole(1, "custom main mode"), c.whole(2, "custom sub mode")
    mode = mode_from_custom(main, sub)
    if mode is None:
        return _denied(f"mode main {main} sub {sub} is not flown by this FC")
    return _from(c.cmd.set_mode(mode, c.wall))


def _set_standard_mode(c: CommandContext) -> CommandResult:
    """DO_SET_STANDARD_MODE: p1 a MAV_STANDARD_MODE (AVAILABLE_MODES lists the ones flown)."""
    standard = c.whole(0, "standard mode")
    mode = mode_from_standard(standard)
    if mode is None:
        return _denied(f"standard mode {standard} is not flown by this FC")
    return _from(c.cmd.set_mode(mode, c.wall))


def _request_message(c: CommandContext) -> CommandResult:
    msg_id = c.whole(0, "message id")
    if msg_id == M.MAVLINK_MSG_ID_AVAILABLE_MODES:  # param2: the mode's index, 0 every mode
        modes = available_modes(0 if math.isnan(c.params[1]) else c.whole(1, "mode index"))
        if not modes:
            return _denied(f"no mode {c.params[1]:g} (modes are 1..{len(available_modes(0))})")
        return CommandResult(M.MAV_RESULT_ACCEPTED, reply=tuple(modes))
    builder = c.tel.builders.get(msg_id)
    if builder is None:
        return _denied(f"message {msg_id} is not available")
    msg = builder()
    if msg is None:
        return CommandResult(M.MAV_RESULT_TEMPORARILY_REJECTED, "no data for it yet")
    return CommandResult(M.MAV_RESULT_ACCEPTED, reply=(msg,))


def _message_interval(c: CommandContext) -> CommandResult:
    """SET_MESSAGE_INTERVAL, for the link it came on only (as PX4)."""
    msg_id = c.whole(0, "message id")
    interval_us = c.finite(1, "interval")
    if interval_us < 0.0 and interval_us != OFF:
        return _denied(f"interval must be -1 (off), 0 (default) or > 0 us, got {interval_us:g}")
    if interval_us > _MAX_INTERVAL_US:
        return _denied(f"interval must be <= {_MAX_INTERVAL_US} us, got {interval_us:g}")
    if not c.link.streamable(msg_id):
        return _denied(f"message {msg_id} cannot be streamed")
    c.link.set_interval(msg_id, math.ceil(interval_us))
    return CommandResult(M.MAV_RESULT_ACCEPTED)


def _get_interval(c: CommandContext) -> CommandResult:
    """GET_MESSAGE_INTERVAL: MESSAGE_INTERVAL of this link (0: not streamable, -1: off)."""
    msg_id = c.whole(0, "message id")
    if not 0 <= msg_id <= _MAX_MESSAGE_ID:
        return _denied(f"message id must be 0..{_MAX_MESSAGE_ID}, got {msg_id}")
    reply = M.MAVLink_message_interval_message(msg_id, c.link.interval_us(msg_id))
    return CommandResult(M.MAV_RESULT_ACCEPTED, reply=(reply,))


def _profile(c: CommandContext) -> CommandResult:
    axis_index = int(c.params[0]) if math.isfinite(c.params[0]) else -1
    if not 0 <= axis_index < len(AXES) or c.params[0] != axis_index:
        return _denied(f"profile axis must be 0 roll, 1 pitch or 2 yaw, got {c.params[0]:g}")
    amplitude_deg = c.finite(1, "profile amplitude")
    if abs(amplitude_deg) > _MAX_YAW_AMPLITUDE_DEG:
        return _denied(f"profile amplitude must be within +-360 deg, got {amplitude_deg:g}")
    durations = [c.finite(i, what) for i, what in ((2, "ramp up"), (3, "hold"), (4, "ramp down"))]
    delay = 0.0 if math.isnan(c.params[5]) else c.finite(5, "profile start delay")
    if delay < 0.0:
        return _denied(f"profile start delay must be >= 0 s, got {delay:g}")
    if max(*durations, delay) > _MAX_PROFILE_S:
        return _denied(f"profile phases and delay must be <= {_MAX_PROFILE_S:g} s each")
    try:
        profile = TrapezoidProfile(AXES[axis_index], math.radians(amplitude_deg), *durations)
    except ValueError as exc:
        return _denied(f"profile refused: {exc}")
    reason = c.cmd.queue_profile(profile, delay)
    if reason is not None:
        return _denied(f"profile refused: {reason}")
    return CommandResult(M.MAV_RESULT_IN_PROGRESS)


def _inject_failure(c: CommandContext) -> CommandResult:
    """Motor or GPS, OFF/OK: the simulator stops the rotor (the FC shuts its unit down) or
    silences the receiver (the FC's estimator dead-reckons)."""
    unit, kind = c.whole(0, "failure unit"), c.whole(1, "failure type")
    instance = c.whole(2, "instance")
    if unit not in (M.FAILURE_UNIT_SYSTEM_MOTOR, M.FAILURE_UNIT_SENSOR_GPS):
        return CommandResult(M.MAV_RESULT_UNSUPPORTED, "only motor and GPS failures are simulated")
    if kind not in (M.FAILURE_TYPE_OK, M.FAILURE_TYPE_OFF):
        return CommandResult(M.MAV_RESULT_UNSUPPORTED, "failures: OK or OFF only")
    failed = kind == M.FAILURE_TYPE_OFF
    if unit == M.FAILURE_UNIT_SENSOR_GPS:
        if instance not in (0, 1):
            return _denied(f"GPS instance must be 1 (0 all), got {instance}")
        c.cmd.inject_gps_failure(failed)
        return CommandResult(M.MAV_RESULT_ACCEPTED)
    if not 0 <= instance <= ROTOR_COUNT:
        return _denied(f"motor instance must be 1..{ROTOR_COUNT} (0 all), got {instance}")
    motors = list(range(ROTOR_COUNT)) if instance == 0 else [instance - 1]
    c.cmd.inject_motor_failure(motors, failed)
    return CommandResult(M.MAV_RESULT_ACCEPTED)


def _autopilot_version(c: CommandContext) -> CommandResult:
    return CommandResult(
        M.MAV_RESULT_ACCEPTED, reply=(c.tel.builders[M.MAVLINK_MSG_ID_AUTOPILOT_VERSION](),)
    )


def _home(c: CommandContext) -> CommandResult:
    msg = c.tel.home_position()
    if msg is None:
        return CommandResult(M.MAV_RESULT_TEMPORARILY_REJECTED, "no home position yet")
    return CommandResult(M.MAV_RESULT_ACCEPTED, reply=(msg,))


def _return_to_launch(c: CommandContext) -> CommandResult:
    return _from(c.cmd.return_to_launch())


def _reposition(c: CommandContext) -> CommandResult:
    target, speed, yaw = reposition_target(c)
    reason = c.cmd.reposition(target, speed)
    if reason is None and yaw is not None:
        reason = c.cmd.face(yaw)
    return _from(reason)


def _change_speed(c: CommandContext) -> CommandResult:
    change_speed(c)
    return CommandResult(M.MAV_RESULT_ACCEPTED)


def _condition_yaw(c: CommandContext) -> CommandResult:
    return _from(condition_yaw(c))


def _mission_start(c: CommandContext) -> CommandResult:
    """MISSION_START: AUTO.MISSION from item param1 (0 or NaN: the current item)."""
    if math.isfinite(c.params[0]) and c.params[0] != 0.0:
        reason = c.cmd.set_mission_current(c.whole(0, "first item"))
        if reason is not None:
            return _denied(f"MISSION_START: {reason}")
    return _from(c.cmd.start_mission())


def _set_mission_current(c: CommandContext) -> CommandResult:
    """DO_SET_MISSION_CURRENT: param1 the item to fly next (-1: keep); MISSION_CURRENT follows."""
    seq = c.whole(0, "mission item")
    if seq != -1:
        reason = c.cmd.set_mission_current(seq)
        if reason is not None:
            return _denied(f"DO_SET_MISSION_CURRENT: {reason}")
    return CommandResult(M.MAV_RESULT_ACCEPTED)


Handler = Callable[[CommandContext], CommandResult]
_HANDLERS: dict[int, Handler] = {
    M.MAV_CMD_COMPONENT_ARM_DISARM: _arm,
    M.MAV_CMD_NAV_TAKEOFF: _takeoff,
    M.MAV_CMD_NAV_LAND: _land,
    M.MAV_CMD_NAV_RETURN_TO_LAUNCH: _return_to_launch,
    M.MAV_CMD_DO_REPOSITION: _reposition,
    M.MAV_CMD_DO_CHANGE_SPEED: _change_speed,
    M.MAV_CMD_CONDITION_YAW: _condition_yaw,
    M.MAV_CMD_DO_SET_MODE: _set_mode,
    M.MAV_CMD_DO_SET_STANDARD_MODE: _set_standard_mode,
    M.MAV_CMD_MISSION_START: _mission_start,
    M.MAV_CMD_DO_SET_MISSION_CURRENT: _set_mission_current,
    M.MAV_CMD_REQUEST_MESSAGE: _request_message,
    M.MAV_CMD_SET_MESSAGE_INTERVAL: _message_interval,
    M.MAV_CMD_GET_MESSAGE_INTERVAL: _get_interval,
    M.MAV_CMD_USER_1: _profile,
    M.MAV_CMD_INJECT_FAILURE: _inject_failure,
    M.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES: _autopilot_version,
    M.MAV_CMD_GET_HOME_POSITION: _home,
}


def handle_command(
    cmd: Commander,
    command: int,
    params: list[float],
    wall: float,
    tel: Telemetry,
    link: LinkStreams,
    frame: int | None = None,
) -> CommandResult:
    """Run one command; unknown ones are UNSUPPORTED, as every COMMAND_LONG needs an ACK.
    `frame` is COMMAND_INT's (None: a COMMAND_LONG); every handler gets one `CommandContext`.

    A parameter a handler cannot convert (NaN or inf where an integer is meant) is DENIED
    here too, so no command goes unanswered.
    """
    handler = _HANDLERS.get(command)
    if handler is None:
        return CommandResult(M.MAV_RESULT_UNSUPPORTED)
    try:
        return handler(CommandContext(cmd, params, wall, tel, link, frame))
    except (CommandParamError, GuidedCommandError) as exc:
        return _denied(str(exc))
    except (ValueError, OverflowError) as exc:
        return _denied(f"command {command} refused: unusable parameter ({exc})")
