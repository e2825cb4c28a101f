"""Prints what the fuzz tests threw and what survived, from every xdist worker's counts."""

from __future__ import annotations

from typing import Any

import pytest

from .budget import LONG, TALLY

_KEY = "fuzz_tally"


def pytest_sessionfinish(session: pytest.Session) -> None:
    """On an xdist worker: hand the counts to the controller."""
    output = getattr(session.config, "workeroutput", None)
    if output is not None:
        output[_KEY] = dict(TALLY)


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node: Any, error: Any) -> None:
    """On the xdist controller: add up a finished worker's counts."""
    TALLY.update(getattr(node, "workeroutput", {}).get(_KEY, {}))


def pytest_terminal_summary(terminalreporter: Any) -> None:
    """One line per target: inputs thrown, inputs survived."""
    if not TALLY:
        return
    mode = "long" if LONG else "ci"
    terminalreporter.write_sep("-", f"fuzz ({mode} profile)")
    targets = sorted({key.rsplit(" ", 1)[0] for key in TALLY})
    for target in targets:
        terminalreporter.write_line(
            f"{target}: {TALLY[target + ' thrown']} thrown, {TALLY[target + ' survived']} survived"
        )
