"""`mode = "mavlink"` sweeps: two tasks at once through their own `octo physics` + `octo fc`
pairs on one host (free ports each), scored as in-process rows are."""

from __future__ import annotations

import json

import pytest

from sitl.sweep.store import ResultStore

from .octo_cli import octo
from .sweep_helpers import write_spec

pytestmark = pytest.mark.processes

SPEC = """\
mode = "mavlink"
world = "ideal"
duration_s = 4.0
[axes]
allocators = ["fd"]
scenarios = ["hover"]
seeds = 2
"""


@pytest.mark.timeout(300)
def test_two_mavlink_tasks_fly_side_by_side_through_the_processes(tmp_path):
    out = tmp_path / "out"
    done = octo("sweep", str(write_spec(tmp_path, SPEC)), "--out", str(out), "--workers", "2")
    assert done.returncode == 0, done.stderr[-2000:]
    rows = ResultStore(out).table().to_pylist()
    assert [row["status"] for row in rows] == ["ok", "ok"], [row["error"] for row in rows]
    assert all(row["mode"] == "mavlink" and row["success"] for row in rows)
    assert {json.loads(row["scores_json"])["seed"] for row in rows} == {0, 1}
    (start_a, end_a), (start_b, end_b) = (
        (row["finished_unix_s"] - row["wall_s"], row["finished_unix_s"]) for row in rows
    )
    assert start_a < end_b and start_b < end_a, "the two flights overlapped in time"
