"""What the Commander tests drive it with: a reporter that keeps what is said, home at the
local origin, a level estimate, and a vehicle that follows its setpoint exactly."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from firmware_model import UNIT_COUNT, VehicleEstimate
from sitl.fc.topics.home import HomePosition
from sitl.fc.topics.modes import FlightMode
from sitl.geo import DEFAULT_HOME

HOME = HomePosition(DEFAULT_HOME, (0.0, 0.0, 0.0))  # found where the vehicle stands


class Said:
    """A Reporter that keeps the STATUSTEXTs and drops the ACKs."""

    def __init__(self) -> None:
        self.texts: list[str] = []

    def say(self, severity: int, text: str) -> None:
        self.texts.append(text)

    def ack(self, command: int, result: int, progress: int = 0) -> None:
        pass


def level_at(down_m: float) -> VehicleEstimate:
    """A level, still vehicle `down_m` below home, units untilted."""
    return VehicleEstimate(
        np.array([0.0, 0.0, down_m]), np.zeros(3), np.array([1.0, 0, 0, 0]), np.zeros(3),
        np.zeros(UNIT_COUNT), np.zeros(UNIT_COUNT),
    )  # fmt: skip


def follow_setpoints(
    cmd: Any, seconds: float, start_s: float = 0.1
) -> list[tuple[FlightMode, np.ndarray]]:
    """Control steps at 250 Hz, each estimate where the last setpoint was."""
    trace = []
    time_s = start_s
    for _ in range(round(seconds * 250)):
        sp = cmd.snapshot.setpoint
        pos = sp.pos_ned_m if sp is not None else cmd.snapshot.estimate.pos_ned_m
        cmd.on_estimate(time_s, dataclasses.replace(level_at(0.0), pos_ned_m=np.array(pos)))
        trace.append((cmd.mode, np.array(pos)))
        time_s += 0.004
        if not cmd.armed:
            break
    return trace
