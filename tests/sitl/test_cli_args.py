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
