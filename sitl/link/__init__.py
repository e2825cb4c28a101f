"""MAVLink transport shared by the physics and FC processes: codec, endpoint URLs, sockets."""

from .client import MavClient, expect, is_control_step
from .codec import Codec, Outgoing, Sender, mavlink
from .endpoint import Endpoint, check_exposure, local_bind_for, parse_endpoint
from .sockets import TcpStream, UdpLink, connect_tcp, listen_tcp
from .wait import wait_readable

__all__ = [
    "Codec",
    "Endpoint",
    "MavClient",
    "Outgoing",
    "Sender",
    "TcpStream",
    "UdpLink",
    "check_exposure",
    "connect_tcp",
    "expect",
    "is_control_step",
    "listen_tcp",
    "local_bind_for",
    "mavlink",
    "parse_endpoint",
    "wait_readable",
]
