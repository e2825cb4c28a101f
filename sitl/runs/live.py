"""`octo scenario --live`: an in-process flight paced to wall time, printed as it goes."""

from __future__ import annotations

import math
import time
from typing import TextIO

import numpy as np

from firmware_model import KGF_N, UNIT_COUNT
from firmware_model.rotation import quat_to_rot, rot_to_euler

from .step import StepSample

__all__ = ["LiveView"]


class LiveView:
    """Paces sim time to wall time × speed and prints one status line per period of sim time."""

    def __init__(self, out: TextIO, speed: float, period_s: float = 0.5) -> None:
        self.out = out
        self.speed = speed
        self.period_s = period_s
        self._next_print_s = 0.0
        self._wall_start: float | None = None

    def __call__(self, sample: StepSample) -> None:
        """Observer hook of `sitl.runs.inprocess.run`."""
        sim_s = sample.time_s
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
    def _line(sample: StepSample) -> str:
        att = np.degrees(rot_to_euler(quat_to_rot(sample.q_wb)))
        att_sp = np.degrees(rot_to_euler(sample.R_sp_wb))
        pos_err = sample.pos_ned_m - sample.pos_sp_ned_m
        unit_kgf = sample.unit_thrust_n / KGF_N
        saturated = sample.motor_saturated
        saturated_units = [
            str(i + 1) for i in range(UNIT_COUNT) if saturated[2 * i : 2 * i + 2].any()
        ]
        phase = sample.profile_phase
        phase_name = phase.name.lower() if phase is not None else "hover"
        return (
            f"t={sample.time_s:5.1f}s {phase_name:<9} "
            f"rpy={att[0]:6.1f} {att[1]:6.1f} {att[2]:6.1f}° "
            f"(sp {att_sp[0]:5.1f} {att_sp[1]:5.1f}) "
            f"|Δp|={np.linalg.norm(pos_err):5.2f}m "
            f"T={' '.join(f'{t:4.2f}' for t in unit_kgf)}kgf "
            f"tilt={' '.join(f'{a:4.0f}' for a in np.degrees(sample.tilt_rad))}° "
            f"sat={','.join(saturated_units) or '-'}"
        )
