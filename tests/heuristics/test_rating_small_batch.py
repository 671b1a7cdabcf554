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


@pytest.mark.parametrize(
    ("key", "value", "col"),
    [
        ("source", np.nan, 0),
        ("target", np.inf, 1),
        ("kick_vel", -np.inf, 2),
        ("kick_speed", np.nan, None),
        ("kick_speed", -1.0, None),
        ("duration", np.inf, None),
        ("duration", -0.5, None),
        ("receiving_speed", np.nan, None),
        ("preparation_time", np.nan, None),
        ("preparation_time", -0.1, None),
        ("shooter", -1, None),
        ("receiver", 99, None),
    ],
)
def test_rate_all_names_the_bad_field_of_a_batch(key: str, value: float, col: int | None) -> None:
    import dataclasses

    from heuristics.rating import RatingContext
    from heuristics.rating.registry import rate_all
    from tests.heuristics.test_rating_support import random_passes

    world, batch = random_passes(np.random.default_rng(6), 6)
    ctx = RatingContext.build(world)
    rate_all(batch, ctx)  # the unmodified batch is fine
    arr = np.array(getattr(batch, key))
    # the last pass, so that a NaN is not the first value any reduction sees
    if col is None:
        arr[-1] = value
    else:
        arr[-1, col] = value
    bad = dataclasses.replace(batch, **{key: arr})
    with pytest.raises(ValueError, match=f"batch.{key}"):
        rate_all(bad, ctx)
