"""Reading a vehicle file from disk (firmware_model only parses the bytes)."""

from __future__ import annotations

from pathlib import Path

from firmware_model import Vehicle, VehicleFileError, default_vehicle_path, parse_vehicle

__all__ = ["load_vehicle"]


def load_vehicle(path: str | Path | None = None) -> Vehicle:
    """Read and validate a vehicle file (the shipped default when path is None)."""
    file = Path(path) if path is not None else default_vehicle_path()
    try:
        raw = file.read_bytes()
    except OSError as exc:
        raise VehicleFileError(f"cannot read vehicle file {file}: {exc.strerror}") from exc
    return parse_vehicle(raw, str(file))
