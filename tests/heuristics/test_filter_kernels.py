"""The compiled filter kernels (IsReachable, NotReachingOurPenAreaSoon) against their numpy
reference formulations."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from heuristics.filters import FilterContext, is_reachable
from heuristics.geometry import Field
from heuristics.passes import KickOrigin
from heuristics.scenes import random_world
from heuristics.world import GameState
from tests.heuristics._filter_reference import is_reachable_reference


@pytest.mark.parametrize("ball_speed", [0.0, 2.5])
@pytest.mark.parametrize("state", [GameState.RUNNING, GameState.STOP])
def test_reachable_kernel_matches_numpy_reference(ball_speed: float, state: GameState) -> None:
    rng = np.random.default_rng(7)
    n_diff = 0
    for fld, n in ((Field.div_b(), 6), (Field.div_a(), 11), (Field.div_b(), 2)):
        for _ in range(6):
            w = random_world(
                rng, fld, n, n, max_robot_speed=2.5, max_ball_speed=ball_speed, game_state=state
            )
            ctx = FilterContext.build(w, KickOrigin(pos=tuple(w.ball_pos), shooter=0))
            # targets all over the field, some outside and inside the penalty areas
            hl, hw = fld.half_length, fld.half_width
            targets = rng.uniform([-hl - 0.3, -hw - 0.3], [hl + 0.3, hw + 0.3], (40, 2))
            receivers = rng.integers(1, n, 40)
            got, t_got = is_reachable(ctx, targets, receivers)
            ref, t_ref = is_reachable_reference(ctx, targets, receivers)
            np.testing.assert_array_equal(got, ref)
            np.testing.assert_array_equal(t_got, t_ref)
            n_diff += int(np.count_nonzero(ref)) * int(np.count_nonzero(~ref))
    assert n_diff > 0  # both outcomes occur


def test_reachable_kernel_without_targets_or_other_robots() -> None:
    rng = np.random.default_rng(1)
    w = random_world(rng, Field.div_b(), 2, 0)
    ctx = FilterContext.build(w, KickOrigin(pos=tuple(w.ball_pos), shooter=0))
    empty, t = is_reachable(ctx, np.zeros((0, 2)), np.zeros(0, dtype=np.int64))
    assert empty.shape == (0,) and t.shape == (0,)
    targets = rng.uniform([-4.0, -2.5], [4.0, 2.5], (20, 2))
    receivers = np.ones(20, dtype=np.int64)
    got, _ = is_reachable(ctx, targets, receivers)
    ref, _ = is_reachable_reference(ctx, targets, receivers)
    np.testing.assert_array_equal(got, ref)


@pytest.mark.parametrize("chip_model", [True, False])
def test_pen_area_kernel_matches_numpy_reference(chip_model: bool) -> None:
    from heuristics.filters import FilterConfig, not_reaching_our_penalty_area_soon
    from tests.heuristics._filter_reference import not_reaching_our_penalty_area_soon_reference
    from tests.heuristics.test_rating_support import random_passes

    rng = np.random.default_rng(11)
    cfg = FilterConfig(chip_model_for_pen_area_timing=chip_model)
    n_rejected = 0
    for fld in (Field.div_a(), Field.div_b()):
        for _ in range(10):
            world, batch = random_passes(rng, 60, 6, 6, fld)
            # targets behind the ball towards our area too (crossings of all three edges)
            flip = rng.random(len(batch)) < 0.5
            target = np.where(flip[:, None], -np.abs(batch.target), batch.target)
            target[::7] = world.ball_pos  # degenerate direction: never rejected
            b = dataclasses.replace(batch, target=target)
            got = not_reaching_our_penalty_area_soon(world, b, cfg)
            ref = not_reaching_our_penalty_area_soon_reference(world, b, cfg)
            np.testing.assert_array_equal(got, ref)
            n_rejected += int(np.count_nonzero(~got))
    assert n_rejected > 0
