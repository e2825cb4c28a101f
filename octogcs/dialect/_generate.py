"""Regenerate octo.py from octo.xml with pymavlink's mavgen (run by `make dialect`).

mavgen resolves <include> next to the XML, so common.xml and its includes are copied from
the installed pymavlink into a scratch directory first; the output is ruff-formatted and
marked as generated so the linters leave it alone.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pymavlink
from pymavlink.generator import mavgen

HERE = Path(__file__).parent
SOURCE = HERE / "octo.xml"
TARGET = HERE / "octo.py"
_STANDARD_XML = ("common.xml", "standard.xml", "minimal.xml")


def generate_unformatted(scratch: Path) -> Path | None:
    """Run mavgen on octo.xml (and the installed pymavlink's common.xml it includes) in the
    directory `scratch`; the generated module's path, or None if mavgen failed."""
    definitions = Path(pymavlink.__file__).parent / "dialects" / "v20"
    for name in _STANDARD_XML:
        shutil.copy(definitions / name, scratch)
    xml = scratch / SOURCE.name
    shutil.copy(SOURCE, xml)
    opts = mavgen.Opts(str(scratch / "octo"), wire_protocol="2.0", language="Python3")
    if not mavgen.mavgen(opts, [str(xml)]):
        return None
    return scratch / "octo.py"


def main() -> int:
    """Generate, format and mark the dialect module; returns the exit code."""
    with tempfile.TemporaryDirectory() as scratch:
        module = generate_unformatted(Path(scratch))
        if module is None:
            print("mavgen failed", file=sys.stderr)
            return 1
        generated = module.read_text()
    header = (
        "# ruff: noqa\n"
        f"# Generated from octo.xml by octogcs/dialect/_generate.py (pymavlink "
        f"{pymavlink.__version__}); do not edit.\n"
    )
    TARGET.write_text(header + generated)
    subprocess.run([sys.executable, "-m", "ruff", "format", "--quiet", str(TARGET)], check=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
