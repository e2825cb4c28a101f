"""`octo sweep report DIR`: Wilson rates per allocator × axis value, the envelope as the
largest amplitude held at ≥ 95 % with every smaller one, distributions, PNGs beside it."""

from __future__ import annotations

import dataclasses

import pytest

from sitl.sweep.report import envelope, rates_by
from sitl.sweep.spec import load_spec
from sitl.sweep.store import ResultStore
from sitl.sweep.tasks import expand

from .octo_cli import octo
from .sweep_helpers import write_spec

SPEC = """\
world = "ideal"
[axes]
allocators = ["fd", "mm"]
scenarios = ["pitch45"]
amplitude_deg = { from = 30, to = 60, step = 10 }
seeds = 20
"""
_FAILS_FROM_DEG = {"fd": 40.0, "mm": 60.0}


def _rows(tmp_path):
    """Synthetic flown rows: FD fails from 40° on, MM from 60°; one MM seed fails at 30° and
    one FD task raised."""
    rows = []
    for task in expand(load_spec(str(write_spec(tmp_path, SPEC)))):
        fails = task.amplitude_deg >= _FAILS_FROM_DEG[task.allocator]
        fails |= task.allocator == "mm" and task.amplitude_deg == 30.0 and task.seed == 0
        row = {"key": task.key, **task.params(), "status": "ok", "success": not fails}
        row |= {"peak_unit_thrust_kgf": 2.0 + task.amplitude_deg / 100, "att_max_err_deg": 1.0}
        if task.allocator == "fd" and task.amplitude_deg == 30.0 and task.seed == 19:
            row = {"key": task.key, **task.params(), "status": "error", "error": "Boom: x"}
        rows.append(row)
    return rows


def test_the_envelope_stops_at_the_first_amplitude_below_95_percent(tmp_path):
    table = rates_by(_rows(tmp_path), "pitch45", "amplitude_deg")
    assert table.values == (30.0, 40.0, 50.0, 60.0)
    assert (table.rates["fd"][30.0].successes, table.rates["fd"][30.0].n) == (19, 19)
    assert (table.rates["mm"][30.0].successes, table.rates["mm"][30.0].n) == (19, 20)
    assert envelope(table) == {"fd": 30.0, "mm": 50.0}
    below = dataclasses.replace(
        table, rates={"fd": {v: table.rates["fd"][40.0] for v in table.values}}
    )
    assert envelope(below) == {"fd": None}


@pytest.mark.processes
def test_the_report_is_markdown_with_its_plots_beside_it(tmp_path):
    out = tmp_path / "out"
    store = ResultStore(out)
    for row in _rows(tmp_path):
        store.add(row)
    done = octo("sweep", "report", str(out))
    assert done.returncode == 0, done.stderr
    report = (out / "report.md").read_text()
    assert "| fd | 30° |" in report and "| mm | 50° |" in report
    assert (
        "| mm | 19/20 (76–99 %) | 20/20 (84–100 %) | 20/20 (84–100 %) | 0/20 (0–16 %) |" in report
    )
    assert "Boom: x" in report
    for png in ("pitch45-success-amplitude_deg.png", "pitch45-distributions.png"):
        assert (out / png).read_bytes().startswith(b"\x89PNG")
        assert f"]({png})" in report


@pytest.mark.processes
def test_a_directory_without_results_is_one_line(tmp_path):
    done = octo("sweep", "report", str(tmp_path))
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "holds no sweep results" in done.stderr
