"""Past nominal positions and velocities, so a delayed GPS fix meets the state of its own time."""

from __future__ import annotations

from collections import deque

__all__ = ["DelayBuffer"]

_Entry = tuple[float, float, float, float, float, float, float]


class DelayBuffer:
    """Nominal p and v of the last `span_s`, net of every correction made since they were stored.

    A correction shifts the present state; the same shift applies to the stored past (kept as a
    running offset, O(1)), so a GPS fix is never compared with a state it already corrected.
    """

    def __init__(self, span_s: float) -> None:
        self.span_s = span_s
        self._entries: deque[_Entry] = deque()
        self._offset = [0.0] * 6

    def clear(self) -> None:
        """Forget the past (after a restart)."""
        self._entries.clear()
        self._offset = [0.0] * 6

    def push(self, time_s: float, pos: list[float], vel: list[float]) -> None:
        """Store the present nominal p, v; drop what is older than the span needs."""
        o = self._offset
        self._entries.append(
            (
                time_s,
                pos[0] - o[0],
                pos[1] - o[1],
                pos[2] - o[2],
                vel[0] - o[3],
                vel[1] - o[4],
                vel[2] - o[5],
            )
        )
        entries = self._entries
        while len(entries) > 2 and entries[1][0] <= time_s - self.span_s:
            entries.popleft()

    def shift(self, correction: list[float]) -> None:
        """Record a correction [δp, δv] applied to the present state."""
        for i in range(6):
            self._offset[i] += correction[i]

    def at(self, time_s: float) -> list[float]:
        """[p, v] at time_s, linearly interpolated (the oldest or newest entry beyond the ends)."""
        entries = self._entries
        newer = entries[-1]
        for older in reversed(entries):
            if older[0] <= time_s:
                break
            newer = older
        else:
            older = newer
        gap = newer[0] - older[0]
        w = (time_s - older[0]) / gap if gap > 0.0 else 0.0
        w = min(max(w, 0.0), 1.0)
        o = self._offset
        return [older[i + 1] + w * (newer[i + 1] - older[i + 1]) + o[i] for i in range(6)]
