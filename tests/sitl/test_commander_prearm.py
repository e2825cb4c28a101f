"""The commander's pre-arm checks, re-run at every arming request."""

from __future__ import annotations

from sitl.fc.commander.commander import Commander
from sitl.fc.param_table import param_table
from sitl.fc.params import ParamStore

from .commander_helpers import HOME, Said, level_at


def test_arming_waits_again_for_an_estimator_that_is_not_fit_to_fly(vehicle):
    said = Said()
    cmd = Commander(vehicle, ParamStore(param_table(vehicle), lambda spec, v: None), said)
    cmd.home_found(HOME)  # home stays set once found: readiness is checked apart, every frame
    cmd.on_estimate(0.0, level_at(0.0))
    cmd.estimator_fit(False)  # rebuilt on new EKF2_* values, or GPS lost on the ground
    assert cmd.arm() == "estimator not ready (needs EKF2_REQ_GPS_H s of unbroken GPS aiding)"
    cmd.estimator_fit(True)
    assert cmd.arm() is None and cmd.armed
