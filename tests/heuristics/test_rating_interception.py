"""INTERCEPTION (spec §9.3): reference table, model agreement, dense-grid safety, behaviour."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from heuristics.ball import ChipBallTrajectory, FlatBallTrajectory
from heuristics.geometry import Field
from heuristics.moving_robot import accelerating_robot, stopping_robot
from heuristics.passes import PassBatch
from heuristics.rating import InterceptionConfig, RateCombination, RatingConfig, RatingContext
from heuristics.rating.interception import (
    BallProfiles,
    _candidates,
    interception_scores,
    penetration_function,
    score_function,
    time_ranges,
)
from tests.heuristics.test_rating_support import random_passes, spec_pass, spec_world


def _score(world: object, batch: PassBatch, **cfg: object) -> float:
    config = RatingConfig(interception=InterceptionConfig(**cfg))  # type: ignore[arg-type]
    return float(interception_scores(batch, RatingContext.build(world, config))[0])  # type: ignore[arg-type]


# ------------------------------------------------------------------ spec §9.3 reference table


def test_time_ranges_of_the_reference_passes() -> None:
    ctx = RatingContext.build(spec_world([(1.5, 0.6)]))
    for chip, expected in (
        (False, [[0, 0.454777], [0.454777, 0.999904]]),
        (True, [[0, 0.056385], [0.542359, 1.184323]]),
    ):
        b = spec_pass(chip)
        ranges, valid = time_ranges(
            b, BallProfiles.build(b, ctx.ball), ctx.world.field, ctx.config.interception
        )
        np.testing.assert_allclose(ranges[valid], expected, atol=2e-6)


@pytest.mark.parametrize(
    ("opp", "chip", "expected"),
    [
        ((1.5, 0.6), False, 0.987990),
        ((1.5, 0.6), True, 0.573508),
        ((1.5, 1.5), False, 1.0),
        ((1.5, 1.5), True, 0.872653),
        ((1.5, 0.05), False, 0.0),
        ((1.5, 0.05), True, 0.0),
    ],
)
def test_reference_table(opp: tuple, chip: bool, expected: float) -> None:
    assert _score(spec_world([opp]), spec_pass(chip)) == pytest.approx(expected, abs=0.01)


def test_reference_table_prepared_moving_opponent_and_marker() -> None:
    b = spec_pass(prep=0.3)
    normal = spec_world([(1.5, 1.5)], velocities=[(0.0, -1.0)])
    marker = spec_world([(1.5, 1.5)], velocities=[(0.0, -1.0)], markers=[True])
    assert _score(normal, b) == pytest.approx(1.0, abs=0.01)
    assert _score(marker, b) == pytest.approx(0.554206, abs=0.01)
    # normal opponent: both circles coincide during our preparation → binary branch = 1
    ctx = RatingContext.build(normal)
    s = score_function(b, ctx, 0, len(ctx.intercept) - 1, np.array([0.1, 0.2, 0.2696]))
    np.testing.assert_array_equal(s, [1.0, 1.0, 1.0])
    # without preparation-time handling the marker is no special case
    assert _score(marker, b, consider_preparation_time=False) == pytest.approx(
        _score(normal, b, consider_preparation_time=False)
    )


@pytest.mark.parametrize(("offset", "expected"), [(0.3, 1.0), (-0.3, 0.976456)])
def test_reference_table_scoring_offset(offset: float, expected: float) -> None:
    ctx = dataclasses.replace(
        RatingContext.build(spec_world([(1.5, 1.5)])), scoring_factor_offset=offset
    )
    assert interception_scores(spec_pass(), ctx)[0] == pytest.approx(expected, abs=0.01)


def test_score_function_matches_the_release_at_its_brent_points() -> None:
    # spec table: minima 1.682195 at t 0.436215 and 0.987990 at t 0.981129
    ctx = RatingContext.build(spec_world([(1.5, 0.6)]))
    s = score_function(spec_pass(), ctx, 0, len(ctx.intercept) - 1, np.array([0.436215, 0.981129]))
    np.testing.assert_allclose(s, [1.682195, 0.987990], atol=1e-5)


def test_exact_minimum_without_time_tolerance() -> None:
    # the score falls until the end of the range; with no tolerance the minimum is at the end
    ctx = RatingContext.build(spec_world([(1.5, 0.6)]))
    end = score_function(spec_pass(), ctx, 0, len(ctx.intercept) - 1, np.array([0.999904]))[0]
    got = _score(
        spec_world([(1.5, 0.6)]), spec_pass(), time_tolerance=0.0, relative_time_tolerance=0.0
    )
    assert got == pytest.approx(end, abs=1e-6)
    assert got < 0.987990


# ------------------------------------------------------------------ models agree with the modules


def test_ball_profiles_agree_with_the_ball_model() -> None:
    rng = np.random.default_rng(3)
    n = 40
    src = rng.uniform(-3, 3, (n, 2))
    ang = rng.uniform(-np.pi, np.pi, n)
    speed = rng.uniform(0.5, 6.2, n)
    chip = rng.random(n) < 0.5
    horiz = np.where(chip, speed / np.sqrt(2), speed)
    kv = np.column_stack(
        [horiz * np.cos(ang), horiz * np.sin(ang), np.where(chip, speed / np.sqrt(2), 0.0)]
    )
    b = PassBatch(
        source=src,
        target=src + np.column_stack([np.cos(ang), np.sin(ang)]),
        kick_vel=kv,
        kick_speed=speed,
        duration=np.ones(n),
        receiving_speed=np.ones(n),
        shooter=np.zeros(n, np.int64),
        receiver=np.ones(n, np.int64),
        redirect=np.zeros(n, bool),
        preparation_time=np.zeros(n),
        impact_time=np.zeros(n),
    )
    ctx = RatingContext.build(spec_world([]))
    prof = BallProfiles.build(b, ctx.ball)
    t = np.linspace(0.0, 4.0, 41)
    pos = prof.position(src, np.broadcast_to(t, (n, t.size)))
    for i in range(n):
        if chip[i]:
            ref = ChipBallTrajectory.from_kick(src[i], kv[i], ctx.ball).pos_at(t)[:, :2]
        else:
            ref = FlatBallTrajectory.from_kick(src[i], kv[i, :2], ctx.ball).pos_at(t)
        np.testing.assert_allclose(pos[i], ref, atol=1e-9)


@pytest.mark.parametrize("speed", [0.0, 0.8, 2.0, 3.1, 4.5])
def test_circles_agree_with_moving_robot(speed: float) -> None:
    vel = (speed * 0.6, -speed * 0.8)
    world = spec_world([(1.0, 2.0)], velocities=[vel])
    ctx = RatingContext.build(world)
    cfg = ctx.config.interception
    b = spec_pass()
    # a pass along +x far from the robot: the score function exposes the circles via
    # penetration = |C − P| − r_slow − radius; compare the circle pair directly instead
    from heuristics.rating import _interception_kernels as ik
    from heuristics.rating import interception as itc

    p = ctx.intercept.table[[-1]]
    t = np.linspace(0.0, 2.5, 26)[None, :]
    cf, rf = itc._fast(p, t, itc._col(p, itc._R_FAST), True)
    cs, rs = itc._slow(p, t, itc._col(p, itc._R_SLOW), cfg)
    lim = world.their_limits
    fast = accelerating_robot(
        world.their_pos[1],
        world.their_vel[1],
        lim.v_max,
        lim.acc_max,
        cfg.dist_to_robot,
        cfg.fast_reaction_time,
    )
    slow = stopping_robot(
        world.their_pos[1],
        world.their_vel[1],
        cfg.slow_vel,
        cfg.slow_acc,
        cfg.slow_brk,
        cfg.dist_to_robot,
        cfg.slow_reaction_time,
    )
    for mine_c, mine_r, robot in ((cf, rf, fast), (cs, rs, slow)):
        centre, radius = robot.horizon(t[0])
        d = p[0, ik.DX : ik.DY + 1]
        np.testing.assert_allclose(world.their_pos[1] + mine_c[0][:, None] * d, centre, atol=1e-9)
        np.testing.assert_allclose(mine_r[0] + cfg.dist_to_robot, radius, atol=1e-9)
    assert b.is_chip.sum() == 0


def test_interception_robot_reference_circles() -> None:
    # spec §13.5 (H): opponent vMax 3 / aMax 3 at the origin, velocity (v, 0)
    from heuristics.rating import interception as itc

    cases = [
        (0.5, 0.0, 0.0, 0.0, 0.5165, 0.0, 0.1856),
        (1.0, 0.0, 0.0, 0.0, 1.6415, 0.0, 0.3531),
        (1.0, 1.0, 0.0, 0.916667, 1.558167, 0.5062, 0.4353),
        (1.0, 2.0, 0.0, 1.666667, 1.308167, 1.0782, 0.2633),
        (1.0, 0.0, 0.3, 0.0, 0.8765, 0.0, 0.2376),
        (2.0, 1.5, 0.0, 1.5, 4.2665, 1.3422, 1.3493),
    ]
    cfg = InterceptionConfig()
    for t_h, v, t_add, fc, fr, sc, sr in cases:
        bots = itc.InterceptionBots.build(
            np.zeros((1, 2)),
            np.array([[v, 0.0]]),
            np.zeros(1, bool),
            np.zeros(1, np.int64),
            np.array([3.0]),
            np.array([3.0]),
            np.zeros(1, bool),
            cfg,
        )
        p = bots.table
        t = np.array([[t_h]])
        c1, r1 = itc._fast(p, t, itc._col(p, itc._R_FAST) + t_add, False)
        c2, r2 = itc._slow(p, t, itc._col(p, itc._R_SLOW) + t_add, cfg)
        np.testing.assert_allclose([c1[0, 0], r1[0, 0] + 0.1415], [fc, fr], atol=2e-4)
        np.testing.assert_allclose([c2[0, 0], r2[0, 0] + 0.1415], [sc, sr], atol=2e-4)


# ------------------------------------------------------------------ never miss an interception


def _dense(ctx: RatingContext, b: PassBatch, i: int) -> tuple[float, float]:
    """(minimum penetration, minimum score on the scored part) on a 1 ms grid."""
    cfg = ctx.config.interception
    prof = BallProfiles.build(b, ctx.ball)
    ranges, valid = time_ranges(b, prof, ctx.world.field, cfg)
    cand = _candidates(b, ctx, b.preparation_time)
    pen_min, score_min = np.inf, np.inf
    for j in np.flatnonzero(cand[i]):
        for r in np.flatnonzero(valid[i]):
            lo, hi = ranges[i, r]
            ts = np.append(np.arange(lo, hi, 0.001), hi)
            pen_min = min(pen_min, float(penetration_function(b, ctx, i, j, ts).min()))
            tl = cfg.time_tolerance + cfg.relative_time_tolerance * abs(lo)
            th = cfg.time_tolerance + cfg.relative_time_tolerance * abs(hi)
            inner = ts[(ts >= lo + tl) & (ts <= hi - th)] if hi - lo > tl + th else ts[:0]
            if inner.size:
                score_min = min(score_min, float(score_function(b, ctx, i, j, inner).min()))
    return pen_min, score_min


@pytest.mark.parametrize("seed", range(6))
def test_never_misses_an_interception_of_a_dense_grid(seed: int) -> None:
    rng = np.random.default_rng(seed)
    world, b = random_passes(rng, 12, n_ours=6, n_theirs=int(rng.integers(2, 8)))
    world = world.replace(their_markers=rng.random(world.n_theirs) < 0.4)
    b = dataclasses.replace(b, preparation_time=rng.uniform(0.0, 1.0, len(b)))
    ctx = RatingContext.build(world)
    mine = interception_scores(b, ctx)
    for i in range(len(b)):
        pen_min, score_min = _dense(ctx, b, i)
        if pen_min <= 0:
            assert mine[i] == 0.0, (seed, i, pen_min)
        elif np.isfinite(score_min):
            dense = np.clip(score_min - 0.1 * b.is_chip[i], 0.0, 1.0)
            assert mine[i] <= dense + 0.03, (seed, i)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(6, 60))
def test_never_misses_an_interception_of_a_dense_grid_many(seed: int) -> None:
    test_never_misses_an_interception_of_a_dense_grid(seed)


def chip_landing_at_the_end() -> PassBatch:
    """The spec chip (0, 0) → (3, 0) with its duration cut 5 ms after the first touchdown.

    Its second range [fall below 150 mm, end] then splits at the touchdown into two pieces
    (hop 0, hop 1), and the second piece lies entirely inside the range's end tolerance band:
    it has no scored part, only its penetration counts.
    """
    b = spec_pass(chip=True)
    touchdown = float(BallProfiles.build(b, RatingContext.build(spec_world([])).ball).t0[0, 1])
    return dataclasses.replace(b, duration=np.array([touchdown + 0.005]))


@pytest.mark.parametrize("skip", [True, False])
@pytest.mark.parametrize("x", [1.1, 1.2, 1.3])
def test_a_piece_inside_a_tolerance_band_is_not_scored_outside_its_range(
    x: float, skip: bool
) -> None:
    # Regression: such a piece was gridded from its start back to start − 1 s, and the scores
    # there counted: the ball of the piece's hop extrapolated backwards, i.e. on the ground
    # under the first hop's flight (and at negative times). An opponent standing under the
    # flight path, whom the chip clears, was rated as intercepting it (0 instead of ~0.2–0.7).
    b = chip_landing_at_the_end()
    cfg = RatingConfig(interception=InterceptionConfig(skip_by_bound=skip))
    ctx = RatingContext.build(spec_world([(x, 0.0)]), cfg)
    icfg = ctx.config.interception
    prof = BallProfiles.build(b, ctx.ball)
    ranges, valid = time_ranges(b, prof, ctx.world.field, icfg)
    _, (lo, hi) = ranges[valid]
    touchdown = prof.t0[0, 1]
    tol_lo = icfg.time_tolerance + icfg.relative_time_tolerance * lo
    tol_hi = icfg.time_tolerance + icfg.relative_time_tolerance * hi
    # the construction: a scored part exists, and the piece after the touchdown lies in the
    # end band
    assert lo < touchdown < hi and hi - lo > tol_lo + tol_hi
    assert hi - touchdown < tol_hi
    mine = interception_scores(b, ctx)[0]
    pen_min, score_min = _dense(ctx, b, 0)
    assert pen_min > 0
    dense = score_min - icfg.chip_kick_penalty
    assert 0.1 < dense < 0.9
    # (the minimiser's minimum is a global one, a little below the 1 ms grid's)
    assert mine == pytest.approx(dense, abs=0.01)


# ------------------------------------------------------------------ behaviour


def test_falls_as_an_opponent_steps_onto_the_line() -> None:
    b = spec_pass()
    ys = [2.5, 1.5, 1.0, 0.8, 0.6, 0.4, 0.25, 0.1]
    scores = [_score(spec_world([(1.5, y)]), b) for y in ys]
    assert np.all(np.diff(scores) <= 1e-9), scores
    assert scores[0] == 1.0 and scores[-1] == 0.0


def test_chip_penalty_and_nothing_collected() -> None:
    # no robot near the line: nothing collected → 1, no chip penalty
    far = spec_world([(-4.0, 4.0)])
    assert _score(far, spec_pass(chip=True)) == 1.0
    # an opponent far enough to score > 1.1 → 1 after the penalty
    assert _score(spec_world([(1.5, 1.5)]), spec_pass(chip=True)) < 1.0
    assert _score(spec_world([(1.5, 0.6)]), spec_pass(chip=True), chip_kick_penalty=0.0) == (
        pytest.approx(0.673508, abs=0.01)
    )


def test_keepers_shooter_and_receiver_are_ignored() -> None:
    b = spec_pass()
    # their keeper (row 0) on the line does not count
    w = spec_world([(-4.0, 4.0)])
    w = w.replace(their_pos=np.array([[1.5, 0.0], [-4.0, 4.0]]))
    assert _score(w, b) == 1.0
    # our robots: keeper (row 0), shooter (1) and receiver (2) on the line do not count,
    # another own robot on the line blocks the pass (binary)
    ours = ((1.0, 0.0), (1.5, 0.0), (2.0, 0.0), (-3.0, 3.0))
    w = spec_world([(-4.0, 4.0)], ours=ours)
    assert _score(w, b) == 1.0
    w = spec_world([(-4.0, 4.0)], ours=(*ours[:3], (1.5, 0.05)))
    assert _score(w, b) == 0.0
    # ... but only within 3 m of the source
    w = spec_world([(-4.0, 4.0)], ours=(*ours[:3], (4.0, 0.02)))
    b5 = dataclasses.replace(spec_pass(), target=np.array([[3.0, 0.0]]))
    assert _score(w, b5) == 1.0


def test_own_robot_near_the_source_makes_a_chip_at_most_0_9() -> None:
    # an own robot counts as a collected score of 1 (spec step 4), so the chip penalty applies
    w = spec_world([(-4.0, 4.0)], ours=((-5.5, 0.0), (-0.1, 0.0), (3.1, 0.0), (0.5, 2.0)))
    assert _score(w, spec_pass(chip=True)) == pytest.approx(0.9)
    assert _score(w, spec_pass()) == 1.0


def test_ball_inside_their_penalty_area_is_not_interceptable() -> None:
    # a pass into their penalty area region: an opponent standing inside it is ignored there
    field = Field.div_b()
    w = spec_world([(4.0, 0.05)], field=field, ours=((-4.0, 0.0), (1.9, 0.0), (4.4, 0.0)))
    b = dataclasses.replace(
        spec_pass(), source=np.array([[2.0, 0.0]]), target=np.array([[4.3, 0.0]])
    )
    ctx = RatingContext.build(w)
    prof = BallProfiles.build(b, ctx.ball)
    ranges, valid = time_ranges(b, prof, field, ctx.config.interception)
    d_end = prof.dist_at(ranges[valid][:, 1][None, :])[0]
    assert np.all(d_end <= 1.5 + 1e-6)  # ranges stop at their area's front line (x = 3.5)
    assert _score(w, b) == 1.0


def test_rate_combinations() -> None:
    w = spec_world([(1.5, 0.6), (1.0, -0.7)])
    b = spec_pass()
    small = _score(w, b)
    recip = _score(w, b, rate_combination=RateCombination.RECIPROCAL_SUM)
    counter = _score(w, b, rate_combination=RateCombination.COUNTER_PROBABILITY)
    assert 0.0 <= recip < small <= 1.0
    assert 0.0 <= counter <= 1.0
    blocked = spec_world([(1.5, 0.05), (1.0, -0.7)])
    for comb in RateCombination:
        assert _score(blocked, b, rate_combination=comb) == 0.0


def test_batch_equals_single_pass_ratings() -> None:
    rng = np.random.default_rng(11)
    world, b = random_passes(rng, 20, 6, 6)
    ctx = RatingContext.build(world)
    together = interception_scores(b, ctx)
    alone = np.array([interception_scores(b.take([i]), ctx)[0] for i in range(len(b))])
    np.testing.assert_allclose(together, alone, atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_skipping_by_bound_does_not_change_the_scores(seed: int) -> None:
    rng = np.random.default_rng(100 + seed)
    world, b = random_passes(rng, 30, 6, 8, Field.div_a())
    fast = interception_scores(b, RatingContext.build(world))
    full_cfg = RatingConfig(interception=InterceptionConfig(skip_by_bound=False))
    full = interception_scores(b, RatingContext.build(world, full_cfg))
    np.testing.assert_allclose(fast, full, atol=2e-3)
    assert np.array_equal(fast == 0, full == 0)


@pytest.mark.parametrize(
    ("v_max", "acc", "speed"),
    [
        (3.0, 3.5, 0.0),
        (3.0, 3.5, 2.0),
        (5.0, 1.0, 0.0),
        (5.0, 1.0, 4.0),
        (2.0, 0.5, 2.1),
        (3.0, 2.0, 4.5),
    ],
)
def test_fast_circles_agree_with_moving_robot_up_to_long_horizons(
    v_max: float, acc: float, speed: float
) -> None:
    # covers the cruise phase, the final braking towards ±20 m and triangular profiles (no
    # cruise when v_max² / acc is large)
    from heuristics.rating import _interception_kernels as ik
    from heuristics.rating import interception as itc

    cfg = InterceptionConfig()
    vel = np.array([[speed * 0.8, speed * 0.6]])
    bots = itc.InterceptionBots.build(
        np.array([[0.5, -0.5]]),
        vel,
        np.zeros(1, bool),
        np.zeros(1, np.int64),
        np.array([v_max]),
        np.array([acc]),
        np.zeros(1, bool),
        cfg,
    )
    p = bots.table
    t = np.linspace(0.0, 14.0, 141)[None, :]
    c, r = itc._fast(p, t, itc._col(p, itc._R_FAST), True)
    robot = accelerating_robot(np.array([0.5, -0.5]), vel[0], v_max, acc, cfg.dist_to_robot, 0.0)
    centre, radius = robot.horizon(t[0])
    d = p[0, ik.DX : ik.DY + 1]
    np.testing.assert_allclose(np.array([0.5, -0.5]) + c[0][:, None] * d, centre, atol=1e-6)
    np.testing.assert_allclose(r[0] + cfg.dist_to_robot, radius, atol=1e-6)
    np.testing.assert_allclose(itc._fast_radius(p, np.zeros(1, np.int64), t[0][:10]), r[0][:10])


# ------------------------------------------------------------------ fast kernels vs plain formulas


def _plain_evaluate(
    p: np.ndarray, t: np.ndarray, factor: float, cfg: InterceptionConfig
) -> tuple[np.ndarray, ...]:
    """The score evaluation written plainly with ``_fast`` / ``_slow`` (``p`` (J, C) job
    parameters, ``t`` (J, X)): (score, pen, dx, dy, r_slow, span)."""
    from heuristics.rating import _interception_kernels as k
    from heuristics.rating import interception as itc

    t_h = t + itc._col(p, k.SHIFT)
    c_fast, r_fast = itc._fast(p, t_h, itc._col(p, k.RFA), True)
    c_slow, r_slow = itc._slow(p, t_h, itc._col(p, k.RSA), cfg)
    c = 0.5 * (c_fast + c_slow)
    tau = t - itc._col(p, k.TK)
    s = itc._col(p, k.SK) + tau * (itc._col(p, k.VK) + itc._col(p, k.HK) * tau)
    dx = itc._col(p, k.WX) + itc._col(p, k.DX) * c - itc._col(p, k.UX) * s
    dy = itc._col(p, k.WY) + itc._col(p, k.DY) * c - itc._col(p, k.UY) * s
    dist = np.sqrt(dx * dx + dy * dy)
    radius = cfg.dist_to_robot
    pen = dist - r_slow - radius
    span = r_fast - r_slow
    wide = span > 1e-12
    score = np.where(wide, pen * (factor / np.where(wide, span, 1.0)), (dist > radius) * 1.0)
    return score, pen, dx, dy, r_slow, span


def _random_jobs(rng: np.random.Generator, n_jobs: int) -> tuple[np.ndarray, RatingContext]:
    """Job parameter rows (J, N_PARAMS) of random (pass, robot, ball segment) triples."""
    from heuristics.rating import _interception_kernels as k

    world, b = random_passes(rng, 24, 6, 8, Field.div_a())
    world = world.replace(their_markers=rng.random(world.n_theirs) < 0.4)
    ctx = RatingContext.build(world)
    prof = BallProfiles.build(b, ctx.ball)
    table = ctx.intercept.table
    i = rng.integers(0, len(b), n_jobs)
    bot = rng.integers(0, len(table), n_jobs)
    seg = rng.integers(0, 2, n_jobs)
    p = np.empty((n_jobs, k.N_PARAMS))
    p[:, : k.N_BOT_COLS] = table[bot]
    p[:, k.WX] = table[bot, k.PX] - b.source[i, 0]
    p[:, k.WY] = table[bot, k.PY] - b.source[i, 1]
    p[:, k.UX : k.UY + 1] = prof.direction[i]
    shift = np.where(rng.random(n_jobs) < 0.5, rng.uniform(0.0, 1.0, n_jobs), 0.0)
    p[:, k.SHIFT] = shift
    p[:, k.RFA] = table[bot, k.R_FAST] + shift[::-1]
    p[:, k.RSA] = table[bot, k.R_SLOW] + shift[::-1]
    p[:, k.TK] = prof.t0[i, seg]
    p[:, k.SK] = prof.s0[i, seg]
    p[:, k.VK] = prof.v0[i, seg]
    p[:, k.HK] = 0.5 * prof.a[i, seg]
    p[:, k.PATH] = 0.0  # no known own-robot paths
    return p, ctx


@pytest.mark.parametrize("horizon", [2.0, 12.0])
def test_compiled_evaluation_equals_the_plain_formulas(horizon: float) -> None:
    # the kernel's evaluation must give the plain _fast/_slow formulas bit for bit, also
    # for horizons in the fast robot's final braking phase (12 s) and at negative times
    from heuristics.rating import _interception_kernels as k
    from heuristics.rating import interception as itc

    rng = np.random.default_rng(11)
    for _ in range(3):
        p, ctx = _random_jobs(rng, 60)
        cfg = ctx.config.interception
        t = rng.uniform(-0.2, horizon, (60, 7))
        t[:, 0] = 0.0
        conf = itc._kernel_conf(cfg, 0.9, itc._accel_bound(ctx))
        fast = k.evaluate_many(p, t, conf, ctx.intercept.paths)
        plain = _plain_evaluate(p, t, 0.9, cfg)
        keys = ("score", "pen", "dx", "dy", "r_slow", "span")
        for key, got, want in zip(keys, fast, plain, strict=True):
            np.testing.assert_array_equal(got, want, key)


def test_pruning_by_the_pass_upper_bound_changes_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    # the kernel drops jobs whose lower bound exceeds a score the pass already reaches: the
    # scores must be the same bit for bit with and without it (and it must drop something)
    from heuristics.rating import interception as itc

    rng = np.random.default_rng(5)
    dropped = 0
    for _ in range(6):
        world, b = random_passes(rng, 40, 11, 11, Field.div_a())
        ctx = RatingContext.build(world)
        monkeypatch.setattr(itc, "_PRUNE_MIN_JOBS", 10**9)
        plain, counts = itc._scores_and_counts(b, ctx)
        assert counts[2] == 0
        monkeypatch.setattr(itc, "_PRUNE_MIN_JOBS", 0)
        pruned, counts = itc._scores_and_counts(b, ctx)
        dropped += counts[2]
        np.testing.assert_array_equal(pruned, plain)
    assert dropped > 0


def test_context_interception_table_equals_a_direct_build() -> None:
    # RatingContext takes the interception robots from the obstacle table (one build per frame)
    from heuristics.rating import interception as itc

    rng = np.random.default_rng(2)
    for _ in range(3):
        world, _ = random_passes(rng, 4, 11, 11, Field.div_a())
        ctx = RatingContext.build(world)
        bots = ctx.bots
        keep = ~bots.is_their_keeper
        direct = itc.InterceptionBots.build(
            bots.pos[keep],
            bots.vel[keep],
            bots.is_ours[keep],
            bots.index[keep],
            bots.v_max[keep],
            bots.acc_max[keep],
            bots.is_marker[keep],
            ctx.config.interception,
        )
        np.testing.assert_array_equal(ctx.intercept.table, direct.table)
        np.testing.assert_array_equal(ctx.intercept.is_ours, direct.is_ours)
        np.testing.assert_array_equal(ctx.intercept.index, direct.index)
        np.testing.assert_array_equal(ctx.intercept.is_marker, direct.is_marker)
