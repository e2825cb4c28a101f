"""Run the real `octo` CLI in a subprocess; scenario results are cached per argument list,
once for the whole test session, whichever xdist worker asks first."""

from __future__ import annotations

import fcntl
import hashlib
import json
import os
import subprocess
import sys
from functools import cache
from pathlib import Path

PAPER_CONTROL = ("--param", "AC_RATE_FF=0", "--param", "UC_MIX_SAT=0")
"""`octo scenario` flags that fly eq. 10 and eq. 17 as printed (the FC's defaults are not)."""

SHARED_DIR_ENV = "OCTO_TEST_SHARED_DIR"
"""A directory every worker of this session shares (`tests/conftest.py` sets it)."""


def octo(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "sitl", *args], capture_output=True, text=True, timeout=300
    )


@cache
def scenario(*args: str) -> dict:
    """`octo scenario ARGS --json`, flown once per session: a worker that finds another one
    flying the same arguments waits for its result instead of flying them again."""
    folder = Path(os.environ[SHARED_DIR_ENV]) / "scenarios"
    folder.mkdir(parents=True, exist_ok=True)
    key = hashlib.sha256("\0".join(args).encode()).hexdigest()[:16]
    result = folder / f"{key}.json"
    with open(folder / f"{key}.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not result.exists():
            done = octo("scenario", *args, "--json")
            assert done.returncode == 0, done.stderr
            json.loads(done.stdout)  # only a whole JSON result is kept
            result.write_text(done.stdout)
    return json.loads(result.read_text())
