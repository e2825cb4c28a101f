"""Side-by-side tables of several logs' scores: plain text, Markdown, CSV or JSON."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable, Sequence
from typing import Any

from .scores import LogScores

__all__ = ["FORMATS", "render"]


def _vector(values: Sequence[float] | None, digits: int) -> str:
    return "-" if values is None else " ".join(f"{v:.{digits}f}" for v in values)


_ROWS: list[tuple[str, Callable[[LogScores], str]]] = [
    ("scored on", lambda s: s.scored_on),
    ("window (s)", lambda s: f"{s.window_s:.1f}"),
    ("diverged", lambda s: "yes" if s.diverged else "no"),
    ("pos RMSE x y z (m)", lambda s: _vector(s.pos_rmse_m, 4)),
    ("att RMSE r p y (deg)", lambda s: _vector(s.att_rmse_deg, 3)),
    ("att max err r p y (deg)", lambda s: _vector(s.att_max_err_deg, 3)),
    ("max unit thrust 1-4 (kgf)", lambda s: _vector(s.max_unit_thrust_kgf, 2)),
    ("mean unit thrust 1-4 (kgf)", lambda s: _vector(s.mean_unit_thrust_kgf, 2)),
    ("motor saturated 1-8 (s)", lambda s: _vector(s.motor_saturated_s, 2)),
    (
        "balance over hold (max/mean)",
        lambda s: "-" if s.balance_hold is None else f"{s.balance_hold:.3f}",
    ),
    ("max tilt 1-4 (deg)", lambda s: _vector(s.max_tilt_deg, 1)),
    ("alloc time mean/p99 (us)", lambda s: f"{s.alloc_us['mean']:.1f} / {s.alloc_us['p99']:.1f}"),
    ("fallback steps (share)", lambda s: f"{s.fallback_steps} ({100 * s.fallback_share:.1f} %)"),
    ("dropped messages", lambda s: "-" if s.dropped_messages is None else str(s.dropped_messages)),
    ("estimate att RMSE r p y (deg)", lambda s: _vector(s.est_att_rmse_deg, 3)),
    ("estimate pos RMSE x y z (m)", lambda s: _vector(s.est_pos_rmse_m, 4)),
    ("estimate tilt RMSE 1-4 (deg)", lambda s: _vector(s.est_tilt_rmse_deg, 3)),
]


def _label(scores: LogScores) -> str:
    return f"{scores.allocator} / {scores.scenario}"


def _table(logs: Sequence[LogScores]) -> list[list[str]]:
    return [["", *(_label(s) for s in logs)]] + [
        [name, *(cell(s) for s in logs)] for name, cell in _ROWS
    ]


def _text(logs: Sequence[LogScores]) -> str:
    table = _table(logs)
    widths = [max(len(row[c]) for row in table) for c in range(len(table[0]))]
    return "\n".join(
        "  ".join(cell.ljust(width) for cell, width in zip(row, widths, strict=True)).rstrip()
        for row in table
    )


def _markdown(logs: Sequence[LogScores]) -> str:
    table = _table(logs)
    lines = ["| " + " | ".join(table[0]) + " |", "|" + "---|" * len(table[0])]
    lines += ["| " + " | ".join(row) + " |" for row in table[1:]]
    return "\n".join(lines)


def _csv(logs: Sequence[LogScores]) -> str:
    out = io.StringIO()
    csv.writer(out).writerows(_table(logs))
    return out.getvalue().rstrip("\n")


def _json(logs: Sequence[LogScores]) -> str:
    payload: list[dict[str, Any]] = [s.to_dict() for s in logs]
    return json.dumps(payload, indent=2)


FORMATS: dict[str, Callable[[Sequence[LogScores]], str]] = {
    "table": _text,
    "md": _markdown,
    "csv": _csv,
    "json": _json,
}


def render(logs: Sequence[LogScores], fmt: str) -> str:
    """All logs side by side in one format."""
    if fmt not in FORMATS:
        raise ValueError(f"format must be one of {', '.join(FORMATS)}, got {fmt!r}")
    return FORMATS[fmt](logs)
