import dataclasses

import pytest

from firmware_model import EstimatorParams
from firmware_model.estimator import ESTIMATOR_PARAMETERS, EstimatorParameterError


def test_every_field_has_one_ekf2_name_and_its_default_is_in_range() -> None:
    fields = [f.name for f in dataclasses.fields(EstimatorParams)]
    assert sorted(spec.field for spec in ESTIMATOR_PARAMETERS.values()) == sorted(fields)
    defaults = EstimatorParams()
    for name, spec in ESTIMATOR_PARAMETERS.items():
        assert name.startswith("EKF2_") and len(name) <= 16  # a MAVLink parameter id
        assert spec.min_value <= getattr(defaults, spec.field) <= spec.max_value
        assert spec.description


def test_ekf2_defaults() -> None:
    p = EstimatorParams()
    assert (p.gyro_noise_rps, p.accel_noise_mps2) == (0.015, 0.35)
    assert (p.gyro_bias_noise_rps2, p.accel_bias_noise_mps3) == (1e-3, 3e-3)
    assert (p.gps_pos_noise_m, p.gps_vel_noise_mps, p.baro_noise_m) == (0.5, 0.3, 3.5)
    assert (p.mag_noise_gauss, p.gps_delay_ms, p.predict_period_us) == (0.05, 110.0, 10000.0)
    assert (p.gps_pos_gate_sd, p.gps_vel_gate_sd, p.baro_gate_sd, p.mag_gate_sd) == (5, 5, 5, 3)
    assert p.mag_declination_deg == pytest.approx(3.97, abs=0.01)


def test_with_values_takes_ekf2_names_and_checks_ranges() -> None:
    rtk = EstimatorParams().with_values({"EKF2_GPS_P_NOISE": 0.01, "EKF2_GPS_V_NOISE": 0.05})
    assert (rtk.gps_pos_noise_m, rtk.gps_vel_noise_mps) == (0.01, 0.05)
    assert rtk.baro_noise_m == EstimatorParams().baro_noise_m
    with pytest.raises(EstimatorParameterError, match="EKF2_NOPE"):
        EstimatorParams().with_values({"EKF2_NOPE": 1.0})
    with pytest.raises(EstimatorParameterError, match="EKF2_MAG_GATE"):
        EstimatorParams().with_values({"EKF2_MAG_GATE": 0.0})
