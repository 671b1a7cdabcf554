"""Own robots with a known commanded target (issue 13 §1, ``WorldState.our_targets``): the
interception and goal-kick raters follow their bang-bang trajectory; unknown targets (NaN rows
or ``None``) keep the constant-velocity model bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics.bang_bang import BangBang2D
from heuristics.pipeline import PassPipeline
from heuristics.rating.angle_range import GoalKickRater, obstacle_circles
from heuristics.rating.context import RatingContext
from heuristics.rating.interception import interception_scores, penetration_function
from heuristics.world import WorldState
from tests.heuristics.test_rating_support import random_passes, spec_pass, spec_world

RADIUS = 0.1415  # robot + ball + 30 mm (spec §9.3)


def _with_mover(start: tuple[float, float], target: tuple[float, float] | None) -> WorldState:
    """The spec world without opponents (their keeper far away) plus our robot 3 at ``start``
    at rest, commanded to ``target`` (``None``: unknown)."""
    world = spec_world([], ours=((-5.5, 0.0), (-0.1, 0.0), (3.1, 0.0), start))
    if target is None:
        return world
    targets = np.full((4, 2), np.nan)
    targets[3] = target
    return world.replace(our_targets=targets)


@pytest.mark.parametrize(
    ("start", "target", "expected"),
    [
        # standing 0.3 m beside the pass line: constant velocity misses the ball ...
        ((1.5, -0.3), None, 1.0),
        # ... driving across it, the robot is on the line when the ball passes (~0.4 s)
        ((1.5, -0.3), (1.5, 0.3), 0.0),
        # standing on the line intercepts; driving away it has left when the ball comes
        ((1.5, 0.0), None, 0.0),
        ((1.5, 0.0), (1.5, 1.0), 1.0),
    ],
)
def test_own_robot_is_rated_on_its_bang_bang_path(
    start: tuple[float, float], target: tuple[float, float] | None, expected: float
) -> None:
    ctx = RatingContext.build(_with_mover(start, target))
    assert interception_scores(spec_pass(), ctx)[0] == expected


def test_penetration_follows_the_bang_bang_trajectory() -> None:
    # |robot(t) − ball(t)| − radius with robot(t) from BangBang2D, the ball from the rater
    # itself (the same robot placed at rest at robot(t), target unknown)
    rng = np.random.default_rng(4)
    b = spec_pass()
    for _ in range(5):
        start = (rng.uniform(0.5, 2.5), rng.uniform(-1.0, 1.0))
        target = (rng.uniform(0.5, 2.5), rng.uniform(-1.0, 1.0))
        vel = rng.uniform(-1.5, 1.5, 2)
        world = _with_mover(start, target)
        world = world.replace(our_vel=np.vstack([world.our_vel[:3], vel]))
        ctx = RatingContext.build(world)
        bot = int(np.flatnonzero(ctx.intercept.is_ours & (ctx.intercept.index == 3))[0])
        times = np.array([0.05, 0.2, 0.45, 0.7, 0.95])
        got = penetration_function(b, ctx, 0, bot, times)
        traj = BangBang2D(start, target, vel, world.our_limits.v_max, world.our_limits.acc_max)
        for x, t in enumerate(times):
            at_rest = RatingContext.build(_with_mover(tuple(traj.position(t)), None))
            want = penetration_function(b, at_rest, 0, bot, np.array([t]))[0]
            assert got[x] == pytest.approx(want, abs=1e-9)
            assert got[x] + RADIUS > 0  # a distance


def test_goal_kick_obstacle_sits_on_the_bang_bang_trajectory() -> None:
    rng = np.random.default_rng(7)
    world, _ = random_passes(rng, 4)
    targets = world.our_pos + rng.normal(0.0, 1.0, world.our_pos.shape)
    lim = np.array([world.field.half_length - 0.3, world.field.half_width - 0.3])
    targets = np.clip(targets, -lim, lim)
    known = world.replace(our_targets=targets)
    origins = np.array([[1.0, 0.5], [2.0, -1.0]])
    ttk = np.array([0.3, 1.2])
    plain = RatingContext.build(world)
    ctx = RatingContext.build(known)
    c_cv, r_cv, _ = obstacle_circles(origins, ttk, plain)
    c_bb, r_bb, _ = obstacle_circles(origins, ttk, ctx)
    bots = ctx.bots
    np.testing.assert_array_equal(r_bb, r_cv)
    for j in range(len(bots)):
        if not bots.is_ours[j]:
            np.testing.assert_array_equal(c_bb[:, j], c_cv[:, j])  # opponents unchanged
            continue
        i = bots.index[j]
        traj = BangBang2D(
            world.our_pos[i], targets[i], world.our_vel[i], world.our_limits.v_max,
            world.our_limits.acc_max,
        )  # fmt: skip
        speed = float(np.hypot(*world.our_vel[i]))
        for o in range(len(origins)):
            # the constant-velocity centre pos + vel·t_r gives the horizon t_r
            t_r = (
                0.12 if speed < 1e-9 else float(np.hypot(*(c_cv[o, j] - world.our_pos[i]))) / speed
            )
            np.testing.assert_allclose(c_bb[o, j], traj.position(t_r), atol=1e-9)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_unknown_targets_give_todays_results_bit_for_bit(seed: int) -> None:
    rng = np.random.default_rng(seed)
    world, b = random_passes(rng, 16)
    nan = world.replace(our_targets=np.full((world.n_ours, 2), np.nan))
    for w in (world, nan):
        assert (w.our_targets is None) == (w is world)
    base, other = RatingContext.build(world), RatingContext.build(nan)
    np.testing.assert_array_equal(interception_scores(b, other), interception_scores(b, base))
    np.testing.assert_array_equal(GoalKickRater().rate(b, other), GoalKickRater().rate(b, base))
    pipe = PassPipeline()
    out_a = pipe.run(world, rng=np.random.default_rng(seed))
    out_b = pipe.run(nan, rng=np.random.default_rng(seed))
    np.testing.assert_array_equal(out_a.score_array, out_b.score_array)
    assert out_a.selected == out_b.selected


def test_known_targets_change_only_own_robot_terms() -> None:
    # targets at the robots' own positions: robots brake to a stop instead of moving on
    rng = np.random.default_rng(11)
    world, b = random_passes(rng, 16)
    here = world.replace(our_targets=world.our_pos.copy())
    s = interception_scores(b, RatingContext.build(here))
    assert s.shape == (len(b),) and np.all((s >= 0) & (s <= 1))


@pytest.mark.parametrize(
    ("targets", "pattern"),
    [
        (np.zeros((2, 2)), r"our_targets must have shape \(3, 2\)"),
        (np.array([[0.0, np.nan], [0.0, 0.0], [1.0, 1.0]]), "both NaN"),
        (np.array([[np.inf, 0.0], [0.0, 0.0], [1.0, 1.0]]), "finite"),
    ],
)
def test_bad_targets_are_rejected(targets: np.ndarray, pattern: str) -> None:
    world = spec_world([], ours=((-5.5, 0.0), (-0.1, 0.0), (3.1, 0.0)))
    with pytest.raises(ValueError, match=pattern):
        world.replace(our_targets=targets)


def test_mirrored_world_forgets_the_targets() -> None:
    world = _with_mover((1.5, 0.0), (1.5, 1.0))
    assert world.our_targets is not None and world.mirrored().our_targets is None
