"""INTERCEPTION (paper §3.1, spec §9.3): how well does a pass avoid being intercepted?

For every opponent two moving robots are considered: a *slow* stopping robot (v 1 m/s, a 1 m/s²,
brake 2.5 m/s², 0.08 s reaction) and a *fast* accelerating robot (the opponent's own limits, no
reaction time), both with radius ``robot + ball + 30 mm = 0.1415 m``. At ball time ``t`` with the
ball at ``P_t`` (paper eqs. 5–9)::

    C = (P_slow + P_fast)/2
    s = (|C − P_t| − r_slow) / (r_fast − r_slow) · max(0, factor + offset)

(0 on the slow circle, 1 on the fast circle). When the two circles coincide (``r_fast − r_slow
<= 0``) the score is binary: 1 if ``|C − P_t| > 0.1415`` else 0. The pass score is the minimum of
``s`` over time and over robots; if any minimum is <= 0 the pass is interceptable (score 0).

Steps per pass (spec §9.3):

1. **Time ranges.** The interceptable segments of the ball trajectory (flat: source → switch
   point → rest; chip: the parts below ``max_interceptable_height``), each clipped to the field,
   with the part inside *their* penalty area removed (only their keeper may be there and the
   keeper is ignored), turned into ball times ``[t(start), min(t(end), duration)]``; a range is
   kept if it starts before ``duration − robot_radius/receiving_speed`` (the last robot radius of
   ball travel belongs to the receiver) and is longer than 10 ms.
2. **Robots.** All robots except our keeper, their keeper, the pass's shooter and receiver. Own
   robots only within ``max_dist_own_bots`` of the source (binary score: the ball passes within
   0.1415 m of the robot's constant-velocity prediction → 0). Opponents only if their fast circle
   at ``duration + preparation_time`` comes within ``radius + 30 mm`` of the pass line.
3. **Preparation time.** Normal opponents are assumed not to react during our preparation: the
   horizon is the ball time and the preparation time is extra constant-velocity reaction time.
   Man-to-man markers (``WorldState.their_markers``) react during the preparation: the horizon is
   ball time + preparation time.
4. **Combination.** ``SMALLEST`` (default: only the most critical robot counts, paper §3.1),
   ``RECIPROCAL_SUM`` (``1/Σ 1/s``) or ``COUNTER_PROBABILITY`` (``1 − Π(1 − s)``) over the
   per-(robot, range) minima; minus ``chip_kick_penalty`` for chips; 1 if nothing was collected
   (no penalty then); clipped to [0, 1].

Dynamic interception (spec §9.4, :mod:`heuristics.rating.dynamic`): the context's
``scoring_factor_offset`` enters the factor above, and the zone bonus is added to the clipped
result (clipped again).

**Minimisation.** Instead of the release's per-(pass, robot, range) Brent search, every job is
minimised on a grid and refined by zoom brackets, in one compiled kernel call per batch
(:mod:`heuristics.rating._interception_kernels`). A *job* is a (pass, robot, range piece),
the pieces being the parts of a range on which the ball follows one quadratic (flat: slide,
roll; chip: each hop, the roll). Steps:

1. *Skip* jobs that provably cannot lower the pass's result (SMALLEST only): if the ball's
   piece stays farther than ``κ·r_fast(end)`` from the bounding circle of the robot's centre
   path, the score stays >= the cut-off (1, or 1 + chip penalty).
   With many jobs (>= 400), also drop those whose score provably stays above a value the
   pass already reaches (its best score at any job's start point); this changes no result,
   the tests compare.
2. *Grid*: ``grid_points`` times over the scored part of each piece, both true ends, and the
   release's Brent start point (the ball time at the point of the pass line closest to the
   robot). Between two grid times the *penetration* ``|C − P_t| − r_slow`` is bounded from
   below by the closest approach of the linearised relative motion minus a curvature term, and
   the score by that bound over the larger circle span.
3. *Refine* the jobs that can matter (grid minimum within ``refine_margin`` of their pass's
   best, a score bound below the pass's best, or a penetration bound <= 0): zoom grids of
   ``refine_points`` times around the grid minimum, around the closest approach in the
   interval with the smallest score bound, and around the one with the smallest penetration
   bound, ``refine_steps`` times.

The score minimum is taken over each range shrunk by a Brent-like time tolerance at its ends
(``InterceptionConfig.time_tolerance``; the release's Brent search never evaluates closer to a
range end, and the spec's reference values depend on that), the penetration over the whole
range. A penetration <= 0 anywhere means the ball enters the slow circle: score 0. A piece
entirely inside a tolerance band (e.g. a chip touching down a few ms before the end of its
range) has no scored part: it is gridded and refined over itself for its penetration only.
Every evaluated time lies inside its piece (spec §9.3: inside the range being minimised; the
tests record every evaluation). The minimum found is a global one over the piece (Brent finds a
local one), and is never above a 1 ms grid's by more than ~1e-3 in the random worlds of the
tests, which also check that every interception such a grid finds is found.

The ball model is evaluated here through a per-pass piecewise-quadratic *distance profile* along
the (straight, in xy) travel line, built from the same :class:`~heuristics.ball.BallParams`
formulas as :mod:`heuristics.ball` (the tests check both agree); the moving-robot circles are
evaluated from a per-robot table of the bang-bang and stopping-model constants (the tests check
:func:`_fast` / :func:`_slow` against :mod:`heuristics.moving_robot`, and the compiled
evaluation against :func:`_fast` / :func:`_slow`). The profiles, time ranges, candidate robots
and the minimisation all run compiled (numba, IEEE arithmetic in the numpy formulas' operation
order, so the same values as the former numpy implementation to the last bit on the benchmark
worlds, except where the former code scored pieces inside a tolerance band outside their range:
see :func:`heuristics.rating._interception_kernels.rate`); the first call of a process loads
them from numba's on-disk cache.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from heuristics._types import BoolArray, FloatArray, IntArray
from heuristics.ball import BallParams
from heuristics.geometry import Field
from heuristics.pass_types import PassBatch
from heuristics.rating import _interception_kernels as _kernels
from heuristics.rating import _interception_prep_kernels as _prep
from heuristics.rating._interception_kernels import H1B as _H1B
from heuristics.rating._interception_kernels import H1F as _H1F
from heuristics.rating._interception_kernels import H3B as _H3B
from heuristics.rating._interception_kernels import H3F as _H3F
from heuristics.rating._interception_kernels import N_BOT_COLS as _N_BOT_COLS
from heuristics.rating._interception_kernels import PX as _PX  # the robot-table columns
from heuristics.rating._interception_kernels import PY as _PY
from heuristics.rating._interception_kernels import R_FAST as _R_FAST
from heuristics.rating._interception_kernels import R_SLOW as _R_SLOW
from heuristics.rating._interception_kernels import SPEED as _SPEED
from heuristics.rating._interception_kernels import STOP as _STOP
from heuristics.rating._interception_kernels import T1B as _T1B
from heuristics.rating._interception_kernels import T1F as _T1F
from heuristics.rating._interception_kernels import T3B as _T3B
from heuristics.rating._interception_kernels import T3F as _T3F
from heuristics.rating._interception_kernels import T12B as _T12B
from heuristics.rating._interception_kernels import T12F as _T12F
from heuristics.rating._interception_kernels import TACC2 as _TACC2
from heuristics.rating._interception_kernels import TB as _TB
from heuristics.rating._interception_kernels import V0 as _V0
from heuristics.rating._interception_kernels import VB as _VB
from heuristics.rating._interception_kernels import VF as _VF
from heuristics.rating.configs import (  # (re-exported: the rater's own parameters)
    InterceptionConfig as InterceptionConfig,
)
from heuristics.rating.configs import RateCombination as RateCombination
from heuristics.rating.context import RatingContext
from heuristics.rating.dynamic import apply_zone_bonus
from heuristics.rating.robots import InterceptionBots as InterceptionBots  # (re-exported)

_ROLLING_TOL = 1e-5
"""Kick speed [m/s] below which a flat ball counts as already rolling (spec: 0.01 mm/s)."""
_PRUNE_MIN_JOBS = 400
"""Jobs from which on the kernel prunes by the pass upper bound (changes no result; with fewer
jobs it cost the former numpy version more than it saved, and it keeps the results identical)."""
_COUNT_BROADCAST_MAX = 8192
"""Up to this many (time, segment) pairs :func:`_count_reached` compares in one broadcast."""


def _col(p: FloatArray, c: int) -> FloatArray:
    return p[:, c : c + 1]


def _fast(
    p: FloatArray, t_h: FloatArray, r_react: FloatArray, phase3: bool
) -> tuple[FloatArray, FloatArray]:
    """Fast robot at horizons ``t_h`` with reaction ``r_react``: (centre offset, dyn. radius)."""
    tm = np.maximum(t_h - r_react, 0.0)
    d_react = _col(p, _SPEED) * (t_h - tm)
    v0, vf, vb = _col(p, _V0), _col(p, _VF), _col(p, _VB)
    t1f, t1b = _col(p, _T1F), _col(p, _T1B)
    tau = np.minimum(tm, t1f)
    f = tau * (v0 + _col(p, _H1F) * tau) + vf * np.maximum(tm - t1f, 0.0)
    tau = np.minimum(tm, t1b)
    b = tau * (v0 + _col(p, _H1B) * tau) - vb * np.maximum(tm - t1b, 0.0)
    if phase3:
        # the final braking towards ±20 m (and standing there) for very long horizons
        for sign, t12, h3, t3, vc in ((1.0, _T12F, _H3F, _T3F, vf), (-1.0, _T12B, _H3B, _T3B, vb)):
            over = np.maximum(tm - _col(p, t12), 0.0)
            tau3 = np.minimum(over, _col(p, t3))
            corr = _col(p, h3) * tau3 * tau3 - sign * vc * (over - tau3)
            if sign > 0:
                f = f + corr
            else:
                b = b + corr
    return d_react + 0.5 * (f + b), 0.5 * (f - b)


def _fast_radius(table: FloatArray, rows: IntArray, t_h: FloatArray) -> FloatArray:
    """Dynamic radius of the fast robots ``table[rows]`` at horizons ``t_h`` (same shape),
    without the final braking phase (callers check that no horizon reaches it)."""

    def col(c: int) -> FloatArray:
        result: FloatArray = np.take(table[:, c], rows)
        return result

    tm = np.maximum(t_h - col(_R_FAST), 0.0)
    v0, vf, vb = col(_V0), col(_VF), col(_VB)
    t1f, t1b = col(_T1F), col(_T1B)
    tau = np.minimum(tm, t1f)
    f = tau * (v0 + col(_H1F) * tau) + vf * np.maximum(tm - t1f, 0.0)
    tau = np.minimum(tm, t1b)
    b = tau * (v0 + col(_H1B) * tau) - vb * np.maximum(tm - t1b, 0.0)
    result: FloatArray = 0.5 * (f - b)
    return result


def _slow(
    p: FloatArray, t_h: FloatArray, r_react: FloatArray, cfg: InterceptionConfig
) -> tuple[FloatArray, FloatArray]:
    """Slow (stopping) robot (spec §5.3): (centre offset along dir, dynamic radius)."""
    tm = np.maximum(t_h - r_react, 0.0)
    v = _col(p, _SPEED)
    d_react = v * (t_h - tm)
    t_brake = _col(p, _TB)
    al = cfg.slow_acc
    t_rem = np.maximum(tm - t_brake, 0.0)
    # forward: speed up towards the limit and back, cruise, brake to rest at the horizon
    t_ab = np.minimum(t_rem, _col(p, _TACC2))
    hump = t_ab * (v + 0.25 * al * t_ab) + (v + 0.5 * al * t_ab) * (t_rem - t_ab)
    # backward: brake to rest, then the same from rest in the other direction
    t_ab0 = np.minimum(t_rem, 2.0 * cfg.slow_vel / al)
    back = 0.5 * al * t_ab0 * (t_rem - 0.5 * t_ab0)
    cannot_stop = t_brake > tm
    braking = tm * (v - 0.5 * cfg.slow_brk * tm)
    centre = d_react + np.where(cannot_stop, braking, _col(p, _STOP) + 0.5 * (hump - back))
    radius = np.where(cannot_stop, 0.0, 0.5 * (hump + back))
    return centre, radius


# ---------------------------------------------------------------------------------------------
# ---------------------------------------------------------------------------------------------
# Ball distance profile along the travel line
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class BallProfiles:
    """Distance travelled along the (straight) xy travel line, piecewise quadratic per pass.

    Segment ``j`` of pass ``i`` starts at time ``t0[i, j]`` and distance ``s0[i, j]`` with
    speed ``v0[i, j]`` and constant acceleration ``a[i, j]`` (<= 0; 0 while a chip is in the
    air). Unused segments have ``t0 = inf``. ``t_rest``/``s_rest`` (n,): rest time/distance.
    ``direction`` (n, 2): unit xy direction of travel. ``segments`` (n, m, 2) and
    ``segment_valid`` (n, m): the interceptable time intervals (flat: slide, roll; chip: below
    the maximum interceptable height).
    """

    t0: FloatArray
    s0: FloatArray
    v0: FloatArray
    a: FloatArray
    t_rest: FloatArray
    s_rest: FloatArray
    direction: FloatArray
    segments: FloatArray
    segment_valid: BoolArray

    @classmethod
    def build(cls, batch: PassBatch, params: BallParams) -> BallProfiles:
        """Profiles of every pass kicked from ``batch.source`` with ``batch.kick_vel``.

        Flat: slide, then roll (zero spin: switch speed v0 / (1 + I)). Chip: hops with
        constant xy speed, then rolling (no sliding phase); closed form per hop j: vz_j =
        vz·dz^j, the xy speed damped at every touchdown (the first touchdown of a kick without
        spin with the first-hop factor). The loops run compiled
        (:func:`heuristics.rating._interception_prep_kernels.profiles`); the powers of the damping
        factors stay numpy's (libm's pow may differ in the last bit).
        """
        kv = np.array(batch.kick_vel, dtype=np.float64)
        g = params.gravity
        threshold = float(np.sqrt(2 * g * params.min_hop_height))
        vz = np.where(kv[:, 2] > 0, kv[:, 2], 0.0)
        vz_max = float(vz.max(initial=0.0))
        dz = params.chip_damping_z
        n_max = (
            int(np.ceil(np.log(threshold / vz_max) / np.log(dz))) + 1 if vz_max > threshold else 0
        )
        hops = np.arange(n_max)
        damp = np.concatenate(
            [
                [1.0],
                params.chip_damping_xy_first_hop * params.chip_damping_xy_other_hops**hops,
            ]
        )  # (H + 1,) xy factor after j touchdowns
        ball = np.array(
            [
                params.acc_slide,
                params.acc_roll,
                g,
                params.inertia_distribution,
                threshold,
                params.max_interceptable_height,
                _ROLLING_TOL,
            ]
        )
        t0, s0, v0, a, t_rest, s_rest, direction, segs, seg_ok = _prep.profiles(
            np.array(batch.source, dtype=np.float64),
            np.array(batch.target, dtype=np.float64),
            kv,
            ball,
            np.array(dz**hops, dtype=np.float64),
            damp,
        )
        return cls(
            t0=t0,
            s0=s0,
            v0=v0,
            a=a,
            t_rest=t_rest,
            s_rest=s_rest,
            direction=direction,
            segments=segs,
            segment_valid=seg_ok,
        )

    def dist_at(self, t: FloatArray, rows: IntArray | None = None) -> FloatArray:
        """Distance [m] along the line at times ``t`` (len(rows), X) for passes ``rows``."""
        return _profile_dist(self.t0, self.s0, self.v0, self.a, self.t_rest, t, rows)

    def position(self, source: FloatArray, t: FloatArray) -> FloatArray:
        """xy ball positions (n, X, 2) [m] at times ``t`` (n, X) for sources (n, 2)."""
        d = self.dist_at(t)
        result: FloatArray = source[:, None, :] + d[..., None] * self.direction[:, None, :]
        return result


def _count_reached(x: FloatArray, starts: FloatArray) -> IntArray:
    """(n, X) how many of the segment starts ``starts[:, 1:]`` (n, m) each ``x`` reaches.

    A loop over the few segments: a sum over a short last axis of an (n, X, m) array is
    several times slower in numpy.
    """
    m = starts.shape[1]
    if x.size * m <= _COUNT_BROADCAST_MAX:
        # small batches: one comparison in a (segment, n, X) layout and a sum over its first
        # axis cost two calls instead of one per segment
        small: IntArray = np.add.reduce(x[None] >= starts.T[1:, :, None], axis=0, dtype=np.int64)
        return small
    idx = np.zeros(x.shape, dtype=np.int64)
    for j in range(1, m):
        idx += x >= starts[:, j, None]
    return idx


def _profile_dist(
    t0: FloatArray,
    s0: FloatArray,
    v0: FloatArray,
    a: FloatArray,
    t_rest: FloatArray,
    t: FloatArray,
    rows: IntArray | None,
) -> FloatArray:
    if rows is not None:
        t0, s0, v0, a, t_rest = t0[rows], s0[rows], v0[rows], a[rows], t_rest[rows]
    m = t0.shape[1]
    tc = np.minimum(t, t_rest[:, None])
    idx = _count_reached(tc, t0)
    flat_idx = idx + (np.arange(t0.shape[0]) * m)[:, None]
    tau = tc - np.take(t0, flat_idx)
    result: FloatArray = np.take(s0, flat_idx) + tau * (
        np.take(v0, flat_idx) + 0.5 * np.take(a, flat_idx) * tau
    )
    return result


# ---------------------------------------------------------------------------------------------
# Time ranges (spec §9.3 step 1)
# ---------------------------------------------------------------------------------------------


def time_ranges(
    batch: PassBatch, profiles: BallProfiles, field: Field, config: InterceptionConfig
) -> tuple[FloatArray, BoolArray]:
    """Interceptable ball-time ranges of every pass (spec §9.3 step 1).

    Returns ``ranges`` (n, r, 2) [s] and ``valid`` (n, r): every interceptable segment split
    into the parts before and after their penalty area, clipped to the field (compiled:
    :func:`heuristics.rating._interception_prep_kernels.time_ranges`).
    """
    rect = field.rect
    pa = field.their_penalty_area.rect
    boxes = np.array(
        [
            [rect.x_min, rect.x_max, rect.y_min, rect.y_max],
            [pa.x_min, pa.x_max, pa.y_min, pa.y_max],
        ]
    )
    return _prep.time_ranges(
        np.array(batch.source, dtype=np.float64),
        np.array(batch.duration, dtype=np.float64),
        np.array(batch.receiving_speed, dtype=np.float64),
        profiles.t0,
        profiles.s0,
        profiles.v0,
        profiles.a,
        profiles.t_rest,
        profiles.s_rest,
        profiles.direction,
        profiles.segments,
        profiles.segment_valid,
        boxes,
        config.receiver_margin,
        config.min_range_duration,
    )


# ---------------------------------------------------------------------------------------------
# The rater
# ---------------------------------------------------------------------------------------------


@lru_cache(maxsize=32)
def _linspace(start: float, stop: float, num: int) -> FloatArray:
    """A read-only ``np.linspace`` (cached: the minimiser's grids have fixed sizes)."""
    result: FloatArray = np.linspace(start, stop, num)
    result.setflags(write=False)
    return result


def _candidates(batch: PassBatch, ctx: RatingContext, prep: FloatArray) -> BoolArray:
    """(n, k) robots considered per pass (spec §9.3 step 2): own robots within
    ``max_dist_own_bots`` of the source, opponents whose fast circle at the end of the pass
    (plus ``prep`` (n,) [s], no extra reaction) touches the pass line; never the pass's
    shooter and receiver."""
    bots = ctx.intercept
    cfg = ctx.config.interception
    return _prep.candidates(
        np.array(batch.source, dtype=np.float64),
        np.array(batch.target, dtype=np.float64),
        np.array(batch.duration + prep, dtype=np.float64),
        np.array(batch.shooter, dtype=np.int64),
        np.array(batch.receiver, dtype=np.int64),
        bots.table,
        np.array(bots.is_ours, dtype=np.bool_),
        np.array(bots.index, dtype=np.int64),
        cfg.dist_to_robot,
        cfg.min_dist_to_robot,
        cfg.max_dist_own_bots,
    )


def _prunable(cfg: InterceptionConfig, ctx: RatingContext) -> bool:
    """The pruning bound assumes the slow robot is no faster than the fast one."""
    lim = ctx.world.their_limits
    return (
        cfg.slow_vel <= lim.v_max
        and cfg.slow_acc <= lim.acc_max
        and (cfg.slow_reaction_time >= cfg.fast_reaction_time)
    )


def _accel_bound(ctx: RatingContext) -> float:
    """Bound on the relative acceleration of ball and circle centre [m/s²] (penetration bound)."""
    lim = ctx.world.their_limits
    return abs(ctx.ball.acc_slide) + max(lim.acc_max, ctx.world.our_limits.acc_max) + 1.0


_COMBINATION_CODES = {
    RateCombination.SMALLEST: _kernels.SMALLEST,
    RateCombination.RECIPROCAL_SUM: _kernels.RECIPROCAL_SUM,
    RateCombination.COUNTER_PROBABILITY: _kernels.COUNTER_PROBABILITY,
}


def _kernel_conf(cfg: InterceptionConfig, factor: float, accel_bound: float) -> FloatArray:
    """The scalar settings of the compiled kernels (``_interception_kernels.C_*``)."""
    conf = np.empty(_kernels.N_CONF)
    conf[_kernels.C_FACTOR] = factor
    conf[_kernels.C_RADIUS] = cfg.dist_to_robot
    conf[_kernels.C_SLOW_ACC] = cfg.slow_acc
    conf[_kernels.C_SLOW_VEL] = cfg.slow_vel
    conf[_kernels.C_SLOW_BRK] = cfg.slow_brk
    conf[_kernels.C_TOL] = cfg.time_tolerance
    conf[_kernels.C_REL_TOL] = cfg.relative_time_tolerance
    conf[_kernels.C_CHIP_PENALTY] = cfg.chip_kick_penalty
    conf[_kernels.C_REFINE_MARGIN] = cfg.refine_margin
    conf[_kernels.C_ACCEL_BOUND] = accel_bound
    return conf


def interception_scores(batch: PassBatch, ctx: RatingContext) -> FloatArray:
    """Plain interception score of every pass (spec §9.3, no zone bonus), (n,) in [0, 1]."""
    if len(batch) == 0:
        return np.zeros(0)
    return _scores_and_counts(batch, ctx)[0]


def _scores_and_counts(batch: PassBatch, ctx: RatingContext) -> tuple[FloatArray, IntArray]:
    """:func:`interception_scores` of a non-empty batch, and the kernel's job counts (4,):
    kept after the skip bound, skipped, pruned, refined."""
    n = len(batch)
    cfg = ctx.config.interception
    profiles = BallProfiles.build(batch, ctx.ball)
    factor = max(0.0, cfg.scoring_factor + ctx.scoring_factor_offset)
    prep = batch.preparation_time if cfg.consider_preparation_time else np.zeros(n)
    ranges, valid = time_ranges(batch, profiles, ctx.world.field, cfg)
    cand = _candidates(batch, ctx, prep)
    bots = ctx.intercept
    skip = (
        cfg.skip_by_bound
        and cfg.rate_combination is RateCombination.SMALLEST
        and factor > 0
        and _prunable(cfg, ctx)
    )
    k = cfg.refine_points
    # (copies of the caller's arrays: writable and contiguous whatever they were, so that one
    # compiled specialisation serves every caller; ``bots.table`` is always read-only)
    return _kernels.rate(
        np.array(batch.source, dtype=np.float64),
        np.array(batch.is_chip, dtype=np.bool_),
        np.array(prep, dtype=np.float64),
        profiles.t0,
        profiles.s0,
        profiles.v0,
        profiles.a,
        profiles.t_rest,
        profiles.direction,
        ranges,
        valid,
        cand,
        bots.table,
        bots.paths,
        np.array(bots.is_ours, dtype=np.bool_),
        np.array(bots.is_marker, dtype=np.bool_),
        _kernel_conf(cfg, factor, _accel_bound(ctx)),
        _linspace(0.0, 1.0, cfg.grid_points),
        _linspace(-1.0, 1.0, k),
        _linspace(0.0, 1.0, k + 1)[1:-1],
        cfg.refine_steps,
        _COMBINATION_CODES[cfg.rate_combination],
        skip,
        _PRUNE_MIN_JOBS,
    )


class InterceptionRater:
    """INTERCEPTION with the dynamic adaptation of spec §9.4 (when enabled in the config)."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        raw = interception_scores(batch, ctx)
        if ctx.zone_bonus is None or len(batch) == 0:
            return raw
        return apply_zone_bonus(
            raw, ctx.zones.zone_of(batch.source), ctx.zones.zone_of(batch.target), ctx.zone_bonus
        )


def score_function(
    batch: PassBatch, ctx: RatingContext, pass_index: int, bot_index: int, times: FloatArray
) -> FloatArray:
    """The raw score ``s(t)`` of one (pass, interception robot) pair at ball ``times`` (X,).

    For tests and plots: ``bot_index`` is a row of ``ctx.intercept``; no range restriction.
    """
    s, _ = _pair_eval(batch, ctx, pass_index, bot_index, times)
    return s


def penetration_function(
    batch: PassBatch, ctx: RatingContext, pass_index: int, bot_index: int, times: FloatArray
) -> FloatArray:
    """``|C − P_t| − r_slow`` [m] of one (pass, robot) pair at ball ``times`` (X,)."""
    _, pen = _pair_eval(batch, ctx, pass_index, bot_index, times)
    return pen


def _pair_eval(
    batch: PassBatch, ctx: RatingContext, pass_index: int, bot_index: int, times: FloatArray
) -> tuple[FloatArray, FloatArray]:
    cfg = ctx.config.interception
    sub = batch.take([pass_index])
    prof = BallProfiles.build(sub, ctx.ball)
    prep = float(sub.preparation_time[0]) if cfg.consider_preparation_time else 0.0
    marker = bool(ctx.intercept.is_marker[bot_index])
    t = np.asarray(times, dtype=np.float64).reshape(-1)
    # one job per time so that each gets its own ball segment
    seg = np.clip((t[:, None] >= prof.t0[0, 1:][None, :]).sum(axis=1), 0, prof.t0.shape[1] - 1)
    row = ctx.intercept.table[bot_index]
    params = np.empty((t.size, _kernels.N_PARAMS))
    params[:, :_N_BOT_COLS] = row
    params[:, _kernels.WX] = row[_PX] - sub.source[0, 0]
    params[:, _kernels.WY] = row[_PY] - sub.source[0, 1]
    params[:, _kernels.UX : _kernels.UY + 1] = prof.direction[0]
    params[:, _kernels.SHIFT] = prep if marker else 0.0
    add = 0.0 if marker else prep
    params[:, _kernels.RFA] = row[_R_FAST] + add
    params[:, _kernels.RSA] = row[_R_SLOW] + add
    params[:, _kernels.TK] = prof.t0[0, seg]
    params[:, _kernels.SK] = prof.s0[0, seg]
    params[:, _kernels.VK] = prof.v0[0, seg]
    params[:, _kernels.HK] = 0.5 * prof.a[0, seg]
    # an own robot with a known path is evaluated on it (rate() does the same per job)
    known = bool(ctx.intercept.is_ours[bot_index]) and ctx.intercept.paths[bot_index, 0] > 0
    params[:, _kernels.PATH] = bot_index + 1.0 if known else 0.0
    tc = np.array(np.minimum(t, prof.t_rest[0])[:, None])
    factor = max(0.0, cfg.scoring_factor + ctx.scoring_factor_offset)
    conf = _kernel_conf(cfg, factor, _accel_bound(ctx))
    ev = _kernels.evaluate_many(params, tc, conf, ctx.intercept.paths)
    return ev[0][:, 0], ev[1][:, 0]
