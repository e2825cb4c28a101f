"""The named flight scenarios: the paper's pitch45 simulation, its roll35 flight test, and hover."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from firmware_model import TrapezoidProfile

from ..physics.sensors import GpsOutage

__all__ = ["SCENARIOS", "Scenario", "get_scenario"]

HOVER_POS_NED_M = (0.0, 0.0, -2.0)


@dataclass(frozen=True)
class Scenario:
    """A flight: start in hover at 2 m, optionally fly a profile, score from `score_from_s`."""

    name: str
    description: str
    duration_s: float
    score_from_s: float  # metrics ignore the initial settling before this time
    profile: TrapezoidProfile | None = None
    motor_cap_kgf: float | None = None  # None: the vehicle file's cap
    hold_pos_ned_m: tuple[float, float, float] = HOVER_POS_NED_M
    gps_outage: GpsOutage | None = None  # no GNSS fix for a while (worlds with sensors)

    def with_amplitude(self, amplitude_deg: float) -> Scenario:
        """The same scenario with another profile amplitude."""
        if self.profile is None:
            raise ValueError(f"scenario {self.name!r} has no profile to scale")
        return replace(
            self, profile=replace(self.profile, amplitude_rad=math.radians(amplitude_deg))
        )


SCENARIOS: dict[str, Scenario] = {
    s.name: s
    for s in (
        Scenario(
            name="hover",
            description="hold 2 m for 10 s (the first 2 s settle the seeded initial offset)",
            duration_s=10.0,
            score_from_s=2.0,
        ),
        Scenario(
            name="hover60",
            description="hold 2 m for 60 s (the first 2 s settle the seeded initial offset)",
            duration_s=60.0,
            score_from_s=2.0,
        ),
        Scenario(
            name="hoveryaw",
            description=(
                "hold 2 m for 60 s, turning to 180° heading from 3 s to 13 s, holding it 5 s and "
                "back by 28 s: the turn lets the estimator tell accelerometer bias from tilt"
            ),
            duration_s=60.0,
            score_from_s=2.0,
            profile=TrapezoidProfile("yaw", math.radians(180.0), 10.0, 5.0, 10.0, start_s=3.0),
        ),
        Scenario(
            name="gpsloss",
            description=(
                "hold 2 m for 30 s with no GPS fix from 10 s to 15 s: dead reckoning on the IMU, "
                "then GPS aiding again (in a world with sensors)"
            ),
            duration_s=30.0,
            score_from_s=2.0,
            gps_outage=GpsOutage(10.0, 5.0),
        ),
        Scenario(
            name="pitch45",
            description=(
                "paper §6.1: hover 1 s, pitch 0→45° in 5 s, hold 12 s, back in 5 s, settle 3 s; "
                "1.7 kgf per motor"
            ),
            duration_s=26.0,
            score_from_s=1.0,
            profile=TrapezoidProfile("pitch", math.radians(45.0), 5.0, 12.0, 5.0, start_s=1.0),
            motor_cap_kgf=1.7,
        ),
        Scenario(
            name="roll35",
            description=(
                "paper §6.2: hover 1 s, roll 0→35° in 5 s, hold 10 s, back in 5 s, settle 3 s; "
                "motors capped at 1.4 kgf"
            ),
            duration_s=24.0,
            score_from_s=1.0,
            profile=TrapezoidProfile("roll", math.radians(35.0), 5.0, 10.0, 5.0, start_s=1.0),
            motor_cap_kgf=1.4,
        ),
    )
}


def get_scenario(name: str) -> Scenario:
    """Look a scenario up by name, with a message listing the known ones."""
    try:
        return SCENARIOS[name]
    except KeyError:
        known = ", ".join(SCENARIOS)
        raise ValueError(f"unknown scenario {name!r}; available: {known}") from None
