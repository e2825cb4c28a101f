"""The TUI at 80×24 and larger: every dialog shows its values, the rows beyond 80×24 show the
units' thrust against the limit and tilt, and a signal quits it as `q` does."""

from __future__ import annotations

import os
import re
import signal
from pathlib import Path
from typing import Any

import pytest
from textual.pilot import Pilot

from octogcs.services.actions import ALLOCATORS
from octogcs.tui import OctoGcsApp
from octogcs.vehicle.unit_trace import UnitTraceRecorder

from .tui_helpers import frozen_session, run_app, wait_for

SIZES = [(80, 24), (100, 32)]


@pytest.mark.parametrize("size", SIZES)
def test_every_dialog_shows_its_values(size: tuple[int, int], tmp_path: Path) -> None:
    app = OctoGcsApp(frozen_session(), log_dir=tmp_path)

    async def script(pilot: Pilot[Any]) -> None:
        await pilot.press("p")
        text = await wait_for(pilot, app, lambda t: "Trapezoid profile" in t, 5.0)
        assert re.search(r"preset\s+pitch45\s", text), text
        assert re.search(r"axis\s+pitch\s", text), text
        assert re.search(r"amplitude °\s+45\.0", text) and "Run" in text, text
        await pilot.press("escape", "c")
        text = await wait_for(pilot, app, lambda t: "Allocator (now FD)" in t, 5.0)
        assert all(re.search(rf"▊ {name}\s", text) for name in ALLOCATORS), text
        await pilot.press("escape", "a")
        text = await wait_for(pilot, app, lambda t: "Disarm the vehicle?" in t, 5.0)
        assert "Yes (y)" in text and "No (n)" in text, text

    run_app(app, script, size)


@pytest.mark.parametrize("size", SIZES)
def test_the_rows_beyond_80x24_show_unit_thrust_and_tilt(
    size: tuple[int, int], tmp_path: Path
) -> None:
    app = OctoGcsApp(frozen_session(), log_dir=tmp_path)
    large = size != (80, 24)

    async def script(pilot: Pilot[Any]) -> None:
        text = await wait_for(pilot, app, lambda t: "q Quit" in t, 10.0)
        assert ("unit thrust kgf (limit 3.40)" in text) is large, text
        for unit, thrust, tilt in (("U1", "3.34", "61.9"), ("U3", "3.35", "-62.5")):
            row = re.search(rf"^{unit} .*{thrust} pk {thrust} .*{tilt}$", text, re.MULTILINE)
            assert (row is not None) is large, text

    run_app(app, script, size)


def test_sigterm_quits_the_tui_and_gives_the_signal_back(tmp_path: Path) -> None:
    before = signal.getsignal(signal.SIGTERM)
    app = OctoGcsApp(frozen_session(), log_dir=tmp_path, stop_on_signals=True)

    async def script(pilot: Pilot[Any]) -> None:
        await wait_for(pilot, app, lambda t: "q Quit" in t, 10.0)
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in range(50):
            if not app.is_running:
                return
            await pilot.pause(0.1)
        raise AssertionError("SIGTERM did not quit the TUI")

    run_app(app, script, (80, 24))
    assert signal.getsignal(signal.SIGTERM) is before


def test_unit_trace_keeps_each_periods_peak_thrust_and_last_tilt_for_the_window() -> None:
    trace = UnitTraceRecorder(window_s=0.3, period_s=0.1)
    steps = [(0.00, 10.0, 0.1), (0.05, 14.0, 0.2), (0.10, 9.0, 0.3), (0.22, 8.0, 0.4)]
    steps += [(0.33, 7.0, 0.5)]
    for now_s, thrust_n, tilt_rad in steps:
        trace.add(now_s, [thrust_n, 1.0], [tilt_rad, 0.0])
    snap = trace.snapshot()
    assert snap.thrust_n[0] == (9.0, 8.0, 7.0)  # the first period fell out of the window
    assert snap.tilt_rad[0] == (0.3, 0.4, 0.5)
    early = UnitTraceRecorder(window_s=1.0, period_s=0.1)
    for now_s, thrust_n, tilt_rad in steps[:2]:
        early.add(now_s, [thrust_n], [tilt_rad])
    assert early.snapshot().thrust_n == ((14.0,),) and early.snapshot().tilt_rad == ((0.2,),)
