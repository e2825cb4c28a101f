"""The FC's own state estimate: the estimator on the simulator link's sensors, its
parameters from the FC's, when it is ready to fly, and its health told to the ground."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol

from firmware_model import Estimator, EstimatorParams, EstimatorStatus, Vehicle, VehicleEstimate
from firmware_model.estimator.params import ESTIMATOR_PARAMETERS

from ...geo import GeoOrigin
from ..params import ParamStore
from ..topics.reporter import SEV_INFO, SEV_WARNING, Reporter
from .params import EKF_TYPES
from .sensing import SensorDecoder

__all__ = ["AidingState", "FcEstimation", "Readiness", "estimator_params"]

_FRESH_GPS_S = 0.5  # GPS fused this recently counts as unbroken aiding (GPS comes at 5-10 Hz)
_REJECTIONS = ("imu", "unit", "mag", "baro", "gps")


def estimator_params(values: Mapping[str, float]) -> EstimatorParams:
    """The estimator's parameters from parameter values by name (others are ignored)."""
    return EstimatorParams().with_values(
        {name: values[name] for name in ESTIMATOR_PARAMETERS if name in values}
    )


class AidingState(Protocol):
    """What readiness reads: an EstimatorStatus, or the Estimator itself (cheaper, per frame)."""

    @property
    def aligned(self) -> bool: ...

    @property
    def gps_fusion_age_s(self) -> float: ...


class Readiness:
    """Ready to fly once aligned with GPS fused, unbroken, for `required_s` (EKF2_REQ_GPS_H,
    as PX4's preflight check); an outage starts the count again."""

    def __init__(self, required_s: float) -> None:
        self.required_s = required_s
        self._aided_since_s: float | None = None

    def update(self, time_s: float, state: AidingState) -> bool:
        """Whether the estimate is fit to fly on at `time_s`."""
        aided = state.aligned and state.gps_fusion_age_s <= _FRESH_GPS_S
        if not aided:
            self._aided_since_s = None
            return False
        if self._aided_since_s is None:
            self._aided_since_s = time_s
        return time_s - self._aided_since_s >= self.required_s


class FcEstimation:
    """The estimator of EKF_TYPE ekf, rebuilt when its parameters change (only while
    disarmed: the FC refuses them in flight) and at every new simulator run."""

    def __init__(
        self, vehicle: Vehicle, params: ParamStore, reporter: Reporter, origin: GeoOrigin
    ) -> None:
        self.vehicle = vehicle
        self.params = params
        self.report = reporter
        self.origin = origin
        self.decoder = SensorDecoder(origin)
        self.ready = False
        self._estimator: Estimator | None = None
        self._built_with: EstimatorParams | None = None
        self._generation = -1
        self._readiness = Readiness(params["EKF2_REQ_GPS_H"])
        self._told: EstimatorStatus | None = None

    @property
    def active(self) -> bool:
        """EKF_TYPE asks for the FC's own estimator."""
        return self.params["EKF_TYPE"] == EKF_TYPES["ekf"]

    @property
    def status(self) -> EstimatorStatus | None:
        """The estimator's health (None before its first frame)."""
        return None if self._estimator is None else self._estimator.status

    def reset(self) -> None:
        """A new run: no sample, no state of the previous one."""
        self.decoder.reset()
        self._estimator = None
        self._told = None
        self.ready = False

    def update(self, sensor: Any) -> VehicleEstimate | None:
        """The estimate after the frame a HIL_SENSOR closes (None: its frame is incomplete),
        and whether it is `ready`; `tell_changes` then tells the ground what changed."""
        frame = self.decoder.frame(sensor)
        if frame is None:
            return None
        estimator = self._current()
        estimate = estimator.update(frame)
        self.ready = self._readiness.update(frame.time_s, estimator)  # not its whole status
        return estimate

    def tell_changes(self) -> None:
        """STATUSTEXT on what changed since the last call (the FC calls it after its reply: the
        status it compares is built for it)."""
        if self._estimator is not None:
            self._tell(self._estimator.status)

    def _current(self) -> Estimator:
        """The estimator, rebuilt (and aligned again) if its parameters changed since it was;
        the readiness count starts again with it, or when EKF2_REQ_GPS_H changes."""
        if self._estimator is None or self.params.generation != self._generation:
            self._generation = self.params.generation
            wanted = estimator_params(self.params.values)
            required_s = self.params["EKF2_REQ_GPS_H"]
            if self._estimator is None or wanted != self._built_with:
                self._estimator = Estimator(wanted, self.vehicle)
                self._built_with = wanted
                self._told = None
                self._readiness = Readiness(required_s)
            elif required_s != self._readiness.required_s:
                self._readiness = Readiness(required_s)
        return self._estimator

    def _tell(self, status: EstimatorStatus) -> None:
        """STATUSTEXT on the changes a pilot must know of: GPS lost and regained, a reset to
        GPS, the first faulty sample of each sensor (the rest are counted in the status)."""
        told, self._told = self._told, status
        if told is None:
            return
        if status.dead_reckoning and not told.dead_reckoning:
            self.report.say(SEV_WARNING, "Estimator: GPS lost, dead reckoning on the IMU")
        if told.dead_reckoning and not status.dead_reckoning:
            self.report.say(SEV_INFO, "Estimator: GPS aiding resumed")
        if status.gps_reset_count > told.gps_reset_count:
            self.report.say(SEV_WARNING, "Estimator: position and velocity reset to GPS")
        for sensor in _REJECTIONS:
            count = getattr(status, f"{sensor}_rejected_count")
            if count and not getattr(told, f"{sensor}_rejected_count"):
                self.report.say(
                    SEV_WARNING, f"Estimator: rejected a faulty {sensor} sample (more are counted)"
                )
