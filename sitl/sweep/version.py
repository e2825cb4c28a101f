"""The code version a task key carries: a hash of the sources that fly and score a flight."""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

import firmware_model
import octogcs
import sitl

__all__ = ["code_version"]

_SUFFIXES = {".py", ".toml", ".json"}  # what a wheel ships (the dialect XML it does not)


@functools.cache
def code_version() -> str:
    """SHA-256 over every shipped source file of firmware_model, sitl and octogcs (relative
    path and bytes, in sorted order), so a clone and an installed copy of one commit agree."""
    digest = hashlib.sha256()
    for package in (firmware_model, sitl, octogcs):
        root = Path(package.__file__).parent
        files = sorted(
            p for p in root.rglob("*") if p.suffix in _SUFFIXES and "__pycache__" not in p.parts
        )
        for file in files:
            digest.update(f"{package.__name__}/{file.relative_to(root).as_posix()}\0".encode())
            digest.update(file.read_bytes())
            digest.update(b"\0")
    return digest.hexdigest()
