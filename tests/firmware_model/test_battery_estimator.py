"""PX4's battery estimate: load compensation, coulomb counting, the warning thresholds."""

from __future__ import annotations

import pytest

from firmware_model.battery import (
    BatteryConfig,
    BatteryEstimator,
    BatteryWarning,
    warning_for,
)

_CONFIG = BatteryConfig(6, 3.6, 4.05, 16000.0, 0.005)


def test_voltage_soc_compensates_the_sag_under_load():
    est = BatteryEstimator(_CONFIG)
    rested = est.voltage_soc(6 * 3.825, 0.0)
    assert rested == pytest.approx(0.5)
    # 40 A through 5 mOhm per cell sags each cell 0.2 V: compensated, the same 50 %.
    assert est.voltage_soc(6 * (3.825 - 0.2), 40.0) == pytest.approx(0.5)
    assert est.voltage_soc(6 * 5.0, 0.0) == 1.0 and est.voltage_soc(6 * 3.0, 0.0) == 0.0


def test_coulomb_counting_takes_the_drawn_charge_off():
    est = BatteryEstimator(_CONFIG)
    est.update(6 * 4.05, 0.0, 0.0)  # full
    for _ in range(600):
        last = est.update(6 * 4.05, 40.0, 0.1)  # 60 s at 40 A = 666.7 mAh
    assert last.discharged_mah == pytest.approx(666.67, rel=1e-3)
    assert last.remaining_frac == pytest.approx(1.0 - 666.67 / 16000.0, abs=1e-3)
    assert last.consumed_j == pytest.approx(6 * 4.05 * 40.0 * 60.0)
    assert last.time_remaining_s == pytest.approx(
        last.remaining_frac * 16.0 / last.current_a * 3600.0
    )


def test_unknown_capacity_uses_the_voltage_alone():
    est = BatteryEstimator(BatteryConfig(6, 3.6, 4.05, -1.0, 0.0))
    est.update(6 * 3.825, 0.0, 0.0)
    assert est.update(6 * 3.825, 10.0, 1.0).remaining_frac == pytest.approx(0.5, abs=0.01)


@pytest.mark.parametrize(
    ("soc", "level"),
    [
        (0.16, BatteryWarning.NONE),
        (0.149, BatteryWarning.LOW),
        (0.069, BatteryWarning.CRITICAL),
        (0.049, BatteryWarning.EMERGENCY),
    ],
)
def test_px4_thresholds(soc, level):
    assert warning_for(soc, 0.15, 0.07, 0.05) is level
