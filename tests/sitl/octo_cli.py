"""Run the real `octo` CLI in a subprocess; scenario results are cached per argument list."""

from __future__ import annotations

import json
import subprocess
import sys
from functools import cache

PAPER_CONTROL = ("--param", "AC_RATE_FF=0", "--param", "UC_MIX_SAT=0")
"""`octo scenario` flags that fly eq. 10 and eq. 17 as printed (the FC's defaults are not)."""


def octo(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "sitl", *args], capture_output=True, text=True, timeout=300
    )


@cache
def scenario(*args: str) -> dict:
    done = octo("scenario", *args, "--json")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)
