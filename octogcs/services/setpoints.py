"""A position setpoint streamer for OFFBOARD: SET_POSITION_TARGET_LOCAL_NED at a steady rate."""

from __future__ import annotations

import contextlib
import threading

from ..dialect import mavlink
from ..link import Link, LinkError

__all__ = ["PositionStreamer"]

_POSITION_AND_YAW = 0b100111111000  # use x, y, z and yaw; ignore velocity, acceleration, yaw rate


class PositionStreamer:
    """Streams one local NED position (and yaw) until stopped; a context manager."""

    def __init__(
        self,
        link: Link,
        pos_ned_m: tuple[float, float, float],
        yaw_rad: float = 0.0,
        rate_hz: float = 10.0,
    ) -> None:
        self.link = link
        self.pos_ned_m = pos_ned_m
        self.yaw_rad = yaw_rad
        self.period_s = 1.0 / rate_hz
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="octogcs-setpoints", daemon=True)

    def send_once(self) -> None:
        """One setpoint now."""
        system, component = self.link.target or (1, 1)
        x, y, z = self.pos_ned_m
        msg = mavlink.MAVLink_set_position_target_local_ned_message(
            0, system, component, mavlink.MAV_FRAME_LOCAL_NED, _POSITION_AND_YAW,
            x, y, z, 0, 0, 0, 0, 0, 0, self.yaw_rad, 0,
        )  # fmt: skip
        with contextlib.suppress(LinkError):
            self.link.send(msg)

    def __enter__(self) -> PositionStreamer:
        self.send_once()
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(timeout=2.0)

    def _run(self) -> None:
        while not self._stop.wait(self.period_s):
            self.send_once()
