"""A sweep's results on disk: one Parquet file per finished task under DIR/rows/, written to a
temporary name and renamed, so a killed sweep loses nothing finished and never half a row."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.dataset as ds
import pyarrow.parquet as pq

__all__ = ["ROW_SCHEMA", "ResultStore"]

_F64, _STR, _BOOL = pa.float64(), pa.string(), pa.bool_()
ROW_SCHEMA = pa.schema(
    [
        ("key", _STR),
        ("scenario", _STR),
        ("allocator", _STR),
        ("amplitude_deg", _F64),
        ("seed", pa.int64()),
        ("world", _STR),
        ("wind_mps", _F64),
        ("mass_pct", _F64),
        ("cog_offset_cm", pa.list_(_F64)),
        ("motor_spread_pct", _F64),
        ("motor_cap_kgf", _F64),
        ("mode", _STR),
        ("control", _STR),
        ("duration_s", _F64),
        ("vehicle", _STR),
        ("vehicle_sha256", _STR),
        ("world_sha256", _STR),
        ("code_version", _STR),
        ("status", _STR),  # "ok" or "error"
        ("error", _STR),  # the exception, one line, when status is "error"
        ("success", _BOOL),  # ran to the end without diverging
        ("diverged", _BOOL),
        ("end_reason", _STR),
        ("peak_unit_thrust_kgf", _F64),  # max over units and the scored flight
        ("att_max_err_deg", _F64),  # max over the three axes
        ("att_rmse_deg", _F64),  # max over the three axes
        ("pos_rmse_m", _F64),  # max over the three axes
        ("scores_json", _STR),  # the whole `octo scenario --json` object but its wall times
        ("flight_wall_s", _F64),
        ("alloc_us_mean", _F64),
        ("alloc_us_p99", _F64),
        ("wall_s", _F64),  # the task's, loading included
        ("cpu_s", _F64),
        ("host", _STR),
        ("pid", pa.int64()),
        ("finished_unix_s", _F64),
    ]
)
"""One row per task; columns a row has no value for (an error's scores) are null."""


class ResultStore:
    """DIR/rows/KEY.parquet, one per task; a task flown again replaces its own file."""

    def __init__(self, out_dir: Path) -> None:
        self.out_dir = out_dir
        self.rows_dir = out_dir / "rows"

    def add(self, row: dict[str, Any]) -> None:
        """Write one row durably: to a temporary file, fsync'ed, then renamed into place."""
        self.rows_dir.mkdir(parents=True, exist_ok=True)
        table = pa.Table.from_pylist([row], schema=ROW_SCHEMA)
        final = self.rows_dir / f"{row['key']}.parquet"
        partial = final.with_name(f".{final.name}.{os.getpid()}.tmp")
        pq.write_table(table, partial)
        with partial.open("rb") as file:
            os.fsync(file.fileno())
        partial.replace(final)

    def statuses(self) -> dict[str, str]:
        """Key → status of every row on disk."""
        if not self.has_rows():
            return {}
        table = self.table(columns=["key", "status"])
        return dict(zip(table["key"].to_pylist(), table["status"].to_pylist(), strict=True))

    def has_rows(self) -> bool:
        return self.rows_dir.is_dir() and any(self.rows_dir.glob("*.parquet"))

    def table(self, columns: list[str] | None = None) -> pa.Table:
        """Every row as one table, sorted by key (a file per row reads as one dataset)."""
        files = sorted(str(p) for p in self.rows_dir.glob("*.parquet"))
        table = ds.dataset(files, schema=ROW_SCHEMA, format="parquet").to_table(columns=columns)
        return table.sort_by("key") if "key" in table.column_names else table
