"""Dropped input summed up per wall-time window: SYS_STATUS's drop rate and one summary a window.

What the FC reports of dropped input. SYS_STATUS `errors_comm`: every message dropped since
start on any link (bad frames and CRCs, unknown ids, MAVLink 1, refused signatures, unusable
content), saturating at 65535; `errors_count1`: the part of it that was well-framed but unusable;
`drop_rate_comm` (c%): dropped / (dropped + GCS messages received) over the last whole window.
And one STATUSTEXT per window in which anything was dropped, never one per message.
"""

from __future__ import annotations

__all__ = ["DROP_WINDOW_S", "DropWindow"]

DROP_WINDOW_S = 10.0


class DropWindow:
    """Counts at the start of the current window, and the last whole window's drop rate."""

    def __init__(self) -> None:
        self.rate_cpct = 0
        self._start_wall: float | None = None
        self._dropped = 0
        self._received = 0

    def tick(self, wall_now: float, dropped: int, received: int) -> str | None:
        """Totals so far; at a window's end, the summary to send if anything was dropped."""
        if self._start_wall is not None and wall_now - self._start_wall < DROP_WINDOW_S:
            return None
        first = self._start_wall is None
        # The FC's total can fall when a simulator link is replaced: count from there.
        new_dropped = max(0, dropped - self._dropped)
        new_received = received - self._received
        self._start_wall, self._dropped, self._received = wall_now, dropped, received
        if first:
            return None
        self.rate_cpct = (
            round(1e4 * new_dropped / (new_dropped + new_received)) if new_dropped else 0
        )
        if not new_dropped:
            return None
        return f"Dropped {new_dropped} bad messages in the last {DROP_WINDOW_S:g} s"
