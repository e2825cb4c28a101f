"""Files the package ships by name (worlds, sweep specs): a bare NAME is the shipped NAME.toml."""

from __future__ import annotations

from pathlib import Path

__all__ = ["shipped_or_path"]


def shipped_or_path(name_or_path: str, shipped_dir: Path) -> Path:
    """`shipped_dir/NAME.toml` for a bare name (no slash, no .toml); anything else a path."""
    if "/" not in name_or_path and not name_or_path.endswith(".toml"):
        return shipped_dir / f"{name_or_path}.toml"
    return Path(name_or_path)
