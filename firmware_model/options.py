"""Control choices the paper leaves open: rate feed-forward and the unit mixer's saturation policy.

Each has a `paper` setting that follows the printed equations (`ControlOptions.PAPER`); the
FC's parameter table (AC_RATE_FF, UC_MIX_SAT) picks what is flown.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import ClassVar

__all__ = ["ControlOptions", "MixerPolicy"]


class MixerPolicy(enum.IntEnum):
    """What a unit's rotor split (eq. 17) gives up when a rotor would leave [0, cap]."""

    CLIP = 0  # each rotor clipped on its own: the paper's eq. 17 under a motor limit
    TILT = 1  # the hinge torque l(t₁ − t₂) first, then the collective t₁ + t₂


@dataclass(frozen=True)
class ControlOptions:
    """Feed-forward gain on the profile's body rate (eq. 10 + RᵀR_d·Ω_d) and the mixer policy."""

    rate_ff_gain: float  # 0: eq. 10 as printed; 1: the whole profile rate fed forward
    mixer: MixerPolicy

    PAPER: ClassVar[ControlOptions]

    def __post_init__(self) -> None:
        if not (math.isfinite(self.rate_ff_gain) and 0.0 <= self.rate_ff_gain <= 1.0):
            raise ValueError(f"rate feed-forward gain must be in [0, 1], got {self.rate_ff_gain}")
        if not isinstance(self.mixer, MixerPolicy):
            raise ValueError(f"mixer policy must be a MixerPolicy, got {self.mixer!r}")


ControlOptions.PAPER = ControlOptions(rate_ff_gain=0.0, mixer=MixerPolicy.CLIP)
