"""`octogcs` on the command line: bad input is one readable line, headless commands work."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from octogcs.cli import main

from .conftest import free_udp_port
from .fake_vehicle import FakeVehicle


def _one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str], code: int) -> str:
    with pytest.raises(SystemExit) as exit_info:
        raise SystemExit(main(argv))
    assert exit_info.value.code == code
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith("octogcs: error: ")
    return err


@pytest.mark.parametrize(
    ("argv", "code", "words"),
    [
        (["profile", "--amplitude", "abc"], 2, "not a number"),
        (["profile", "--amplitude", "nan"], 2, "not a finite number"),
        (["profile", "--preset", "pitch90"], 2, "invalid choice"),
        (["profile", "--ramp", "-1", "--timeout", "1"], 1, "ramp_up_s must be >= 0"),
        (["record", "x.mcap", "--duration", "0"], 2, "must be > 0"),
        (["params", "frobnicate"], 2, "invalid choice"),
        (["recover", "missing.mcap", "-o", "out.mcap"], 1, "does not exist"),
        (["params", "list", "--connect", "bogus:thing", "--timeout", "1"], 1, "cannot open"),
        (["record", "x.mcap", "--foxglove", "abc"], 2, "is not [HOST:]PORT"),
        (["record", "x.mcap", "--foxglove", "1:2:99999"], 2, "a port in 0..65535"),
        (["--foxglove", "0.0.0.0:8765"], 2, "add --allow-remote"),
        (["export", "missing.mcap", "--tlog", "x.tlog"], 1, "cannot read missing.mcap"),
        (["export", "x.mcap"], 2, "--tlog"),
    ],
)
def test_bad_input_gets_one_readable_line(
    capsys: pytest.CaptureFixture[str], argv: list[str], code: int, words: str
) -> None:
    assert words in _one_line_error(capsys, argv, code)


def test_no_vehicle_times_out_with_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    url = f"udpin:127.0.0.1:{free_udp_port()}"
    err = _one_line_error(capsys, ["params", "get", "X", "--connect", url, "--timeout", "0.5"], 1)
    assert "no vehicle heartbeat" in err


def test_params_get_set_and_save(
    vehicle: FakeVehicle, gcs_port: int, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    url = ["--connect", f"udpin:127.0.0.1:{gcs_port}", "--timeout", "5"]
    assert main(["params", "set", "MOT_CAP_KGF", "1.4", *url]) == 0
    assert main(["params", "get", "MOT_CAP_KGF", *url]) == 0
    assert capsys.readouterr().out.split() == ["1.4", "1.4"]
    assert main(["params", "save", str(tmp_path / "p.txt"), *url]) == 0
    assert "MOT_CAP_KGF\t1.4" in (tmp_path / "p.txt").read_text()
    assert main(["params", "set", "MOT_CAP_KGF", "5", *url]) == 1
    assert "refused" in capsys.readouterr().err


@pytest.mark.processes
def test_headless_profile_exits_zero_and_records(
    vehicle: FakeVehicle, gcs_port: int, tmp_path: Path
) -> None:
    log = tmp_path / "p.mcap"
    result = subprocess.run(
        [sys.executable, "-m", "octogcs", "profile", "--axis", "pitch", "--amplitude", "45"]
        + ["--ramp", "0.2", "--hold", "0.2", "--ramp-down", "0.2", "--allocator", "mm"]
        + ["--record", str(log), "--connect", f"udpin:127.0.0.1:{gcs_port}", "--timeout", "20"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 0, result.stderr
    assert "profile done" in result.stderr and "landed" in result.stderr
    assert log.stat().st_size > 1000


@pytest.mark.processes
def test_headless_profile_refused_exits_nonzero_with_reason(
    vehicle: FakeVehicle, gcs_port: int
) -> None:
    vehicle.refuse_profile = "not today"  # after the preset's 1.4 kgf cap was set
    result = subprocess.run(
        [sys.executable, "-m", "octogcs", "profile", "--preset", "roll35"]
        + ["--connect", f"udpin:127.0.0.1:{gcs_port}", "--timeout", "20"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert result.returncode == 1
    last = result.stderr.strip().splitlines()[-1]
    assert last.startswith("octogcs: error: ") and "not today" in last
    assert "motor cap 1.4 kgf" in result.stderr
    assert vehicle.params[1].value == pytest.approx(1.4)


def test_tui_with_a_bad_url_is_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert "cannot open" in _one_line_error(capsys, ["--connect", "nonsense"], 1)


@pytest.mark.processes
def test_record_finishes_the_file_on_sigterm(
    vehicle: FakeVehicle, gcs_port: int, tmp_path: Path
) -> None:
    import signal

    from mcap.reader import make_reader

    path = tmp_path / "term.mcap"
    proc = subprocess.Popen(
        [sys.executable, "-m", "octogcs", "record", str(path)]
        + ["--connect", f"udpin:127.0.0.1:{gcs_port}", "--timeout", "10"],
        stderr=subprocess.PIPE,
        text=True,
    )
    assert proc.stderr is not None
    assert "recording to" in proc.stderr.readline()
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=10) == 0
    assert "wrote" in proc.stderr.read()
    with path.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_count > 10


def test_analyze_is_wired_into_the_cli(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["analyze", "missing.mcap"]) == 1
    assert "missing.mcap" in capsys.readouterr().err
