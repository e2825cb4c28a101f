"""`octo paper --mavlink`: every claim of §6 reproduced through the whole system (minutes)."""

from __future__ import annotations

import subprocess
import sys


def test_octo_paper_reproduces_every_claim(tmp_path):
    command = ["paper", "--mavlink", "--world", "ideal", "--out", str(tmp_path)]
    done = subprocess.run([sys.executable, "-m", "sitl", *command],
                          capture_output=True, text=True, timeout=900)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    out = tmp_path / "mavlink-ideal"
    report = (out / "report.md").read_text()
    claims = [line for line in report.splitlines() if line.startswith("| §6")]
    assert len(claims) == 13
    assert all("| yes |" in line for line in claims), "\n".join(claims)
    assert len(list((out / "figures").glob("*.png"))) == 10
    assert "## Table 1" in report and "## Table 2" in report
    motor_out = report[report.index("## Motor failure") :]
    rows = [line for line in motor_out.splitlines() if line.startswith("| ") and "kgf" not in line]
    allocators = {line.split("|")[2].strip() for line in rows}
    assert {"fd", "ns", "mm", "mmx", "mn"} <= allocators, rows
