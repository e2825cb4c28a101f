"""The FC's time per armed frame by stage: the end-of-run line the bench parses."""

from __future__ import annotations

import dataclasses
import re

import pytest

from sitl.fc.stages import DECODE, ENCODE, STAGE_NAMES, StageTimes
from sitl.physics.world import load_world
from sitl.runs.lockstep import run_mavlink
from sitl.runs.scenarios import get_scenario
from sitl.vehicle_file import load_vehicle

_LINE = re.compile(
    r"^octo fc: stages per armed frame \(us\): "
    + ", ".join(rf"{name} (\d+)" for name in STAGE_NAMES)
    + "$",
    re.MULTILINE,
)


def test_laps_count_only_while_counting_and_report_per_frame(monkeypatch):
    clock = iter([0.0, 0.001, 0.003, 0.010, 0.014, 0.018])
    monkeypatch.setattr("sitl.fc.stages.perf_counter", lambda: next(clock))
    stages = StageTimes()
    assert stages.report() is None
    stages.start()  # 0.0
    stages.lap(DECODE)  # 1 ms, not counted: not armed
    stages.counting = True
    stages.lap(DECODE)  # 2 ms
    stages.lap(ENCODE)  # 7 ms
    stages.start()  # 10 ms: the wait between frames is no stage's
    stages.lap(ENCODE)  # 4 ms
    stages.frames = 2
    report = stages.report()
    assert report is not None
    assert report.startswith("stages per armed frame (us): decode 1000, estimator 0,")
    assert report.endswith("mixer 0, encode 5500, telemetry 0")


@pytest.mark.processes
@pytest.mark.timeout(120)
def test_a_lockstep_run_ends_with_one_line_of_plausible_stage_times(tmp_path):
    """A short outdoor MN hover through the real processes: every stage took time, none a
    frame's worth (4 ms: the FC's whole reply fits in one on any host this runs on)."""
    scenario = dataclasses.replace(get_scenario("hover"), duration_s=1.0)
    run_mavlink(scenario, load_vehicle(), "mn", log_dir=tmp_path, world=load_world("outdoor"))
    lines = _LINE.findall((tmp_path / "sitl.log").read_text())
    assert len(lines) == 1
    stage_us = dict(zip(STAGE_NAMES, map(int, lines[0]), strict=True))
    for name in ("estimator", "controller", "allocator"):
        assert stage_us[name] > 0, name
    assert 0 < sum(stage_us.values()) < 4000
