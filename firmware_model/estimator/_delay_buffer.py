"""Past nominal positions and velocities, so a delayed GPS fix meets the state of its own time."""

from __future__ import annotations

import math
from collections import deque

__all__ = ["DelayBuffer"]

_Six = tuple[float, float, float, float, float, float]
_Entry = tuple[float, _Six, _Six]  # time, [p, v], the running correction offset then


class DelayBuffer:
    """Nominal p and v over the last `span_s`, plus every correction made since they were stored.

    A correction shifts the present state; the same shift applies to the stored past. Each entry
    keeps the running correction offset of its time, so a shift costs O(1) and a GPS fix is
    never compared with a state it has already corrected.
    """

    def __init__(self, span_s: float, step_s: float) -> None:
        self.span_s = span_s
        # Room for the span at half the nominal step: frames may come faster than nominal.
        self._entries: deque[_Entry] = deque(maxlen=2 * math.ceil(span_s / step_s) + 2)
        self._offset: _Six = (0.0,) * 6

    def clear(self) -> None:
        """Forget the past (after a restart)."""
        self._entries.clear()
        self._offset = (0.0,) * 6

    def push(self, time_s: float, pos: list[float], vel: list[float]) -> None:
        """Store the present nominal p, v."""
        self._entries.append(
            (time_s, (pos[0], pos[1], pos[2], vel[0], vel[1], vel[2]), self._offset)
        )

    def shift(self, correction: list[float]) -> None:
        """Record a correction [δp, δv] applied to the present state."""
        o = self._offset
        self._offset = (
            o[0] + correction[0],
            o[1] + correction[1],
            o[2] + correction[2],
            o[3] + correction[3],
            o[4] + correction[4],
            o[5] + correction[5],
        )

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
        w = min(max((time_s - older[0]) / gap, 0.0), 1.0) if gap > 0.0 else 0.0
        now = self._offset
        return [
            (1.0 - w) * (older[1][i] + now[i] - older[2][i])
            + w * (newer[1][i] + now[i] - newer[2][i])
            for i in range(6)
        ]
