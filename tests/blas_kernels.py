"""Run Python in a fresh interpreter under a chosen OpenBLAS CPU kernel (OPENBLAS_CORETYPE).

numpy's OpenBLAS picks its kernel by CPU when it loads; forcing another is how one host
reproduces another's rounding and LAPACK choices (the SVD's nullspace basis among them).
"""

from __future__ import annotations

import os
import platform
import subprocess
import sys

import pytest

__all__ = ["KERNELS", "on_x86_64", "run_python"]

KERNELS = ("Prescott", "Nehalem", "Sandybridge", "Haswell")
"""x86-64 kernels every AVX2 host runs (the SkylakeX and Zen ones need that CPU)."""

on_x86_64 = pytest.mark.skipif(platform.machine() != "x86_64", reason="OpenBLAS x86-64 kernels")


def run_python(args: list[str], kernel: str | None) -> str:
    """`python ARGS` with `kernel` forced (None: the host's own); its stdout, or the test fails."""
    env = {key: value for key, value in os.environ.items() if key != "OPENBLAS_CORETYPE"}
    if kernel is not None:
        env["OPENBLAS_CORETYPE"] = kernel
    done = subprocess.run(
        [sys.executable, *args], env=env, capture_output=True, text=True, timeout=300
    )
    assert done.returncode == 0, done.stderr
    return done.stdout
