"""The tracker's per-frame float helpers give the values of the numpy expressions they replace
(issue 12: the per-frame update reads the observed snapshot without small-array numpy)."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics.tracking import _first_argmax, _nearest


@pytest.mark.parametrize("seed", range(20))
def test_nearest_is_the_argmin_and_min_of_the_row_norms(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 12))
    points = rng.uniform(-6.0, 6.0, (n, 2))
    if seed % 4 == 0 and n > 2:
        points[2] = points[0]  # equal distances: the first row wins, as np.argmin
    x, y = (float(v) for v in rng.uniform(-6.0, 6.0, 2))
    d = np.linalg.norm(points - np.array([x, y]), axis=1)
    i, dist = _nearest(points, x, y)
    assert i == int(np.argmin(d))
    assert dist == float(d.min())  # the same bits, not only close
    exclude = int(rng.integers(0, n))
    d_ex = d.copy()
    d_ex[exclude] = np.inf
    i_ex, dist_ex = _nearest(points, x, y, exclude=exclude)
    if n == 1:
        assert (i_ex, dist_ex) == (-1, np.inf)
    else:
        assert i_ex == int(np.argmin(d_ex))
        assert dist_ex == float(d_ex.min())


def test_nearest_of_no_points_is_none_at_infinity() -> None:
    assert _nearest(np.zeros((0, 2)), 1.0, 2.0) == (-1, np.inf)


@pytest.mark.parametrize(
    "values", [[0.3], [0.1, 0.5, 0.5, 0.2], [1.0, 1.0], [-1.0, -0.5, -0.5], [0.0, 0.9, 0.95]]
)
def test_first_argmax_is_numpys_argmax(values: list[float]) -> None:
    assert _first_argmax(values) == int(np.argmax(values))


@pytest.mark.parametrize("seed", range(5))
def test_our_kickers_are_world_kicker_pos(seed: int) -> None:
    from heuristics.geometry import Field
    from heuristics.scenes import random_world
    from heuristics.tracking import PassTracker

    world = random_world(np.random.default_rng(seed), Field.div_b(), 6, 6)
    tracker = PassTracker(world.field)
    expected = [tuple(row) for row in world.kicker_pos(ours=True).tolist()]
    assert tracker._our_kickers(world) == expected  # the same bits
    assert tracker._our_kickers(world) is tracker._our_kickers(world)  # once per world
