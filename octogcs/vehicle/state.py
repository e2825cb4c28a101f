"""What the ground station knows about the vehicle, as immutable snapshots."""

from __future__ import annotations

from dataclasses import dataclass, field

from .unit_trace import UnitTrace

__all__ = [
    "AllocationState",
    "AttitudeState",
    "GlobalPosition",
    "LogLine",
    "PositionState",
    "ProfileProgress",
    "StatusState",
    "VehicleSnapshot",
]


@dataclass(frozen=True)
class StatusState:
    """HEARTBEAT, SYS_STATUS and EXTENDED_SYS_STATE."""

    system_id: int | None = None
    mode: str = "-"
    armed: bool = False
    system_status: str = "-"
    landed: str = "-"
    autopilot: int | None = None
    prearm_ok: bool | None = None
    battery_v: float | None = None


@dataclass(frozen=True)
class AttitudeState:
    """Euler ZYX attitude and its setpoint (ATTITUDE, ATTITUDE_TARGET)."""

    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    yaw_rad: float = 0.0
    roll_sp_rad: float | None = None
    pitch_sp_rad: float | None = None
    yaw_sp_rad: float | None = None


@dataclass(frozen=True)
class PositionState:
    """Local NED position and its setpoint (LOCAL_POSITION_NED, POSITION_TARGET_LOCAL_NED)."""

    pos_ned_m: tuple[float, float, float] = (0.0, 0.0, 0.0)
    vel_ned_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    pos_sp_ned_m: tuple[float, float, float] | None = None


@dataclass(frozen=True)
class GlobalPosition:
    """GLOBAL_POSITION_INT in degrees and metres."""

    lat_deg: float
    lon_deg: float
    alt_m: float
    relative_alt_m: float


@dataclass(frozen=True)
class AllocationState:
    """The FC's allocator internals (OCTO_CONTROL_STEP) or, on other vehicles, the outputs."""

    allocator: str | None = None
    alloc_time_us: float | None = None
    motor_thrust_n: tuple[float, ...] = ()
    motor_saturated: tuple[bool, ...] = ()
    throttle: tuple[float, ...] = ()
    tilt_sp_rad: tuple[float, ...] = ()
    tilt_rad: tuple[float, ...] = ()
    flags: int = 0
    profile_phase: str | None = None
    fallback_active: bool = False  # a step whose allocator fell back within FALLBACK_HOLD_S


@dataclass(frozen=True)
class ProfileProgress:
    """The trapezoid-profile command as the vehicle's COMMAND_ACKs report it."""

    progress_pct: int = 0
    result: str = "none"  # none, in_progress, accepted, denied, cancelled, failed


@dataclass(frozen=True)
class LogLine:
    """One STATUSTEXT."""

    time_s: float
    severity: int
    text: str


@dataclass(frozen=True)
class VehicleSnapshot:
    """Everything at one moment, with short histories for sparklines (oldest first)."""

    status: StatusState
    attitude: AttitudeState
    position: PositionState
    global_position: GlobalPosition | None
    allocation: AllocationState
    profile: ProfileProgress
    motor_limit_n: float | None
    log: tuple[LogLine, ...]
    history: dict[str, tuple[float, ...]] = field(default_factory=dict)
    unit_trace: UnitTrace = field(default_factory=UnitTrace)
