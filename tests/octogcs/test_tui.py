"""The TUI with Textual's pilot against the scripted vehicle, and its 80×24 layout."""

from __future__ import annotations

import os
import re
from pathlib import Path
from typing import Any

from textual.pilot import Pilot

from octogcs.dialect import mavlink
from octogcs.session import GcsSession
from octogcs.tui import OctoGcsApp

from .conftest import free_udp_port
from .fake_vehicle import FakeVehicle
from .tui_helpers import run_app, screen_text, wait_for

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
        await pilot.press(*"MOT_CAP_KGF=9", "enter")
        await pilot.press("escape")
        await wait_for(pilot, app, lambda t: "outside [1.2, 1.7]" in t, 4.0)

    run_app(app, script, SIZE)


def _frozen_session() -> GcsSession:
    """No vehicle on the link; a fixed state fed straight into the model."""
    session = GcsSession(f"udpin:127.0.0.1:{free_udp_port()}").start()
    mav = mavlink.MAVLink(None, srcSystem=1, srcComponent=1)
    q = [0.9239, 0.0, 0.3827, 0.0]  # 45° pitch
    messages = [
        mavlink.MAVLink_heartbeat_message(
            13, 12, 129, 4 << 16 | 3 << 24, mavlink.MAV_STATE_ACTIVE, 3
        ),
        mavlink.MAVLink_extended_sys_state_message(0, mavlink.MAV_LANDED_STATE_IN_AIR),
        mavlink.MAVLink_param_value_message(b"MOT_CAP_KGF", 1.7, 9, 2, 1),
        mavlink.MAVLink_attitude_target_message(0, 7, q, 0, 0, 0, 0.6),
        mavlink.MAVLink_position_target_local_ned_message(
            0, 1, 0, 0.0, 0.0, -2.5, 0, 0, 0, 0, 0, 0, 0, 0
        ),
        mavlink.MAVLink_local_position_ned_message(0, 0.02, -0.01, -2.48, 0, 0, 0),
        mavlink.MAVLink_octo_control_step_message(
            1,
            q,
            [0, 0, -2.5],
            q,
            [0, 0, -2.5],
            [0.0] * 6,
            [0.0, 0.0],
            [30.0, 10.0, 30.0, 10.0],
            [1.1, 0.2, -1.1, -0.2],
            [1.08, 0.21, -1.09, -0.2],
            [16.67, 16.1, 5.2, 5.0, 16.67, 16.2, 5.1, 4.9],
            38.0,
            1,
            0b10001,
            0,
            2,
        ),
        mavlink.MAVLink_command_ack_message(31010, mavlink.MAV_RESULT_IN_PROGRESS, 40, 0, 0, 0),
        mavlink.MAVLink_statustext_message(6, b"Takeoff complete: holding", 0, 0),
        mavlink.MAVLink_statustext_message(6, b"Profile pitch: hold", 0, 0),
    ]
    for step in range(40):
        pitch = min(step / 30.0, 1.0) * 0.785
        messages.append(mavlink.MAVLink_attitude_message(step, 0.01, pitch, 0.0, 0, 0, 0))
    for msg in messages:
        msg.pack(mav)
        session.model.on_message(msg)
    return session


def test_layout_at_80x24_matches_the_snapshot(tmp_path: Path) -> None:
    session = _frozen_session()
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
