"""Statistics over seeds: a success rate with its Wilson 95 % interval, a mean ± std."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["Rate", "mean_std", "wilson_interval"]

Z_95 = 1.959963984540054
"""Two-sided 95 % quantile of the standard normal."""


def wilson_interval(successes: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """Wilson score interval of a binomial proportion: unlike the normal one it stays inside
    [0, 1] and is not empty at 0 or n successes, which is where few seeds leave us."""
    if not 0 <= successes <= n or n < 1:
        raise ValueError(f"need 0 <= successes <= n and n >= 1, got {successes} of {n}")
    p = successes / n
    denominator = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denominator
    half = z * math.sqrt(p * (1.0 - p) / n + z * z / (4 * n * n)) / denominator
    # The interval holds p exactly; at 0 or n successes rounding would leave p ~1e-17 outside.
    return min(p, max(0.0, centre - half)), max(p, min(1.0, centre + half))


@dataclass(frozen=True)
class Rate:
    """How many of n seeded flights a claim held in, with its Wilson 95 % interval."""

    successes: int
    n: int

    @property
    def value(self) -> float:
        return self.successes / self.n

    @property
    def interval(self) -> tuple[float, float]:
        return wilson_interval(self.successes, self.n)

    @property
    def verdict(self) -> bool | None:
        """True when the claim holds in most flights at 95 % (the interval lies above one
        half), False when in few (below it), None when the seeds cannot tell."""
        low, high = self.interval
        return True if low > 0.5 else False if high < 0.5 else None

    def as_json(self) -> dict[str, object]:
        low, high = self.interval
        return {
            "successes": self.successes,
            "n": self.n,
            "rate": round(self.value, 4),
            "wilson95": [round(low, 4), round(high, 4)],
        }

    def text(self) -> str:
        low, high = self.interval
        return f"{self.successes}/{self.n} ({100 * low:.0f}–{100 * high:.0f} %)"


def mean_std(values: Sequence[float]) -> tuple[float, float]:
    """Mean and sample standard deviation (0 for a single value)."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, 0.0
    return mean, math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
