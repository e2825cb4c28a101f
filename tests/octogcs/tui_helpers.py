"""Helpers for the TUI tests: run a coroutine against the app, read the screen as text."""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable, Callable
from typing import Any

from textual.pilot import Pilot

from octogcs.tui import OctoGcsApp


def screen_text(app: OctoGcsApp) -> str:
    """What the terminal shows, one line per row (a text capture)."""
    strips = app.screen._compositor.render_strips()
    return "\n".join(strip.text.rstrip() for strip in strips)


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


def run_app(
    app: OctoGcsApp, script: Callable[[Pilot[Any]], Awaitable[None]], size: tuple[int, int]
) -> None:
    """Run `script` with the app at `size` (plain pytest: no asyncio plugin needed)."""

    async def main() -> None:
        async with app.run_test(size=size) as pilot:
            await script(pilot)

    asyncio.run(main())
