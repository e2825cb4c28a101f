"""How hard the fuzz suite pushes: a bounded "ci" run by default, `OCTO_FUZZ=long` for more.

Every fuzz test counts the inputs it threw and how many the target survived (answered as the
protocol says, kept its loop); `tally.py` prints the totals, which docs/developers.md's Fuzzing
section quotes.
"""

from __future__ import annotations

import os
from collections import Counter

from hypothesis import HealthCheck, settings

__all__ = ["LONG", "TALLY", "examples", "survived", "thrown", "timeout_s"]

LONG = os.environ.get("OCTO_FUZZ", "ci") == "long"
_LONG_FACTOR = 20

settings.register_profile(
    "ci",
    max_examples=100,
    deadline=None,
    derandomize=True,  # CI throws the same inputs every run: a failure is reproducible
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
settings.register_profile(
    "long",
    max_examples=100 * _LONG_FACTOR,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
settings.load_profile("long" if LONG else "ci")

TALLY: Counter[str] = Counter()


def examples(ci: int) -> int:
    """max_examples for a test that runs `ci` examples in CI (more in long mode)."""
    return ci * _LONG_FACTOR if LONG else ci


def timeout_s(ci: float) -> float:
    """A test's time limit, stretched in long mode as its examples are."""
    return ci * _LONG_FACTOR if LONG else ci


def thrown(target: str, count: int = 1) -> None:
    """Count inputs thrown at `target` ("fc-gcs", "fc-sim", "physics", "analyser", …)."""
    TALLY[f"{target} thrown"] += count


def survived(target: str, count: int = 1) -> None:
    """Count inputs `target` survived (checked after they were thrown)."""
    TALLY[f"{target} survived"] += count
