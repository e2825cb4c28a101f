"""`octo sweep --cluster`: a real two-worker Dask cluster on loopback (`dask scheduler`,
`dask worker`) flies a 12-task spec to the same rows as the local pool, times and host aside."""

from __future__ import annotations

import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from sitl.sweep.store import ResultStore

from .octo_cli import octo
from .sweep_helpers import untimed, write_spec

pytestmark = pytest.mark.processes

distributed = pytest.importorskip("distributed")

_START_TIMEOUT_S = 60.0
_STOP_TIMEOUT_S = 10.0


def _free_tcp_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _stop(proc: subprocess.Popen[bytes]) -> None:
    """SIGTERM the process's whole group (a worker's nanny and its child), then SIGKILL."""
    if proc.poll() is None:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(_STOP_TIMEOUT_S)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


@pytest.fixture
def dask_cluster(tmp_path: Path) -> Iterator[str]:
    """A scheduler and two one-thread workers on 127.0.0.1, stopped whatever happens."""
    dask = str(Path(sys.executable).with_name("dask"))
    address = f"tcp://127.0.0.1:{_free_tcp_port()}"
    procs: list[subprocess.Popen[bytes]] = []

    def start(*args: str) -> None:
        log = (tmp_path / f"dask-{len(procs)}.log").open("wb")
        procs.append(
            subprocess.Popen(
                [dask, *args], stdout=log, stderr=subprocess.STDOUT, start_new_session=True
            )
        )

    try:
        port = address.rsplit(":", 1)[1]
        start("scheduler", "--host", "127.0.0.1", "--port", port, "--no-dashboard")
        for index in range(2):
            start(
                "worker", address, "--host", "127.0.0.1", "--nworkers", "1", "--nthreads", "1",
                "--no-dashboard", "--local-directory", str(tmp_path / f"worker-{index}"),
            )  # fmt: skip
        with distributed.Client(address, timeout=_START_TIMEOUT_S) as client:
            client.wait_for_workers(2, timeout=_START_TIMEOUT_S)
        yield address
    finally:
        for proc in reversed(procs):
            _stop(proc)


@pytest.mark.timeout(300)
def test_a_cluster_flies_the_rows_the_local_pool_flies(tmp_path, dask_cluster):
    spec = write_spec(tmp_path)
    local, remote = tmp_path / "local", tmp_path / "cluster"
    started = time.monotonic()
    done = octo("sweep", str(spec), "--out", str(remote), "--cluster", dask_cluster)
    assert done.returncode == 0, done.stderr[-2000:]
    cluster_s = time.monotonic() - started
    done = octo("sweep", str(spec), "--out", str(local), "--workers", "2")
    assert done.returncode == 0, done.stderr[-2000:]
    remote_rows = ResultStore(remote).table().to_pylist()
    local_rows = ResultStore(local).table().to_pylist()
    assert len(remote_rows) == 12 and all(row["status"] == "ok" for row in remote_rows)
    assert untimed(remote_rows) == untimed(local_rows)
    assert len({row["pid"] for row in remote_rows}) == 2, "both workers flew"
    print(f"cluster sweep of 12 tasks: {cluster_s:.1f} s")


@pytest.mark.parametrize("command", ["sweep", "paper", "train-nn"])
def test_a_cluster_nobody_listens_on_is_one_line(tmp_path, command):
    """Every campaign command takes --cluster, through the one executor."""
    address = f"tcp://127.0.0.1:{_free_tcp_port()}"
    args = {"sweep": [str(write_spec(tmp_path))], "paper": ["--seeds", "1"], "train-nn": []}
    out = str(tmp_path / "out")
    done = octo(
        command, *args[command], "--out", out, "--cluster", address, "--cluster-timeout", "1"
    )
    assert done.returncode == 1, done.stderr
    assert "cannot reach the Dask scheduler" in done.stderr.splitlines()[-1]


def test_without_dask_cluster_is_one_line_naming_the_extra(tmp_path):
    """The [cluster] extra is optional: without it `--cluster` says what to install."""
    blocked = "import sys; sys.modules['distributed'] = None; from sitl.cli import main; "
    argv = ["octo", "sweep", str(write_spec(tmp_path)), "--out", str(tmp_path / "out")]
    argv += ["--cluster", "tcp://127.0.0.1:1"]
    done = subprocess.run(
        [sys.executable, "-c", blocked + f"sys.argv = {argv!r}; raise SystemExit(main())"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 1, done.stderr
    assert done.stderr.strip().splitlines() == [
        "octo: error: --cluster needs Dask: pip install 'octogcs[cluster]' (dask, distributed)"
    ]
