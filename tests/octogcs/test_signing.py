"""octogcs on an FC that signs: with the key it flies and records "signing: on" (never the key);
without it, or with another key, it says what is wrong in one line."""

from __future__ import annotations

import hashlib
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from mcap.records import Channel, Message, Metadata, Schema

from octogcs import cli
from octogcs.link import load_signing_key
from octogcs.recorder import iter_raw, read_metadata
from octogcs.session import GcsSession

from .conftest import free_udp_port

launcher = pytest.importorskip("sitl.processes.launcher")
pytestmark = pytest.mark.timeout(120)
PASSPHRASE = "tilt rotors, not servos"
KEY = hashlib.sha256(PASSPHRASE.encode()).digest()


@pytest.fixture(scope="module")
def signed_sim(tmp_path_factory: pytest.TempPathFactory) -> Iterator[tuple[str, Path]]:
    """A sim whose FC signs with PASSPHRASE's key; yields the GCS URL and the key file."""
    tmp = tmp_path_factory.mktemp("signed_sim")
    key_file = tmp / "octo.key"
    key_file.write_text(PASSPHRASE + "\n")
    port = free_udp_port()
    processes = launcher.SitlProcesses(
        ["--speed", "2"],
        [
            "--allocator",
            "fd",
            "--udp-out",
            f"127.0.0.1:{port}",
            "--signing-key-file",
            str(key_file),
        ],
        log_dir=tmp,
    )
    with processes:
        yield f"udpin:127.0.0.1:{port}", key_file


def _wait(condition, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.05)
    return False


@pytest.mark.processes
def test_with_the_key_octogcs_arms_the_signed_fc_and_logs_only_that_signing_is_on(
    signed_sim: tuple[str, Path], tmp_path: Path
) -> None:
    url, key_file = signed_sim
    assert load_signing_key(key_file) == KEY  # the passphrase form, hashed as MAVProxy does
    log = tmp_path / "signed.mcap"
    with GcsSession(url, signing_key=load_signing_key(key_file)) as session:
        assert session.link.wait_vehicle(20.0)
        session.start_recording(log, ["octogcs", "--signing-key-file", str(key_file)])
        assert _wait(lambda: session.model.snapshot().status.prearm_ok is True, 20)
        session.actions.arm()
        assert _wait(lambda: session.model.snapshot().status.armed, 5)
        session.actions.disarm()
        assert _wait(lambda: not session.model.snapshot().status.armed, 5)
        assert session.link.stats().rejected == 0 and session.link.signing_problem() is None
    assert read_metadata(log)["octogcs"]["signing"] == "on"
    secrets = [KEY, KEY.hex().encode(), KEY.hex().upper().encode(), PASSPHRASE.encode()]
    contents = [log.read_bytes()]
    for record in iter_raw(log):
        if isinstance(record, Message | Schema):
            contents.append(record.data)
        elif isinstance(record, Metadata | Channel):
            contents.append(repr(record).encode())
    assert len(contents) > 100
    assert not any(secret in blob for secret in secrets for blob in contents)


@pytest.mark.processes
def test_without_the_key_octogcs_says_the_vehicle_signs(
    signed_sim: tuple[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    url, _ = signed_sim
    assert cli.main(["params", "get", "MIS_TAKEOFF_ALT", "--connect", url, "--timeout", "20"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "the vehicle signs its MAVLink messages" in err and "--signing-key-file" in err


@pytest.mark.processes
def test_without_the_key_octogcs_still_records_what_a_signed_fc_sends(
    signed_sim: tuple[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    url, _ = signed_sim
    log = tmp_path / "listen.mcap"
    argv = ["record", str(log), "--duration", "2", "--connect", url, "--timeout", "20"]
    assert cli.main(argv) == 0
    assert "warning: the vehicle signs its MAVLink messages" in capsys.readouterr().err
    assert read_metadata(log)["octogcs"]["signing"] == "off"
    assert any(isinstance(record, Message) for record in iter_raw(log))


@pytest.mark.processes
def test_with_another_key_octogcs_says_the_signatures_fail(
    signed_sim: tuple[str, Path], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    url, _ = signed_sim
    wrong = tmp_path / "wrong.key"
    wrong.write_text("not the vehicle's passphrase\n")
    argv = ["params", "get", "MIS_TAKEOFF_ALT", "--connect", url, "--timeout", "3"]
    assert cli.main([*argv, "--signing-key-file", str(wrong)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert "failed the signature check (first: wrongly signed" in err


@pytest.mark.processes
def test_headless_params_with_the_key_file(
    signed_sim: tuple[str, Path], capsys: pytest.CaptureFixture[str]
) -> None:
    url, key_file = signed_sim
    argv = ["params", "get", "MIS_TAKEOFF_ALT", "--connect", url, "--timeout", "20"]
    assert cli.main([*argv, "--signing-key-file", str(key_file)]) == 0
    assert capsys.readouterr().out.strip()


def test_listening_beyond_loopback_needs_allow_remote(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["params", "list", "--connect", "udpin:0.0.0.0:14550", "--timeout", "1"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "add --allow-remote" in err


@pytest.mark.processes
def test_the_tui_without_the_key_says_the_vehicle_signs(signed_sim: tuple[str, Path]) -> None:
    from octogcs.tui import OctoGcsApp

    from .tui_helpers import run_app, wait_for

    url, _ = signed_sim

    async def script(pilot) -> None:  # type: ignore[no-untyped-def]
        await wait_for(pilot, app, lambda text: "give its key with" in text, 20.0)

    with GcsSession(url) as session:
        app = OctoGcsApp(session)
        run_app(app, script, (120, 40))
