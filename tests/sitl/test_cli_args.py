"""`octo`'s shared flags: a value argparse refuses is one line naming the command's help."""

from __future__ import annotations

import pytest

from sitl import cli


@pytest.mark.parametrize(
    ("argv", "words", "command"),
    [
        (["scenario", "loop"], "argument NAME: invalid choice: 'loop'", "scenario"),
        (["bench"], "the following arguments are required: BENCH", "bench"),
        (["physics", "--seed", "1.5"], "--seed: must be a whole number >= 0, got '1.5'", "physics"),
        (["physics", "--start", "1,2,nan"], "--start: must be three numbers N,E,D", "physics"),
        (["fc", "--udp-in", "nohost"], "--udp-in: endpoint 'udpin:nohost' must look", "fc"),
        (["bench", "recorder", "--live", "0"], "--live: must be a number > 0", "bench recorder"),
        (["scenario", "hover", "--world", "mars"], "--world: ", "scenario"),
        (["fc", "--param", "EKF2_GPS_P_NOISE"], "--param: must be NAME=VALUE", "fc"),
        (["fc", "--param", "EKF_TYPE=x"], "--param: must be NAME=VALUE with a number", "fc"),
        (["fc", "--estimator", "kalman"], "--estimator: invalid choice: 'kalman'", "fc"),
        (["physics", "--gps-outage", "10"], "--gps-outage: must be START,LENGTH", "physics"),
        (["physics", "--gps-outage", "10,0"], "--gps-outage: must be START,LENGTH", "physics"),
        (["physics", "--gps-outage=-1,5"], "--gps-outage: must be START,LENGTH", "physics"),
        (["physics", "--gps-outage", "nan,5"], "--gps-outage: must be START,LENGTH", "physics"),
    ],
)
def test_refused_values_are_one_line_pointing_at_help(
    argv: list[str], words: str, command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        cli.main(argv)
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("octo: error: ") and words in err
    assert err.endswith(f" (see octo {command} --help)\n")


@pytest.mark.parametrize(
    ("param", "words"),
    [
        ("NO_SUCH_PARAM=1", "--param NO_SUCH_PARAM=1: unknown parameter NO_SUCH_PARAM"),
        ("EKF2_GPS_P_NOISE=0", "--param EKF2_GPS_P_NOISE=0: EKF2_GPS_P_NOISE=0 outside"),
        ("EKF_TYPE=2", "--param EKF_TYPE=2: EKF_TYPE must be 1 (ekf) or 10 (truth)"),
        ("EKF_TYPE=1.5", "--param EKF_TYPE=1.5: EKF_TYPE is an integer, not 1.5"),
    ],
)
def test_a_refused_startup_parameter_is_one_line(
    param: str, words: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert cli.main(["fc", "--param", param, "--duration", "0.1"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("octo: error: ") and words in err
