"""The code version in a task key is the same from this checkout and from an installed wheel
of it, so a sweep resumes across the two."""

from __future__ import annotations

import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from sitl.sweep.version import code_version

pytestmark = pytest.mark.processes

_PRINT_VERSION = (
    "import sys; sys.path.insert(0, sys.argv[1]); import sitl; "
    "from sitl.sweep.version import code_version; print(sitl.__file__); print(code_version())"
)


def _copy_of_the_checkout(root: Path, into: Path) -> Path:
    """What a wheel is built from, copied: setuptools builds in the source tree's `build/`,
    which keeps files deleted since the last build and which another test run may share."""
    into.mkdir(parents=True)
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(root / name, into / name)
    for package in ("firmware_model", "sitl", "octogcs"):
        shutil.copytree(
            root / package, into / package, ignore=shutil.ignore_patterns("__pycache__")
        )
    return into


@pytest.mark.timeout(300)
def test_a_wheel_of_this_checkout_has_its_code_version(tmp_path):
    source = _copy_of_the_checkout(Path(__file__).parents[2], tmp_path / "source")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q",
         str(source), "-w", str(tmp_path / "wheel")],
        check=True, capture_output=True, timeout=240,
    )  # fmt: skip
    (wheel,) = (tmp_path / "wheel").glob("*.whl")
    installed = tmp_path / "installed"
    zipfile.ZipFile(wheel).extractall(installed)
    done = subprocess.run(
        [sys.executable, "-c", _PRINT_VERSION, str(installed)],
        capture_output=True, text=True, check=True, cwd=tmp_path, timeout=60,
    )  # fmt: skip
    module_file, version = done.stdout.split()
    assert module_file.startswith(str(installed)), "the wheel's copy was imported"
    assert version == code_version()
