"""A plain-text progress bar on stderr: done/total, rate and ETA, one line per update (a
terminal sees it redrawn in place, a log file gets lines)."""

from __future__ import annotations

import sys
import time
from typing import TextIO

__all__ = ["Progress", "format_duration"]

_WIDTH = 24


def format_duration(seconds: float) -> str:
    """`1h02m`, `3m07s`, `12s`."""
    whole = round(seconds)
    hours, rest = divmod(whole, 3600)
    minutes, secs = divmod(rest, 60)
    if hours:
        return f"{hours}h{minutes:02d}m"
    return f"{minutes}m{secs:02d}s" if minutes else f"{secs}s"


class Progress:
    """Counts finished tasks of this run against `total` (`skipped` were already on disk)."""

    def __init__(self, total: int, skipped: int, stream: TextIO = sys.stderr) -> None:
        self.total, self.skipped, self.stream = total, skipped, stream
        self.done = self.errors = 0
        self.started_s = time.monotonic()
        self.tty = stream.isatty()

    def update(self, error: bool) -> None:
        """One more task finished."""
        self.done += 1
        self.errors += error
        self.stream.write(("\r" if self.tty else "") + self.line() + ("" if self.tty else "\n"))
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self.stream.write("\n")
            self.stream.flush()

    def line(self) -> str:
        """`octo sweep: [#####-----] 12/40 30 % 0.52 task/s ETA 53s (1 error)`."""
        todo = self.total - self.skipped
        finished = self.skipped + self.done
        filled = round(_WIDTH * finished / self.total) if self.total else _WIDTH
        elapsed = max(time.monotonic() - self.started_s, 1e-9)
        rate = self.done / elapsed
        eta = format_duration((todo - self.done) / rate) if rate > 0 else "?"
        errors = f" ({self.errors} error{'s' * (self.errors != 1)})" if self.errors else ""
        percent = 100 * finished // max(self.total, 1)
        return (
            f"octo sweep: [{'#' * filled}{'-' * (_WIDTH - filled)}] {finished}/{self.total} "
            f"{percent} % {rate:.2f} task/s ETA {eta}{errors}"
        )
