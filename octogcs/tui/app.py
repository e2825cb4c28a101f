"""The OctoGCS terminal app: live state at 10 Hz, actions in worker threads."""

from __future__ import annotations

import asyncio
import contextlib
import signal
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, ClassVar

from rich.text import Text
from textual.app import App, ComposeResult
from textual.binding import Binding, BindingType
from textual.containers import Horizontal, Vertical
from textual.widgets import Footer, RichLog, Static

from ..errors import OctoGcsError
from ..link import LinkState
from ..services import ProfileSpec, write_param_file
from ..session import GcsSession
from . import render
from .flight import FLIGHT_ROWS, render_flight
from .screens import AllocatorScreen, ConfirmScreen, ParamsScreen, ProfileScreen

__all__ = ["OctoGcsApp"]

_REFRESH_S = 0.1  # 10 Hz redraws
_FAILURES = (OctoGcsError, OSError, ValueError)  # an action's failure, shown as a note


class OctoGcsApp(App[int]):
    """One vehicle on one link; every blocking call runs in a thread worker."""

    CSS_PATH = "app.tcss"
    TITLE = "OctoGCS"
    ENABLE_COMMAND_PALETTE = False
    BINDINGS: ClassVar[list[BindingType]] = [
        Binding("a", "arm", "Arm"),
        Binding("t", "takeoff", "Takeoff"),
        Binding("l", "land", "Land"),
        Binding("h", "hold", "Hold"),
        Binding("p", "profile", "Profile"),
        Binding("c", "allocator", "Alloc"),
        Binding("m", "params", "Params"),
        Binding("r", "record", "Rec"),
        Binding("q", "quit", "Quit"),
        Binding("ctrl+c", "quit", "Quit", show=False, priority=True),  # Textual's: a hint only
    ]

    def __init__(
        self,
        session: GcsSession,
        record: Path | None = None,
        log_dir: Path = Path("logs"),
        stop_on_signals: bool = False,  # SIGTERM quits as `q` does
    ) -> None:
        super().__init__()
        self.session = session
        self.record_path = record
        self.log_dir = log_dir
        self.stop_on_signals = stop_on_signals
        self._signal_handlers: dict[int, Any] = {}
        self._shown: dict[str, tuple[str, tuple[Any, ...]]] = {}
        self._log_seen_s = -1.0
        self._params_requested = False
        self._link_state: LinkState | None = None
        self._signing_noted = False

    def compose(self) -> ComposeResult:
        yield Static(id="status")
        with Horizontal(id="main"):
            with Vertical(id="left"):
                yield Static(id="attitude")
                yield Static(id="position")
                yield Static(id="profile")
            with Vertical(id="right"):
                yield Static(id="motors")
                yield Static(id="units")
        yield Static(id="flight")  # the rows beyond 80×24
        yield RichLog(id="log", max_lines=300, wrap=False, markup=False)
        yield Footer()

    def on_mount(self) -> None:
        """Start recording if asked, then redraw at 10 Hz."""
        # Held, not queried: a modal or the parameter screen may be on top while we redraw.
        self._panels = {panel.id: panel for panel in self.query(Static) if panel.id}
        self._log_pane = self.query_one(RichLog)
        if self.record_path is not None:
            self._start_recording(self.record_path)
        if self.stop_on_signals:  # SIGTERM: quit as on q (SIGHUP: see run_session)
            self._signal_handlers[signal.SIGTERM] = signal.getsignal(signal.SIGTERM)
            asyncio.get_running_loop().add_signal_handler(signal.SIGTERM, self.exit)
        self.set_interval(_REFRESH_S, self.refresh_view)
        self.refresh_view()

    # -- drawing ------------------------------------------------------------------------
    def _put(self, widget_id: str, text: Text) -> None:
        key = (text.plain, tuple(text.spans))
        if self._shown.get(widget_id) != key:
            self._shown[widget_id] = key
            self._panels[widget_id].update(text)

    def refresh_view(self) -> None:
        """Redraw what changed from the model's latest snapshot."""
        snap = self.session.model.snapshot()
        link = self.session.link.stats()
        recorder = self.session.recorder
        self._put(
            "status", render.render_status(link, snap, recorder.path.name if recorder else None)
        )
        self._put("attitude", render.render_attitude(snap))
        self._put("position", render.render_position(snap))
        self._put("profile", render.render_profile(snap))
        self._put("motors", render.render_motors(snap))
        self._put("units", render.render_units(snap))
        flight = self._panels["flight"].size
        self._put(
            "flight",
            render_flight(snap, flight.width) if flight.height >= FLIGHT_ROWS else Text(),
        )
        for line in snap.log:
            if line.time_s > self._log_seen_s:
                self._log_pane.write(render.render_log_line(line))
                self._log_seen_s = line.time_s
        self._note_link(link.state, link.heartbeat_age_s)
        if not self._signing_noted:
            problem = self.session.link.signing_problem()
            if problem is not None:
                self._signing_noted = True
                self.note(problem, error=True)
        if link.up and not self._params_requested:
            self._params_requested = True
            self._in_thread("parameters", self._fetch_params, quiet=True)

    def _note_link(self, state: LinkState, age_s: float | None) -> None:
        """Say when the vehicle goes silent and when it is heard again."""
        was, self._link_state = self._link_state, state
        if state is LinkState.LOST and was is not LinkState.LOST:
            self.note(f"link lost: no heartbeat for {age_s or 0.0:.1f} s", error=True)
        elif state is LinkState.CONNECTED and was is LinkState.LOST:
            self.note("link regained")

    def note(self, text: str, error: bool = False) -> None:
        """A ground-station line in the log pane (and a toast for errors)."""
        self._log_pane.write(Text(f"» {text}", style="bold red" if error else "green"))
        if error:
            self.notify(text, severity="error", timeout=6)

    # -- workers ------------------------------------------------------------------------
    def _in_thread(self, label: str, job: Callable[[], object], quiet: bool = False) -> None:
        def run() -> None:
            try:
                job()
            except _FAILURES as exc:
                self._from_thread(self.note, str(exc), True)
            else:
                if not quiet:
                    self._from_thread(self.note, f"{label}: done")

        self.run_worker(run, name=label, group="actions", thread=True, exit_on_error=False)

    def _from_thread(self, fn: Callable[..., object], *args: object) -> None:
        with contextlib.suppress(RuntimeError):  # the app is closing
            self.call_from_thread(fn, *args)

    def _fetch_params(self) -> None:
        self.session.params.fetch_all()
        self.session.record_parameters()

    # -- actions ------------------------------------------------------------------------
    def action_arm(self) -> None:
        """Arm or disarm, after a confirmation."""
        armed = self.session.model.status.armed
        question = "Disarm the vehicle? (it will fall if flying)" if armed else "Arm the vehicle?"

        def answered(yes: bool | None) -> None:
            if not yes:
                return
            if armed:
                self._in_thread("disarm", lambda: self.session.actions.disarm(force=True))
            else:
                self._in_thread("arm", self.session.actions.arm)

        self.push_screen(ConfirmScreen(question), answered)

    def action_takeoff(self) -> None:
        """Take off to the vehicle's default height."""
        self.note("take off")
        self._in_thread("takeoff", self.session.actions.takeoff)

    def action_land(self) -> None:
        """Land where the vehicle is."""
        self.note("land")
        self._in_thread("land", self.session.actions.land)

    def action_hold(self) -> None:
        """Hold position."""
        self.note("hold")
        self._in_thread("hold", self.session.actions.hold)

    def action_profile(self) -> None:
        """Open the profile form; run what it returns."""

        def chosen(spec: ProfileSpec | None) -> None:
            if spec is None:
                return
            self.note(f"profile {spec.axis} {spec.amplitude_deg:g}°")
            commander = self.session.profile_commander(
                say=lambda text: self._from_thread(self.note, text)
            )
            self._in_thread("profile", lambda: commander.run(spec, then="hold"), quiet=True)

        self.push_screen(ProfileScreen(), chosen)

    def action_allocator(self) -> None:
        """Choose the allocator."""

        def chosen(name: str | None) -> None:
            if name is not None:
                self.note(f"allocator {name}")
                self._in_thread(
                    f"allocator {name}", lambda: self.session.actions.set_allocator(name)
                )

        self.push_screen(AllocatorScreen(self.session.model.allocation.allocator), chosen)

    def action_params(self) -> None:
        """The parameter screen."""
        self.push_screen(ParamsScreen(lambda: dict(self.session.model.params), self._param_command))

    def _param_command(self, verb: str, args: list[str]) -> None:
        params = self.session.params
        if verb == "set":
            name, text = args
            try:
                value = float(text)
            except ValueError:
                self.note(f"{name}: {text!r} is not a number", error=True)
                return
            self._in_thread(f"{name}={text}", lambda: params.set(name, value))
        elif verb == "save":
            path = Path(args[0])
            self._in_thread(
                f"saved to {path}", lambda: write_param_file(path, params.fetch_all().values())
            )
        elif verb == "load":
            self._in_thread(f"loaded {args[0]}", lambda: params.load(Path(args[0])))
        elif verb == "refresh":
            self._in_thread("parameters", params.fetch_all)

    def action_record(self) -> None:
        """Start or stop recording."""
        if self.session.recorder is not None:
            self._in_thread("recording stopped", self.session.stop_recording)
            return
        name = time.strftime("octogcs-%Y%m%d-%H%M%S.mcap")
        directory = self.log_dir if self.log_dir.is_dir() else Path.cwd()
        self._start_recording(directory / name)

    def _start_recording(self, path: Path) -> None:
        try:
            self.session.start_recording(path)
        except OSError as exc:
            self.note(str(exc), error=True)
        else:
            self.note(f"recording to {path}")

    def on_unmount(self) -> None:
        """Finish the recording, close the link, give the signals back to the process."""
        self.session.stop()
        loop = asyncio.get_running_loop()
        for signum, handler in self._signal_handlers.items():
            loop.remove_signal_handler(signum)
            signal.signal(signum, handler)
