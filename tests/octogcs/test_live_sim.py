"""Against the real thing: `octo physics` and `octo fc` on loopback, always stopped after."""

from __future__ import annotations

import json
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import jsonschema
import pytest
from mcap.reader import make_reader
from textual.pilot import Pilot

from octogcs import cli
from octogcs.recorder import iter_log
from octogcs.session import GcsSession
from octogcs.tui import OctoGcsApp

from .conftest import free_udp_port
from .foxglove_schemas import BY_NAME
from .tui_helpers import run_app, screen_text, wait_for

launcher = pytest.importorskip("sitl.processes.launcher")
pytestmark = [pytest.mark.processes, pytest.mark.timeout(120)]
_CHECKED_PER_CHANNEL = 300


@pytest.fixture(scope="module")
def sim(tmp_path_factory: pytest.TempPathFactory) -> Iterator[int]:
    """A headless sim at 3× real time streaming to a free port; yields that port."""
    port = free_udp_port()
    processes = launcher.SitlProcesses(
        ["--speed", "3"],
        ["--allocator", "fd", "--udp-out", f"127.0.0.1:{port}"],
        log_dir=tmp_path_factory.mktemp("sitl"),
    )
    with processes:
        # A loaded 2-core runner can starve the physics for 0.5 s, the FC's default
        # simulator-loss timeout; the tests are not about that failsafe.
        url = f"udpin:127.0.0.1:{port}"
        assert cli.main(["params", "set", "COM_SIM_LOSS_T", "5", "--connect", url]) == 0
        yield port


def test_headless_profile_on_the_sim_records_a_valid_log(sim: int, tmp_path: Path) -> None:
    log = tmp_path / "pitch.mcap"
    result = subprocess.run(
        [sys.executable, "-m", "octogcs", "profile", "--axis", "pitch", "--amplitude", "30"]
        + ["--ramp", "1", "--hold", "1", "--ramp-down", "1", "--allocator", "mm"]
        + ["--record", str(log), "--connect", f"udpin:127.0.0.1:{sim}", "--timeout", "60"],
        capture_output=True,
        text=True,
        timeout=90,
    )
    assert result.returncode == 0, result.stderr
    with log.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        validators: dict[int, Any] = {}
        checked: dict[int, int] = {}
        for schema, channel, message in reader.iter_messages():
            assert schema is not None
            # The first few hundred of each channel: jsonschema is slow, and every message of a
            # channel has the one schema (two 250 Hz streams would take minutes on a busy host).
            checked[channel.id] = checked.get(channel.id, 0) + 1
            if checked[channel.id] > _CHECKED_PER_CHANNEL:
                continue
            if schema.id not in validators:
                validators[schema.id] = jsonschema.Draft202012Validator(json.loads(schema.data))
            data = json.loads(message.data)
            validators[schema.id].validate(data)
            if schema.name in BY_NAME:
                jsonschema.validate(data, BY_NAME[schema.name])
        assert len(checked) > 5
    phases = {
        e.data["fields"]["phase"]
        for e in iter_log(log, {"/gcs/event"})
        if e.data["name"] == "phase"
    }
    assert {"ramp_up", "hold", "ramp_down"} <= phases
    steps = list(iter_log(log, {"/mavlink/OCTO_CONTROL_STEP"}))
    assert max(abs(s.data["q_sp"][2]) for s in steps) > 0.25  # sin(30°/2)
    links = list(iter_log(log, {"/gcs/link"}))
    assert links and links[-1].data["dropped"] == 0


def test_tui_flies_the_sim_with_its_bindings(sim: int, tmp_path: Path) -> None:
    session = GcsSession(f"udpin:127.0.0.1:{sim}").start()
    app = OctoGcsApp(session, log_dir=tmp_path)

    async def script(pilot: Pilot[Any]) -> None:
        await wait_for(pilot, app, lambda t: "CONNECTED" in t and "disarmed" in t, 20.0)
        await pilot.press("c")
        await wait_for(pilot, app, lambda t: "Allocator (now" in t, 2.0)
        await pilot.press("enter")  # the first entry, FD
        await wait_for(pilot, app, lambda t: "alloc FD" in t, 5.0)
        await pilot.press("a")
        await wait_for(pilot, app, lambda t: "Arm the vehicle?" in t, 2.0)
        await pilot.press("y")
        await wait_for(pilot, app, lambda t: "ARMED" in t, 5.0)
        await pilot.press("t")
        await wait_for(pilot, app, lambda t: "LOITER" in t and "IN_AIR" in t, 30.0)
        await pilot.press("p")
        await wait_for(pilot, app, lambda t: "Trapezoid profile" in t, 2.0)
        form = (("#amplitude", "20"), ("#ramp", "1"), ("#hold", "3"), ("#ramp_down", "1"))
        for field, value in form:
            app.screen.query_one(field).value = value  # type: ignore[attr-defined]
        await pilot.press("enter")
        await wait_for(pilot, app, lambda t: "profile done" in t, 30.0)
        # What the pitch sparkline drew: the vehicle followed the 20° profile.
        assert max(session.model.snapshot().history["pitch"]) > 18.0
        await pilot.press("t")
        await wait_for(pilot, app, lambda t: "refused" in t and "already flying" in t, 5.0)
        await pilot.press("l")
        await wait_for(pilot, app, lambda t: "disarmed" in screen_text(app), 30.0)

    run_app(app, script, (80, 24))
