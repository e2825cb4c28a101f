"""Process lifetime: a spawned `octo`/`octogcs` dies with the process that spawned it, and
SIGTERM or SIGHUP stop a process the way Ctrl-C does.

The parent passes its pid in `OCTO_PARENT_PID` (`child_env`); the child, first thing in its
`main`, asks Linux for SIGTERM when that parent dies (PR_SET_PDEATHSIG) and then checks that
the parent is still the one named, since it may have died before the request was made. This
runs in the child's own startup rather than in a `preexec_fn`, which is unsafe in a parent
with threads. Linux sends the signal when the *thread* that forked exits, so spawn from a
thread that lives as long as the child (every spawner here uses the main thread).
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
from types import FrameType

__all__ = ["PARENT_PID_ENV", "child_env", "die_with", "follow_parent", "interrupt_on_stop_signals"]

PARENT_PID_ENV = "OCTO_PARENT_PID"
_PR_SET_PDEATHSIG = 1  # <linux/prctl.h>
_STOP_SIGNALS = (signal.SIGTERM, signal.SIGHUP)


def child_env() -> dict[str, str]:
    """This process's environment plus our pid, for a child that calls `follow_parent`."""
    return {**os.environ, PARENT_PID_ENV: str(os.getpid())}


def follow_parent() -> None:
    """When spawned by `child_env`, get SIGTERM as soon as the parent dies (Linux only).

    Exits at once (status 1) when the parent is already gone; a no-op without the variable.
    """
    parent = os.environ.pop(PARENT_PID_ENV, None)  # not for our own children
    if parent is not None:
        die_with(int(parent))


def die_with(parent_pid: int) -> None:
    """Get SIGTERM as soon as `parent_pid`, this process's parent, dies (Linux only); exit
    at once (status 1) when it already has. Also a pool initializer, given the pool's pid."""
    if not sys.platform.startswith("linux"):
        return
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_PDEATHSIG) failed")
    if os.getppid() != parent_pid:
        os._exit(1)  # the parent died before prctl: nobody will signal us


def interrupt_on_stop_signals() -> None:
    """SIGTERM and SIGHUP raise KeyboardInterrupt, so they clean up as Ctrl-C does."""

    def stop(signum: int, frame: FrameType | None) -> None:
        raise KeyboardInterrupt

    for signum in _STOP_SIGNALS:
        signal.signal(signum, stop)
