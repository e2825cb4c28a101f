"""Headless commands for scripts and CI: profile, record, params, recover, export."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .export import TlogWriter, export_tlog
from .link import LinkError
from .recorder import recover
from .services import PRESETS, ParamError, ProfileSpec, write_param_file
from .session import GcsSession

__all__ = [
    "parse_ned",
    "run_export",
    "run_params",
    "run_profile",
    "run_record",
    "run_recover",
    "spec_from",
]


def _note(text: str) -> None:
    print(f"octogcs: {text}", file=sys.stderr, flush=True)


def _wait_vehicle(session: GcsSession, timeout_s: float, listen_only: bool = False) -> bool:
    """Wait for the vehicle; True when it also obeys us (LinkError/TimeoutError say why not).

    `listen_only` (recording) goes on with a warning, returning False, when the vehicle is
    heard but signs and we have no key: its telemetry decodes, its commands are out of reach.
    """
    heard = session.link.wait_vehicle(timeout_s)
    problem = session.link.signing_problem()
    if problem is not None and listen_only and heard:
        _note(f"warning: {problem}; recording what it sends")
        return False
    if problem is not None:
        raise LinkError(f"{session.link.url}: {problem}")
    if not heard:
        raise TimeoutError(f"no vehicle heartbeat on {session.link.url} within {timeout_s:g} s")
    return True


def _fetch_params_for_log(session: GcsSession) -> None:
    try:
        session.params.fetch_all(timeout_s=10.0)
    except ParamError as exc:
        _note(f"warning: parameters incomplete in the log metadata ({exc})")
    session.record_parameters()


def run_profile(
    session: GcsSession,
    spec: ProfileSpec,
    *,
    allocator: str | None = None,
    record: Path | None = None,
    then: str = "land",
    settle_s: float = 0.0,
    timeout_s: float = 120.0,
    command_line: list[str] | None = None,
    offboard_hold_ned_m: tuple[float, float, float] | None = None,
    motor_cap_kgf: float | None = None,
) -> None:
    """Fly one profile end to end on an open session (raises ProfileError with the reason)."""
    if record is not None:
        session.start_recording(record, command_line)
    _wait_vehicle(session, timeout_s)
    if record is not None:
        _fetch_params_for_log(session)
    session.profile_commander(say=_note).run(
        spec,
        allocator=allocator,
        then=then,
        settle_s=settle_s,
        timeout_s=timeout_s,
        offboard_hold_ned_m=offboard_hold_ned_m,
        motor_cap_kgf=motor_cap_kgf,
    )


def spec_from(
    preset: str | None,
    axis: str | None,
    amplitude_deg: float | None,
    ramp_s: float | None,
    hold_s: float | None,
    ramp_down_s: float | None,
    start_delay_s: float = 0.0,
) -> ProfileSpec:
    """A preset with any flag overriding it; without a preset, pitch45's values fill in."""
    base = PRESETS[preset or "pitch45"]
    return ProfileSpec(
        axis=axis or base.axis,
        amplitude_deg=base.amplitude_deg if amplitude_deg is None else amplitude_deg,
        ramp_up_s=base.ramp_up_s if ramp_s is None else ramp_s,
        hold_s=base.hold_s if hold_s is None else hold_s,
        ramp_down_s=(base.ramp_down_s if ramp_down_s is None else ramp_down_s),
        start_delay_s=start_delay_s,
    )


def parse_ned(text: str) -> tuple[float, float, float]:
    """`N,E,D` in metres."""
    parts = text.split(",")
    try:
        north, east, down = (float(part) for part in parts)
    except ValueError:
        raise ValueError(f"expected N,E,D in metres, got {text!r}") from None
    return north, east, down


def run_record(
    session: GcsSession,
    path: Path,
    duration_s: float | None,
    timeout_s: float,
    command_line: list[str] | None = None,
    tlog: Path | None = None,
) -> None:
    """Record until `duration_s` has passed or Ctrl-C / SIGTERM; prints a one-line summary.

    With `tlog`, every frame received also goes to that MAVLink telemetry log.
    """
    recorder = session.start_recording(path, command_line)
    tlog_writer = None if tlog is None else TlogWriter(tlog)
    if tlog_writer is not None:
        session.link.subscribe(tlog_writer.on_message)
    started = time.monotonic()
    try:
        if _wait_vehicle(session, timeout_s, listen_only=True):
            _fetch_params_for_log(session)
        _note(f"recording to {path} (Ctrl-C stops)")
        while duration_s is None or time.monotonic() - started < duration_s:
            time.sleep(0.1)
    except KeyboardInterrupt:
        pass
    finally:
        if tlog_writer is not None:  # first: the MCAP holds every frame of the tlog, and more
            session.link.unsubscribe(tlog_writer.on_message)
            tlog_writer.close()
        stats = session.stop_recording() or recorder.stats()
        _note(f"wrote {stats.messages} messages to {path}")
        if tlog_writer is not None:
            _note(f"wrote {tlog_writer.frames} MAVLink frames to {tlog}")


def run_params(session: GcsSession, action: str, args: list[str], timeout_s: float) -> None:
    """`params list|get NAME|set NAME VALUE|save FILE|load FILE`."""
    _wait_vehicle(session, timeout_s)
    params = session.params
    if action == "list":
        for p in sorted(params.fetch_all(timeout_s).values(), key=lambda p: p.name):
            print(f"{p.name:<16} {p.text()}")
    elif action == "get":
        print(params.get(args[0]).text())
    elif action == "set":
        try:
            value = float(args[1])
        except ValueError:
            raise ValueError(f"{args[1]!r} is not a number") from None
        print(params.set(args[0], value).text())
    elif action == "save":
        count = write_param_file(Path(args[0]), params.fetch_all(timeout_s).values())
        _note(f"saved {count} parameters to {args[0]}")
    elif action == "load":
        params.fetch_all(timeout_s)
        changed = params.load(Path(args[0]))
        _note(f"set {len(changed)} parameters from {args[0]}: {' '.join(changed) or 'none'}")


def run_recover(source: Path, target: Path) -> None:
    """Rewrite what survives of `source` into `target`."""
    if not source.exists():
        raise FileNotFoundError(f"{source} does not exist")
    report = recover(source, target)
    _note(
        f"recovered {report.messages} messages on {report.channels} channels "
        f"({report.span_s:.1f} s) into {target}"
    )


def run_export(log: Path, tlog: Path) -> None:
    """Write the MAVLink messages of an MCAP log as a tlog (LogFileError for a damaged log)."""
    report = export_tlog(log, tlog)
    unknown = (
        f" ({report.skipped} messages of types the dialect lacks left out)"
        if report.skipped
        else ""
    )
    _note(f"exported {report.frames} MAVLink frames to {tlog}{unknown}")
