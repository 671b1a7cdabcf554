"""The interception rater's small-batch code paths equal the general ones (same values)."""

from __future__ import annotations

import numpy as np
import pytest

import heuristics.rating.interception as itc
from heuristics.rating import InterceptionConfig


def _bots(rng: np.random.Generator, k: int) -> itc.InterceptionBots:
    return itc.InterceptionBots.build(
        rng.uniform(-4.0, 4.0, (k, 2)),
        rng.uniform(-2.5, 2.5, (k, 2)),
        rng.random(k) < 0.3,
        np.arange(k),
        np.full(k, 2.5),
        np.full(k, 3.0),
        np.zeros(k, bool),
        InterceptionConfig(),
    )


def test_fast_radius_on_gathered_rows_equals_fast_radius() -> None:
    rng = np.random.default_rng(3)
    bots = _bots(rng, 9)
    rows = rng.integers(0, 9, 40)
    th = rng.uniform(0.0, 1.5, 40)
    q = np.take(bots.table_t, rows, axis=1)
    expected = itc._fast_radius(bots.table, rows, th)
    assert np.any(expected > 0)
    np.testing.assert_array_equal(itc._fast_radius_rows(q, th), expected)


@pytest.mark.parametrize("shape", [(5, 7), (3, 1), (4, 30), (0, 4)])
def test_count_reached_broadcast_equals_the_segment_loop(
    shape: tuple[int, ...], monkeypatch: pytest.MonkeyPatch
) -> None:
    rng = np.random.default_rng(4)
    n, m = shape[0], 6
    starts = np.sort(rng.uniform(0.0, 2.0, (n, m)), axis=1)
    starts[:, 0] = 0.0
    starts[: n // 2, 4:] = np.inf  # unused segments
    x = rng.uniform(-0.5, 2.5, shape)
    x.flat[:2] = starts.flat[1:3] if n else x.flat[:2]  # ties count as reached
    small = itc._count_reached(x, starts)
    monkeypatch.setattr(itc, "_COUNT_BROADCAST_MAX", -1)
    loop = itc._count_reached(x, starts)
    assert small.dtype == loop.dtype == np.int64
    assert small.shape == x.shape
    np.testing.assert_array_equal(small, loop)
    if x.size:
        assert 0 < loop.max() <= m - 1


def test_angle_range_clip_and_relative_equal_numpy_and_geometry() -> None:
    from heuristics.geometry import relative as geometry_relative
    from heuristics.rating import angle_range as ar

    rng = np.random.default_rng(5)
    x = rng.uniform(-2.0, 2.0, (7, 5))
    x[0, 0] = np.nan
    np.testing.assert_array_equal(ar._clip(x, -0.5, 0.75), np.clip(x, -0.5, 0.75))
    for start, end in ((0.0, 0.5), (1.2, 0.3), (-1.0, 1.5)):
        np.testing.assert_array_equal(ar.relative(x, start, end), geometry_relative(x, start, end))


def test_uncovered_ranges_with_no_relevant_circle() -> None:
    from heuristics.rating import angle_range as ar

    origins = np.array([[1.0, 0.5], [2.0, -1.0]])
    post_a, post_b = np.array([4.5, 0.5]), np.array([4.5, -0.5])
    far = np.full((2, 3, 2), -4.0)
    u = ar.uncovered_ranges(
        origins, post_a, post_b, far, np.full((2, 3), 0.1), np.ones((2, 3), bool)
    )
    # nothing covers the goal: one range, the whole goal, per origin
    assert u.valid.sum(axis=1).tolist() == [1, 1]
    np.testing.assert_allclose(u.width[u.valid], u.full_width)
