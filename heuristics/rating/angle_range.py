"""Goal-kick raters (paper §2.3, spec §9.5–9.7): the parts of their goal no robot can block.

**Angle ranges** (spec §9.5 ``AngleRangeGenerator``). Seen from an origin, the goal (post to
post) spans an angle measured relative to the direction towards the bisector point of the
angle (post₁, origin, post₂) on the goal line. Every obstacle circle covers the angle between
its two tangents (a tangent point behind the goal line is replaced by the nearest intersection
of the circle with the goal segment); a circle containing the origin covers everything. The
*uncovered* ranges are the full range minus all covered ranges. Each uncovered range scores
``min(width / probably_a_goal_angle, 1)`` (0.3 rad) and points at the goal where the ray through
its middle meets the goal line.

**Obstacles** (spec §9.5 ``MovingObstacleGen``): every considered robot (both teams, not our
keeper) becomes an accelerating moving robot (own limits, radius robot + ball = 0.1115 m,
reaction 0.1 s) placed where it will be ``t_r = time_before_kick + 0.12 s`` from now (constant
velocity). ``time_before_kick = time_to_kick · relative(|v|, 0, 1.5)`` (0 outside the field grown
by 0.36 m): robots only get the pass's time to react if they are already moving.
``time_to_kick = preparation_time + 0.5·duration``. Opponents get the horizon
``min(2, T_ball(|p_r − origin|, 6.5 m/s) + 0.1·t_r − 0.12)`` (the time a 6.5 m/s shot needs to
pass them); our robots the horizon 0 (just their body: they do not try to block).

**[QUIRK fixed]** (Decision 2) The release also uses the pass's own shooter and receiver as
obstacles: the receiver standing at the target covers the target (GOAL_KICK 0 for a target
within 0.1115 m of its predicted position, e.g. the generation-circle centre) and the shooter
covers the source. Here both are excluded from their own pass's obstacles
(``GoalKickConfig.exclude_shooter_and_receiver``, default ``True``; ``False`` reproduces the
release).

Raters, with ``rate(o)`` the best uncovered-range score from ``o`` (0 if none):

* GOAL_KICK (§9.5, Decision 5): ``rate(target)``, the chance to score from the target (paper:
  "the chance to score from this position"). The release's ``min(relative(rate(target) −
  rate(source), 0, 0.5), rate(target))`` is the option ``GoalKickConfig.improvement_over_source``
  (on in ``PipelineConfig.release()``): with the shooter excluded it rates an *improvement* over
  shooting now (an open goal at both ends gives ≈ 0.015), which the release never effectively
  computed (its shooter covered the source, so ``rate(source)`` ≈ 0).
* REDIRECT_GOAL_KICK (§9.6): over the uncovered ranges (score ``s_r``, goal point ``G``) from
  the target, the best ``min(relative(s_r − rate(source), 0, 0.5), s_r) · (1 − relative(angle,
  lo, hi))`` with ``angle`` the redirect angle ∠(source − target, G − target). Defaults: the
  paper's "1 below 50°, 0 above 70°" (Decision 6); the release preset uses its 0.9 rad (51.6°) /
  1.2 rad (68.8°) (:class:`RedirectConfig`).
* FINISHER (§9.7): see :class:`FinisherRater` (an approximation of the release's dribbling
  shape).

Everything runs over all passes at once: the obstacles, the uncovered ranges, the finisher
samples and the redirect scores in compiled per-origin loops
(:mod:`heuristics.rating._angle_kernels`, numba; the tests compare them with the numpy
formulation they replaced).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from heuristics._types import BoolArray, FloatArray
from heuristics.geometry import Field
from heuristics.pass_types import PassBatch
from heuristics.rating._angle_kernels import (
    finisher_samples_kernel,
    obstacle_circles_kernel,
    redirect_kernel,
    uncovered_kernel,
)
from heuristics.rating.configs import (  # (re-exported: the rater's own parameters)
    AngleRangeConfig as AngleRangeConfig,
)
from heuristics.rating.configs import FinisherConfig as FinisherConfig
from heuristics.rating.configs import GoalKickConfig as GoalKickConfig
from heuristics.rating.configs import RedirectConfig as RedirectConfig
from heuristics.rating.context import RatingContext


def _norm(x: FloatArray, y: FloatArray) -> FloatArray:
    """``sqrt(x² + y²)``: several times faster than ``np.hypot`` on large arrays (no overflow
    guard needed at field scales)."""
    result: FloatArray = np.sqrt(x * x + y * y)
    return result


def _clip(x: FloatArray, lo: FloatArray | float, hi: FloatArray | float) -> FloatArray:
    """``np.clip`` (same values, NaN included) without its Python-level dispatch."""
    result: FloatArray = np.minimum(np.maximum(x, lo), hi)
    return result


def relative(value: FloatArray, start: float, end: float) -> FloatArray:
    """:func:`heuristics.geometry.relative` (spec §1.4, same values) for float arrays, without
    ``np.clip``'s dispatch (called a few times per batch)."""
    lo, hi = min(start, end), max(start, end)
    result: FloatArray = (_clip(value, lo, hi) - start) / (end - start)
    return result


# ---------------------------------------------------------------------------------------------
# Angle ranges
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class UncoveredRanges:
    """Uncovered angle ranges of ``N`` origins, padded to ``m`` per origin.

    ``offset`` / ``width`` (N, m) [rad] relative to ``reference`` (N,) [rad, field frame];
    ``valid`` (N, m); ``score`` (N, m) = min(width / probably-a-goal angle, 1) (0 if invalid);
    ``target`` (N, m, 2) the goal points [m]; ``full_width`` (N,) the goal's angular width;
    ``best_score`` (N,) the best score per origin if known (else computed from ``score``).
    """

    offset: FloatArray
    width: FloatArray
    valid: BoolArray
    score: FloatArray
    target: FloatArray
    reference: FloatArray
    full_width: FloatArray
    best_score: FloatArray | None = field(default=None, repr=False)

    @property
    def best(self) -> FloatArray:
        """(N,) best range score (0 where nothing is uncovered)."""
        if self.best_score is not None:
            return self.best_score
        result: FloatArray = self.score.max(axis=1, initial=0.0)
        return result


def _wrap(a: FloatArray) -> FloatArray:
    result: FloatArray = (a + np.pi) % (2 * np.pi) - np.pi
    return result


def uncovered_ranges(
    origins: FloatArray,
    post_a: FloatArray,
    post_b: FloatArray,
    centres: FloatArray,
    radii: FloatArray,
    active: BoolArray,
    goal_angle: float = 0.3,
) -> UncoveredRanges:
    """Uncovered ranges of the segment ``post_a``–``post_b`` (2,) from ``origins`` (N, 2).

    Obstacles: circles ``centres`` (N, k, 2), ``radii`` (N, k) [m], used where ``active``
    (N, k). See the module docstring (spec §9.5 AngleRangeGenerator).
    """
    o = np.asarray(origins, dtype=np.float64).reshape(-1, 2)
    n = o.shape[0]
    # explicit k: reshape(-1) cannot infer it for zero origins
    c = np.asarray(centres, dtype=np.float64).reshape(n, np.shape(radii)[-1], 2)
    return _uncovered(o, post_a, post_b, c[..., 0], c[..., 1], radii, active, goal_angle)


def _uncovered(
    o: FloatArray,
    post_a: FloatArray,
    post_b: FloatArray,
    c_x: FloatArray,
    c_y: FloatArray,
    radii: FloatArray,
    active: BoolArray,
    goal_angle: float,
) -> UncoveredRanges:
    """:func:`uncovered_ranges` with the circle centres as x and y arrays (N, k).

    Runs :func:`heuristics.rating._angle_kernels.uncovered_kernel` (one origin at a time; the
    numpy formulation was a few hundred array calls per batch). The layout is the padded one
    of the numpy formulation: as many columns as the most covering circles of one origin, plus
    one.
    """
    n = o.shape[0]
    k = np.shape(radii)[-1]
    pa = np.ascontiguousarray(post_a, dtype=np.float64)
    pb = np.ascontiguousarray(post_b, dtype=np.float64)
    cx = np.ascontiguousarray(c_x, dtype=np.float64).reshape(n, k)
    cy = np.ascontiguousarray(c_y, dtype=np.float64).reshape(n, k)
    r = np.ascontiguousarray(radii, dtype=np.float64).reshape(n, k)
    act = np.ascontiguousarray(active, dtype=np.bool_).reshape(n, k)
    offset = np.empty((n, k + 1))
    width = np.empty((n, k + 1))
    valid = np.empty((n, k + 1), dtype=np.bool_)
    score = np.empty((n, k + 1))
    target = np.empty((n, k + 1, 2))
    ref = np.empty(n)
    full_width = np.empty(n)
    best = np.empty(n)
    cols = 1 + uncovered_kernel(
        np.ascontiguousarray(o, dtype=np.float64),
        pa,
        pb,
        cx,
        cy,
        r,
        act,
        float(goal_angle),
        offset,
        width,
        valid,
        score,
        target,
        ref,
        full_width,
        best,
    )
    if cols < k + 1:
        offset, width, valid = offset[:, :cols], width[:, :cols], valid[:, :cols]
        score, target = score[:, :cols], target[:, :cols]
    return UncoveredRanges(offset, width, valid, score, target, ref, full_width, best)


# ---------------------------------------------------------------------------------------------
# Obstacles and the per-batch cache
# ---------------------------------------------------------------------------------------------


def obstacle_circles(
    origins: FloatArray,
    time_to_kick: FloatArray,
    ctx: RatingContext,
    exclude: BoolArray | None = None,
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Moving-obstacle circles of the considered robots for ``N`` origins (spec §9.5).

    ``origins`` (N, 2) [m], ``time_to_kick`` (N,) [s]; ``exclude`` (N, k) robots to leave out.
    Returns centres (N, k, 2), radii (N, k) and the active mask (N, k).
    """
    c_x, c_y, radius, active = _obstacle_circles_xy(origins, time_to_kick, ctx, exclude)
    centre = np.empty((*c_x.shape, 2))
    centre[..., 0] = c_x
    centre[..., 1] = c_y
    return centre, radius, active


def _obstacle_circles_xy(
    origins: FloatArray,
    time_to_kick: FloatArray,
    ctx: RatingContext,
    exclude: BoolArray | None = None,
    owner: NDArray[np.int64] | None = None,
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """:func:`obstacle_circles` with the centres as x and y arrays (N, k).

    ``exclude`` is (N, k), or (n, k) per pass with ``owner`` (N,) the pass of each origin.
    Runs :func:`heuristics.rating._angle_kernels.obstacle_circles_kernel`.
    """
    bots = ctx.bots
    n, k = origins.shape[0], len(bots)
    if k == 0:
        return np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 0), dtype=bool)
    react, is_opp, params = _obstacle_constants(ctx)
    c_x = np.empty((n, k))
    c_y = np.empty((n, k))
    radius = np.empty((n, k))
    active = np.empty((n, k), dtype=np.bool_)
    if exclude is None:
        excl, own, use = np.zeros((1, k), dtype=np.bool_), np.zeros(1, dtype=np.int64), False
    else:
        excl = np.ascontiguousarray(exclude, dtype=np.bool_)
        own = np.arange(n, dtype=np.int64) if owner is None else owner.astype(np.int64)
        use = True
    obstacle_circles_kernel(
        np.ascontiguousarray(origins, dtype=np.float64),
        np.ascontiguousarray(time_to_kick, dtype=np.float64),
        np.ascontiguousarray(bots.pos, dtype=np.float64),
        np.ascontiguousarray(bots.vel, dtype=np.float64),
        react,
        is_opp,
        np.ascontiguousarray(ctx.obstacle_table, dtype=np.float64),
        np.ascontiguousarray(bots.paths, dtype=np.float64),
        excl,
        own,
        use,
        params,
        c_x,
        c_y,
        radius,
        active,
    )
    return c_x, c_y, radius, active


def _obstacle_constants(ctx: RatingContext) -> tuple[FloatArray, BoolArray, FloatArray]:
    """Per-frame inputs of the obstacle kernel (cached in ``ctx.cache``): the reaction factor
    (k,), the opponent mask (k,) and the kernel's parameter vector."""
    hit = ctx.cache.get("obstacle_constants")
    if hit is not None:
        result: tuple[FloatArray, BoolArray, FloatArray] = hit
        return result
    cfg = ctx.config.angle_range
    bots = ctx.bots
    speed = np.hypot(bots.vel[:, 0], bots.vel[:, 1])
    inside = ctx.world.field.is_inside(bots.pos, margin=cfg.reaction_field_margin)
    react = np.ascontiguousarray(
        np.where(inside, relative(speed, 0.0, cfg.max_opponent_reaction_vel), 0.0),
        dtype=np.float64,
    )
    is_opp = np.ascontiguousarray(~bots.is_ours, dtype=np.bool_)
    # flat-kick constants (spec §2.1), in the order of the reference formulation
    ball, v0 = ctx.ball, cfg.kick_speed
    a_s, a_r, inertia = ball.acc_slide, ball.acc_roll, ball.inertia_distribution
    t_sw = v0 * inertia / ((1 + inertia) * -a_s)
    v_sw = v0 / (1 + inertia)
    d_sw = 0.5 * (v0 + v_sw) * t_sw
    params = np.array(
        [
            cfg.time_for_bot_to_react,
            cfg.obstacle_radius,
            v0,
            cfg.none_optimal_drive_factor,
            cfg.time_before_reaction_usage_factor,
            cfg.max_horizon,
            a_s,
            a_r,
            t_sw,
            v_sw,
            d_sw,
        ],
        dtype=np.float64,
    )
    result = (react, is_opp, params)
    ctx.cache["obstacle_constants"] = result
    return result


def _involved(batch: PassBatch, ctx: RatingContext) -> BoolArray | None:
    """(n, k) the pass's own shooter and receiver among the considered bots (quirk fix)."""
    if not ctx.config.goal_kick.exclude_shooter_and_receiver:
        return None
    b = ctx.bots
    result: BoolArray = b.is_ours[None, :] & (
        (b.index[None, :] == batch.shooter[:, None]) | (b.index[None, :] == batch.receiver[:, None])
    )
    return result


def rate_multiple(
    origins: FloatArray,
    time_to_kick: FloatArray,
    ctx: RatingContext,
    exclude: BoolArray | None = None,
) -> UncoveredRanges:
    """Uncovered ranges of their goal from ``origins`` (N, 2) [m] (spec §9.5 ``rateMultiple``).

    ``time_to_kick`` (N,) [s] is the time the obstacles get to react; ``exclude`` (N, k) masks
    considered bots (rows of ``ctx.bots``) that are no obstacle for that origin. The best range
    score per origin is :attr:`UncoveredRanges.best` (the spec's ``rate``), the goal points are
    :attr:`UncoveredRanges.target`.
    """
    o = np.asarray(origins, dtype=np.float64)
    if o.ndim != 2 or o.shape[1] != 2 or not np.all(np.isfinite(o)):
        raise ValueError(f"origins must be finite points of shape (N, 2), got {o.shape}")
    ttk = np.asarray(time_to_kick, dtype=np.float64)
    if ttk.shape != (o.shape[0],):
        ttk = np.broadcast_to(ttk, (o.shape[0],))
    if not np.all(np.isfinite(ttk) & (ttk >= 0)):
        raise ValueError("time_to_kick must be finite and >= 0")
    if exclude is not None and np.shape(exclude) != (o.shape[0], len(ctx.bots)):
        raise ValueError(
            f"exclude must have shape ({o.shape[0]}, {len(ctx.bots)}), got {np.shape(exclude)}"
        )
    return _ranges_trusted(o, ttk, ctx, exclude, None)


def _ranges_trusted(
    o: FloatArray,
    ttk: FloatArray,
    ctx: RatingContext,
    exclude: BoolArray | None,
    owner: NDArray[np.int64] | None,
) -> UncoveredRanges:
    """:func:`rate_multiple` on checked inputs; ``exclude`` per origin, or per pass with
    ``owner`` (N,) the pass of each origin."""
    c_x, c_y, radius, active = _obstacle_circles_xy(o, ttk, ctx, exclude, owner)
    posts = ctx.world.field.their_goal_posts
    return _uncovered(
        o,
        posts[0],
        posts[1],
        c_x,
        c_y,
        radius,
        active,
        ctx.config.angle_range.probably_a_goal_angle,
    )


def _rate_points(
    points: FloatArray, owner: NDArray[np.int64], batch: PassBatch, ctx: RatingContext
) -> UncoveredRanges:
    """Uncovered ranges from ``points`` (N, 2), each belonging to pass ``owner[i]``."""
    gk = ctx.config.goal_kick
    ttk = (batch.preparation_time + gk.time_to_kick_factor * batch.duration)[owner]
    return _ranges_trusted(points, ttk, ctx, _involved(batch, ctx), owner)


def _source_target_ranges(
    batch: PassBatch, ctx: RatingContext
) -> tuple[UncoveredRanges, UncoveredRanges]:
    """Uncovered ranges from every source and every target (computed once per batch)."""
    shared = _shared_ranges(batch, ctx)
    return shared.source, shared.target


@dataclass(frozen=True, eq=False)
class _FinisherSamples:
    """The finisher's dribbling samples of one batch.

    ``rows`` (q,) passes whose target is on the shape; ``i_row`` (N,) owner (index into
    ``rows``) of each sample; ``points`` (N, 2) [m].
    """

    rows: NDArray[np.int64]
    i_row: NDArray[np.int64]
    points: FloatArray


@dataclass(frozen=True, eq=False)
class _SharedRanges:
    """Per-batch angle ranges of the three goal-kick raters; ``finisher_best`` (N,) the best
    range score of each finisher sample."""

    source: UncoveredRanges
    target: UncoveredRanges
    samples: _FinisherSamples
    finisher_best: FloatArray


def _finisher_samples(batch: PassBatch, ctx: RatingContext) -> _FinisherSamples:
    """Samples every ``sampling_step`` along the finisher shape within reach of the target.

    Runs :func:`heuristics.rating._angle_kernels.finisher_samples_kernel` (the formulas of
    :class:`FinisherShape`, one pass at a time).
    """
    cfg = ctx.config.finisher
    fld = ctx.world.field
    half_l = fld.half_length
    y_min = fld.penalty_area_width / 2 + cfg.side_margin
    x_max = half_l - fld.penalty_area_depth - cfg.front_margin
    params = np.array(
        [
            half_l,
            y_min,
            cfg.side_band,
            x_max,
            cfg.front_band,
            cfg.corner_radius,
            cfg.on_shape_tolerance,
            cfg.sampling_step,
            cfg.max_dribbling_length,
        ]
    )
    # no shape is longer than its widest, deepest variant (x1 lowest, w highest)
    longest = 2 * (half_l - x_max + cfg.front_band) + 2 * (y_min + cfg.side_band)
    longest += np.pi * cfg.corner_radius
    per_row = int(longest / cfg.sampling_step) + 2
    n = len(batch)
    rows = np.empty(n, dtype=np.int64)
    i_row = np.empty(n * per_row, dtype=np.int64)
    points = np.empty((n * per_row, 2))
    n_rows, n_pts = finisher_samples_kernel(
        np.ascontiguousarray(batch.target, dtype=np.float64), params, rows, i_row, points
    )
    return _FinisherSamples(rows[:n_rows], i_row[:n_pts], points[:n_pts])


def _shared_ranges(batch: PassBatch, ctx: RatingContext) -> _SharedRanges:
    """Sources, targets and finisher samples rated in one batched call (cached per batch).

    One :func:`rate_multiple` over all origins instead of one per rater (fewer kernel calls and
    one obstacle set-up). Each origin's row is computed independently, so the results equal
    separate calls.
    """
    cache = ctx.cache
    hit = cache.get("goal_ranges")
    if hit is not None and hit[0] is batch:
        result: _SharedRanges = hit[1]
        return result
    n = len(batch)
    samples = _finisher_samples(batch, ctx)
    q = samples.i_row.size
    owner = np.empty(2 * n + q, dtype=np.int64)
    owner[:n] = np.arange(n)
    owner[n : 2 * n] = owner[:n]
    owner[2 * n :] = samples.rows[samples.i_row]
    points = np.empty((2 * n + q, 2))
    points[:n] = batch.source
    points[n : 2 * n] = batch.target
    points[2 * n :] = samples.points
    both = _rate_points(points, owner, batch, ctx)
    result = _SharedRanges(
        source=_take_rows(both, slice(0, n)),
        target=_take_rows(both, slice(n, 2 * n)),
        samples=samples,
        finisher_best=both.best[2 * n :],
    )
    cache["goal_ranges"] = (batch, result)
    return result


def _take_rows(u: UncoveredRanges, rows: slice) -> UncoveredRanges:
    return UncoveredRanges(
        u.offset[rows],
        u.width[rows],
        u.valid[rows],
        u.score[rows],
        u.target[rows],
        u.reference[rows],
        u.full_width[rows],
        u.best[rows],
    )


# ---------------------------------------------------------------------------------------------
# Raters
# ---------------------------------------------------------------------------------------------


class GoalKickRater:
    """GOAL_KICK (spec §9.5, Decision 5): the chance to score from the target (or, as an
    option, the improvement of the shot chance from source to target)."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        if len(batch) == 0:
            return np.zeros(0)
        cfg = ctx.config.goal_kick
        src, tgt = _source_target_ranges(batch, ctx)
        s_tgt = tgt.best
        if not cfg.improvement_over_source:
            return s_tgt.copy()
        gain = relative(s_tgt - src.best, 0.0, cfg.best_improvement)
        result: FloatArray = np.minimum(gain, s_tgt)
        return result


def redirect_angle(source: FloatArray, target: FloatArray, goal: FloatArray) -> FloatArray:
    """|∠(source − target, goal − target)| [rad], π where a vector is zero; (..., 2) → (...)."""
    a = source - target
    b = goal - target
    na = _norm(a[..., 0], a[..., 1])
    nb = _norm(b[..., 0], b[..., 1])
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]
    result: FloatArray = np.where((na > 1e-9) & (nb > 1e-9), np.abs(np.arctan2(cross, dot)), np.pi)
    return result


class RedirectGoalKickRater:
    """REDIRECT_GOAL_KICK (spec §9.6): a one-touch redirect from the target into their goal."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        if len(batch) == 0:
            return np.zeros(0)
        cfg = ctx.config.redirect
        src, tgt = _source_target_ranges(batch, ctx)
        # per pass and target range (compiled; the formula of the class docstring, with
        # redirect_angle's angle)
        result = np.empty(len(batch))
        redirect_kernel(
            np.ascontiguousarray(src.best, dtype=np.float64),
            np.ascontiguousarray(tgt.score),
            np.ascontiguousarray(tgt.valid),
            np.ascontiguousarray(tgt.target),
            np.ascontiguousarray(batch.source, dtype=np.float64),
            np.ascontiguousarray(batch.target, dtype=np.float64),
            np.array([cfg.best_improvement, cfg.min_critical_angle, cfg.max_critical_angle]),
            result,
        )
        return result


@dataclass(frozen=True, eq=False)
class FinisherShape:
    """A "U" around their penalty area, open towards their goal line (spec §9.7, approximated).

    Two lines parallel to x at ``y = ±w`` from the goal line down to ``x1``, joined by the line
    ``x = x1`` with quarter-circle corners of radius ``corner`` (per pass, shapes (n,)).
    """

    half_length: float
    x1: FloatArray
    w: FloatArray
    corner: FloatArray

    @classmethod
    def for_targets(cls, targets: FloatArray, field: Field, cfg: FinisherConfig) -> FinisherShape:
        """The shape through (or next to) each target: w and x1 clipped from the target.

        Approximation of the release's FinisherMoveShape: ``w = clip(|y|, y_min, y_min +
        side_band)`` with ``y_min = PA width/2 + side_margin`` and ``x1 = clip(x, x_max −
        front_band, x_max)`` with ``x_max = L/2 − PA depth − front_margin``; the release's
        extra adjustments of up to 0.5 m near the penalty-area corners are left out.
        """
        half_l = field.half_length
        y_min = field.penalty_area_width / 2 + cfg.side_margin
        x_max = half_l - field.penalty_area_depth - cfg.front_margin
        w = _clip(np.abs(targets[:, 1]), y_min, y_min + cfg.side_band)
        x1 = _clip(targets[:, 0], x_max - cfg.front_band, x_max)
        corner = np.minimum(cfg.corner_radius, np.minimum(w, half_l - x1))
        return cls(half_l, x1, w, corner)

    @property
    def length(self) -> FloatArray:
        """(n,) total length [m]."""
        side = self.half_length - self.x1 - self.corner
        result: FloatArray = 2 * side + 2 * (self.w - self.corner) + np.pi * self.corner
        return result

    def point_at(self, s: FloatArray) -> FloatArray:
        """Points (n, X, 2) at arc lengths ``s`` (n, X) [m] from (L/2, −w) around to (L/2, w)."""
        x1, w, rc = self.x1[:, None], self.w[:, None], self.corner[:, None]
        side = self.half_length - x1 - rc
        arc = 0.5 * np.pi * rc
        front = 2 * (w - rc)
        b1, b2, b3, b4 = side, side + arc, side + arc + front, side + 2 * arc + front
        # bottom side, lower corner, front, upper corner, top side
        phi1 = -0.5 * np.pi - (s - b1) / np.maximum(rc, 1e-9)
        phi2 = np.pi - (s - b3) / np.maximum(rc, 1e-9)
        # nested wheres: np.select's choice stacking costs more than the work here
        c1, c2, c3, c4 = s < b1, s < b2, s < b3, s < b4
        x = np.where(
            c1,
            self.half_length - s,
            np.where(
                c2,
                x1 + rc + rc * np.cos(phi1),
                np.where(c3, x1, np.where(c4, x1 + rc + rc * np.cos(phi2), x1 + rc + (s - b4))),
            ),
        )
        y = np.where(
            c1,
            -w + 0 * s,
            np.where(
                c2,
                -w + rc + rc * np.sin(phi1),
                np.where(
                    c3, -w + rc + (s - b2), np.where(c4, w - rc + rc * np.sin(phi2), w + 0 * s)
                ),
            ),
        )
        out = np.empty((*x.shape, 2))
        out[..., 0] = x
        out[..., 1] = y
        return out

    def distance(self, points: FloatArray) -> FloatArray:
        """(n,) distance [m] from one point per pass (n, 2) to its shape."""
        px, py = points[:, 0], points[:, 1]
        x1, w, rc, hl = self.x1, self.w, self.corner, self.half_length
        ay = np.abs(py)  # the shape is symmetric in y
        d_side = np.hypot(px - _clip(px, x1 + rc, hl), ay - w)
        d_front = np.hypot(px - x1, ay - _clip(ay, 0.0, w - rc))
        cx, cy = x1 + rc, w - rc
        in_quarter = (px <= cx) & (ay >= cy)
        d_arc = np.where(in_quarter, np.abs(np.hypot(px - cx, ay - cy) - rc), np.inf)
        result: FloatArray = np.minimum(np.minimum(d_side, d_front), d_arc)
        return result


class FinisherRater:
    """FINISHER (spec §9.7): receive, dribble along the shape around their penalty area, shoot.

    ``0`` if the target is farther than ``on_shape_tolerance`` from :class:`FinisherShape`;
    otherwise, with samples every ``sampling_step`` along the shape within
    ``max_dribbling_length`` of the target, ``min(relative(best − rate(source), 0, 0.5),
    best) · penalty_factor`` where ``best`` is the best sample's goal-kick range score.
    """

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        n = len(batch)
        if n == 0:
            return np.zeros(0)
        cfg = ctx.config.finisher
        result = np.zeros(n)
        shared = _shared_ranges(batch, ctx)
        rows = shared.samples.rows
        if rows.size == 0:
            return result
        best = np.zeros(rows.size)
        if shared.samples.i_row.size:
            np.maximum.at(best, shared.samples.i_row, shared.finisher_best)
        gain = relative(best - shared.source.best[rows], 0.0, cfg.best_improvement)
        result[rows] = np.minimum(gain, best) * cfg.penalty_factor
        return result
