"""`octo paper --mavlink`: every claim of §6 reproduced through the whole system (minutes)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

pytestmark = pytest.mark.processes

FULL = os.environ.get("OCTO_PAPER") == "full"  # `make paper`: every flight of the default run
EVERY = ("fd", "ns", "mm", "mmx", "mn")  # the paper's allocators: pitch45 flies them all
ROLL35 = EVERY if FULL else ("fd", "mn")


def test_octo_paper_reproduces_every_claim(tmp_path):
    """Every claim of §6 is judged and holds, Tables 1 and 2 and the motor-out section are
    written. `make test` flies roll35 only with FD and MN: Table 2 and every §6.2 claim read
    those two alone, so the three other roll35 flights (`make paper` flies them) add rows to
    the report and judge nothing."""
    command = ["paper", "--mavlink", "--world", "ideal", "--out", str(tmp_path)]
    command += ["--roll35-allocators", ",".join(ROLL35)]
    done = subprocess.run([sys.executable, "-m", "sitl", *command],
                          capture_output=True, text=True, timeout=900)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    out = tmp_path / "mavlink-ideal"
    report = (out / "report.md").read_text()
    claims = [line for line in report.splitlines() if line.startswith("| §6")]
    assert len(claims) == 13
    assert all("| yes |" in line for line in claims), "\n".join(claims)
    flights = [
        line for line in report.splitlines() if line.startswith(("| pitch45 |", "| roll35 |"))
    ]
    flown = {tuple(cell.strip() for cell in line.split("|")[1:3]) for line in flights}
    assert flown == {("pitch45", a) for a in EVERY} | {("roll35", a) for a in ROLL35}, flown
    assert len(list((out / "figures").glob("*.png"))) == len(flown)
    assert "## Table 1" in report and "## Table 2" in report
    motor_out = report[report.index("## Motor failure") :]
    rows = [line for line in motor_out.splitlines() if line.startswith("| ") and "kgf" not in line]
    allocators = {line.split("|")[2].strip() for line in rows}
    assert set(EVERY) <= allocators, rows
