"""Run a sweep: plan the tasks, skip those already on disk, submit the rest to the executor
and store each row as it finishes."""

from __future__ import annotations

import hashlib
import shutil
from collections.abc import Callable
from concurrent.futures import Executor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..errors import SitlError
from .fly import error_row, fly_task
from .progress import Progress
from .spec import SweepSpec
from .store import ResultStore
from .tasks import SweepTask, expand

__all__ = ["SweepOutcome", "SweepResumeError", "pending", "run_sweep"]


class SweepResumeError(SitlError):
    """DIR holds another sweep's results, or results --resume was not asked to keep."""

    exit_code = 2


@dataclass(frozen=True)
class SweepOutcome:
    """What one invocation did: tasks in the spec, already on disk, flown now, failed now."""

    total: int
    skipped: int
    flown: int
    errors: int


def pending(tasks: list[SweepTask], store: ResultStore) -> list[SweepTask]:
    """The tasks without a successful row on disk (an error row is flown again)."""
    statuses = store.statuses()
    return [task for task in tasks if statuses.get(task.key) != "ok"]


def _check_dir(spec: SweepSpec, out_dir: Path, resume: bool) -> None:
    """A new sweep needs an empty DIR; --resume needs the same spec as the one DIR ran."""
    copy = out_dir / "spec.toml"
    if not resume:
        if ResultStore(out_dir).has_rows():
            raise SweepResumeError(
                f"{out_dir} already holds results: pass --resume or another --out"
            )
    elif copy.exists() and hashlib.sha256(copy.read_bytes()).hexdigest() != spec.sha256:
        raise SweepResumeError(f"{out_dir} was started with another spec ({copy})")
    out_dir.mkdir(parents=True, exist_ok=True)
    if not copy.exists():
        shutil.copyfile(spec.source, copy)


def run_sweep(
    spec: SweepSpec,
    out_dir: Path,
    executor: Executor,
    resume: bool = False,
    progress: Callable[[int, int], Progress] = Progress,
    fly: Callable[[SweepTask], dict[str, Any]] = fly_task,
) -> SweepOutcome:
    """Fly every task of `spec` not yet in `out_dir` on `executor`, appending rows as they
    finish; a task that raises is stored as an error row and the sweep goes on."""
    _check_dir(spec, out_dir, resume)
    store = ResultStore(out_dir)
    tasks = expand(spec)
    todo = pending(tasks, store)
    bar = progress(len(tasks), len(tasks) - len(todo))
    errors = 0
    futures = {executor.submit(fly, task): task for task in todo}
    try:
        for future in as_completed(futures):
            try:
                row = future.result()
            except Exception as exc:  # the task or its worker died: recorded, the sweep goes on
                row = error_row(futures[future], exc)
            store.add(row)
            failed = row["status"] != "ok"
            errors += failed
            bar.update(failed)
    finally:
        bar.close()
    return SweepOutcome(len(tasks), len(tasks) - len(todo), len(todo), errors)
