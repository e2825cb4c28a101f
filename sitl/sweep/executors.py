"""The one Executor a campaign runs on: a local process pool, or a Dask cluster's
`Client.get_executor()` (the optional `[cluster]` extra)."""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Iterator
from concurrent.futures import Executor, ProcessPoolExecutor
from contextlib import contextmanager

from octogcs.host import die_with

from ..errors import SitlError

__all__ = ["CONNECT_TIMEOUT_S", "ClusterError", "campaign_executor"]

CONNECT_TIMEOUT_S = 20.0  # how long a campaign tries to reach its Dask scheduler, by default
_STOP_SIGNALS = (signal.SIGTERM, signal.SIGHUP)


def _start_worker(parent_pid: int) -> None:
    """A pool worker: SIGTERM ends it (a forked one inherits `octo`'s stop handlers, which
    would make it finish its task first), and it gets SIGTERM when `parent_pid` dies."""
    for signum in _STOP_SIGNALS:
        signal.signal(signum, signal.SIG_DFL)
    die_with(parent_pid)


class ClusterError(SitlError):
    """No Dask, or no scheduler at the address given."""


@contextmanager
def campaign_executor(
    cluster: str | None = None,
    workers: int | None = None,
    start_method: str | None = None,
    cluster_timeout_s: float = CONNECT_TIMEOUT_S,
) -> Iterator[Executor]:
    """A process pool of `workers` (all cores when None; `start_method` None: the platform's),
    or with `cluster` (tcp://HOST:PORT) the Dask scheduler's executor, reached within
    `cluster_timeout_s`; shut down on the way out, cancelling what has not run. A local worker
    dies with this process, however that was killed."""
    if cluster is not None and workers is not None:
        raise ValueError("--workers sizes the local pool; a cluster has its own workers")
    if cluster is None:
        pool = ProcessPoolExecutor(
            max_workers=workers or os.cpu_count() or 1,
            mp_context=multiprocessing.get_context(start_method),
            initializer=_start_worker,
            initargs=(os.getpid(),),
        )
        try:
            yield pool
        finally:
            pool.shutdown(cancel_futures=True)
        return
    try:
        from distributed import Client
    except ImportError:
        raise ClusterError(
            "--cluster needs Dask: pip install 'octogcs[cluster]' (dask, distributed)"
        ) from None
    try:
        client = Client(cluster, timeout=cluster_timeout_s)
    except (OSError, TimeoutError, ValueError) as exc:
        raise ClusterError(f"cannot reach the Dask scheduler at {cluster}: {exc}") from None
    try:
        executor = client.get_executor()
        try:
            yield executor
        finally:
            executor.shutdown(wait=False)  # Dask's: cancels whatever has not finished
    finally:
        client.close()
