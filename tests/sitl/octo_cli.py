"""Run the real `octo` CLI in a subprocess; scenario results are cached per argument list."""

from __future__ import annotations

import json
import subprocess
import sys
from functools import cache


def octo(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "sitl", *args], capture_output=True, text=True, timeout=300
    )


@cache
def scenario(*args: str) -> dict:
    done = octo("scenario", *args, "--json")
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)
