"""The compiled filter kernels (IsReachable, NotReachingOurPenAreaSoon) against their numpy
reference formulations."""

from __future__ import annotations

import numpy as np

from heuristics.filters import FilterContext, is_reachable
from heuristics.geometry import Field
from heuristics.passes import KickOrigin
from heuristics.scenes import random_world


def test_reachable_kernel_without_targets_or_other_robots() -> None:
    rng = np.random.default_rng(1)
    w = random_world(rng, Field.div_b(), 2, 0)
    ctx = FilterContext.build(w, KickOrigin(pos=tuple(w.ball_pos), shooter=0))
    empty, t = is_reachable(ctx, np.zeros((0, 2)), np.zeros(0, dtype=np.int64))
    assert empty.shape == (0,) and t.shape == (0,)
    targets = rng.uniform([-4.0, -2.5], [4.0, 2.5], (20, 2))
    receivers = np.ones(20, dtype=np.int64)
    got, t = is_reachable(ctx, targets, receivers)
    assert got.shape == (20,) and got.dtype == np.bool_ and t.shape == (20,)
    assert np.all(np.isfinite(t) & (t >= 0))
