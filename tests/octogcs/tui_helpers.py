"""Helpers for the TUI tests: run a coroutine against the app, read the screen as text."""

from __future__ import annotations

import asyncio
import re
from collections.abc import Awaitable, Callable
from typing import Any
from xml.etree import ElementTree

from rich.cells import cell_len
from textual import events
from textual.pilot import Pilot

from octogcs.dialect import mavlink
from octogcs.session import GcsSession
from octogcs.tui import OctoGcsApp

from .conftest import free_udp_port

_SVG_TEXT = "{http://www.w3.org/2000/svg}text"
_SVG_ROW = re.compile(r"-line-(\d+)\)$")


def screen_text(app: OctoGcsApp) -> str:
    """What the terminal shows, one line per row, read from Textual's public screenshot.

    `App.export_screenshot` draws the screen (and any screen showing through a dialog) as an
    SVG with one `<text>` per run of styled characters, clipped to its terminal row and placed
    at x = column × cell width, the cell width being `textLength` / characters; blank runs
    are left out, so the row is rebuilt from each run's column.
    """
    width, height = app.size
    rows = [[" "] * width for _ in range(height)]
    for run in ElementTree.fromstring(app.export_screenshot()).iter(_SVG_TEXT):
        row = _SVG_ROW.search(run.get("clip-path", ""))
        if row is None or not run.text:  # the window title, not a terminal row
            continue
        text = run.text.replace("\xa0", " ")  # Rich writes every space as &#160;
        column = round(float(run.get("x", "0")) * len(text) / float(run.get("textLength", "1")))
        cells = rows[int(row.group(1))]
        for char in text:
            cells[column : column + cell_len(char)] = [char] + [""] * (cell_len(char) - 1)
            column += cell_len(char)
    return "\n".join("".join(cells).rstrip() for cells in rows)


async def wait_for(
    pilot: Pilot[Any], app: OctoGcsApp, ready: Callable[[str], bool], timeout_s: float
) -> str:
    """Pause until the screen text satisfies `ready` (returns it) or fail with the last one."""
    loop = asyncio.get_running_loop()
    deadline = loop.time() + timeout_s
    text = screen_text(app)
    while not ready(text):
        if loop.time() > deadline:
            raise AssertionError(f"screen never became ready:\n{text}")
        await pilot.pause(0.1)
        text = screen_text(app)
    return text


async def paste(pilot: Pilot[Any], app: OctoGcsApp, text: str) -> None:
    """Paste `text` into the focused widget, as a terminal's bracketed paste delivers it. Typing
    it key by key costs about a second a key beside a live link: the pilot waits for the
    process to go idle after each key, and the link's threads keep it busy."""
    focused = app.focused
    assert focused is not None, "nothing has the focus to paste into"
    focused.post_message(events.Paste(text))
    await pilot.pause()


def run_app(
    app: OctoGcsApp, script: Callable[[Pilot[Any]], Awaitable[None]], size: tuple[int, int]
) -> None:
    """Run `script` with the app at `size` (plain pytest: no asyncio plugin needed)."""

    async def main() -> None:
        async with app.run_test(size=size) as pilot:
            await script(pilot)

    asyncio.run(main())


def frozen_session() -> GcsSession:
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
