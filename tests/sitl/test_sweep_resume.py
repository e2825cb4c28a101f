"""A killed `octo sweep` loses nothing finished, leaves no worker behind, and `--resume` flies
only what is missing; a task that raises is an error row and the sweep goes on."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sitl.sweep.executors import campaign_executor
from sitl.sweep.runner import run_sweep
from sitl.sweep.spec import load_spec
from sitl.sweep.store import ResultStore

from .octo_cli import octo
from .sweep_helpers import write_spec

pytestmark = pytest.mark.processes

_WAIT_S = 240.0
_WORKERS_DIE_S = 10.0


def _processes_naming(text: str) -> list[int]:
    """Pids of the processes whose command line holds `text`."""
    found = []
    for cmdline in Path("/proc").glob("[0-9]*/cmdline"):
        try:
            if text in cmdline.read_bytes().decode(errors="replace"):
                found.append(int(cmdline.parent.name))
        except OSError:  # gone meanwhile
            continue
    return found


@pytest.mark.timeout(600)
def test_a_killed_sweep_resumes_without_flying_a_finished_task_again(tmp_path):
    spec, out = write_spec(tmp_path), tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "sitl", "sweep", str(spec), "--out", str(out), "--workers", "2"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True,
    )  # fmt: skip
    store = ResultStore(out)
    try:
        deadline = time.monotonic() + _WAIT_S
        while time.monotonic() < deadline and len(list(store.rows_dir.glob("*.parquet"))) < 3:
            assert proc.poll() is None, "the sweep ended before it could be killed"
            time.sleep(0.2)
        os.kill(proc.pid, signal.SIGKILL)  # the sweep alone: its workers must follow
        proc.wait()
        deadline = time.monotonic() + _WORKERS_DIE_S
        while _processes_naming(str(out)) and time.monotonic() < deadline:
            time.sleep(0.2)
        assert not _processes_naming(str(out)), "a pool worker outlived its sweep"
    finally:
        if proc.poll() is None or _processes_naming(str(out)):
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    before = {row["key"]: row["finished_unix_s"] for row in store.table().to_pylist()}
    assert 3 <= len(before) < 12
    done = octo("sweep", str(spec), "--out", str(out))
    assert done.returncode == 2 and "--resume" in done.stderr
    done = octo("sweep", str(spec), "--out", str(out), "--resume", "--workers", "2")
    assert done.returncode == 0, done.stderr[-2000:]
    assert f"{12 - len(before)} flown (0 failed to run), {len(before)} already in" in done.stderr
    after = {row["key"]: row["finished_unix_s"] for row in store.table().to_pylist()}
    assert len(after) == 12
    assert {key: after[key] for key in before} == before, "a finished task was flown again"
    assert "ETA" in done.stderr


def _fly_or_raise(task):
    if task.seed == 1:
        raise RuntimeError("boom")
    return {"key": task.key, **task.params(), "status": "ok", "success": True}


def test_a_task_that_raises_is_an_error_row_and_the_rest_still_fly(tmp_path):
    spec = load_spec(str(write_spec(tmp_path)))
    with campaign_executor(workers=1) as executor:
        outcome = run_sweep(spec, tmp_path / "out", executor, fly=_fly_or_raise)
    rows = ResultStore(tmp_path / "out").table().to_pylist()
    assert outcome.errors == 6 and len(rows) == 12
    failed = [row for row in rows if row["status"] == "error"]
    assert {row["seed"] for row in failed} == {1}
    assert all("RuntimeError: boom" in row["error"] for row in failed)
