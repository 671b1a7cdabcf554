"""Interval and comparison maths against known values (scipy is the reference, dev extra)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats as sps

from train import stats


@pytest.mark.parametrize("df", [1, 2, 3, 4.5, 9, 29, 200])
@pytest.mark.parametrize("p", [0.5, 0.6, 0.9, 0.975, 0.995, 0.025])
def test_t_quantile_matches_scipy(p: float, df: float) -> None:
    assert stats.student_t_quantile(p, df) == pytest.approx(sps.t.ppf(p, df), rel=1e-9, abs=1e-10)


@pytest.mark.parametrize("t", [-30.0, -2.0, -0.3, 0.0, 0.7, 2.262, 12.0])
@pytest.mark.parametrize("df", [1, 3, 9, 50])
def test_t_cdf_matches_scipy(t: float, df: float) -> None:
    assert stats.student_t_cdf(t, df) == pytest.approx(sps.t.cdf(t, df), abs=1e-12)


def test_t_quantile_textbook_values() -> None:
    # Printed t tables: t_{0.975, 9} = 2.262, t_{0.975, 1} = 12.706, t_{0.975, 30} = 2.042.
    assert stats.student_t_quantile(0.975, 9) == pytest.approx(2.262, abs=5e-4)
    assert stats.student_t_quantile(0.975, 1) == pytest.approx(12.706, abs=5e-4)
    assert stats.student_t_quantile(0.975, 30) == pytest.approx(2.042, abs=5e-4)


def test_wilson_known_values() -> None:
    # Wilson (1927) / Newcombe (1998) table: 81 of 263 -> [0.2553, 0.3662]; 0 of 10 -> [0, 0.2775].
    s = stats.wilson_interval(81, 263)
    assert s.mean == pytest.approx(81 / 263)
    assert (s.ci_low, s.ci_high) == pytest.approx((0.2553, 0.3662), abs=1e-4)
    z = stats.wilson_interval(0, 10)
    assert z.ci_low == 0.0
    assert z.ci_high == pytest.approx(0.2775, abs=1e-4)
    full = stats.wilson_interval(10, 10)
    assert full.ci_high == 1.0
    assert full.ci_low == pytest.approx(1 - 0.2775, abs=1e-4)


def test_wilson_matches_statsmodels_formula_at_other_levels() -> None:
    # Closed form recomputed independently, 90 % level.
    k, n, conf = 7, 20, 0.90
    z = sps.norm.ppf(0.95)
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    s = stats.wilson_interval(k, n, conf)
    assert (s.ci_low, s.ci_high) == pytest.approx((centre - half, centre + half), rel=1e-12)


def test_wilson_zero_trials_and_bad_input() -> None:
    s = stats.wilson_interval(0, 0)
    assert math.isnan(s.mean)
    assert (s.ci_low, s.ci_high) == (0.0, 1.0)
    assert s.to_json()["mean"] is None
    with pytest.raises(ValueError, match="successes <= trials"):
        stats.wilson_interval(3, 2)
    with pytest.raises(ValueError, match="confidence"):
        stats.wilson_interval(1, 2, confidence=1.5)


def test_t_interval_matches_scipy() -> None:
    x = np.array([2.0, 4.0, 4.0, 5.0, 7.0, 9.0, 1.0])
    s = stats.t_interval(x)
    lo, hi = sps.t.interval(0.95, x.size - 1, loc=x.mean(), scale=sps.sem(x))
    assert s.mean == pytest.approx(x.mean())
    assert (s.ci_low, s.ci_high) == pytest.approx((lo, hi), rel=1e-10)


def test_t_interval_edge_cases() -> None:
    one = stats.t_interval([3.0])
    assert one.mean == 3.0 and math.isnan(one.ci_low)
    assert one.to_json()["ci_low"] is None
    assert math.isnan(stats.t_interval([]).mean)
    flat = stats.t_interval([2.0, 2.0, 2.0])
    assert (flat.ci_low, flat.ci_high) == (2.0, 2.0)
    with pytest.raises(ValueError, match="finite"):
        stats.t_interval([1.0, math.nan])


def test_bootstrap_is_seeded_and_covers_the_mean() -> None:
    x = np.random.default_rng(0).normal(1.0, 2.0, size=200)
    a = stats.mean_interval(x, method="bootstrap", rng=np.random.default_rng(5))
    b = stats.mean_interval(x, method="bootstrap", rng=np.random.default_rng(5))
    assert a == b
    t = stats.mean_interval(x)
    # For n = 200 near-normal data the percentile bootstrap agrees with t to a few percent.
    assert a.ci_low == pytest.approx(t.ci_low, abs=0.1)
    assert a.ci_high == pytest.approx(t.ci_high, abs=0.1)
    with pytest.raises(ValueError, match="rng"):
        stats.mean_interval(x, method="bootstrap")
    with pytest.raises(ValueError, match="method"):
        stats.mean_interval(x, method="wald")  # type: ignore[arg-type]


def test_t_interval_coverage_is_nominal() -> None:
    rng = np.random.default_rng(1)
    samples = rng.exponential(1.0, size=(2000, 30))
    hits = 0
    for row in samples:
        s = stats.t_interval(row)
        hits += s.ci_low <= 1.0 <= s.ci_high
    # Skewed data, n = 30: coverage a little below 95 %, certainly above 90 %.
    assert 0.90 < hits / len(samples) < 0.97


def test_paired_difference_cancels_common_noise_and_gives_verdicts() -> None:
    rng = np.random.default_rng(2)
    common = rng.normal(0.0, 5.0, size=40)
    a = common + 1.0 + rng.normal(0.0, 0.1, size=40)
    b = common
    cmp = stats.paired_difference(a, b, metric="return", a="learned", b="heuristic")
    assert cmp.difference.mean == pytest.approx(1.0, abs=0.05)
    assert cmp.difference.ci_low > 0.9
    assert cmp.verdict == "learned better on return"
    # Unpaired, the same data would not separate: the pairing is what makes the verdict.
    ua, ub = stats.t_interval(a), stats.t_interval(b)
    assert ua.ci_low < ub.ci_high
    lower = stats.paired_difference(a, b, a="learned", b="heuristic", higher_is_better=False)
    assert lower.verdict == "heuristic better"
    same = stats.paired_difference(b + rng.normal(0, 0.1, 40), b, a="x", b="y")
    assert same.verdict is None
    j = cmp.to_json()
    assert j["verdict"] == "learned better on return"
    with pytest.raises(ValueError, match="equal lengths"):
        stats.paired_difference([1.0, 2.0], [1.0])


def test_paired_difference_matches_scipy_paired_t() -> None:
    a = np.array([3.0, 5.0, 2.0, 8.0, 6.0])
    b = np.array([2.5, 4.0, 2.5, 6.0, 5.0])
    d = a - b
    lo, hi = sps.t.interval(0.95, d.size - 1, loc=d.mean(), scale=sps.sem(d))
    cmp = stats.paired_difference(a, b)
    assert (cmp.difference.ci_low, cmp.difference.ci_high) == pytest.approx((lo, hi))


def test_paired_ratio_difference() -> None:
    rng = np.random.default_rng(3)
    n = 300
    att_a = rng.integers(1, 6, size=n)
    att_b = rng.integers(1, 6, size=n)
    comp_a = rng.binomial(att_a, 0.8)
    comp_b = rng.binomial(att_b, 0.4)
    cmp = stats.paired_ratio_difference(
        comp_a,
        att_a,
        comp_b,
        att_b,
        np.random.default_rng(0),
        metric="pass_success_rate",
        a="heuristic",
        b="random",
    )
    assert cmp.difference.mean == pytest.approx(
        comp_a.sum() / att_a.sum() - comp_b.sum() / att_b.sum()
    )
    assert cmp.difference.ci_low < cmp.difference.mean < cmp.difference.ci_high
    assert cmp.difference.ci_low > 0.3
    assert cmp.verdict == "heuristic better on pass_success_rate"
    again = stats.paired_ratio_difference(
        comp_a,
        att_a,
        comp_b,
        att_b,
        np.random.default_rng(0),
        metric="pass_success_rate",
        a="heuristic",
        b="random",
    )
    assert again == cmp
    none = stats.paired_ratio_difference([0], [0], [1], [2], np.random.default_rng(0))
    assert math.isnan(none.difference.mean) and none.verdict is None


def test_verdict_needs_finite_interval() -> None:
    nan = stats.Summary(1.0, math.nan, math.nan, 1, "t")
    assert stats.verdict(nan, "a", "b") is None
