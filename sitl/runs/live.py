"""A paced, printed view of an in-process flight for `octo sim` (until the TUI lands)."""

from __future__ import annotations

import math
import time
from typing import TextIO

import numpy as np

from firmware_model import KGF_N
from firmware_model.rotation import quat_to_rot, rot_to_euler

from .inprocess import Sample

__all__ = ["LiveView"]


class LiveView:
    """Paces sim time to wall time × speed and prints one status line per period of sim time."""

    def __init__(self, out: TextIO, speed: float, period_s: float = 0.5) -> None:
        self.out = out
        self.speed = speed
        self.period_s = period_s
        self._next_print_s = 0.0
        self._wall_start: float | None = None

    def __call__(self, sample: Sample) -> None:
        """Observer hook of `sitl.runs.inprocess.run`."""
        sim_s = sample.truth.time_s
        if self._wall_start is None:
            self._wall_start = time.perf_counter()
        if math.isfinite(self.speed):
            ahead_s = sim_s / self.speed - (time.perf_counter() - self._wall_start)
            if ahead_s > 0.0:
                time.sleep(ahead_s)
        if sim_s + 1e-9 >= self._next_print_s:
            self._next_print_s += self.period_s
            self.out.write(self._line(sample) + "\n")
            self.out.flush()

    @staticmethod
    def _line(sample: Sample) -> str:
        truth, motors = sample.truth, sample.output.motors
        att = np.degrees(rot_to_euler(quat_to_rot(truth.q_wb)))
        att_sp = np.degrees(rot_to_euler(sample.setpoint.R_wb))
        pos_err = truth.pos_ned_m - sample.setpoint.pos_ned_m
        unit_kgf = truth.unit_thrust_n / KGF_N
        saturated_units = [
            str(i + 1) for i in range(4) if motors.saturated[2 * i : 2 * i + 2].any()
        ]
        phase = sample.phase.name.lower() if sample.phase is not None else "hover"
        return (
            f"t={truth.time_s:5.1f}s {phase:<9} "
            f"rpy={att[0]:6.1f} {att[1]:6.1f} {att[2]:6.1f}° "
            f"(sp {att_sp[0]:5.1f} {att_sp[1]:5.1f}) "
            f"|Δp|={np.linalg.norm(pos_err):5.2f}m "
            f"T={' '.join(f'{t:4.2f}' for t in unit_kgf)}kgf "
            f"tilt={' '.join(f'{a:4.0f}' for a in np.degrees(truth.tilt_rad))}° "
            f"sat={','.join(saturated_units) or '-'}"
        )
