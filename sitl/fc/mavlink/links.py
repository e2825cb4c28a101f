"""The FC's ground-station links, each one a PX4-style MAVLink instance.

Each link numbers its own packets and keeps its own message intervals, so what one peer asks
for (OCTO_CONTROL_STEP for a log, ATTITUDE at 1 Hz) never reaches, or shows as loss on, another.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, Protocol

from ...link import Codec, Outgoing, Sender, UdpLink
from .streams import LinkStreams

__all__ = ["Builders", "GcsLink", "GcsLinks", "Origin", "StepBuilders"]

Builders = Mapping[int, Callable[[], Any | None]]
"""A message builder per id; a builder returns None while it has nothing to say."""
StepBuilders = Mapping[int, Callable[[], Outgoing | None]]
"""The step streams' builders: a message as its class and arguments, or None."""


class Origin(Protocol):
    """The link a message came on: where its replies go, whose intervals it sets."""

    streams: LinkStreams

    def send(self, msg: Any) -> None:
        """Queue one message on this link only."""


class GcsLink:
    """One ground-station socket with its own sequence numbers and message intervals."""

    def __init__(self, udp: UdpLink, sender: Sender) -> None:
        self.udp = udp
        self.sender = sender
        self.streams = LinkStreams()

    def send(self, msg: Any) -> None:
        """Queue one message on this link only (flushed by GcsLinks.flush)."""
        self.udp.queue(self.sender.pack(msg))

    def send_encoded(self, outgoing: Outgoing) -> None:
        """Queue one message given as its class and arguments (Sender.encode)."""
        self.udp.queue(self.sender.encode(*outgoing))


class GcsLinks:
    """Every ground-station link: broadcast, per-link streams, flush and close."""

    def __init__(self, udps: Sequence[UdpLink], codec: Codec) -> None:
        self.links = [GcsLink(udp, codec.sender()) for udp in udps]

    def __iter__(self) -> Iterator[GcsLink]:
        return iter(self.links)

    def by_socket(self, udp: Any) -> GcsLink:
        """The link of socket `udp` (one select() returned)."""
        return next(link for link in self.links if link.udp is udp)

    def broadcast(self, msg: Any) -> None:
        """Queue one message on every link."""
        for link in self.links:
            link.send(msg)

    def send_due(self, wall_s: float, builders: Builders) -> None:
        """Each link's wall-time streams that are due; a message due on several is built once."""
        built: dict[int, Any | None] = {}
        for link in self.links:
            for msg_id in link.streams.due(wall_s):
                if msg_id not in built:
                    built[msg_id] = builders[msg_id]()
                msg = built[msg_id]
                if msg is not None:
                    link.send(msg)

    @property
    def wants_steps(self) -> bool:
        """Whether any link has a step stream on."""
        return any(link.streams.wants_steps for link in self.links)

    def send_steps(self, time_us: int, builders: StepBuilders) -> None:
        """The step streams due at the control step of sim time `time_us`, in `builders`' order
        (OCTO_GROUND_TRUTH after the OCTO_CONTROL_STEP it goes with)."""
        built: dict[int, Outgoing | None] = {}
        for link in self.links:
            for msg_id, build in builders.items():
                if not link.streams.step_due(msg_id, time_us):
                    continue
                if msg_id not in built:
                    built[msg_id] = build()
                outgoing = built[msg_id]
                if outgoing is not None:
                    link.send_encoded(outgoing)

    def flush(self) -> None:
        """Send what is queued on every link."""
        for link in self.links:
            link.udp.flush()

    def close(self) -> None:
        """Flush and close every socket."""
        for link in self.links:
            link.udp.flush()
            link.udp.close()
