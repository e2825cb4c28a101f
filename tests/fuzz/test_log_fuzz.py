"""Broken logs at `octogcs analyze` and `octogcs recover`: exit 0, or exit 1 with one line.

Each example damages a real octogcs log (truncation, flipped bytes, inserted or overwritten
runs of bytes) and runs both commands through the CLI's main, as a user would.
"""

from __future__ import annotations

import contextlib
import io
import tempfile
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader

from octogcs.cli import main

from ..octogcs.bad_logs import flight_log
from .budget import examples, survived, thrown

# Its module-scoped fixture is built once, on one worker.
pytestmark = pytest.mark.xdist_group("test_log_fuzz")


@pytest.fixture(scope="module")
def good(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    return flight_log(tmp_path_factory.mktemp("log") / "flight.mcap", steps=200)


@st.composite
def _damaged(draw: st.DrawFn, good: bytes) -> bytes:
    data = bytearray(good)
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, max(0, len(data) - 1)))
        how = draw(st.sampled_from(["truncate", "flip", "insert", "overwrite"]))
        if how == "truncate":
            del data[at:]
        elif how == "flip" and data:
            data[at] ^= draw(st.integers(1, 255))
        elif how == "insert":
            data[at:at] = draw(st.binary(min_size=1, max_size=64))
        else:
            run = draw(st.binary(min_size=1, max_size=64))
            data[at : at + len(run)] = run
    return bytes(data)


def _run(argv: list[str]) -> tuple[int, list[str]]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    return code, err.getvalue().strip().splitlines()


def _exit_0_or_one_line(code: int, lines: list[str]) -> bool:
    if code == 0:
        return True
    return code == 1 and len(lines) == 1 and lines[0].startswith("octogcs")


@settings(max_examples=examples(150))
@given(st.data())
def test_a_damaged_log_is_analysed_or_refused_in_one_line_and_recovered_or_refused(good, data):
    content = data.draw(_damaged(good))
    thrown("analyser", 2)
    with tempfile.TemporaryDirectory() as tmp:
        broken, fixed = Path(tmp) / "broken.mcap", Path(tmp) / "fixed.mcap"
        broken.write_bytes(content)
        assert _exit_0_or_one_line(*_run(["analyze", str(broken)]))
        code, lines = _run(["recover", str(broken), "-o", str(fixed)])
        assert _exit_0_or_one_line(code, lines)
        if code == 0:
            with fixed.open("rb") as stream:
                assert make_reader(stream).get_summary() is not None
            assert _exit_0_or_one_line(*_run(["analyze", str(fixed)]))
        else:
            assert not fixed.exists()
    survived("analyser", 2)
