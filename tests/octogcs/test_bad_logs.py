"""`octogcs analyze` and `octogcs recover` on files that are no good log: one line, exit 1."""

from __future__ import annotations

from pathlib import Path

import pytest
from mcap.reader import make_reader

from octogcs.cli import main

from .bad_logs import flight_log, foreign_mcap

# Its module-scoped fixture is built once, on one worker.
pytestmark = pytest.mark.xdist_group("test_bad_logs")

_STEP = "/mavlink/OCTO_CONTROL_STEP"


def _one_line(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    assert main(argv) == 1
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    return err


@pytest.fixture(scope="module")
def good(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    return flight_log(tmp_path_factory.mktemp("log") / "flight.mcap")


def _bad_files(good: bytes) -> dict[str, tuple[bytes, str, str]]:
    """name: (content, what analyze says, what recover says)."""
    corrupt = bytearray(good)
    for at in range(200, len(corrupt) - 100, 97):
        corrupt[at] ^= 0x55
    return {
        "empty": (b"", "is empty", "is empty"),
        "text": (b"hello, world\n", "is not an MCAP file", "is not an MCAP file"),
        "magic only": (good[:8], "truncated or corrupt", "no whole record to recover"),
        "cut in the header": (good[:20], "truncated or corrupt", "no whole record to recover"),
        "cut in half": (good[: len(good) // 2], "truncated or corrupt near byte", ""),
        "corrupt chunks": (bytes(corrupt), "truncated or corrupt", "no whole message"),
        "protobuf": (foreign_mcap(_STEP, "protobuf", b"\x08\x01\xff"), "no JSON objects", ""),
        "json list": (foreign_mcap(_STEP, "json", b"[1, 2]"), "no JSON objects", ""),
        "json, other fields": (
            foreign_mcap(_STEP, "json", b'{"time_usec": "soon"}'),
            "not as octogcs writes them",
            "",
        ),
        "other topics": (foreign_mcap("/tf", "json", b"{}"), "no OCTO_CONTROL_STEP", ""),
    }


@pytest.mark.parametrize(
    "name",
    [
        "empty",
        "text",
        "magic only",
        "cut in the header",
        "cut in half",
        "corrupt chunks",
        "protobuf",
        "json list",
        "json, other fields",
        "other topics",
    ],
)
def test_analyze_refuses_a_bad_log_in_one_line(name, good, tmp_path, capsys):
    content, says, _ = _bad_files(good)[name]
    path = tmp_path / "bad.mcap"
    path.write_bytes(content)
    err = _one_line(capsys, ["analyze", str(path)])
    assert err.startswith("octogcs analyze: ") and says in err


@pytest.mark.parametrize(
    "name", ["empty", "text", "magic only", "cut in the header", "corrupt chunks"]
)
def test_recover_refuses_what_holds_nothing_and_writes_no_file(name, good, tmp_path, capsys):
    content, _, says = _bad_files(good)[name]
    path, out = tmp_path / "bad.mcap", tmp_path / "out.mcap"
    path.write_bytes(content)
    assert says in _one_line(capsys, ["recover", str(path), "-o", str(out)])
    assert not out.exists()


@pytest.mark.parametrize("name", ["cut in half", "protobuf", "other topics"])
def test_recover_keeps_what_is_whole_and_the_result_is_a_finished_mcap(name, good, tmp_path):
    content, _, _ = _bad_files(good)[name]
    path, out = tmp_path / "bad.mcap", tmp_path / "out.mcap"
    path.write_bytes(content)
    assert main(["recover", str(path), "-o", str(out)]) == 0
    with out.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_count > 0


def test_a_recovered_half_log_analyses(good, tmp_path, capsys):
    path, out = tmp_path / "half.mcap", tmp_path / "fixed.mcap"
    path.write_bytes(good[: len(good) // 2])
    assert main(["recover", str(path), "-o", str(out)]) == 0
    assert main(["analyze", str(out), "--format", "json"]) == 0


@pytest.mark.parametrize("where", ["directory", "missing"])
def test_a_directory_or_a_missing_file_is_one_line(where, tmp_path: Path, capsys):
    path = tmp_path if where == "directory" else tmp_path / "missing.mcap"
    assert "cannot read" in _one_line(capsys, ["analyze", str(path)])
    _one_line(capsys, ["recover", str(path), "-o", str(tmp_path / "out.mcap")])
