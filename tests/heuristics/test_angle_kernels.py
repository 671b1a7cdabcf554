"""The compiled goal-kick kernels: consistency of the uncovered angle ranges on edge cases and
the kernels' shared table layout (the pipeline baseline test covers their values)."""

from __future__ import annotations

import numpy as np

from heuristics.rating import angle_range as ar
from heuristics.rating.angle_range import UncoveredRanges

POST_A, POST_B = np.array([4.5, -0.5]), np.array([4.5, 0.5])
ATOL = 1e-9


def _assert_consistent(got: UncoveredRanges) -> None:
    """Uncovered ranges are non-negative, together no wider than the goal seen from the
    origin, and ``best`` is the largest valid score."""
    assert np.all(got.width[got.valid] >= -ATOL)
    assert np.all(got.width.sum(axis=1, where=got.valid) <= got.full_width + ATOL)
    np.testing.assert_allclose(
        got.best, np.max(got.score, axis=1, initial=0.0, where=got.valid), rtol=0, atol=ATOL
    )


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
    _assert_consistent(got)
    assert got.best[0] == 0.0 and got.full_width[0] == 0.0  # the origin is inside a circle
    z2, z3, b3 = np.zeros((0, 2)), np.zeros((0, 3)), np.zeros((0, 3), bool)
    none = ar._uncovered(z2, POST_A, POST_B, z3, z3, z3, b3, 0.3)
    _assert_consistent(none)
    assert none.offset.shape[0] == 0
    # no obstacles: the whole goal is one uncovered range
    free = ar._uncovered(o, POST_A, POST_B, c_x, c_y, radii, ~active, 0.3)
    _assert_consistent(free)
    assert np.all(free.valid.sum(axis=1) == 1)
    np.testing.assert_allclose(free.width.sum(axis=1, where=free.valid), free.full_width)


def test_kernel_table_columns_are_the_interception_tables() -> None:
    # the obstacle kernel reads the moving-robot table by column number: the columns are the
    # ones the table is built with (one definition, in the interception kernels)
    from heuristics.rating import _angle_kernels as ak
    from heuristics.rating import _interception_kernels as ik

    for name in ("SPEED", "R_FAST", "DX", "DY"):
        assert getattr(ak, "_" + name) == getattr(ik, name), name
    # and the fast robot's reach is the interception kernels' one (no copy of the formula)
    assert ak._forward_backward is ik._forward_backward
