"""Goal-kick raters (spec §9.5–9.7): angle ranges, quirk fix, redirect, finisher."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics.geometry import Field
from heuristics.rating import (
    RATERS,
    GoalKickConfig,
    PassRating,
    RatingConfig,
    RatingContext,
    RedirectConfig,
)
from heuristics.rating.angle_range import (
    FinisherConfig,
    FinisherShape,
    _source_target_ranges,
    redirect_angle,
    uncovered_ranges,
)
from heuristics.world import WorldState
from tests.heuristics.test_rating_support import random_passes, straight_batch

POST_A, POST_B = np.array([2.0, -0.5]), np.array([2.0, 0.5])


def _ranges(circles: list[tuple[float, float, float]]) -> np.ndarray:
    c = np.array([[[x, y] for x, y, _ in circles]])
    r = np.array([[rad for *_, rad in circles]])
    u = uncovered_ranges(np.zeros((1, 2)), POST_A, POST_B, c, r, np.ones(r.shape, bool))
    v = u.valid[0]
    return np.stack([u.offset[0][v] - u.width[0][v] / 2, u.offset[0][v] + u.width[0][v] / 2], 1)


def test_angle_range_generator_reference_values() -> None:
    # spec §9.5 (HP) / §13.7
    np.testing.assert_allclose(
        _ranges([(1.0, 0.0, 0.15)]), [[-0.244979, -0.150568], [0.150568, 0.244979]], atol=1e-6
    )
    np.testing.assert_allclose(
        _ranges([(1.0, 0.0, 0.15), (1.5, 0.3, 0.2)]), [[-0.244979, -0.150568]], atol=1e-6
    )
    assert _ranges([(1.0, 0.0, 0.8)]).shape == (0, 2)
    u = uncovered_ranges(
        np.zeros((1, 2)),
        POST_A,
        POST_B,
        np.zeros((1, 0, 2)),
        np.zeros((1, 0)),
        np.zeros((1, 0), bool),
    )
    assert u.full_width[0] == pytest.approx(0.489957, abs=1e-6)
    assert u.best[0] == 1.0  # 0.49 rad uncovered ≥ 0.3 rad
    np.testing.assert_allclose(u.target[0][u.valid[0]], [[2.0, 0.0]], atol=1e-12)


def test_circle_containing_the_origin_covers_everything() -> None:
    assert _ranges([(0.05, 0.0, 0.1), (-3.0, 3.0, 0.1)]).shape == (0, 2)


def test_tangent_point_behind_the_goal_line_is_replaced() -> None:
    # circle straddling the goal line: its tangent points lie behind it, the covered range is
    # limited by the circle ∩ goal segment at y = ±0.1732
    got = _ranges([(2.1, 0.0, 0.2)])
    edge = np.arctan2(np.sqrt(0.2**2 - 0.1**2), 2.0)
    np.testing.assert_allclose(got, [[-0.244979, -edge], [edge, 0.244979]], atol=1e-6)


def test_score_is_width_over_probably_a_goal_angle() -> None:
    got = _ranges([(1.0, 0.1, 0.1)])
    u = uncovered_ranges(
        np.zeros((1, 2)),
        POST_A,
        POST_B,
        np.array([[[1.0, 0.1]]]),
        np.array([[0.1]]),
        np.ones((1, 1), bool),
    )
    widths = got[:, 1] - got[:, 0]
    np.testing.assert_allclose(
        np.sort(u.score[0][u.valid[0]]), np.sort(np.minimum(widths / 0.3, 1))
    )


# ------------------------------------------------------------------ GOAL_KICK and the quirk


def _world(
    ours: list[tuple[float, float]],
    theirs: list[tuple[float, float]],
    ball: tuple[float, float] = (0.0, 0.0),
) -> WorldState:
    return WorldState(
        field=Field.div_a(),
        ball_pos=np.array(ball),
        ball_vel=np.zeros(2),
        our_pos=np.array(ours),
        our_vel=np.zeros((len(ours), 2)),
        their_pos=np.array(theirs),
        their_vel=np.zeros((len(theirs), 2)),
        their_keeper=None,
    )


def _rate(rating: PassRating, world: WorldState, batch: object, **goal: object) -> float:
    cfg = RatingConfig(goal_kick=GoalKickConfig(**goal))  # type: ignore[arg-type]
    return float(RATERS[rating].rate(batch, RatingContext.build(world, cfg))[0])  # type: ignore[arg-type]


FAR = [(-3.0, 4.0), (-4.0, -4.0)]


def test_goal_rater_reference_values_of_the_release() -> None:
    # spec §9.5 (HP), release behaviour (shooter and receiver are obstacles)
    w = _world([(-5.5, 0.0), (0.9, 1.0), (2.0, 3.0)], FAR, ball=(1.0, 1.0))
    b = straight_batch([(1.0, 1.0)], [(4.0, -1.5)])
    assert _rate(PassRating.GOAL_KICK, w, b, exclude_shooter_and_receiver=False) == 1.0
    w = _world([(-5.5, 0.0), (-0.1, 0.0), (3.093, 0.0)], FAR)
    b = straight_batch([(0.0, 0.0)], [(3.0, 0.0)])
    assert _rate(PassRating.GOAL_KICK, w, b, exclude_shooter_and_receiver=False) == 0.0


def test_quirk_fix_shooter_and_receiver_are_no_obstacles() -> None:
    # [QUIRK fixed] the receiver resting 93 mm behind the target no longer covers the target,
    # and the shooter at the ball no longer covers the source
    w = _world([(-5.5, 0.0), (-0.1, 0.0), (3.093, 0.0)], FAR)
    b = straight_batch([(0.0, 0.0)], [(3.0, 0.0)])
    for exclude, covered in ((False, True), (True, False)):
        cfg = RatingConfig(goal_kick=GoalKickConfig(exclude_shooter_and_receiver=exclude))
        src, tgt = _source_target_ranges(b, RatingContext.build(w, cfg))
        assert bool(tgt.best[0] == 0.0) is covered
        assert bool(src.best[0] == 0.0) is covered
    # Decision 5: GOAL_KICK is the chance to score from the target, so an open goal rates 1;
    # the release's formula (an improvement over the source) rates the same pass ~0.015 once
    # the shooter no longer covers the source
    assert _rate(PassRating.GOAL_KICK, w, b) == 1.0
    improvement = _rate(PassRating.GOAL_KICK, w, b, improvement_over_source=True)
    assert improvement == pytest.approx(0.0148, abs=2e-3)
    # other own robots still are obstacles: one in front of the target covers it
    w2 = _world([(-5.5, 0.0), (-0.1, 0.0), (3.093, 0.0), (3.3, 0.0)], FAR)
    src, tgt = _source_target_ranges(b, RatingContext.build(w2))
    assert tgt.best[0] == 0.0


def test_goal_kick_is_the_chance_from_the_target() -> None:
    # source view blocked by an opponent next to it, target with an open goal: both formulas
    # give full marks
    w = _world([(-5.5, 0.0), (-0.1, 0.0), (3.1, 0.0)], [(0.3, 0.0), *FAR])
    b = straight_batch([(0.0, 0.0)], [(3.0, 1.0)])
    for improvement in (False, True):
        assert _rate(PassRating.GOAL_KICK, w, b, improvement_over_source=improvement) == 1.0
    # an opponent standing in front of the target's goal view takes it away
    w = _world([(-5.5, 0.0), (-0.1, 0.0), (3.1, 1.0)], [(0.3, 0.0), (3.285, 0.905), *FAR])
    assert _rate(PassRating.GOAL_KICK, w, b) == 0.0
    # GOAL_KICK equals the target's best uncovered-range score, whatever the source sees
    rng = np.random.default_rng(3)
    for _ in range(20):
        theirs = [tuple(p) for p in rng.uniform([0.0, -2.5], [5.5, 2.5], (3, 2))]
        w = _world([(-5.5, 0.0), (-0.1, 0.0), (3.1, 0.0)], theirs)
        b = straight_batch([(0.0, 0.0)], [tuple(rng.uniform([1.5, -2.0], [4.5, 2.0]))])
        ctx = RatingContext.build(w)
        _, tgt = _source_target_ranges(b, ctx)
        assert RATERS[PassRating.GOAL_KICK].rate(b, ctx)[0] == tgt.best[0]


def test_release_preset_keeps_its_goal_kick_formula_and_redirect_angles() -> None:
    from heuristics.pipeline import PipelineConfig

    paper, release = PipelineConfig.paper().rating, PipelineConfig.release().rating
    assert not paper.goal_kick.improvement_over_source
    assert release.goal_kick.improvement_over_source
    assert paper.goal_kick.exclude_shooter_and_receiver  # the quirk fix holds in both
    assert release.goal_kick.exclude_shooter_and_receiver
    assert paper.redirect.min_critical_angle == pytest.approx(np.radians(50))
    assert paper.redirect.max_critical_angle == pytest.approx(np.radians(70))
    assert (release.redirect.min_critical_angle, release.redirect.max_critical_angle) == (0.9, 1.2)


def test_moving_opponents_react_with_the_time_to_kick() -> None:
    # an opponent below the target's shot cone moving up into it covers more of the goal the
    # longer the pass takes (time to kick = preparation + duration / 2); a resting one does not
    # care about the pass duration
    def uncovered(vel: tuple[float, float], duration: float) -> float:
        w = WorldState(
            field=Field.div_a(),
            ball_pos=np.zeros(2),
            ball_vel=np.zeros(2),
            our_pos=np.array([(-5.5, 0.0), (-0.1, 0.0), (2.0, 3.5)]),
            our_vel=np.zeros((3, 2)),
            their_pos=np.array([(4.5, -1.5), *FAR]),
            their_vel=np.array([vel, (0.0, 0.0), (0.0, 0.0)]),
            their_keeper=None,
        )
        b = straight_batch([(0.0, 0.0)], [(3.0, 0.0)], duration=duration)
        _, tgt = _source_target_ranges(b, RatingContext.build(w))
        return float(tgt.width[0][tgt.valid[0]].sum())

    moving = [uncovered((0.0, 1.5), d) for d in (0.2, 0.6, 1.0)]
    assert moving[0] > moving[1] > moving[2]
    resting = [uncovered((0.0, 0.0), d) for d in (0.2, 0.6, 1.0)]
    assert resting[0] == resting[1] == resting[2]


def test_uncovered_ranges_are_disjoint_and_inside_the_goal() -> None:
    rng = np.random.default_rng(9)
    n, k = 200, 8
    origins = rng.uniform([-1.0, -2.0], [1.8, 2.0], (n, 2))
    centres = rng.uniform([0.0, -2.0], [2.5, 2.0], (n, k, 2))
    radii = rng.uniform(0.05, 0.4, (n, k))
    active = rng.random((n, k)) < 0.7
    u = uncovered_ranges(origins, POST_A, POST_B, centres, radii, active)
    for i in range(n):
        v = u.valid[i]
        lo = u.offset[i][v] - u.width[i][v] / 2
        hi = u.offset[i][v] + u.width[i][v] / 2
        assert np.all(np.diff(lo) > 0) and np.all(lo[1:] >= hi[:-1] - 1e-12)
        assert u.width[i][v].sum() <= u.full_width[i] + 1e-12
        np.testing.assert_allclose(u.target[i][v][:, 0], 2.0, atol=1e-9)
        assert np.all(np.abs(u.target[i][v][:, 1]) <= 0.5 + 1e-9)


# ------------------------------------------------------------------ REDIRECT_GOAL_KICK


def test_redirect_angle() -> None:
    np.testing.assert_allclose(
        redirect_angle(
            np.array([[0.0, 1.0], [1.0, 0.0], [0.0, 0.0]]),
            np.zeros((3, 2)),
            np.array([[1.0, 0.0], [1.0, 0.0], [1.0, 1.0]]),
        ),
        [np.pi / 2, 0.0, np.pi],
    )


def _redirect_sweep(cfg: RedirectConfig, phis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """REDIRECT_GOAL_KICK of passes arriving at (2, 0) from the direction ``phi`` [rad], with the
    source's own goal view covered (sSrc = 0), and the smallest redirect angle of each."""
    target = np.array([2.0, 0.0])
    scores, angles = [], []
    for phi in phis:
        d = np.array([np.cos(phi), np.sin(phi)])
        src = target + 3.0 * d
        # an opponent right behind the source covers its own view of the goal (sSrc = 0)
        w = _world(
            [(-5.5, 0.0), (-3.0, -3.0), (-2.0, -3.0)],
            [tuple(src + 0.05 * d), *FAR],
            ball=(0.0, 0.0),
        )
        b = straight_batch([src], [target])
        ctx = RatingContext.build(w, RatingConfig(redirect=cfg))
        scores.append(RATERS[PassRating.REDIRECT_GOAL_KICK].rate(b, ctx)[0])
        _, tgt = _source_target_ranges(b, ctx)
        angles.append(redirect_angle(src, target, tgt.target[0][tgt.valid[0]]).min())
    return np.array(scores), np.array(angles)


@pytest.mark.parametrize(
    "cfg", [RedirectConfig(), RedirectConfig.release()], ids=["paper", "release"]
)
def test_redirect_falls_past_the_angle_thresholds(cfg: RedirectConfig) -> None:
    lo, hi = cfg.min_critical_angle, cfg.max_critical_angle
    phis = np.linspace(0.55, 1.5, 60)
    scores, angles = _redirect_sweep(cfg, phis)
    assert np.all(np.diff(scores) <= 1e-12), scores
    assert np.all(scores[angles <= lo] == 1.0)
    assert np.all(scores[angles >= hi] == 0.0)
    inside = (angles > lo) & (angles < hi)
    assert inside.any() and np.all((scores[inside] > 0) & (scores[inside] < 1))
    # the sweep scores redirects close to each threshold, on both sides
    for edge in (lo, hi):
        assert np.any((angles > edge - 0.03) & (angles <= edge))
        assert np.any((angles > edge) & (angles < edge + 0.03))


def test_paper_and_release_redirect_angles_differ_where_they_should() -> None:
    # Decision 6: paper 50° / 70° (0.873 / 1.222 rad) by default, release 0.9 / 1.2 rad
    assert RedirectConfig().min_critical_angle == pytest.approx(0.8727, abs=1e-4)
    assert RedirectConfig().max_critical_angle == pytest.approx(1.2217, abs=1e-4)
    phis = np.linspace(0.55, 1.5, 60)
    paper, angles = _redirect_sweep(RedirectConfig(), phis)
    release, _ = _redirect_sweep(RedirectConfig.release(), phis)
    # between 50° and 0.9 rad only the release gives full marks; between 1.2 rad and 70° only
    # the paper still gives some
    low = (angles > np.radians(50)) & (angles < 0.9)
    high = (angles > 1.2) & (angles < np.radians(70))
    assert low.any() and high.any()
    assert np.all(release[low] == 1.0) and np.all(paper[low] < 1.0)
    assert np.all(release[high] == 0.0) and np.all(paper[high] > 0.0)


# ------------------------------------------------------------------ FINISHER


def test_finisher_shape_and_rating() -> None:
    f = Field.div_a()
    cfg = FinisherConfig()
    shape = FinisherShape.for_targets(np.array([[3.0, 0.0], [0.0, 0.0], [4.8, 2.3]]), f, cfg)
    dist = shape.distance(np.array([[3.0, 0.0], [0.0, 0.0], [4.8, 2.3]]))
    assert dist[0] < 1e-9 and dist[1] > 1.0 and dist[2] < 1e-9
    s = np.linspace(0.0, float(shape.length[0]), 200)[None, :]
    pts = shape.point_at(np.broadcast_to(s, (3, 200)))[0]
    steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert np.allclose(steps, steps[0], rtol=1e-3)  # continuous, unit-speed parametrisation
    np.testing.assert_allclose(pts[0], [6.0, -shape.w[0]])
    np.testing.assert_allclose(pts[-1], [6.0, shape.w[0]], atol=1e-9)
    # covered source, open goal around the target on the shape → 0.8; off the shape → 0
    w = _world([(-5.5, 0.0), (-0.1, 0.0), (3.1, 0.0)], [(0.3, 0.0), *FAR])
    b = straight_batch([(0.0, 0.0), (0.0, 0.0)], [(3.0, 0.0), (0.5, 2.0)])
    got = RATERS[PassRating.FINISHER].rate(b, RatingContext.build(w))
    np.testing.assert_allclose(got, [0.8, 0.0])


# ------------------------------------------------------------------ vectorisation


def test_batch_equals_single_pass_ratings() -> None:
    rng = np.random.default_rng(5)
    world, b = random_passes(rng, 16, 6, 6, Field.div_a())
    ctx = RatingContext.build(world)
    for rating in (PassRating.GOAL_KICK, PassRating.REDIRECT_GOAL_KICK, PassRating.FINISHER):
        together = RATERS[rating].rate(b, ctx)
        alone = [
            RATERS[rating].rate(b.take([i]), RatingContext.build(world))[0] for i in range(len(b))
        ]
        np.testing.assert_allclose(together, alone, atol=1e-12)


def test_rate_multiple_public_api() -> None:
    w = _world([(-5.5, 0.0), (-0.1, 0.0), (2.0, 3.0)], [(4.0, 0.0), *FAR])
    ctx = RatingContext.build(w)
    from heuristics.rating.angle_range import rate_multiple

    u = rate_multiple(np.array([[3.0, 0.0], [3.0, 2.5]]), np.array([0.5, 0.5]), ctx)
    assert u.valid.shape[0] == 2
    # the opponent at (4, 0) splits the view from (3, 0) into two ranges
    assert u.valid[0].sum() == 2
    assert np.all(np.abs(u.target[u.valid][:, 0] - 6.0) < 1e-9)
    with pytest.raises(ValueError, match="origins"):
        rate_multiple(np.zeros(3), np.zeros(1), ctx)
    with pytest.raises(ValueError, match="time_to_kick"):
        rate_multiple(np.zeros((1, 2)), np.array([-1.0]), ctx)
    with pytest.raises(ValueError, match="exclude"):
        rate_multiple(np.zeros((1, 2)), np.zeros(1), ctx, np.zeros((1, 1), bool))


def test_uncovered_ranges_match_ray_sampling() -> None:
    # circles away from the goal line: a ray is covered iff it passes between a circle's tangents
    rng = np.random.default_rng(21)
    n, k = 60, 6
    origins = rng.uniform([-1.0, -1.0], [0.5, 1.0], (n, 2))
    centres = rng.uniform([0.6, -1.5], [1.6, 1.5], (n, k, 2))
    radii = rng.uniform(0.05, 0.3, (n, k))
    active = rng.random((n, k)) < 0.8
    u = uncovered_ranges(origins, POST_A, POST_B, centres, radii, active)
    for i in range(n):
        w = centres[i] - origins[i]
        d = np.hypot(w[:, 0], w[:, 1])
        if np.any(active[i] & (d <= radii[i])):
            assert not u.valid[i].any()
            continue
        phis = u.reference[i] + np.linspace(-u.full_width[i] / 2, u.full_width[i] / 2, 401)[1:-1]
        theta = np.arctan2(w[:, 1], w[:, 0])
        half = np.arcsin(np.clip(radii[i] / d, 0, 1))
        diff = np.abs((phis[:, None] - theta[None, :] + np.pi) % (2 * np.pi) - np.pi)
        covered = np.any(active[i][None, :] & (diff <= half[None, :]), axis=1)
        rel = phis - u.reference[i]
        v = u.valid[i]
        lo = u.offset[i][v] - u.width[i][v] / 2
        hi = u.offset[i][v] + u.width[i][v] / 2
        in_range = np.any(
            (rel[:, None] > lo[None, :] + 1e-9) & (rel[:, None] < hi[None, :] - 1e-9), axis=1
        )
        edge = np.any(np.abs(rel[:, None] - np.concatenate([lo, hi])[None, :]) < 1e-6, axis=1)
        assert np.all((in_range == ~covered) | edge), i


def test_uncovered_ranges_of_no_origins_and_no_obstacles() -> None:
    none = uncovered_ranges(
        np.zeros((0, 2)),
        POST_A,
        POST_B,
        np.zeros((0, 4, 2)),
        np.zeros((0, 4)),
        np.zeros((0, 4), bool),
    )
    assert none.best.shape == (0,)
    free = uncovered_ranges(
        np.zeros((2, 2)),
        POST_A,
        POST_B,
        np.zeros((2, 0, 2)),
        np.zeros((2, 0)),
        np.zeros((2, 0), bool),
    )
    # nothing blocks: the whole goal (about 0.49 rad from 2 m) is one uncovered range
    np.testing.assert_allclose(free.width[free.valid], [2 * np.arctan(0.25)] * 2)
    assert np.all(free.best == 1.0)


def test_shared_angle_ranges_equal_separate_calls() -> None:
    # sources, targets and finisher samples are rated in one call; every row must equal a
    # separate rate_multiple of that origin group
    from heuristics.rating import angle_range as ar

    rng = np.random.default_rng(4)
    for _ in range(3):
        world, b = random_passes(rng, 30, 11, 11, Field.div_a())
        ctx = RatingContext.build(world)
        shared = ar._shared_ranges(b, ctx)
        src = ar._rate_points(b.source, np.arange(len(b)), b, ctx)
        tgt = ar._rate_points(b.target, np.arange(len(b)), b, ctx)
        np.testing.assert_allclose(shared.source.best, src.best, atol=1e-12)
        np.testing.assert_allclose(shared.target.best, tgt.best, atol=1e-12)
        smp = shared.samples
        if smp.i_row.size:
            alone = ar._rate_points(smp.points, smp.rows[smp.i_row], b, ctx)
            np.testing.assert_allclose(shared.finisher_best, alone.best, atol=1e-12)
