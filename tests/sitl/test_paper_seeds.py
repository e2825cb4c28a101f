"""`octo paper`'s seed sweep: report.json's schema, rates on every claim, the same report
whatever the worker count, and the Wilson interval it rests on."""

from __future__ import annotations

import json
import math

import pytest

from sitl.runs.paper_claims import TABLE_2_COLUMNS
from sitl.runs.seed_stats import Rate, mean_std, wilson_interval

from .octo_cli import octo

COLUMNS = [name for _, names in TABLE_2_COLUMNS for name in names]


def _paper(tmp_path, name: str, *flags: str) -> dict:
    out = tmp_path / name
    done = octo("paper", "--seeds", "2", "--world", "ideal", "--out", str(out), *flags)
    assert done.returncode == 0, done.stderr[-2000:]
    assert (out / "report.md").read_text().startswith("# The paper's §6 over seeds")
    return json.loads((out / "report.json").read_text())


def test_wilson_interval_matches_the_textbook_values():
    assert wilson_interval(5, 10) == pytest.approx((0.2366, 0.7634), abs=1e-4)
    assert wilson_interval(0, 10) == pytest.approx((0.0, 0.2775), abs=1e-4)
    assert wilson_interval(10, 10) == pytest.approx((0.7225, 1.0), abs=1e-4)
    assert wilson_interval(20, 20)[0] > 0.8


def test_a_rate_is_decided_only_when_its_interval_leaves_one_half():
    assert Rate(20, 20).verdict is True
    assert Rate(0, 20).verdict is False
    assert Rate(2, 2).verdict is None  # two seeds cannot tell
    assert Rate(10, 20).verdict is None


def test_wilson_interval_holds_the_observed_rate_even_at_none_or_all():
    for n in range(1, 200):
        for successes in (0, n // 2, n):
            low, high = wilson_interval(successes, n)
            assert 0.0 <= low <= successes / n <= high <= 1.0, (successes, n)


def test_wilson_interval_refuses_impossible_counts():
    with pytest.raises(ValueError):
        wilson_interval(3, 2)


def test_mean_std_is_the_sample_deviation():
    mean, std = mean_std([1.0, 2.0, 3.0])
    assert mean == 2.0 and math.isclose(std, 1.0)
    assert mean_std([4.0]) == (4.0, 0.0)


@pytest.mark.processes
def test_report_json_carries_a_rate_on_every_claim_and_table_2(tmp_path):
    report = _paper(tmp_path, "fdmn", "--allocators", "fd,mn", "--fc-allocators", "fd")
    assert set(report) >= {"claims", "table2", "seeds", "wall_time_s"}
    assert report["seeds"] == [0, 1]
    assert report["claims"]
    for claim in report["claims"]:
        assert set(claim) == {"claim", "world", "reproduced", "rate", "evidence"}
        assert claim["world"] == "ideal" and claim["claim"].startswith("§6")
        assert claim["rate"]["paper"]["n"] == 2
        assert 0.0 <= claim["rate"]["paper"]["rate"] <= 1.0
        low, high = claim["rate"]["paper"]["wilson95"]
        assert 0.0 <= low <= claim["rate"]["paper"]["rate"] <= high <= 1.0
    fd_only = [c for c in report["claims"] if c["claim"].startswith("§6.1: FD diverges")]
    assert set(fd_only[0]["rate"]) == {"paper", "fc"}  # FD flew both controls
    assert set(report["table2"]["ideal"]) == {"fd", "mn"}
    for columns in report["table2"]["ideal"].values():
        assert list(columns) == COLUMNS
        assert all(set(stat) == {"mean", "std"} for stat in columns.values())
    assert set(report["table2_fc_defaults"]["ideal"]) == {"fd"}
    fallback = report["mn_fallback"]["ideal"]
    assert set(fallback) == {"paper"}  # MN flew under the paper's control only
    for stat in fallback["paper"].values():
        assert stat["flights"] == 2 and 0 <= stat["flights_fired"] <= 2
        assert 0.0 <= stat["mean_frac"] <= stat["max_frac"] <= 1.0


@pytest.mark.processes
def test_the_report_does_not_depend_on_the_worker_count(tmp_path):
    flags = ("--allocators", "fd", "--fc-allocators", "")
    one = _paper(tmp_path, "one", *flags, "--workers", "1")
    two = _paper(tmp_path, "two", *flags, "--workers", "2")
    one.pop("wall_time_s"), two.pop("wall_time_s")
    assert one == two
