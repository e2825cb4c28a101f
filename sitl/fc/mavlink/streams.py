"""Message intervals of one ground-station link, kept per link as PX4 keeps them per instance.

A SET_MESSAGE_INTERVAL changes only the link it came on. Wall-time streams follow the wall
clock, so a ground station sees normal rates at any sim speed. Step streams (the dialect's
OCTO_CONTROL_STEP and OCTO_GROUND_TRUTH) go out at control steps, scheduled in sim time, and
are off unless a link asks: at 250 Hz they would read as packet loss to every tool that does
not know the dialect (each skipped sequence number counts as a lost packet).
"""

from __future__ import annotations

from types import MappingProxyType

from octogcs.dialect import STEP_STREAMS

from ...link import mavlink

__all__ = ["DEFAULT_HZ", "OFF", "STEP_STREAMS", "LinkStreams"]

M = mavlink
OFF = -1
"""An interval that means the stream is off (MESSAGE_INTERVAL's −1: disabled)."""
DEFAULT_HZ = MappingProxyType(
    {
        M.MAVLINK_MSG_ID_HEARTBEAT: 1.0,
        M.MAVLINK_MSG_ID_SYS_STATUS: 1.0,
        M.MAVLINK_MSG_ID_EXTENDED_SYS_STATE: 1.0,
        M.MAVLINK_MSG_ID_ATTITUDE: 20.0,
        M.MAVLINK_MSG_ID_ATTITUDE_QUATERNION: 20.0,
        M.MAVLINK_MSG_ID_ATTITUDE_TARGET: 10.0,
        M.MAVLINK_MSG_ID_LOCAL_POSITION_NED: 10.0,
        M.MAVLINK_MSG_ID_POSITION_TARGET_LOCAL_NED: 10.0,
        M.MAVLINK_MSG_ID_GLOBAL_POSITION_INT: 10.0,
        M.MAVLINK_MSG_ID_GPS_RAW_INT: 5.0,
        M.MAVLINK_MSG_ID_ESTIMATOR_STATUS: 1.0,
        M.MAVLINK_MSG_ID_HOME_POSITION: 0.5,
        M.MAVLINK_MSG_ID_ACTUATOR_OUTPUT_STATUS: 10.0,
        M.MAVLINK_MSG_ID_AUTOPILOT_VERSION: 0.0,
        # Added following PX4's "normal" mode (its GCS link); the off ones are its onboard
        # mode's (HIGHRES_IMU, ODOMETRY, SYSTEM_TIME) or sent on a change (GPS_GLOBAL_ORIGIN).
        M.MAVLINK_MSG_ID_VFR_HUD: 4.0,
        M.MAVLINK_MSG_ID_ALTITUDE: 1.0,
        M.MAVLINK_MSG_ID_BATTERY_STATUS: 0.5,  # PX4's normal mode
        M.MAVLINK_MSG_ID_SCALED_PRESSURE: 1.0,
        M.MAVLINK_MSG_ID_MISSION_CURRENT: 1.0,
        M.MAVLINK_MSG_ID_CURRENT_MODE: 0.5,  # the standard-modes protocol's rate (and on change)
        M.MAVLINK_MSG_ID_HIGHRES_IMU: 0.0,
        M.MAVLINK_MSG_ID_ODOMETRY: 0.0,
        M.MAVLINK_MSG_ID_SYSTEM_TIME: 0.0,
        M.MAVLINK_MSG_ID_GPS_GLOBAL_ORIGIN: 0.0,
        M.MAVLINK_MSG_ID_OCTO_CONTROL_STEP: 0.0,
        M.MAVLINK_MSG_ID_OCTO_GROUND_TRUTH: 0.0,
    }
)
"""Each stream's rate on a new link (0: off until asked for)."""


def _default_us(msg_id: int) -> int:
    hz = DEFAULT_HZ[msg_id]
    return OFF if hz == 0.0 else round(1e6 / hz)


class LinkStreams:
    """One link's interval per stream (µs, or OFF) and when each is next due."""

    def __init__(self) -> None:
        self._interval_us = {msg_id: _default_us(msg_id) for msg_id in DEFAULT_HZ}
        self._next_wall_s: dict[int, float] = {}
        self._next_step_us: dict[int, int] = {}
        self._wants_steps = self._steps_on()

    @staticmethod
    def streamable(msg_id: int) -> bool:
        """Whether `msg_id` can be streamed at an interval."""
        return msg_id in DEFAULT_HZ

    def set_interval(self, msg_id: int, interval_us: int) -> None:
        """SET_MESSAGE_INTERVAL's param2: OFF stops, 0 restores the default, > 0 is the
        interval; the next send is due at once. KeyError for a stream not in DEFAULT_HZ."""
        if msg_id not in self._interval_us:
            raise KeyError(msg_id)
        if interval_us < 0 and interval_us != OFF:
            raise ValueError(f"interval must be {OFF} (off), 0 (default) or > 0 us")
        self._interval_us[msg_id] = _default_us(msg_id) if interval_us == 0 else interval_us
        self._next_wall_s.pop(msg_id, None)
        self._next_step_us.pop(msg_id, None)
        self._wants_steps = self._steps_on()

    def interval_us(self, msg_id: int) -> int:
        """MESSAGE_INTERVAL's interval_us: OFF (−1) when off, 0 when not streamable."""
        return self._interval_us.get(msg_id, 0)

    def due(self, wall_s: float) -> list[int]:
        """The wall-time streams whose interval has elapsed; each is then due an interval on."""
        out = []
        for msg_id, interval_us in self._interval_us.items():
            if interval_us == OFF or msg_id in STEP_STREAMS:
                continue
            if wall_s >= self._next_wall_s.get(msg_id, 0.0):
                self._next_wall_s[msg_id] = wall_s + interval_us / 1e6
                out.append(msg_id)
        return out

    def step_due(self, msg_id: int, time_us: int) -> bool:
        """Whether step stream `msg_id` goes out at the control step of sim time `time_us`:
        every step when the interval is at most the control period. A clock that went back
        (a new run) makes it due at once."""
        interval_us = self._interval_us[msg_id]
        if interval_us == OFF:
            return False
        next_us = self._next_step_us.get(msg_id)
        if next_us is None or time_us >= next_us or time_us < next_us - interval_us:
            self._next_step_us[msg_id] = time_us + interval_us
            return True
        return False

    @property
    def wants_steps(self) -> bool:
        """Whether any step stream is on (the FC builds step messages only then; asked every
        frame, so kept up to date by set_interval)."""
        return self._wants_steps

    def _steps_on(self) -> bool:
        return any(self._interval_us[msg_id] != OFF for msg_id in STEP_STREAMS)
