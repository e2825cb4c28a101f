"""A small sweep spec for tests, and rows compared but for when and where they ran."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from sitl.sweep.fly import TIMING_COLUMNS

SMALL_SPEC = """\
description = "12 short hovers in the ideal world, for tests"
world = "ideal"
duration_s = 3.0
[axes]
allocators = ["fd", "ns", "mm"]
scenarios = ["hover"]
seeds = 2
mass_pct = [0, 10]
"""
"""12 tasks: 3 allocators × 2 seeds × 2 masses."""


def write_spec(tmp_path: Path, text: str = SMALL_SPEC, name: str = "small.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def untimed(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Rows without their timing and host columns, sorted by key."""
    return sorted(
        ({k: v for k, v in row.items() if k not in TIMING_COLUMNS} for row in rows),
        key=lambda row: row["key"],
    )
