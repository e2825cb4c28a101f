"""The TUI with Textual's pilot against the scripted vehicle, and its 80×24 layout."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

from textual.pilot import Pilot

from octogcs.session import GcsSession
from octogcs.tui import OctoGcsApp

from .fake_vehicle import FakeVehicle
from .tui_helpers import frozen_session, paste, run_app, screen_text, wait_for

SNAPSHOT = Path(__file__).parent / "snapshots" / "tui_80x24.txt"
SIZE = (80, 24)


def _roll(text: str) -> str:
    match = re.search(r"^roll\s+(-?\d+\.\d)", text, re.MULTILINE)
    assert match, text
    return match.group(1)


def test_screen_shows_link_up_and_attitude_moving(session: GcsSession, tmp_path: Path) -> None:
    app = OctoGcsApp(session, log_dir=tmp_path)

    async def script(pilot: Pilot[Any]) -> None:
        text = await wait_for(pilot, app, lambda t: "CONNECTED" in t and "POSCTL" in t, 5.0)
        rolls = {_roll(text)}
        for _ in range(10):
            await pilot.pause(0.15)
            rolls.add(_roll(screen_text(app)))
        assert len(rolls) >= 3, rolls
        assert "motors kgf (limit 1.70)" in screen_text(app)

    run_app(app, script, SIZE)


def test_bindings_arm_take_off_and_run_a_profile(
    session: GcsSession, vehicle: FakeVehicle, tmp_path: Path
) -> None:
    app = OctoGcsApp(session, log_dir=tmp_path)

    async def script(pilot: Pilot[Any]) -> None:
        await wait_for(pilot, app, lambda t: "CONNECTED" in t, 5.0)
        await pilot.press("a")
        await wait_for(pilot, app, lambda t: "Arm the vehicle?" in t, 2.0)
        await pilot.press("y")
        await wait_for(pilot, app, lambda t: "ARMED" in t, 3.0)
        await pilot.press("t")
        await wait_for(pilot, app, lambda t: "LOITER" in t and "IN_AIR" in t, 3.0)
        await pilot.press("p")
        await wait_for(pilot, app, lambda t: "Trapezoid profile" in t, 2.0)
        await pilot.press("enter")
        text = await wait_for(pilot, app, lambda t: "profile done" in t, 10.0)
        assert "ACCEPTED" not in text
        assert any(m.get_type() == "COMMAND_LONG" and m.command == 31010 for m in vehicle.received)

    run_app(app, script, SIZE)


def test_refused_command_shows_the_vehicles_reason(session: GcsSession, tmp_path: Path) -> None:
    app = OctoGcsApp(session, log_dir=tmp_path)

    async def script(pilot: Pilot[Any]) -> None:
        await wait_for(pilot, app, lambda t: "CONNECTED" in t, 5.0)
        await pilot.press("t")
        await wait_for(pilot, app, lambda t: "NAV_TAKEOFF refused (DENIED): arm first" in t, 4.0)

    run_app(app, script, SIZE)


def test_record_binding_writes_a_file(session: GcsSession, tmp_path: Path) -> None:
    app = OctoGcsApp(session, log_dir=tmp_path)

    async def script(pilot: Pilot[Any]) -> None:
        await wait_for(pilot, app, lambda t: "CONNECTED" in t, 5.0)
        await pilot.press("r")
        await wait_for(pilot, app, lambda t: "REC octogcs-" in t, 2.0)
        await pilot.pause(0.5)
        await pilot.press("r")
        await wait_for(pilot, app, lambda t: "recording stopped" in t, 4.0)

    run_app(app, script, SIZE)
    files = list(tmp_path.glob("octogcs-*.mcap"))
    assert len(files) == 1 and files[0].stat().st_size > 1000


def test_params_screen_lists_and_sets(session: GcsSession, tmp_path: Path) -> None:
    app = OctoGcsApp(session, log_dir=tmp_path)

    async def script(pilot: Pilot[Any]) -> None:
        await wait_for(pilot, app, lambda t: "CONNECTED" in t, 5.0)
        await pilot.press("m")
        await wait_for(pilot, app, lambda t: "MOT_CAP_KGF" in t, 5.0)
        await pilot.click("#edit")
        await paste(pilot, app, "MOT_CAP_KGF=9")
        await pilot.press("enter")
        await pilot.press("escape")
        await wait_for(pilot, app, lambda t: "outside [1.2, 1.7]" in t, 4.0)

    run_app(app, script, SIZE)


def test_layout_at_80x24_matches_the_snapshot(tmp_path: Path) -> None:
    session = frozen_session()
    app = OctoGcsApp(session, log_dir=tmp_path)
    captured: list[str] = []

    update = bool(os.environ.get("OCTOGCS_UPDATE_SNAPSHOTS")) or not SNAPSHOT.exists()

    def drawn(text: str) -> bool:
        """The whole layout is on screen (a loaded machine draws the first frame late)."""
        if not update:
            return text + "\n" == SNAPSHOT.read_text()
        lines = text.splitlines()
        return len(lines) == SIZE[1] and "q Quit" in lines[-1]

    async def script(pilot: Pilot[Any]) -> None:
        captured.append(await wait_for(pilot, app, drawn, 10.0))

    run_app(app, script, SIZE)
    text = captured[0]
    lines = text.splitlines()
    assert len(lines) == 24 and max(len(line) for line in lines) <= 80
    if update:
        SNAPSHOT.write_text(text + "\n")
    assert text + "\n" == SNAPSHOT.read_text()


def test_sparkline_averages_history_and_keeps_noise_flat() -> None:
    from octogcs.tui.render import sparkline

    assert sparkline([0.0, 1.0, 2.0, 3.0], 4, min_span=0.1) == "▁▃▆█"
    assert sparkline([45.0, 45.05, 44.95] * 10, 5, min_span=2.0) == "▄▄▄▄▄"
    assert len(sparkline(list(range(120)), 14, min_span=1.0)) == 14
    assert sparkline([], 3, min_span=1.0) == "   "
