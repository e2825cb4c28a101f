"""The allocator label shows FALLBACK while the FC's steps say its allocator fell back."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from textual.pilot import Pilot

from octogcs.dialect import mavlink
from octogcs.link.stats import LinkState, LinkStats
from octogcs.tui import OctoGcsApp
from octogcs.tui.render import render_status
from octogcs.vehicle.model import FALLBACK_HOLD_S, VehicleModel

from .test_tui import SIZE
from .tui_helpers import frozen_session, run_app, wait_for

_FALLBACK = mavlink.OCTO_ALLOCATION_FALLBACK
_LINK = LinkStats(LinkState.CONNECTED, "udpin:127.0.0.1:0", 0.1, 250.0, 10, 0, 0)


def _step(flags: int) -> Any:
    q = [1.0, 0.0, 0.0, 0.0]
    msg = mavlink.MAVLink_octo_control_step_message(
        1, q, [0, 0, -2], q, [0, 0, -2], [0.0] * 6, [0.0, 0.0], [20.0] * 4, [0.0] * 4,
        [0.0] * 4, [5.0] * 8, 40.0, flags, 0, mavlink.OCTO_ALLOCATOR_MN, 0,
    )  # fmt: skip
    msg.pack(mavlink.MAVLink(None, srcSystem=1, srcComponent=1))
    return msg


def test_model_holds_the_fallback_mark_briefly_after_the_last_such_step():
    now = [0.0]
    model = VehicleModel(clock=lambda: now[0])
    model.on_message(_step(0))
    assert not model.snapshot().allocation.fallback_active
    model.on_message(_step(_FALLBACK | mavlink.OCTO_ALLOCATION_INFEASIBLE))
    now[0] = 0.8 * FALLBACK_HOLD_S
    model.on_message(_step(0))
    assert model.snapshot().allocation.fallback_active
    now[0] = 1.2 * FALLBACK_HOLD_S
    model.on_message(_step(0))
    assert not model.snapshot().allocation.fallback_active


def test_status_line_marks_fallback_beside_the_allocator_only_while_active():
    model = VehicleModel()
    model.on_message(_step(0))
    quiet = render_status(_LINK, model.snapshot(), None).plain
    assert "alloc MN" in quiet and "FALLBACK" not in quiet
    model.on_message(_step(_FALLBACK))
    assert "alloc MN FALLBACK" in render_status(_LINK, model.snapshot(), None).plain


def test_tui_shows_fallback_when_a_step_falls_back(tmp_path: Path) -> None:
    session = frozen_session()
    app = OctoGcsApp(session, log_dir=tmp_path)

    async def script(pilot: Pilot[Any]) -> None:
        await wait_for(pilot, app, lambda t: "alloc" in t and "FALLBACK" not in t, 10.0)
        session.model.on_message(_step(_FALLBACK))
        await wait_for(pilot, app, lambda t: "alloc MN FALLBACK" in t, 5.0)

    run_app(app, script, SIZE)
