"""What the Commander tests drive it with: a reporter that keeps what is said, a level estimate."""

from __future__ import annotations

import numpy as np

from firmware_model import UNIT_COUNT, VehicleEstimate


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
