"""The `processes` marker, enforced: a test that starts a process without it fails.

`make check` runs `-m "not processes"`, the tests that need no process; this plugin keeps
that tier honest. Every start of a child (`subprocess.Popen`, and
`multiprocessing`'s `Process.start`, which pools use) while a test runs, its fixtures'
setup and teardown included, is checked against the running test's markers.
"""

from __future__ import annotations

import multiprocessing.process
import subprocess
from collections.abc import Callable, Iterator
from typing import Any

import pytest

MARKER = "processes"
_running: list[pytest.Item] = []  # the test whose setup, call or teardown runs now


class UndeclaredProcessError(RuntimeError):
    """A test started a process without `@pytest.mark.processes`."""


def _check(what: str) -> None:
    """Refuse a child of an unmarked test (outside tests, e.g. xdist's own workers, allow)."""
    if _running and _running[-1].get_closest_marker(MARKER) is None:
        raise UndeclaredProcessError(
            f"{_running[-1].nodeid} starts a process ({what}): mark it "
            f"@pytest.mark.{MARKER} (docs/developers.md, Testing)"
        )


def _guarded(original: Callable[..., Any], what: str) -> Callable[..., Any]:
    def start(self: Any, *args: Any, **kwargs: Any) -> Any:
        _check(what)
        return original(self, *args, **kwargs)

    return start


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line(
        "markers", f"{MARKER}: starts a process (a server, a CLI, a pool); not in `make check`"
    )
    subprocess.Popen._execute_child = _guarded(  # type: ignore[attr-defined]
        subprocess.Popen._execute_child,  # type: ignore[attr-defined]
        "subprocess",
    )
    base = multiprocessing.process.BaseProcess
    base.start = _guarded(base.start, "multiprocessing")  # type: ignore[method-assign]


@pytest.hookimpl(wrapper=True)
def pytest_runtest_protocol(item: pytest.Item) -> Iterator[None]:
    _running.append(item)
    try:
        return (yield)
    finally:
        _running.pop()
