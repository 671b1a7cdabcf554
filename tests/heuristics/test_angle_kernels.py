"""The compiled goal-kick kernels against their numpy reference formulation.

``tests/heuristics/_angle_reference.py`` holds the numpy code the kernels replaced; on random
inputs (edge cases included) both must agree to rounding, with the same padded layout.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from heuristics.geometry import Field
from heuristics.passes import PassBatch
from heuristics.rating import RatingConfig, RatingContext
from heuristics.rating import angle_range as ar
from heuristics.rating.angle_range import AngleRangeConfig, UncoveredRanges
from tests.heuristics._angle_reference import (
    finisher_samples_reference,
    obstacle_circles_reference,
    uncovered_reference,
)
from tests.heuristics.test_rating_support import random_passes

POST_A, POST_B = np.array([4.5, -0.5]), np.array([4.5, 0.5])
ATOL = 1e-9


def _assert_same_ranges(got: UncoveredRanges, ref: UncoveredRanges) -> None:
    assert got.offset.shape == ref.offset.shape
    np.testing.assert_array_equal(got.valid, ref.valid)
    for name in ("offset", "width", "score", "target", "reference", "full_width"):
        np.testing.assert_allclose(getattr(got, name), getattr(ref, name), rtol=0, atol=ATOL)
    np.testing.assert_allclose(got.best, ref.score.max(axis=1, initial=0.0), rtol=0, atol=ATOL)


def _random_circles(
    rng: np.random.Generator, n: int, k: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    origins = np.column_stack([rng.uniform(-1.0, 4.4, n), rng.uniform(-3.0, 3.0, n)])
    # circles mostly between the origins and the goal, some around the posts and behind them
    c_x = rng.uniform(0.0, 5.0, (n, k))
    c_y = rng.uniform(-1.5, 1.5, (n, k))
    radii = rng.uniform(0.05, 0.6, (n, k))
    active = rng.random((n, k)) < 0.85
    return origins, c_x, c_y, radii, active


@pytest.mark.parametrize("k", [0, 1, 3, 12])
def test_uncovered_kernel_matches_numpy_reference(k: int) -> None:
    rng = np.random.default_rng(10 + k)
    for _ in range(5):
        o, c_x, c_y, radii, active = _random_circles(rng, 80, k)
        got = ar._uncovered(o, POST_A, POST_B, c_x, c_y, radii, active, 0.3)
        ref = uncovered_reference(o, POST_A, POST_B, c_x, c_y, radii, active, 0.3)
        _assert_same_ranges(got, ref)


def test_uncovered_kernel_edge_cases() -> None:
    # origin inside a circle (all blocked), circles on the posts, tangent to the goal line,
    # exactly on the origin-post rays, identical circles (ties in the sort), zero origins
    o = np.array([[2.0, 0.0], [2.0, 0.0], [3.0, 1.0], [4.0, -0.4], [1.0, 0.0], [4.5, 0.0]])
    c_x = np.array(
        [
            [2.05, 3.0, 3.0],
            [4.5, 4.5, 3.0],
            [4.5, 3.5, 3.5],
            [4.6, 4.2, 4.2],
            [3.0, 3.0, 2.0],
            [4.0, 4.6, 4.6],
        ]
    )
    c_y = np.array(
        [
            [0.0, 0.2, -0.2],
            [-0.5, 0.5, 0.0],
            [0.0, 0.75, 0.75],
            [0.0, -0.4, -0.4],
            [0.1, 0.1, 0.1],
            [0.0, 0.3, -0.3],
        ]
    )
    radii = np.full((6, 3), 0.2)
    radii[3, 0] = 0.1  # tangent to the goal line from behind
    active = np.ones((6, 3), dtype=bool)
    got = ar._uncovered(o, POST_A, POST_B, c_x, c_y, radii, active, 0.3)
    ref = uncovered_reference(o, POST_A, POST_B, c_x, c_y, radii, active, 0.3)
    _assert_same_ranges(got, ref)
    assert got.best[0] == 0.0 and got.full_width[0] == 0.0  # the origin is inside a circle
    z2, z3, b3 = np.zeros((0, 2)), np.zeros((0, 3)), np.zeros((0, 3), bool)
    none = ar._uncovered(z2, POST_A, POST_B, z3, z3, z3, b3, 0.3)
    _assert_same_ranges(none, uncovered_reference(z2, POST_A, POST_B, z3, z3, z3, b3, 0.3))


@pytest.mark.parametrize("max_horizon", [2.0, 20.0])  # 20 s: the final braking phase too
def test_obstacle_kernel_matches_numpy_reference(max_horizon: float) -> None:
    rng = np.random.default_rng(3)
    config = RatingConfig(angle_range=AngleRangeConfig(max_horizon=max_horizon, kick_speed=2.0))
    for n_ours, n_theirs in ((6, 6), (11, 11), (1, 0), (0, 3)):
        world, batch = random_passes(rng, 20, max(n_ours, 2), n_theirs, Field.div_a())
        ctx = RatingContext.build(world, config)
        n = 40
        origins = rng.uniform(-5.0, 5.0, (n, 2))
        ttk = rng.uniform(0.0, 3.0, n)
        k = len(ctx.bots)
        for exclude in (None, rng.random((n, k)) < 0.3):
            got = ar._obstacle_circles_xy(origins, ttk, ctx, exclude)
            ref = obstacle_circles_reference(origins, ttk, ctx, exclude)
            for g, r in zip(got[:3], ref[:3], strict=True):
                np.testing.assert_allclose(g, r, rtol=0, atol=ATOL)
            np.testing.assert_array_equal(got[3], ref[3])
        # per-pass exclusion through the owner rows equals the gathered per-origin one
        owner = rng.integers(0, len(batch), n)
        per_pass = rng.random((len(batch), k)) < 0.5
        got = ar._obstacle_circles_xy(origins, ttk, ctx, per_pass, owner)
        ref = obstacle_circles_reference(origins, ttk, ctx, per_pass[owner])
        np.testing.assert_array_equal(got[3], ref[3])
        np.testing.assert_allclose(got[2], ref[2], rtol=0, atol=ATOL)


def test_finisher_kernel_matches_numpy_reference() -> None:
    rng = np.random.default_rng(8)
    for fld in (Field.div_a(), Field.div_b()):
        world, batch = random_passes(rng, 40, 6, 6, fld)
        # targets all around their penalty area (on and off the shape)
        hl = fld.half_length
        targets = np.column_stack(
            [rng.uniform(hl - 3.5, hl + 0.1, len(batch)), rng.uniform(-3.0, 3.0, len(batch))]
        )
        batch = dataclasses.replace(batch, target=targets)
        assert isinstance(batch, PassBatch)
        ctx = RatingContext.build(world)
        got = ar._finisher_samples(batch, ctx)
        ref = finisher_samples_reference(batch, ctx)
        assert got.rows.size > 0
        np.testing.assert_array_equal(got.rows, ref.rows)
        np.testing.assert_array_equal(got.i_row, ref.i_row)
        np.testing.assert_allclose(got.points, ref.points, rtol=0, atol=ATOL)
    empty = ar._finisher_samples(batch.take(np.zeros(len(batch), bool)), ctx)
    assert empty.rows.size == 0 and empty.points.shape == (0, 2)


def test_redirect_kernel_matches_numpy_reference() -> None:
    from heuristics.rating import RATERS, PassRating, RedirectConfig
    from tests.heuristics._angle_reference import redirect_reference

    rng = np.random.default_rng(6)
    n_positive = 0
    for cfg in (RatingConfig(), RatingConfig(redirect=RedirectConfig(0.2, 2.5, 0.3))):
        for fld in (Field.div_a(), Field.div_b()):
            world, batch = random_passes(rng, 60, 6, 6, fld)
            hl = fld.half_length
            # targets in front of their goal, so that redirects have something to score
            targets = np.column_stack(
                [rng.uniform(hl - 3.0, hl - 0.3, len(batch)), rng.uniform(-2.0, 2.0, len(batch))]
            )
            batch = dataclasses.replace(batch, target=targets)
            ctx = RatingContext.build(world, cfg)
            got = RATERS[PassRating.REDIRECT_GOAL_KICK].rate(batch, ctx)
            ref = redirect_reference(batch, ctx)
            np.testing.assert_allclose(got, ref, rtol=0, atol=ATOL)
            n_positive += int(np.count_nonzero(ref > 0))
    assert n_positive > 0


def test_kernel_table_columns_are_the_interception_tables() -> None:
    # the obstacle kernel reads the fast-robot table of heuristics.rating.interception by
    # column number; its copies of the column indices must be that module's
    from heuristics.rating import _angle_kernels as ak
    from heuristics.rating import interception as ri

    for name in ("_SPEED", "_R_FAST", "_V0", "_VF", "_VB", "_DX", "_DY", "_T1F", "_H1F", "_T12F"):
        assert getattr(ak, name) == getattr(ri, name), name
    for name in ("_H3F", "_T3F", "_T1B", "_H1B", "_T12B", "_H3B", "_T3B"):
        assert getattr(ak, name) == getattr(ri, name), name
