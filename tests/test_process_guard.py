"""The `processes` marker's guard fails an unmarked test that starts a child, and only that."""

from __future__ import annotations

from pathlib import Path

import pytest

pytestmark = pytest.mark.processes  # the inner pytest runs in a process of its own

_ROOT = Path(__file__).parents[1]
_INNER = """
import multiprocessing
import subprocess
import sys

import pytest


def test_unmarked_subprocess():
    subprocess.run([sys.executable, "-c", "pass"], check=True)


def test_unmarked_pool_worker():
    process = multiprocessing.get_context("spawn").Process(target=print)
    process.start()
    process.join()


@pytest.mark.processes
def test_marked_subprocess():
    subprocess.run([sys.executable, "-c", "pass"], check=True)


def test_unmarked_without_a_child():
    assert True
"""


def test_an_unmarked_child_fails_its_test_and_a_marked_one_runs(
    pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch
):
    pytester.makepyfile(test_inner=_INNER)
    monkeypatch.setenv("PYTHONPATH", str(_ROOT))
    result = pytester.runpytest_subprocess("-p", "tests.process_guard", "-p", "no:cacheprovider")
    result.assert_outcomes(passed=2, failed=2)
    result.stdout.fnmatch_lines(
        [
            "*test_unmarked_subprocess starts a process (subprocess)*",
            "*test_unmarked_pool_worker starts a process (multiprocessing)*",
        ]
    )
