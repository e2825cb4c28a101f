"""One ground-station session: the link, the vehicle model, the services and the recorder."""

from __future__ import annotations

import sys
from importlib import metadata
from pathlib import Path

from .dialect import EVERY_STEP_US, STEP_STREAMS, mavlink
from .link import GCS_COMPONENT_ID, GCS_SYSTEM_ID, Link
from .recorder import Recorder, RecorderStats
from .services import (
    CommandService,
    EventBus,
    ParamService,
    ProfileCommander,
    StreamRequests,
    VehicleActions,
)
from .services.profile import Progress
from .vehicle import VehicleModel

__all__ = ["DEFAULT_URL", "VIEW_STEP_US", "GcsSession", "software_version"]

DEFAULT_URL = "udpin:127.0.0.1:14550"
VIEW_STEP_US = 50_000
"""OCTO_CONTROL_STEP interval the vehicle model asks for (20 Hz): the unit panels and profile
phases; a recording asks for every step and its ground truth."""


def software_version() -> str:
    """The installed octogcs version."""
    try:
        return metadata.version("octogcs")
    except metadata.PackageNotFoundError:
        return "0+unknown"


class GcsSession:
    """Wires the layers together; front ends hold one of these."""

    def __init__(
        self,
        url: str = DEFAULT_URL,
        system_id: int = GCS_SYSTEM_ID,
        component_id: int = GCS_COMPONENT_ID,
        signing_key: bytes | None = None,
    ) -> None:
        self.link = Link(url, system_id, component_id, signing_key=signing_key)
        self.model = VehicleModel()
        self.events = EventBus()
        self.link.subscribe(self.model.on_message)
        self.commands = CommandService(self.link, self.model, self.events)
        self.params = ParamService(self.link, self.model, self.events)
        self.actions = VehicleActions(self.commands, self.params)
        self.streams = StreamRequests(self.link)
        self.streams.want("model", mavlink.MAVLINK_MSG_ID_OCTO_CONTROL_STEP, VIEW_STEP_US)
        self.recorder: Recorder | None = None

    def start(self) -> GcsSession:
        """Open the link (raises LinkError on a bad URL)."""
        self.link.start()
        return self

    def stop(self) -> RecorderStats | None:
        """Finish any recording and close the link."""
        stats = self.stop_recording()
        self.link.stop()
        return stats

    def __enter__(self) -> GcsSession:
        return self.start()

    def __exit__(self, *exc: object) -> None:
        self.stop()

    def profile_commander(self, say: Progress = print) -> ProfileCommander:
        """A profile commander reporting through `say`."""
        return ProfileCommander(self.actions, self.events, say)

    def start_recording(self, path: Path, command_line: list[str] | None = None) -> Recorder:
        """Record everything from now on to `path` (replacing a running recording)."""
        self.stop_recording()
        meta = {
            "software": "octogcs",
            "version": software_version(),
            "command_line": " ".join(sys.argv if command_line is None else command_line),
            "connect": self.link.url,
            "signing": "on" if self.link.signing else "off",  # never the key
            "python": sys.version.split()[0],
        }
        recorder = Recorder(path, meta, link_stats=self.link.stats)
        self.recorder = recorder
        self.link.subscribe(recorder.on_message)
        self.events.subscribe(recorder.on_event)
        for msg_id in STEP_STREAMS:  # every step and its truth, on this link only
            self.streams.want("recorder", msg_id, EVERY_STEP_US)
        if self.model.params:
            self.record_parameters()
        return recorder

    def record_parameters(self) -> None:
        """Write the parameters known now as the `parameters` metadata record."""
        if self.recorder is not None:
            values = {name: p.text() for name, p in sorted(self.model.params.items())}
            self.recorder.add_metadata("parameters", values)

    def stop_recording(self) -> RecorderStats | None:
        """Finish the recording (summary and footer); None when none was running."""
        recorder, self.recorder = self.recorder, None
        if recorder is None:
            return None
        self.streams.release("recorder")
        self.link.unsubscribe(recorder.on_message)
        self.events.unsubscribe(recorder.on_event)
        return recorder.stop()
