"""The compiled kernels of the interception rater and the bang-bang bisection against
straightforward references: the plain spec loop and a dense time grid; with the edge cases
(zero distance, zero speed, already at the target, chips, no opponents)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from heuristics import _bang_bang_solver as bbs
from heuristics import bang_bang as bb
from heuristics.geometry import Field
from heuristics.passes import PassBatch
from heuristics.rating import InterceptionConfig, RatingConfig, RatingContext
from heuristics.rating import _interception_kernels as kernels
from heuristics.rating import interception as itc
from tests.heuristics.test_rating_interception import chip_landing_at_the_end
from tests.heuristics.test_rating_support import random_passes, spec_pass, spec_world


def _edge_batch(rng: np.random.Generator, world_batch: PassBatch) -> PassBatch:
    """The batch plus passes with edge-case kicks: zero speed, source on the target, a slow
    roll, a steep high chip (many hops) and a chip that barely leaves the ground."""
    b = world_batch
    n = len(b)
    extra = 5
    idx = rng.integers(0, n, extra)
    e = b.take(idx)
    kv = e.kick_vel.copy()
    kv[0] = 0.0  # zero kick speed
    kv[2] = [1e-6, 0.0, 0.0]  # already rolling
    kv[3] = [0.8, 0.3, 6.5]  # high chip: many hops
    kv[4] = [2.0, -1.0, 0.05]  # chip below the hop threshold
    tgt = e.target.copy()
    tgt[1] = e.source[1]  # zero distance
    e = dataclasses.replace(e, kick_vel=kv, target=tgt)
    fields = {
        f.name: np.concatenate([getattr(b, f.name), getattr(e, f.name)])
        for f in dataclasses.fields(b)
    }
    return PassBatch(**fields)


def _cases(seed: int) -> list[tuple[RatingContext, PassBatch]]:
    rng = np.random.default_rng(seed)
    out = []
    for n_theirs, field in ((6, Field.div_b()), (11, Field.div_a()), (1, Field.div_b())):
        world, b = random_passes(rng, 30, 6, n_theirs, field)
        world = world.replace(their_markers=rng.random(world.n_theirs) < 0.4)
        b = dataclasses.replace(b, preparation_time=rng.uniform(0.0, 1.0, len(b)))
        out.append((RatingContext.build(world), _edge_batch(rng, b)))
    return out


def test_no_robots_no_ranges_and_empty_batches() -> None:
    # no opponent (and only the three own robots that never count): nothing is collected
    w = spec_world([], ours=((-5.5, 0.0), (-0.1, 0.0), (3.1, 0.0)))
    ctx = RatingContext.build(w)
    for chip in (False, True):
        assert itc.interception_scores(spec_pass(chip), ctx)[0] == 1.0
    assert itc.interception_scores(spec_pass().take(np.zeros(0, np.int64)), ctx).shape == (0,)
    # a zero-speed pass has no interceptable range: 1 as well
    b = dataclasses.replace(spec_pass(), kick_vel=np.zeros((1, 3)))
    assert itc.interception_scores(b, RatingContext.build(spec_world([(1.5, 0.05)])))[0] == 1.0


def _dense_rating(ctx: RatingContext, b: PassBatch) -> np.ndarray:
    """SMALLEST rating from a 1 ms grid over every candidate's every range (the spec's
    definition evaluated plainly, with the score function of the rater)."""
    cfg = ctx.config.interception
    prof = itc.BallProfiles.build(b, ctx.ball)
    ranges, valid = itc.time_ranges(b, prof, ctx.world.field, cfg)
    cand = itc._candidates(b, ctx, b.preparation_time)
    out = np.ones(len(b))
    for i in range(len(b)):
        best, hit, any_job = np.inf, False, False
        for j in np.flatnonzero(cand[i]):
            for r in np.flatnonzero(valid[i]):
                any_job = True
                lo, hi = ranges[i, r]
                ts = np.append(np.arange(lo, hi, 0.001), hi)
                hit |= bool(itc.penetration_function(b, ctx, i, j, ts).min() <= 0)
                tl = cfg.time_tolerance + cfg.relative_time_tolerance * abs(lo)
                th = cfg.time_tolerance + cfg.relative_time_tolerance * abs(hi)
                inner = ts[(ts >= lo + tl) & (ts <= hi - th)]
                if hi - lo > tl + th and inner.size:
                    best = min(best, float(itc.score_function(b, ctx, i, j, inner).min()))
        if any_job:
            raw = 0.0 if hit else best - cfg.chip_kick_penalty * b.is_chip[i]
            out[i] = min(max(raw, 0.0), 1.0)
    return out


@pytest.mark.parametrize("seed", range(2))
def test_rating_kernel_agrees_with_a_dense_grid_both_ways(seed: int) -> None:
    rng = np.random.default_rng(40 + seed)
    world, b = random_passes(rng, 10, 6, int(rng.integers(2, 7)))
    b = dataclasses.replace(b, preparation_time=rng.uniform(0.0, 0.6, len(b)))
    ctx = RatingContext.build(world)
    mine = itc.interception_scores(b, ctx)
    dense = _dense_rating(ctx, b)
    assert np.array_equal(mine == 0, dense == 0)
    np.testing.assert_allclose(mine, dense, atol=0.03)
    assert np.any((mine > 0) & (mine < 1))


_RATE_SOURCE = kernels.rate.py_func  # type: ignore[attr-defined]
"""The rating kernel as plain Python (numba keeps the source function)."""


def _times_outside_their_piece(
    b: PassBatch, ctx: RatingContext, monkeypatch: pytest.MonkeyPatch
) -> tuple[list[tuple[int, float, float]], int]:
    """Run the rating kernel's Python source (``rate.py_func``) pass by pass with a recording
    ``evaluate``: the (pass, ball-segment start, time) of every evaluation outside the job's
    piece (spec §9.3: inside a valid range, and inside the ball segment whose quadratic the job
    evaluates), and the number of evaluations."""
    real = kernels.evaluate
    log: list[tuple[float, float]] = []

    def recording(p: np.ndarray, t: float, *rest: float) -> tuple[float, ...]:
        log.append((float(p[kernels.TK]), float(t)))
        return real(p, t, *rest)

    monkeypatch.setattr(kernels, "evaluate", recording)
    monkeypatch.setattr(kernels, "rate", _RATE_SOURCE)
    cfg = ctx.config.interception
    outside, n_eval = [], 0
    for i in range(len(b)):
        one = b.take([i])
        log.clear()
        itc.interception_scores(one, ctx)
        n_eval += len(log)
        prof = itc.BallProfiles.build(one, ctx.ball)
        ranges, valid = itc.time_ranges(one, prof, ctx.world.field, cfg)
        starts = prof.t0[0]
        for tk, t in log:
            seg = int(np.flatnonzero(starts == tk)[-1])
            nxt = starts[seg + 1] if seg + 1 < starts.size else np.inf
            seg_end = nxt if np.isfinite(nxt) else prof.t_rest[0]
            in_range = any(lo - 1e-9 <= t <= hi + 1e-9 for lo, hi in ranges[0][valid[0]])
            if not (in_range and tk - 1e-9 <= t <= seg_end + 1e-9):
                outside.append((i, tk, t))
    return outside, n_eval


@pytest.mark.parametrize("skip", [True, False])
def test_every_evaluated_time_lies_inside_its_piece(
    skip: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Regression: a piece entirely inside a tolerance band (here: the chip touches down 5 ms
    # before its end) was gridded from its start back to start − 1 s, down to negative times.
    cfg = RatingConfig(interception=InterceptionConfig(skip_by_bound=skip))
    band = chip_landing_at_the_end()
    touchdown = float(
        itc.BallProfiles.build(band, RatingContext.build(spec_world([])).ball).t0[0, 1]
    )
    for x in (1.0, 1.3, 1.6):
        ctx = RatingContext.build(spec_world([(x, 0.0)]), cfg)
        outside, n_eval = _times_outside_their_piece(band, ctx, monkeypatch)
        assert n_eval > 0
        assert outside == [], (x, outside[:5])
    # ... and where it matters (the opponent near the touchdown): the piece was evaluated
    ctx = RatingContext.build(spec_world([(1.6, 0.0)]), cfg)
    real = kernels.evaluate
    seen: list[float] = []

    def recording(p: np.ndarray, t: float, *rest: float) -> tuple[float, ...]:
        if p[kernels.TK] == touchdown:
            seen.append(float(t))
        return real(p, t, *rest)

    monkeypatch.setattr(kernels, "evaluate", recording)
    monkeypatch.setattr(kernels, "rate", _RATE_SOURCE)
    itc.interception_scores(band, ctx)
    assert seen and min(seen) >= touchdown
    # random worlds with preparation times and markers, and the edge-case kicks
    ctx, b = _cases(3)[0]
    ctx = RatingContext.build(ctx.world, cfg)
    outside, n_eval = _times_outside_their_piece(b.take(np.arange(0, len(b), 3)), ctx, monkeypatch)
    assert n_eval > 100
    assert outside == [], outside[:5]


# ------------------------------------------------------------------ bang-bang α bisection


def _loop_alpha(
    s0: np.ndarray, s1: np.ndarray, v0: np.ndarray, vm: float, am: float, asyn: bool
) -> tuple[float, float]:
    """The spec §4.2 loop for one problem in plain Python floats (math.cos/sin)."""
    alpha = math.pi / 4
    tx = ty = 0.0
    for k, inc in enumerate(bbs._INCREMENTS):
        angle = alpha + (math.pi / 2 - alpha) * 0.5 if asyn else alpha
        c, s = math.cos(angle), math.sin(angle)
        t = bbs._generate_1d(
            s0, s1, v0, np.array([vm * c, vm * s]), np.array([am * c, am * s])
        ).total_time
        tx, ty = float(t[0]), float(t[1])
        if abs(tx - ty) < bb.SYNC_ACCURACY or k == len(bbs._INCREMENTS) - 1:
            break
        alpha = alpha - inc if tx > ty else alpha + inc
    return alpha, max(tx, ty)


@pytest.mark.parametrize("asyn", [False, True])
def test_bisection_kernel_equals_the_plain_loop_with_edge_cases(asyn: bool) -> None:
    rng = np.random.default_rng(8 + asyn)
    n = 60
    s0 = rng.uniform(-5, 5, (n, 2))
    s1 = rng.uniform(-5, 5, (n, 2))
    v0 = rng.normal(0.0, 1.5, (n, 2))
    s1[:6] = s0[:6]  # already at the target ...
    v0[:3] = 0.0  # ... and at rest
    s1[6:9, 0] = s0[6:9, 0]  # zero distance on one axis
    v0[9:12] = [[3.2, 0.0], [0.0, -3.1], [2.0, 2.0]]  # at / above v_max
    vm, am = 2.5, 3.0
    v0 = bbs._adapt_vel_2d(v0, np.full(n, vm))
    alpha, total = bbs._bisect_alpha(s0.T, s1.T, v0.T, np.full(n, vm), np.full(n, am), asyn)
    for i in range(n):
        a, t = _loop_alpha(s0[i], s1[i], v0[i], vm, am, asyn)
        assert alpha[i] == a, i
        assert total[i] == t, i
    assert np.all(total[:3] == 0.0)
