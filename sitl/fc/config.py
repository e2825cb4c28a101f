"""What `octo fc` starts from: its flags (`FcConfig`), and the parameter store they set up."""

from __future__ import annotations

from dataclasses import dataclass, field

from firmware_model import Vehicle

from ..errors import SitlError
from ..link import Endpoint, mavlink
from .control.allocators import ALLOCATOR_IDS
from .estimation.params import EKF_TYPES
from .param_table import param_table, param_validator
from .params import ParamStore

__all__ = ["FcConfig", "FcConfigError", "startup_params"]


class FcConfigError(SitlError):
    """A startup value the FC refuses (an unknown parameter, or one out of range)."""

    exit_code = 2


@dataclass(frozen=True)
class FcConfig:
    """Everything `octo fc` takes from its flags."""

    vehicle: Vehicle
    sim: Endpoint
    outputs: tuple[Endpoint, ...]  # udpout: stream there, answer whoever replies
    inputs: tuple[Endpoint, ...] = ()  # udpin: listen, answer whoever sends
    system_id: int = 1
    component_id: int = mavlink.MAV_COMP_ID_AUTOPILOT1
    allocator: str | None = None  # initial CA_METHOD (None: the default)
    estimator: str | None = None  # initial EKF_TYPE name, "ekf" or "truth" (None: the default)
    params: tuple[tuple[str, float], ...] = ()  # other initial parameter values
    signing_key: bytes | None = field(default=None, repr=False)  # never printed


def startup_params(config: FcConfig) -> ParamStore:
    """The parameter table at its defaults, then the flags' allocator, estimator and
    `--param`s, each checked by the store as a PARAM_SET is."""
    params = ParamStore(param_table(config.vehicle), param_validator(config.vehicle))
    if config.allocator is not None:
        params.values["CA_METHOD"] = float(ALLOCATOR_IDS[config.allocator])
    initial = list(config.params)
    if config.estimator is not None:
        initial.append(("EKF_TYPE", float(EKF_TYPES[config.estimator])))
    for name, value in initial:
        reason = params.assign(name, value)
        if reason is not None:
            raise FcConfigError(f"--param {name}={value:g}: {reason}")
    return params
