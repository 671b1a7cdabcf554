"""Confidence intervals and paired comparisons for agent evaluation.

Everything here is plain numpy and the standard library (no scipy at run time), so the evaluation
script runs with only the ``train`` extra installed. All intervals are two-sided at level
``confidence`` (default 0.95).

* :func:`wilson_interval`: a binomial proportion (pass success rate, ball-out rate). Wilson rather
  than the normal ("Wald") interval because pass counts are small and rates near 0 or 1 are
  common; Wald collapses to a zero-width interval there.
* :func:`mean_interval`: a per-episode mean, Student-t (default) or percentile bootstrap drawn
  from a ``numpy.random.Generator`` you pass in.
* :func:`paired_difference`: agent A minus agent B on the *same* seeds (common random numbers), so
  the episode-to-episode variation of the scenario cancels; a verdict is given only when the
  interval excludes zero.
* :func:`paired_ratio_difference`: the same for a ratio of sums (completed / attempted passes),
  by a paired bootstrap over episodes.

Undefined quantities (a rate with zero trials, an interval from a single episode) are ``nan``;
:meth:`Summary.to_json` turns them into ``null`` so the JSON stays standard.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from statistics import NormalDist
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "PairedComparison",
    "Summary",
    "bootstrap_mean_interval",
    "mean_interval",
    "normal_quantile",
    "paired_difference",
    "paired_ratio_difference",
    "student_t_cdf",
    "student_t_quantile",
    "t_interval",
    "verdict",
    "wilson_interval",
]


def _check_confidence(confidence: float) -> None:
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")


def _finite_or_none(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


@dataclass(frozen=True)
class Summary:
    """A point estimate with its confidence interval.

    ``n`` is the sample size the interval is based on (episodes, or trials for a proportion).
    """

    mean: float
    ci_low: float
    ci_high: float
    n: int
    method: str

    def to_json(self) -> dict[str, float | int | str | None]:
        """The contract form ``{"mean", "ci_low", "ci_high"}`` plus ``n`` and ``method``."""
        return {
            "mean": _finite_or_none(self.mean),
            "ci_low": _finite_or_none(self.ci_low),
            "ci_high": _finite_or_none(self.ci_high),
            "n": self.n,
            "method": self.method,
        }


# --------------------------------------------------------------------------------------------
# Distributions
# --------------------------------------------------------------------------------------------


def normal_quantile(p: float) -> float:
    """Standard normal quantile (inverse CDF) at probability ``p`` in (0, 1)."""
    return NormalDist().inv_cdf(p)


def _betacf(a: float, b: float, x: float) -> float:
    """Continued fraction of the regularised incomplete beta function (modified Lentz)."""
    tiny = 1e-300
    qab, qap, qam = a + b, a + 1.0, a - 1.0
    c, d = 1.0, 1.0 - qab * x / qap
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 400):
        m2 = 2 * m
        aa = m * (b - m) * x / ((qam + m2) * (a + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        h *= d * c
        aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2))
        d = 1.0 + aa * d
        d = 1.0 / (d if abs(d) > tiny else tiny)
        c = 1.0 + aa / c
        c = c if abs(c) > tiny else tiny
        delta = d * c
        h *= delta
        if abs(delta - 1.0) < 1e-15:
            break
    return h


def _regularized_beta(a: float, b: float, x: float) -> float:
    """I_x(a, b) for a, b > 0 and x in [0, 1]."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    log_front = (
        math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b) + a * math.log(x) + b * math.log1p(-x)
    )
    front = math.exp(log_front)
    # The continued fraction converges fast for x < (a + 1) / (a + b + 2); use the symmetry
    # I_x(a, b) = 1 - I_{1-x}(b, a) on the other side.
    if x < (a + 1.0) / (a + b + 2.0):
        return front * _betacf(a, b, x) / a
    return 1.0 - front * _betacf(b, a, 1.0 - x) / b


def student_t_cdf(t: float, df: float) -> float:
    """CDF of Student's t distribution with ``df > 0`` degrees of freedom."""
    if df <= 0:
        raise ValueError(f"df must be > 0, got {df!r}")
    x = df / (df + t * t)
    tail = 0.5 * _regularized_beta(0.5 * df, 0.5, x)
    return 1.0 - tail if t > 0 else tail


def student_t_quantile(p: float, df: float) -> float:
    """Quantile of Student's t distribution (``p`` in (0, 1), ``df > 0``), to ~1e-12.

    Bisection on :func:`student_t_cdf`, bracketed by a bound that grows until it holds the
    quantile; robust for the small ``df`` of short evaluations (df = 1 is the Cauchy).
    """
    if not 0.0 < p < 1.0:
        raise ValueError(f"p must be in (0, 1), got {p!r}")
    if df <= 0:
        raise ValueError(f"df must be > 0, got {df!r}")
    if p == 0.5:
        return 0.0
    if p < 0.5:
        return -student_t_quantile(1.0 - p, df)
    lo, hi = 0.0, max(1.0, 2.0 * normal_quantile(p))
    while student_t_cdf(hi, df) < p:
        lo, hi = hi, 2.0 * hi
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if student_t_cdf(mid, df) < p:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-13 * max(1.0, hi):
            break
    return 0.5 * (lo + hi)


# --------------------------------------------------------------------------------------------
# One-sample intervals
# --------------------------------------------------------------------------------------------


def wilson_interval(successes: int, trials: int, confidence: float = 0.95) -> Summary:
    """Wilson score interval for a binomial proportion ``successes / trials``.

    With ``trials == 0`` the rate is undefined: mean ``nan``, interval ``[0, 1]`` (nothing is
    known). Assumes independent trials; passes within an episode are not quite that, so treat
    the interval as slightly optimistic.
    """
    _check_confidence(confidence)
    if trials < 0 or successes < 0 or successes > trials:
        raise ValueError(
            f"need 0 <= successes <= trials, got successes={successes!r}, trials={trials!r}"
        )
    if trials == 0:
        return Summary(math.nan, 0.0, 1.0, 0, "wilson")
    z = normal_quantile(0.5 + 0.5 * confidence)
    n = float(trials)
    p = successes / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2.0 * n)) / denom
    half = z * math.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denom
    # At k = 0 (k = n) the lower (upper) bound is exactly 0 (1); set it so rounding cannot leak.
    low = 0.0 if successes == 0 else max(0.0, centre - half)
    high = 1.0 if successes == trials else min(1.0, centre + half)
    return Summary(p, low, high, trials, "wilson")


def _as_1d(values: ArrayLike, name: str) -> NDArray[np.float64]:
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite")
    return arr


def t_interval(values: ArrayLike, confidence: float = 0.95) -> Summary:
    """Student-t interval for the mean of ``values`` (shape ``(n,)``).

    ``n == 0``: everything ``nan``; ``n == 1``: the mean with a ``nan`` interval (no spread is
    known); zero sample variance: a zero-width interval at the mean.
    """
    _check_confidence(confidence)
    x = _as_1d(values, "values")
    n = x.size
    if n == 0:
        return Summary(math.nan, math.nan, math.nan, 0, "t")
    mean = float(x.mean())
    if n == 1:
        return Summary(mean, math.nan, math.nan, 1, "t")
    sem = float(x.std(ddof=1)) / math.sqrt(n)
    half = student_t_quantile(0.5 + 0.5 * confidence, n - 1) * sem
    return Summary(mean, mean - half, mean + half, n, "t")


def bootstrap_mean_interval(
    values: ArrayLike,
    rng: np.random.Generator,
    confidence: float = 0.95,
    n_resamples: int = 10_000,
) -> Summary:
    """Percentile-bootstrap interval for the mean of ``values`` (shape ``(n,)``).

    Resamples are drawn from ``rng``, so the interval is reproducible for a seeded generator.
    """
    _check_confidence(confidence)
    if n_resamples < 1:
        raise ValueError(f"n_resamples must be >= 1, got {n_resamples!r}")
    x = _as_1d(values, "values")
    n = x.size
    if n == 0:
        return Summary(math.nan, math.nan, math.nan, 0, "bootstrap")
    idx = rng.integers(0, n, size=(n_resamples, n))
    means = x[idx].mean(axis=1)
    alpha = 1.0 - confidence
    lo, hi = np.quantile(means, [0.5 * alpha, 1.0 - 0.5 * alpha])
    return Summary(float(x.mean()), float(lo), float(hi), n, "bootstrap")


def mean_interval(
    values: ArrayLike,
    confidence: float = 0.95,
    method: Literal["t", "bootstrap"] = "t",
    rng: np.random.Generator | None = None,
    n_resamples: int = 10_000,
) -> Summary:
    """Interval for the mean of per-episode ``values``; ``"bootstrap"`` draws from ``rng``."""
    if method == "t":
        return t_interval(values, confidence)
    if method == "bootstrap":
        if rng is None:
            raise ValueError("method='bootstrap' needs rng (a numpy.random.Generator)")
        return bootstrap_mean_interval(values, rng, confidence, n_resamples)
    raise ValueError(f"method must be 't' or 'bootstrap', got {method!r}")


# --------------------------------------------------------------------------------------------
# Paired comparisons (common random numbers)
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class PairedComparison:
    """``a - b`` on identical seeds, with its interval and a verdict.

    ``verdict`` is ``None`` when the interval contains zero (no evidence either way); otherwise it
    names the better agent given ``higher_is_better``.
    """

    metric: str
    a: str
    b: str
    difference: Summary
    higher_is_better: bool
    verdict: str | None

    def to_json(self) -> dict[str, object]:
        return {
            "metric": self.metric,
            "a": self.a,
            "b": self.b,
            "difference": self.difference.to_json(),
            "higher_is_better": self.higher_is_better,
            "verdict": self.verdict,
        }


def verdict(
    difference: Summary, a: str, b: str, higher_is_better: bool = True, metric: str = ""
) -> str | None:
    """``"<a> better"``/``"<b> better"`` only when the interval of ``a - b`` excludes zero."""
    lo, hi = difference.ci_low, difference.ci_high
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return None
    if lo > 0.0:
        better = a if higher_is_better else b
    elif hi < 0.0:
        better = b if higher_is_better else a
    else:
        return None
    what = f" on {metric}" if metric else ""
    return f"{better} better{what}"


def paired_difference(
    a_values: ArrayLike,
    b_values: ArrayLike,
    *,
    metric: str = "",
    a: str = "a",
    b: str = "b",
    higher_is_better: bool = True,
    confidence: float = 0.95,
) -> PairedComparison:
    """Paired-t interval of ``mean(a_values - b_values)``; both shape ``(n,)``, same seed order."""
    x = _as_1d(a_values, "a_values")
    y = _as_1d(b_values, "b_values")
    if x.shape != y.shape:
        raise ValueError(
            f"paired samples need equal lengths (same seeds), got {x.size} and {y.size}"
        )
    diff = t_interval(x - y, confidence)
    diff = Summary(diff.mean, diff.ci_low, diff.ci_high, diff.n, "paired-t")
    return PairedComparison(
        metric, a, b, diff, higher_is_better, verdict(diff, a, b, higher_is_better, metric)
    )


def paired_ratio_difference(
    a_num: ArrayLike,
    a_den: ArrayLike,
    b_num: ArrayLike,
    b_den: ArrayLike,
    rng: np.random.Generator,
    *,
    metric: str = "",
    a: str = "a",
    b: str = "b",
    higher_is_better: bool = True,
    confidence: float = 0.95,
    n_resamples: int = 10_000,
) -> PairedComparison:
    """Difference of ratios of sums, ``sum(a_num)/sum(a_den) - sum(b_num)/sum(b_den)``.

    Per-episode counts, shape ``(n,)`` each, in the same seed order. The interval is a paired
    percentile bootstrap: episodes are resampled jointly for both agents, which keeps the
    common-random-number pairing. Resamples where either denominator sums to zero are dropped;
    if either agent has no trials at all the difference is ``nan``.
    """
    _check_confidence(confidence)
    arrays = [_as_1d(v, n) for v, n in ((a_num, "a_num"), (a_den, "a_den"), (b_num, "b_num"))]
    arrays.append(_as_1d(b_den, "b_den"))
    n = arrays[0].size
    if any(arr.size != n for arr in arrays):
        raise ValueError("paired ratio samples need equal lengths (same seeds)")
    an, ad, bn, bd = arrays
    if n == 0 or ad.sum() == 0 or bd.sum() == 0:
        diff = Summary(math.nan, math.nan, math.nan, n, "paired-bootstrap")
        return PairedComparison(metric, a, b, diff, higher_is_better, None)
    point = float(an.sum() / ad.sum() - bn.sum() / bd.sum())
    idx = rng.integers(0, n, size=(n_resamples, n))
    sad, sbd = ad[idx].sum(axis=1), bd[idx].sum(axis=1)
    ok = (sad > 0) & (sbd > 0)
    boot = an[idx].sum(axis=1)[ok] / sad[ok] - bn[idx].sum(axis=1)[ok] / sbd[ok]
    alpha = 1.0 - confidence
    lo, hi = np.quantile(boot, [0.5 * alpha, 1.0 - 0.5 * alpha])
    diff = Summary(point, float(lo), float(hi), n, "paired-bootstrap")
    return PairedComparison(
        metric, a, b, diff, higher_is_better, verdict(diff, a, b, higher_is_better, metric)
    )
