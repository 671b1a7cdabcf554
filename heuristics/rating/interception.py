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

**Minimisation.** Instead of the release's per-(pass, robot, range) Brent search, all jobs are
minimised together, one broadcast evaluation per step. A *job* is a (pass, robot, range piece),
the pieces being the parts of a range on which the ball follows one quadratic (flat: slide,
roll; chip: each hop, the roll). Steps:

1. *Skip* jobs that provably cannot lower the pass's result (SMALLEST only): if the ball's
   piece stays farther than ``κ·r_fast(end)`` from the bounding circle of the robot's centre
   path, the score stays >= the cut-off (1, or 1 + chip penalty).
   With many jobs (>= 400), also drop those whose score provably stays above a value the
   pass already reaches (its best score at any job's start point, see :func:`_prune`); this
   changes no result, the tests compare.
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
range. A penetration <= 0 anywhere means the ball enters the slow circle: score 0. The minimum
found is a global one over the piece (Brent finds a local one), and is never above a 1 ms grid's
by more than ~1e-3 in the random worlds of the tests, which also check that every interception
such a grid finds is found.

The ball model is evaluated here through a per-pass piecewise-quadratic *distance profile* along
the (straight, in xy) travel line, built from the same :class:`~heuristics.ball.BallParams`
formulas as :mod:`heuristics.ball` (the tests check both agree); the moving-robot circles are
evaluated by a kernel over gathered per-job parameters (the tests check it against
:mod:`heuristics.moving_robot`). Both exist so that the whole rating is a handful of large numpy
calls instead of per-pass object construction. The job parameters are stored as rows (one
per parameter) and the kernel runs in a (times, jobs) layout, so that numpy's inner loops run
over all jobs rather than over a handful of times.
"""

from __future__ import annotations

import enum
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heuristics.ball import BallParams
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS, Field
from heuristics.passes import PassBatch
from heuristics.rating.dynamic import apply_zone_bonus

if TYPE_CHECKING:
    from heuristics.rating.context import RatingContext

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

LARGE_DISTANCE = 20.0
"""Target distance [m] of the fast robot's bang-bang trajectories (spec §5.2)."""
_ADAPT_VEL_MARGIN = 0.2
"""adaptVel (spec §4.1): a speed up to this much above v_max is treated as v_max [m/s]."""
_ROLLING_TOL = 1e-5
"""Kick speed [m/s] below which a flat ball counts as already rolling (spec: 0.01 mm/s)."""
_PRUNE_MIN_JOBS = 400
"""Jobs from which on :func:`_prune` runs (below, its extra evaluation costs more than it saves)."""
_ONE_TAKE_MAX = 2048
"""Up to this many jobs the skip bound gathers the whole robot table in one take."""
_COUNT_BROADCAST_MAX = 8192
"""Up to this many (time, segment) pairs :func:`_count_reached` compares in one broadcast."""


def _norm(x: FloatArray, y: FloatArray) -> FloatArray:
    """``sqrt(x² + y²)``: several times faster than ``np.hypot`` on large arrays (no overflow
    guard needed at field scales)."""
    result: FloatArray = np.sqrt(x * x + y * y)
    return result


class RateCombination(enum.Enum):
    """How the per-(robot, range) minima of one pass are combined (spec §9.3)."""

    SMALLEST = "smallest"
    RECIPROCAL_SUM = "reciprocal_sum"
    COUNTER_PROBABILITY = "counter_probability"


@dataclass(frozen=True)
class InterceptionConfig:
    """Spec §9.3 defaults (SI units) plus the minimiser's resolution.

    Attributes:
        slow_reaction_time / fast_reaction_time: reaction of the slow / fast robot [s].
        scoring_factor: multiplies the score (the dynamic offset is added to it).
        min_dist_to_robot: extra clearance [m]; radius = robot + ball + this = 0.1415 m.
        chip_kick_penalty: subtracted from chip passes (paper §3.1).
        max_dist_own_bots: own robots farther than this from the source are ignored [m].
        slow_vel / slow_acc / slow_brk: limits of the slow robot [m/s, m/s², m/s²].
        consider_preparation_time: use the pass's preparation time (else 0).
        rate_combination: see :class:`RateCombination`.
        robot_radius / ball_radius: [m].
        receiver_margin: ranges must start this much ball travel before the target [m].
        min_range_duration: shorter time ranges are dropped [s].
        time_tolerance / relative_time_tolerance: time resolution of the minimum [s, -]; the
            score minimum is taken over each range shrunk by ``tol(t) = time_tolerance +
            relative_time_tolerance·t`` at both ends, as the release's Brent search (absolute
            0.01 s, relative 1e-3) never evaluates that close to a range end. This reproduces
            the release's values where the minimum lies at a range end (spec §9.3 table: e.g.
            the minimum at t 0.981 of the range ending at 0.9999). Interception (the ball
            entering the slow circle) is still detected over the whole range. 0 gives the
            exact minimum.
        grid_points: grid times per piece of a range (>= 3).
        skip_by_bound: skip jobs whose bound shows they cannot lower the score (SMALLEST).
        refine_steps / refine_points: refinement steps of the minimiser and the times each
            step evaluates per bracket (a zoom grid; the first penetration step starts from the
            closest approach of the linearised motion).
        refine_margin: with SMALLEST, a job is refined only if its grid minimum is within this
            of its pass's best grid minimum (or its penetration bound reaches 0).
    """

    slow_reaction_time: float = 0.08
    fast_reaction_time: float = 0.0
    scoring_factor: float = 1.0
    min_dist_to_robot: float = 0.03
    chip_kick_penalty: float = 0.1
    max_dist_own_bots: float = 3.0
    slow_vel: float = 1.0
    slow_acc: float = 1.0
    slow_brk: float = 2.5
    consider_preparation_time: bool = True
    rate_combination: RateCombination = RateCombination.SMALLEST
    robot_radius: float = ROBOT_RADIUS
    ball_radius: float = BALL_RADIUS
    receiver_margin: float = ROBOT_RADIUS
    min_range_duration: float = 0.01
    time_tolerance: float = 0.01
    relative_time_tolerance: float = 1e-3
    grid_points: int = 7
    skip_by_bound: bool = True
    refine_steps: int = 2
    refine_points: int = 8
    refine_margin: float = 0.25

    def __post_init__(self) -> None:
        for key in (
            "slow_reaction_time",
            "fast_reaction_time",
            "scoring_factor",
            "min_dist_to_robot",
            "chip_kick_penalty",
            "max_dist_own_bots",
            "robot_radius",
            "ball_radius",
            "receiver_margin",
            "min_range_duration",
            "time_tolerance",
            "relative_time_tolerance",
        ):
            value = getattr(self, key)
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"InterceptionConfig.{key} must be >= 0 and finite, got {value!r}")
        for key in ("slow_vel", "slow_acc", "slow_brk"):
            value = getattr(self, key)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"InterceptionConfig.{key} must be > 0, got {value!r}")
        if not isinstance(self.rate_combination, RateCombination):
            raise ValueError(
                "InterceptionConfig.rate_combination must be a RateCombination "
                f"({', '.join(c.name for c in RateCombination)}), got {self.rate_combination!r}"
            )
        if (
            self.grid_points < 3
            or self.refine_steps < 0
            or self.refine_points < 2
            or not self.refine_margin >= 0
        ):
            raise ValueError(
                "InterceptionConfig needs grid_points >= 3, refine_steps >= 0, "
                "refine_points >= 2, refine_margin >= 0"
            )

    @property
    def dist_to_robot(self) -> float:
        """Radius of both moving robots: robot + ball + min distance (0.1415 m)."""
        return self.robot_radius + self.ball_radius + self.min_dist_to_robot


# ---------------------------------------------------------------------------------------------
# Moving robots (spec §5), batched over robots and evaluated per job
# ---------------------------------------------------------------------------------------------

# Columns of the per-robot table. Fast robot: forward/backward bang-bang towards ±20 m as
# "accelerate (or brake) to ±v_max, cruise" plus the final braking phase (only evaluated when a
# horizon gets that long). Slow robot: the stopping model's per-robot constants.
(
    _PX,
    _PY,
    _DX,
    _DY,
    _SPEED,
    _R_FAST,
    _R_SLOW,
    _V0,
    _VF,
    _T1F,
    _H1F,
    _T12F,
    _H3F,
    _T3F,
    _T1B,
    _H1B,
    _T12B,
    _H3B,
    _T3B,
    _TB,
    _STOP,
    _TACC2,
    _VB,
) = range(23)
_N_BOT_COLS = 23
_SKIP_COLS = (_SPEED, _PX, _PY, _DX, _DY, _R_FAST, _V0, _VF, _VB, _T1F, _T1B, _H1F, _H1B)
"""Robot-table rows the skip bound uses."""


def _trapz(v0: FloatArray, v_max: FloatArray, s3: float, a: FloatArray) -> tuple[FloatArray, ...]:
    """Bang-bang (spec §4.1) from 0 at speed ``v0`` >= 0 towards ``s3`` = ±20 m.

    TRAPZ cruising at ``±v_max``, or TRI (no cruise) when the target is too close for
    reaching ``v_max``: then the peak speed ``sqrt(a·|s3| + v0²/2)`` takes its place.
    Returns (t1, a1/2, t1 + t2, a3/2, t3, |cruise speed|).
    """
    peak = np.sqrt(a * abs(s3) + 0.5 * v0 * v0)
    v1 = np.sign(s3) * np.minimum(v_max, np.maximum(peak, v0 if s3 > 0 else 0.0))
    a1 = np.where(v0 > v1, -a, a)
    a3 = np.where(v1 > 0, -a, a)
    t1 = (v1 - v0) / a1
    t3 = -v1 / a3
    s1 = 0.5 * (v0 + v1) * t1
    s2 = s3 - 0.5 * v1 * t3
    t2 = np.maximum((s2 - s1) / v1, 0.0)
    return t1, 0.5 * a1, t1 + t2, 0.5 * a3, t3, np.abs(v1)


@dataclass(frozen=True, eq=False)
class InterceptionBots:
    """The interception rater's robots (spec §9: considered bots minus their keeper).

    ``table`` (k, 22): position, unit direction, speed, fast/slow reaction time (``inf`` for own
    robots, which turns both circles into their constant-velocity prediction with the bare
    radius, i.e. the binary own-robot rule), and the fast/slow model constants.
    ``is_ours``, ``index`` (row in ``our_pos`` / ``their_pos``), ``is_marker``: (k,).
    """

    table: FloatArray
    is_ours: BoolArray
    index: IntArray
    is_marker: BoolArray

    def __len__(self) -> int:
        return int(self.table.shape[0])

    @classmethod
    def build(
        cls,
        pos: FloatArray,
        vel: FloatArray,
        is_ours: BoolArray,
        index: IntArray,
        v_max: FloatArray,
        acc_max: FloatArray,
        is_marker: BoolArray,
        config: InterceptionConfig,
    ) -> InterceptionBots:
        """Precompute the moving-robot tables of ``k`` robots (pos/vel (k, 2), rest (k,))."""
        pos = np.asarray(pos, dtype=np.float64).reshape(-1, 2)
        vel = np.asarray(vel, dtype=np.float64).reshape(-1, 2)
        k = pos.shape[0]
        v_max = np.asarray(v_max, dtype=np.float64)
        if v_max.shape != (k,):  # (broadcast_to only when needed: it is slow at small k)
            v_max = np.broadcast_to(v_max, (k,))
        acc = np.asarray(acc_max, dtype=np.float64)
        if acc.shape != (k,):
            acc = np.broadcast_to(acc, (k,))
        speed = np.hypot(vel[:, 0], vel[:, 1])
        moving = speed > 1e-9
        direction = np.where(moving[:, None], vel / np.where(moving, speed, 1.0)[:, None], 0.0)
        # adaptVel (spec §4.1): slightly too fast counts as v_max
        v0 = np.where((speed > v_max) & (speed < v_max + _ADAPT_VEL_MARGIN), v_max, speed)
        ours = np.asarray(is_ours, dtype=bool)
        t = np.empty((k, _N_BOT_COLS))
        t[:, _PX : _PY + 1] = pos
        t[:, _DX : _DY + 1] = direction
        t[:, _SPEED] = speed
        t[:, _R_FAST] = np.where(ours, np.inf, config.fast_reaction_time)
        t[:, _R_SLOW] = np.where(ours, np.inf, config.slow_reaction_time)
        t[:, _V0] = v0
        t1, h1, t12, h3, t3, vc = _trapz(v0, v_max, LARGE_DISTANCE, acc)
        t[:, _T1F], t[:, _H1F], t[:, _T12F], t[:, _H3F], t[:, _T3F], t[:, _VF] = (
            t1,
            h1,
            t12,
            h3,
            t3,
            vc,
        )
        t1, h1, t12, h3, t3, vc = _trapz(v0, v_max, -LARGE_DISTANCE, acc)
        t[:, _T1B], t[:, _H1B], t[:, _T12B], t[:, _H3B], t[:, _T3B], t[:, _VB] = (
            t1,
            h1,
            t12,
            h3,
            t3,
            vc,
        )
        t[:, _TB] = speed / config.slow_brk
        t[:, _STOP] = 0.5 * speed * t[:, _TB]
        t[:, _TACC2] = 2.0 * np.maximum(config.slow_vel - speed, 0.0) / config.slow_acc
        t.setflags(write=False)
        return cls(
            table=t,
            is_ours=ours,
            index=np.asarray(index, dtype=np.int64),
            is_marker=np.asarray(is_marker, dtype=bool) & ~ours,
        )

    def subset(
        self, rows: IntArray, is_ours: BoolArray, is_marker: BoolArray, config: InterceptionConfig
    ) -> InterceptionBots:
        """The robots ``rows`` with other team flags and reaction times (``config``'s).

        The bang-bang and stopping constants depend on the robot and the slow-robot limits
        only, so a context builds one table for the goal-kick obstacles and takes the
        interception robots from it (``config`` must have this table's slow-robot limits).
        """
        ours = np.asarray(is_ours, dtype=bool)
        t = self.table[rows]
        t[:, _R_FAST] = np.where(ours, np.inf, config.fast_reaction_time)
        t[:, _R_SLOW] = np.where(ours, np.inf, config.slow_reaction_time)
        t.setflags(write=False)
        return InterceptionBots(
            table=t,
            is_ours=ours,
            index=self.index[rows],
            is_marker=np.asarray(is_marker, dtype=bool) & ~ours,
        )

    @cached_property
    def table_t(self) -> FloatArray:
        """``table`` transposed, (22, k) contiguous rows (the job tables are built by rows)."""
        result: FloatArray = np.ascontiguousarray(self.table.T)
        return result

    @cached_property
    def min_cruise_end(self) -> float:
        """Earliest time [s] at which a fast robot's final braking phase starts."""
        if len(self) == 0:
            return np.inf
        return float(min(self.table[:, _T12F].min(), self.table[:, _T12B].min()))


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


def _fast_radius_rows(q: Mapping[int, FloatArray] | FloatArray, t_h: FloatArray) -> FloatArray:
    """:func:`_fast_radius` on gathered rows ``q`` (C, E) of the transposed table, or a mapping
    of the rows used (same values)."""
    tm = np.maximum(t_h - q[_R_FAST], 0.0)
    v0, vf, vb = q[_V0], q[_VF], q[_VB]
    t1f, t1b = q[_T1F], q[_T1B]
    tau = np.minimum(tm, t1f)
    f = tau * (v0 + q[_H1F] * tau) + vf * np.maximum(tm - t1f, 0.0)
    tau = np.minimum(tm, t1b)
    b = tau * (v0 + q[_H1B] * tau) - vb * np.maximum(tm - t1b, 0.0)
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
        """Profiles of every pass kicked from ``batch.source`` with ``batch.kick_vel``."""
        n = len(batch)
        kv = batch.kick_vel
        vxy = np.hypot(kv[:, 0], kv[:, 1])
        fallback = batch.target - batch.source
        fb_len = np.hypot(fallback[:, 0], fallback[:, 1])
        direction = np.where(
            (vxy > 1e-12)[:, None],
            kv[:, :2] / np.where(vxy > 1e-12, vxy, 1.0)[:, None],
            np.where(
                (fb_len > 1e-12)[:, None],
                fallback / np.where(fb_len > 1e-12, fb_len, 1.0)[:, None],
                np.array([1.0, 0.0]),
            ),
        )
        chip = kv[:, 2] > 0
        a_s, a_r = params.acc_slide, params.acc_roll
        g = params.gravity

        # flat: slide then roll (zero spin: switch speed v0 / (1 + I))
        inertia = params.inertia_distribution
        rolling = vxy < _ROLLING_TOL
        t_sw = np.where(rolling, 0.0, vxy * inertia / ((1.0 + inertia) * -a_s))
        v_sw = np.where(rolling, vxy, vxy / (1.0 + inertia))
        d_sw = 0.5 * (vxy + v_sw) * t_sw

        # chip: hops with constant xy speed, then rolling (no sliding phase for chips).
        # Closed form per hop j: vz_j = vz·dz^j, xy speed damped at every touchdown (the first
        # touchdown of a kick without spin with the first-hop factor).
        vz = np.where(chip, kv[:, 2], 0.0)
        dz = params.chip_damping_z
        vz_max = float(vz.max(initial=0.0))
        threshold = np.sqrt(2 * g * params.min_hop_height)
        n_max = (
            int(np.ceil(np.log(threshold / vz_max) / np.log(dz))) + 1 if vz_max > threshold else 0
        )
        j = np.arange(n_max)
        vz_j = vz[:, None] * dz**j  # (n, H)
        hopping = chip[:, None] & (vz_j > threshold)
        damp = np.concatenate(
            [
                [1.0],
                params.chip_damping_xy_first_hop
                * params.chip_damping_xy_other_hops ** np.arange(n_max),
            ]
        )  # (H + 1,) xy factor after j touchdowns
        v_j = vxy[:, None] * damp[None, :n_max]
        fly = np.where(hopping, 2 * vz_j / g, 0.0)
        run = v_j * fly
        t_j = np.cumsum(fly, axis=1) - fly
        s_j = np.cumsum(run, axis=1) - run
        n_hops = hopping.sum(axis=1)
        t_roll_c = fly.sum(axis=1)
        s_roll_c = run.sum(axis=1)
        v_roll_c = vxy * damp[n_hops]
        t_roll0 = np.where(chip, t_roll_c, t_sw)
        s_roll0 = np.where(chip, s_roll_c, d_sw)
        v_roll0 = np.where(chip, v_roll_c, v_sw)
        t_rest = t_roll0 + v_roll0 / -a_r
        s_rest = s_roll0 + v_roll0 * v_roll0 / (-2 * a_r)

        # segment table: flat [slide, roll]; chip [hop_0 .. hop_k, roll]; unused: t0 = inf
        m = max(2, n_max + 1)
        col = np.arange(m)[None, :]
        pad = np.zeros((n, m - n_max))
        hop_t = np.concatenate([np.where(hopping, t_j, np.inf), pad], axis=1)
        hop_s = np.concatenate([s_j, pad], axis=1)
        hop_v = np.concatenate([v_j, pad], axis=1)
        is_roll = col == n_hops[:, None]
        c_t0 = np.where(is_roll, t_roll0[:, None], np.where(col < n_hops[:, None], hop_t, np.inf))
        c_s0 = np.where(is_roll, s_roll0[:, None], hop_s)
        c_v0 = np.where(is_roll, v_roll0[:, None], hop_v)
        c_a = np.where(is_roll, a_r, 0.0)
        f_t0 = np.where(col == 0, 0.0, np.where(col == 1, t_sw[:, None], np.inf))
        f_s0 = np.where(col == 1, d_sw[:, None], 0.0)
        f_v0 = np.where(col == 0, vxy[:, None], np.where(col == 1, v_sw[:, None], 0.0))
        f_a = np.where(col == 0, a_s, np.where(col == 1, a_r, 0.0))
        ch = chip[:, None]
        t0 = np.where(ch, c_t0, f_t0)
        s0 = np.where(ch, c_s0, f_s0)
        v0 = np.where(ch, c_v0, f_v0)
        acc = np.where(ch, c_a, f_a)

        # interceptable time segments. Chip: hops higher than the interceptable height are a
        # prefix; segment j runs from the fall of high hop j-1 (0 for j = 0) to the rise of
        # high hop j, the last one from the fall of the last high hop to rest.
        h_int = params.max_interceptable_height
        high = hopping & (vz_j * vz_j / (2 * g) > h_int)
        root = np.sqrt(np.maximum(vz_j * vz_j - 2 * g * h_int, 0.0))
        rise = t_j + (vz_j - root) / g
        fall = t_j + (vz_j + root) / g
        n_high = high.sum(axis=1)
        n_seg = max(2, n_max + 1)
        scol = np.arange(n_seg)[None, :]
        fall_pad = np.concatenate(
            [np.zeros((n, 1)), fall, np.zeros((n, n_seg - n_max - 1))], axis=1
        )
        rise_pad = np.concatenate([rise, np.zeros((n, n_seg - n_max))], axis=1)
        c_start = fall_pad[:, :n_seg]
        c_end = np.where(scol == n_high[:, None], t_rest[:, None], rise_pad)
        c_valid = scol <= n_high[:, None]
        f_start = np.where(scol == 1, t_sw[:, None], 0.0)
        f_end = np.where(scol == 0, t_sw[:, None], t_rest[:, None])
        f_valid = scol < 2
        segs = np.empty((n, n_seg, 2))
        segs[..., 0] = np.where(ch, c_start, f_start)
        segs[..., 1] = np.where(ch, c_end, f_end)
        valid = np.where(ch, c_valid, f_valid)
        segs = np.where(valid[..., None], segs, 0.0)
        return cls(
            t0=t0,
            s0=s0,
            v0=v0,
            a=acc,
            t_rest=t_rest,
            s_rest=s_rest,
            direction=direction,
            segments=segs,
            segment_valid=valid,
        )

    def dist_at(self, t: FloatArray, rows: IntArray | None = None) -> FloatArray:
        """Distance [m] along the line at times ``t`` (len(rows), X) for passes ``rows``."""
        return _profile_dist(self.t0, self.s0, self.v0, self.a, self.t_rest, t, rows)

    def position(self, source: FloatArray, t: FloatArray) -> FloatArray:
        """xy ball positions (n, X, 2) [m] at times ``t`` (n, X) for sources (n, 2)."""
        d = self.dist_at(t)
        result: FloatArray = source[:, None, :] + d[..., None] * self.direction[:, None, :]
        return result

    def time_by_dist(self, d: FloatArray) -> FloatArray:
        """Time [s] at which each pass's ball has travelled ``d`` (n, X) [m]; inf beyond rest."""
        n = self.t0.shape[0]
        d = np.asarray(d, dtype=np.float64)
        # segment index: last segment whose start distance is <= d (only used segments)
        used = np.isfinite(self.t0)
        s_start = np.where(used, self.s0, np.inf)
        idx = _count_reached(d, s_start)
        flat = idx + (np.arange(n) * self.t0.shape[1])[:, None]
        t0, s0 = np.take(self.t0, flat), np.take(self.s0, flat)
        v0, a = np.take(self.v0, flat), np.take(self.a, flat)
        x = np.maximum(d - s0, 0.0)
        disc = np.maximum(v0 * v0 + 2 * a * x, 0.0)
        denom = v0 + np.sqrt(disc)
        tau = np.where(denom > 0, 2 * x / np.where(denom > 0, denom, 1.0), 0.0)
        result: FloatArray = np.where(
            d > self.s_rest[:, None] + 1e-9, np.inf, np.minimum(t0 + tau, self.t_rest[:, None])
        )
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


def _ray_boxes(
    origin: FloatArray, direction: FloatArray, boxes: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Parameter intervals [enter, exit] (B, n) of the lines ``origin + s·direction`` (n, 2)
    inside each of the boxes ``boxes`` (B, 2, 2) = [[x_min, x_max], [y_min, y_max]]."""
    p = origin.T[None]  # (1, 2, n)
    u = direction.T[None]
    lo, hi = boxes[:, :, 0, None], boxes[:, :, 1, None]  # (B, 2, 1)
    par = np.abs(u) < 1e-12
    safe = np.where(par, 1.0, u)
    a, b = (lo - p) / safe, (hi - p) / safe
    inside = (p >= lo) & (p <= hi)
    enter = np.where(par, np.where(inside, -np.inf, np.inf), np.minimum(a, b)).max(axis=1)
    exit_ = np.where(par, np.where(inside, np.inf, -np.inf), np.maximum(a, b)).min(axis=1)
    return enter, exit_


def time_ranges(
    batch: PassBatch, profiles: BallProfiles, field: Field, config: InterceptionConfig
) -> tuple[FloatArray, BoolArray]:
    """Interceptable ball-time ranges of every pass (spec §9.3 step 1).

    Returns ``ranges`` (n, r, 2) [s] and ``valid`` (n, r): every interceptable segment split
    into the parts before and after their penalty area, clipped to the field.
    """
    n = len(batch)
    src = batch.source
    u = profiles.direction
    rect = field.rect
    pa = field.their_penalty_area.rect
    boxes = np.array(
        [
            [[rect.x_min, rect.x_max], [rect.y_min, rect.y_max]],
            [[pa.x_min, pa.x_max], [pa.y_min, pa.y_max]],
        ]
    )
    (f_in, p_in), (f_out, p_out) = _ray_boxes(src, u, boxes)
    segs = profiles.segments
    m = segs.shape[1]
    # distances of the segment ends along the line
    flat_t = segs.reshape(n, 2 * m)
    d = profiles.dist_at(np.where(np.isfinite(flat_t), flat_t, 0.0)).reshape(n, m, 2)
    start = np.maximum(d[..., 0], np.maximum(f_in, 0.0)[:, None])
    end = np.minimum(d[..., 1], f_out[:, None])
    pa_hit = (p_in < p_out)[:, None]
    # left piece: up to the penalty area; right piece: after it
    left_end = np.where(pa_hit, np.minimum(end, p_in[:, None]), end)
    right_start = np.where(pa_hit, np.maximum(start, p_out[:, None]), end)
    # (np.empty and assignments: np.stack's Python-level checks cost more at tens of passes)
    quad = np.empty((n, m, 2, 2))
    quad[:, :, 0, 0] = start
    quad[:, :, 0, 1] = left_end
    quad[:, :, 1, 0] = right_start
    quad[:, :, 1, 1] = end
    pieces = quad.reshape(n, 2 * m, 2)
    ok = np.repeat(profiles.segment_valid, 2, axis=1) & (pieces[..., 1] > pieces[..., 0])
    times = profiles.time_by_dist(np.where(ok[..., None], pieces, 0.0).reshape(n, 4 * m))
    times = times.reshape(n, 2 * m, 2)
    dur = batch.duration[:, None]
    lo = times[..., 0]
    hi = np.minimum(times[..., 1], dur)
    v_recv = np.maximum(batch.receiving_speed, 1e-9)[:, None]
    ok &= (lo < dur - config.receiver_margin / v_recv) & (
        np.abs(hi - lo) > config.min_range_duration
    )
    ranges = np.zeros((n, 2 * m, 2))
    np.copyto(ranges[..., 0], lo, where=ok)
    np.copyto(ranges[..., 1], hi, where=ok)
    return ranges, ok


# ---------------------------------------------------------------------------------------------
# The rater
# ---------------------------------------------------------------------------------------------

# per-job columns appended after the robot table: robot minus source, pass direction,
# horizon shift / reaction offsets, the ball segment (start time, distance, speed, acc/2)
_WX, _WY, _UX, _UY, _SHIFT, _RFA, _RSA, _TK, _SK, _VK, _HK = range(_N_BOT_COLS, _N_BOT_COLS + 11)


@dataclass(frozen=True, eq=False)
class _Jobs:
    """Sub-ranges to minimise: one (pass, robot, time range, ball segment) each.

    ``params`` (34, J), one row per parameter; ``lo``/``hi`` the sub-range, ``lo_s``/``hi_s``
    where the score counts (shrunk by the time tolerance at true range ends); ``group`` the
    (pass, robot, range) id. ``gap`` (J,) [m], when the skip bound was computed: a lower
    bound of the ball's distance to the robot's circle centres over the sub-range.
    """

    pass_index: IntArray
    group: IntArray
    lo: FloatArray
    hi: FloatArray
    lo_s: FloatArray
    hi_s: FloatArray
    params: FloatArray
    gap: FloatArray | None = None

    def take(self, idx: IntArray) -> _Jobs:
        return _Jobs(
            self.pass_index[idx],
            self.group[idx],
            self.lo[idx],
            self.hi[idx],
            self.lo_s[idx],
            self.hi_s[idx],
            self.params[:, idx],
            None if self.gap is None else self.gap[idx],
        )


@dataclass(frozen=True)
class _Eval:
    score: FloatArray
    pen: FloatArray
    dx: FloatArray
    dy: FloatArray
    r_slow: FloatArray
    span: FloatArray


def _evaluate(
    q: FloatArray, t: FloatArray, factor: float, cfg: InterceptionConfig, phase3: bool
) -> _Eval:
    """Score, penetration, ball-minus-centre vector and slow radius at times ``t`` (J, X).

    ``q`` (C, J) holds the job parameters as rows (the transposed job table). The work runs in
    a (X, J) layout with mostly in-place operations: with a per-job (J, 1) parameter against a
    (J, X) grid numpy's inner loops would only be X long, and the (1, J) rows against (X, J)
    give loops over all jobs instead (about 2–3x faster at thousands of jobs). The formulas and
    their operation order are those of :func:`_fast` and :func:`_slow` (the tests compare), so
    the values are the same bit for bit. The returned arrays are (J, X) views.
    """
    tt = t.T.copy()  # a copy: modified in place below
    th = tt + q[_SHIFT]
    # fast robot (see _fast)
    tm = th - q[_RFA]
    np.maximum(tm, 0.0, out=tm)
    d_fast = th - tm
    d_fast *= q[_SPEED]
    v0 = q[_V0]
    tau = np.minimum(tm, q[_T1F])
    f = q[_H1F] * tau
    f += v0
    f *= tau
    w = tm - q[_T1F]
    np.maximum(w, 0.0, out=w)
    w *= q[_VF]
    f += w
    np.minimum(tm, q[_T1B], out=tau)
    bk = q[_H1B] * tau
    bk += v0
    bk *= tau
    np.subtract(tm, q[_T1B], out=w)
    np.maximum(w, 0.0, out=w)
    w *= q[_VB]
    bk -= w
    if phase3:
        for sign, t12, h3, t3, vc, acc in (
            (1.0, _T12F, _H3F, _T3F, _VF, f),
            (-1.0, _T12B, _H3B, _T3B, _VB, bk),
        ):
            over = tm - q[t12]
            np.maximum(over, 0.0, out=over)
            tau3 = np.minimum(over, q[t3])
            corr = q[h3] * tau3
            corr *= tau3
            over -= tau3
            over *= sign * q[vc]
            corr -= over
            acc += corr
    c = f + bk
    c *= 0.5
    c += d_fast
    r_fast = f
    r_fast -= bk
    r_fast *= 0.5
    # slow robot (see _slow); tm, w, tau, bk reused as buffers
    al = cfg.slow_acc
    v = q[_SPEED]
    t_b = q[_TB]
    np.subtract(th, q[_RSA], out=tm)
    np.maximum(tm, 0.0, out=tm)
    d_slow = th
    d_slow -= tm
    d_slow *= v
    t_rem = w
    np.subtract(tm, t_b, out=t_rem)
    np.maximum(t_rem, 0.0, out=t_rem)
    t_ab = tau
    np.minimum(t_rem, q[_TACC2], out=t_ab)
    hump = (0.25 * al) * t_ab
    hump += v
    hump *= t_ab
    x = (0.5 * al) * t_ab
    x += v
    t_ab = np.subtract(t_rem, t_ab, out=t_ab)
    x *= t_ab
    hump += x
    t_ab0 = np.minimum(t_rem, 2.0 * cfg.slow_vel / al, out=t_ab)
    back = np.multiply(t_ab0, 0.5 * al, out=bk)
    np.multiply(t_ab0, 0.5, out=x)
    np.subtract(t_rem, x, out=x)
    back *= x
    cannot_stop = t_b > tm
    braking = tm * (0.5 * cfg.slow_brk)
    np.subtract(v, braking, out=braking)
    braking *= tm
    x = np.subtract(hump, back, out=x)
    x *= 0.5
    x += q[_STOP]
    centre = np.where(cannot_stop, braking, x)
    centre += d_slow
    hump += back
    hump *= 0.5
    r_slow = np.where(cannot_stop, 0.0, hump)
    # ball and distance
    c += centre
    c *= 0.5
    np.subtract(tt, q[_TK], out=tt)
    s_ball = q[_HK] * tt
    s_ball += q[_VK]
    s_ball *= tt
    s_ball += q[_SK]
    dx = q[_DX] * c
    dx += q[_WX]
    np.multiply(q[_UX], s_ball, out=tm)
    dx -= tm
    dy = np.multiply(q[_DY], c, out=c)
    dy += q[_WY]
    np.multiply(q[_UY], s_ball, out=tm)
    dy -= tm
    dist = np.multiply(dx, dx, out=s_ball)
    np.multiply(dy, dy, out=tm)
    dist += tm
    np.sqrt(dist, out=dist)
    radius = cfg.dist_to_robot
    pen = dist - r_slow
    pen -= radius
    span = r_fast
    span -= r_slow
    wide = span > 1e-12
    scale = np.where(wide, span, 1.0)
    np.divide(factor, scale, out=scale)
    scale *= pen
    score = np.where(wide, scale, (dist > radius) * 1.0)
    return _Eval(score.T, pen.T, dx.T, dy.T, r_slow.T, span.T)


def _evaluate_reference(
    p: FloatArray, t: FloatArray, factor: float, cfg: InterceptionConfig, phase3: bool
) -> _Eval:
    """:func:`_evaluate` written plainly with :func:`_fast` / :func:`_slow` (``p`` (J, C)),
    for the tests."""
    t_h = t + _col(p, _SHIFT)
    c_fast, r_fast = _fast(p, t_h, _col(p, _RFA), phase3)
    c_slow, r_slow = _slow(p, t_h, _col(p, _RSA), cfg)
    c = 0.5 * (c_fast + c_slow)
    tau = t - _col(p, _TK)
    s = _col(p, _SK) + tau * (_col(p, _VK) + _col(p, _HK) * tau)
    dx = _col(p, _WX) + _col(p, _DX) * c - _col(p, _UX) * s
    dy = _col(p, _WY) + _col(p, _DY) * c - _col(p, _UY) * s
    dist = np.sqrt(dx * dx + dy * dy)
    radius = cfg.dist_to_robot
    pen = dist - r_slow - radius
    span = r_fast - r_slow
    wide = span > 1e-12
    score = np.where(wide, pen * (factor / np.where(wide, span, 1.0)), (dist > radius) * 1.0)
    return _Eval(score, pen, dx, dy, r_slow, span)


def _start_time(jobs: _Jobs) -> FloatArray:
    """(J,) the release's Brent start point: the ball time at the point of the pass line
    closest to the robot (where a narrow dip of the score usually is), clipped to the job."""
    p = jobs.params
    x = p[_WX] * p[_UX] + p[_WY] * p[_UY] - p[_SK]
    v_k = p[_VK]
    denom = v_k + np.sqrt(np.maximum(v_k * v_k + 4.0 * p[_HK] * x, 0.0))
    t0 = p[_TK] + 2.0 * x / np.where(denom > 1e-12, denom, 1e-12)
    result: FloatArray = np.minimum(np.maximum(t0, jobs.lo), jobs.hi)
    return result


def _prune(
    jobs: _Jobs, factor: float, cfg: InterceptionConfig, phase3: bool, n_passes: int
) -> _Jobs:
    """Drop the jobs that provably cannot set their pass's minimum (SMALLEST only).

    Per pass, the score at the start point of any job is an upper bound ``U`` of the pass's
    result (that time is a grid time of the job). A job whose score stays above ``U`` cannot
    lower the result, nor take part in the refinement's choices (the pass's grid best is
    unchanged), so dropping it changes no value. Its lower bound: the ball stays ``gap`` away
    from the circle centres, and both radii grow with time, so with ``r_slow``/``r_fast`` at
    the job's end the score is at least ``factor·(gap − radius − r_slow)/r_fast`` (1 where the
    circles coincide) while that numerator is positive.
    """
    assert jobs.gap is not None
    t = np.empty((jobs.lo.size, 2))
    t[:, 0] = _start_time(jobs)
    t[:, 1] = jobs.hi
    ev = _evaluate(jobs.params, t, factor, cfg, phase3)
    scored = (t[:, 0] >= jobs.lo_s) & (t[:, 0] <= jobs.hi_s)
    upper = np.full(n_passes, np.inf)
    np.minimum.at(upper, jobs.pass_index, np.where(scored, ev.score[:, 0], np.inf))
    r_slow = ev.r_slow[:, 1]
    r_fast = ev.span[:, 1] + r_slow
    # (1e-9: rounding of the centre-path bound)
    num = jobs.gap - cfg.dist_to_robot - r_slow - 1e-9
    wide = r_fast > 1e-12
    lower = np.minimum(np.where(wide, factor * num / np.where(wide, r_fast, 1.0), 1.0), 1.0)
    drop = (num > 0) & (lower > upper[jobs.pass_index])
    if not drop.any():
        return jobs
    return jobs.take(np.flatnonzero(~drop))


@lru_cache(maxsize=32)
def _linspace(start: float, stop: float, num: int) -> FloatArray:
    """A read-only ``np.linspace`` (cached: the minimiser's grids have fixed sizes)."""
    result: FloatArray = np.linspace(start, stop, num)
    result.setflags(write=False)
    return result


def _closest(
    ax: FloatArray, ay: FloatArray, bx: FloatArray, by: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Closest point of segments a→b to the origin: (parameter in [0, 1], distance)."""
    ex, ey = bx - ax, by - ay
    e2 = ex * ex + ey * ey
    lam = np.minimum(np.maximum(-(ax * ex + ay * ey) / np.where(e2 > 0, e2, 1.0), 0.0), 1.0)
    qx, qy = ax + lam * ex, ay + lam * ey
    return lam, np.sqrt(qx * qx + qy * qy)


def _minimise(
    jobs: _Jobs,
    factor: float,
    cfg: InterceptionConfig,
    phase3: bool,
    n_passes: int,
    accel_bound: float,
) -> FloatArray:
    """Approximate minimum of the score over each job's sub-range, (J,).

    Grid, bounds, then zoom brackets for the jobs that can matter (see the module docstring).
    A returned value <= 0 means the ball enters the slow circle.
    """
    n_jobs = jobs.lo.shape[0]
    g = cfg.grid_points
    lo, hi = jobs.lo[:, None], jobs.hi[:, None]
    lo_s, hi_s = jobs.lo_s[:, None], jobs.hi_s[:, None]
    # plus the release's Brent start point: the ball time at the point of the pass line closest
    # to the robot (where a narrow dip of the score usually is)
    p = jobs.params
    t = np.empty((n_jobs, g + 3))
    t[:, :1] = lo
    np.multiply(hi_s - lo_s, _linspace(0.0, 1.0, g), out=t[:, 1 : g + 1])
    t[:, 1 : g + 1] += lo_s
    t[:, g + 1 : g + 2] = hi
    t[:, g + 2] = _start_time(jobs)
    ev = _evaluate(p, t, factor, cfg, phase3)
    score = ev.score
    score[:, 0] = np.inf
    score[:, g + 1] = np.inf
    score[:, g + 2] = np.where(
        (t[:, g + 2] >= jobs.lo_s) & (t[:, g + 2] <= jobs.hi_s), score[:, g + 2], np.inf
    )
    i_s = np.argmin(score, axis=1)
    # (the (J, X) arrays are transposed views: reductions over axis 1 are cheap, 2-D fancy
    # indexing is not)
    best: FloatArray = score.min(axis=1)
    pen_min = ev.pen.min(axis=1)
    best = np.where(pen_min <= 0, np.minimum(best, 0.0), best)

    # penetration lower bound per grid interval (linearised relative motion, curvature term),
    # and from it a lower bound of the score (radii grow with time, so the larger end bounds)
    # (intervals of the ordered grid lo .. hi only; the extra start-point column is no part)
    e = g + 2
    lam, dmin = _closest(ev.dx[:, : e - 1], ev.dy[:, : e - 1], ev.dx[:, 1:e], ev.dy[:, 1:e])
    h = t[:, 1:e] - t[:, : e - 1]
    r_slow_max = np.maximum(ev.r_slow[:, : e - 1], ev.r_slow[:, 1:e])
    bound = dmin - r_slow_max - cfg.dist_to_robot - 0.125 * accel_bound * h * h
    i_b = np.argmin(bound, axis=1)
    span_max = np.maximum(ev.span[:, : e - 1], ev.span[:, 1:e])
    score_bound = np.where(
        bound < 0,
        bound,
        np.where(span_max > 1e-12, factor * bound / np.maximum(span_max, 1e-12), 1.0),
    )
    i_sb = np.argmin(score_bound, axis=1)

    # which jobs to refine
    intercepted = np.zeros(n_passes, dtype=bool)
    intercepted[jobs.pass_index[best <= 0]] = True
    open_job = ~intercepted[jobs.pass_index]
    need_pen = open_job & (bound.min(axis=1) <= 0)
    if cfg.rate_combination is RateCombination.SMALLEST:
        pass_best = np.full(n_passes, np.inf)
        np.minimum.at(pass_best, jobs.pass_index, best)
        # refine near the grid minimum, and wherever the bound lets the score dip below the
        # pass's current best (a narrow dip between two grid points)
        cut = np.minimum(pass_best, 1.0 + cfg.chip_kick_penalty)[jobs.pass_index]
        need_score = open_job & (
            (best <= pass_best[jobs.pass_index] + cfg.refine_margin)
            | (score_bound.min(axis=1) < cut)
        )
    else:
        need_score = open_job & np.isfinite(best)
    sel = np.flatnonzero(need_pen | need_score)
    if sel.size == 0 or cfg.refine_steps == 0:
        return best
    sub = jobs.take(sel)
    m = sel.size
    rr = np.arange(m)
    ts = t[sel]
    lo_s, hi_s = sub.lo_s[:, None], sub.hi_s[:, None]
    lo_a, hi_a = sub.lo[:, None], sub.hi[:, None]
    k = cfg.refine_points
    offsets = _linspace(-1.0, 1.0, k)
    r2 = np.arange(2 * m)
    # two score brackets: around the grid minimum (half-width one grid step) and around the
    # closest approach in the interval with the smallest score bound (half-width: that
    # interval), where a narrow dip the grid stepped over would be
    a1 = i_s[sel]
    sc_grid = score[sel]
    ia = i_sb[sel]
    ta, tb = ts[rr, ia], ts[rr, ia + 1]
    c_s = np.empty((m, 2))
    c_s[:, 0] = ts[rr, a1]
    c_s[:, 1] = ta + lam[sel, ia] * (tb - ta)
    v_s = np.full((m, 2), np.inf)
    v_s[:, 0] = sc_grid[rr, a1]
    h_s = np.empty((m, 2, 1))
    h_s[:, 0, 0] = (sub.hi_s - sub.lo_s) / (g - 1)
    h_s[:, 1, 0] = np.abs(tb - ta)
    lo_s3, hi_s3 = lo_s[:, :, None], hi_s[:, :, None]
    spread = _linspace(0.0, 1.0, k + 1)[1:-1]
    # penetration: the closest approach of the linearised motion in the interval with the
    # smallest bound, plus a uniform spread over that interval
    ib = i_b[sel]
    pa, pb = ts[rr, ib][:, None], ts[rr, ib + 1][:, None]
    c_p = pa + lam[sel, ib][:, None] * (pb - pa)
    h_p = pb - pa
    v_p = np.full((m, 1), np.inf)
    sub_best = best[sel]
    shrink = 2.0 / (k - 1) if k > 2 else 0.5
    for step in range(cfg.refine_steps):
        tt = np.empty((m, 3 * k if step == 0 else 3 * k - 1))
        tt_s = tt[:, : 2 * k].reshape(m, 2, k)
        np.multiply(h_s, offsets, out=tt_s)
        tt_s += c_s[:, :, None]
        np.maximum(tt_s, lo_s3, out=tt_s)
        np.minimum(tt_s, hi_s3, out=tt_s)
        if step == 0:
            tt[:, 2 * k : 2 * k + 1] = c_p
            np.multiply(h_p, spread, out=tt[:, 2 * k + 1 :])
            tt[:, 2 * k + 1 :] += pa
        else:
            tt_p = tt[:, 2 * k :]
            np.multiply(h_p, offsets[1:], out=tt_p)
            tt_p += c_p
            np.maximum(tt_p, lo_a, out=tt_p)
            np.minimum(tt_p, hi_a, out=tt_p)
        ev2 = _evaluate(sub.params, tt, factor, cfg, phase3)
        sc = np.where((tt >= lo_s) & (tt <= hi_s), ev2.score, np.inf)
        sub_best = np.minimum(sub_best, sc.min(axis=1))
        pen = ev2.pen
        # move each bracket to its best point and shrink it
        sc_b = sc[:, : 2 * k].reshape(2 * m, k)
        j = np.argmin(sc_b, axis=1)
        new = sc_b[r2, j].reshape(m, 2)
        better = new < v_s
        c_s = np.where(better, tt[:, : 2 * k].reshape(2 * m, k)[r2, j].reshape(m, 2), c_s)
        v_s = np.where(better, new, v_s)
        j = np.argmin(pen[:, 2 * k :], axis=1) + 2 * k
        new = pen[rr, j][:, None]
        better = new < v_p
        c_p = np.where(better, tt[rr, j][:, None], c_p)
        v_p = np.where(better, new, v_p)
        h_s = h_s * shrink
        h_p = h_p * (0.5 if step == 0 else shrink)
    sub_best = np.where(v_p[:, 0] <= 0, np.minimum(sub_best, 0.0), sub_best)
    best[sel] = sub_best
    return best


def _candidates(batch: PassBatch, ctx: RatingContext, prep: FloatArray) -> BoolArray:
    """(n, k) robots considered per pass (spec §9.3 step 2)."""
    bots = ctx.intercept
    cfg = ctx.config.interception
    p = bots.table
    src, tgt = batch.source, batch.target
    own = bots.is_ours
    # shooter and receiver are never obstacles of their own pass
    involved = own[None, :] & (
        (bots.index[None, :] == batch.shooter[:, None])
        | (bots.index[None, :] == batch.receiver[:, None])
    )
    px, py = p[None, :, _PX], p[None, :, _PY]
    d_src = _norm(px - src[:, 0, None], py - src[:, 1, None])
    own_ok = own[None, :] & (d_src < cfg.max_dist_own_bots)
    # opponents: fast circle at the end of the pass (no extra reaction) touches the pass line
    horizon = (batch.duration + prep)[None, :]  # (1, n): broadcast against (k, 1) columns
    c_off, r_dyn = _fast(
        p, horizon, _col(p, _R_FAST), horizon.max(initial=0.0) > bots.min_cruise_end
    )
    cx = (p[:, _PX, None] + p[:, _DX, None] * c_off).T  # (n, k)
    cy = (p[:, _PY, None] + p[:, _DY, None] * c_off).T
    abx, aby = (tgt - src)[:, 0, None], (tgt - src)[:, 1, None]
    ab2 = np.maximum(abx * abx + aby * aby, 1e-18)
    wx, wy = cx - src[:, 0, None], cy - src[:, 1, None]
    lam = np.minimum(np.maximum((wx * abx + wy * aby) / ab2, 0.0), 1.0)
    dist = _norm(wx - lam * abx, wy - lam * aby)
    opp_ok = ~own[None, :] & (dist < r_dyn.T + cfg.dist_to_robot + cfg.min_dist_to_robot)
    result: BoolArray = (own_ok | opp_ok) & ~involved
    return result


def _sub_ranges(
    ranges: FloatArray, valid: BoolArray, profiles: BallProfiles
) -> tuple[FloatArray, FloatArray, IntArray, IntArray, BoolArray]:
    """Split every range at the ball-profile segment boundaries (so that the ball follows one
    quadratic on each piece), compacted per pass. Returns (lo, hi, range index, segment index,
    valid), each (n, S); invalid entries hold zeros.
    """
    n, n_r = valid.shape
    t0 = profiles.t0
    m = t0.shape[1]
    seg_end = np.concatenate([t0[:, 1:], np.full((n, 1), np.inf)], axis=1)
    seg_end = np.where(np.isfinite(seg_end), seg_end, profiles.t_rest[:, None])
    lo = np.maximum(ranges[:, :, None, 0], t0[:, None, :]).reshape(n, n_r * m)
    hi = np.minimum(ranges[:, :, None, 1], seg_end[:, None, :]).reshape(n, n_r * m)
    ok = np.repeat(valid, m, axis=1) & (hi > lo + 1e-12)
    # compaction: each valid entry goes to the slot given by its rank in its row (unused
    # slots hold column 0 and are invalid)
    rank = np.cumsum(ok, axis=1)
    count = rank[:, -1:]
    n_sub = max(int(count.max(initial=0)), 1)
    rows, cols = np.nonzero(ok)
    order = np.zeros((n, n_sub), dtype=np.int64)
    order[rows, rank[rows, cols] - 1] = cols
    ok = np.arange(n_sub)[None, :] < count
    flat = order + (np.arange(n) * (n_r * m))[:, None]
    return (
        np.where(ok, np.take(lo, flat), 0.0),
        np.where(ok, np.take(hi, flat), 0.0),
        order // m,
        order % m,
        ok,
    )


def _collect_jobs(
    batch: PassBatch, ctx: RatingContext, profiles: BallProfiles, factor: float
) -> tuple[_Jobs, BoolArray, FloatArray]:
    """All sub-range jobs to evaluate.

    Also returns (n,) whether any (robot, range) was collected per pass (spec step 4), and (n,)
    the least score of the jobs that were skipped because their bound shows they cannot lower
    the pass's result (1 where such a skipped job has a binary part, else inf).
    """
    cfg = ctx.config.interception
    n = len(batch)
    prep = batch.preparation_time if cfg.consider_preparation_time else np.zeros(n)
    ranges, valid = time_ranges(batch, profiles, ctx.world.field, cfg)
    cand = _candidates(batch, ctx, prep)
    collected: BoolArray = np.logical_and(cand.any(axis=1), valid.any(axis=1))
    s_lo, s_hi, i_rng, i_seg, s_ok = _sub_ranges(ranges, valid, profiles)
    bots = ctx.intercept
    pair_pass, pair_bot = np.nonzero(cand)
    marker = bots.is_marker[pair_bot]
    pp = prep[pair_pass]
    shift = np.where(marker, pp, 0.0)  # (P,)
    add = pp - shift
    # every (pair, piece of its pass's ranges), flattened: E entries
    rep = s_ok.sum(axis=1)[pair_pass]
    e_pair = np.repeat(np.arange(pair_pass.size), rep)
    e_sub = np.arange(e_pair.size) - (np.cumsum(rep) - rep)[e_pair]
    e_pass = pair_pass[e_pair]
    e_bot = pair_bot[e_pair]
    # 1-D takes on flat indices are much cheaper than 2-D fancy indexing
    n_sub = s_lo.shape[1]
    flat = e_pass * n_sub + e_sub
    lo, hi = np.take(s_lo, flat), np.take(s_hi, flat)
    skipped: FloatArray = np.full(n, np.inf)
    if (
        cfg.skip_by_bound
        and cfg.rate_combination is RateCombination.SMALLEST
        and factor > 0
        and _prunable(cfg, ctx)
        and e_pair.size
    ):
        # skip (pass, robot, piece) whose score provably stays >= the pass's cut-off U
        # (1, or 1 + chip penalty): ball piece farther than κ·r_fast(end) from the bounding
        # circle of the centre path (centre offset in [0, v·t])
        cut = 1.0 + cfg.chip_kick_penalty * batch.is_chip
        kappa = np.take(np.maximum(1.0, cut / factor), e_pass)
        # both ends in one profile evaluation: (n, 2S, 2), the starts first
        pos = profiles.position(batch.source, np.concatenate([s_lo, s_hi], axis=1))
        px, py = pos[..., 0], pos[..., 1]
        f_lo = e_pass * n_sub + flat  # flat = e_pass·S + e_sub, so this is e_pass·2S + e_sub
        ax, ay = np.take(px, f_lo), np.take(py, f_lo)
        ex, ey = np.take(px, f_lo + n_sub) - ax, np.take(py, f_lo + n_sub) - ay
        th = hi + np.take(shift, e_pair)
        t = bots.table
        # small batches: one 2-D take of the row table (a take per column costs a call each);
        # large ones: only the rows used (the others would be copied for nothing)
        cols: Mapping[int, FloatArray] | FloatArray
        if e_bot.size <= _ONE_TAKE_MAX:
            cols = np.take(bots.table_t, e_bot, axis=1)
        else:
            cols = {c: np.take(bots.table_t[c], e_bot) for c in _SKIP_COLS}
        half = 0.5 * cols[_SPEED] * th
        mx = cols[_PX] + cols[_DX] * half
        my = cols[_PY] + cols[_DY] * half
        # fast circle without the extra reaction time: it contains every circle used below
        long = bool(th.max(initial=0.0) > bots.min_cruise_end)
        if long:
            r_dyn = _fast(t[e_bot], th[:, None], t[e_bot, _R_FAST, None], True)[1][:, 0]
        else:
            r_dyn = _fast_radius_rows(cols, th)
        r_dyn = np.where(np.take(bots.is_ours, e_bot), 0.0, r_dyn)
        e2 = ex * ex + ey * ey
        lam = np.minimum(
            np.maximum(((mx - ax) * ex + (my - ay) * ey) / np.where(e2 > 0, e2, 1.0), 0.0), 1.0
        )
        gap = _norm(mx - ax - lam * ex, my - ay - lam * ey) - half
        far = gap >= kappa * (cfg.dist_to_robot + r_dyn)
        # a skipped part where both circles coincide (own robots; normal opponents during our
        # preparation) still scores exactly 1
        r_lo = np.take(ranges[..., 0], e_pass * ranges.shape[1] + np.take(i_rng, flat))
        binary = np.take(bots.is_ours, e_bot) | (
            ~np.take(marker, e_pair)
            & (np.maximum(lo, r_lo + cfg.time_tolerance) < np.take(pp, e_pair))
        )
        skipped[e_pass[far & binary]] = 1.0
        keep = np.flatnonzero(~far)
        e_pair, e_pass, lo, hi, flat = e_pair[keep], e_pass[keep], lo[keep], hi[keep], flat[keep]
        gap_kept: FloatArray | None = gap[keep]
    else:
        gap_kept = None
    i_pair, i_pass = e_pair, e_pass
    rng_idx = np.take(i_rng, flat)
    r_flat = i_pass * ranges.shape[1] + rng_idx
    rl, rh = np.take(ranges[..., 0], r_flat), np.take(ranges[..., 1], r_flat)
    tl = cfg.time_tolerance + cfg.relative_time_tolerance * np.abs(rl)
    tr = cfg.time_tolerance + cfg.relative_time_tolerance * np.abs(rh)
    sc_lo = np.maximum(lo, rl + tl)
    sc_hi = np.minimum(hi, rh - tr)
    # a range shorter than both tolerances is scored at its middle only
    short = rh - rl <= tl + tr
    mid = np.minimum(np.maximum(0.5 * (rl + rh), lo), hi)
    sc_lo = np.where(short, mid, sc_lo)
    sc_hi = np.where(short, mid, sc_hi)
    empty = sc_hi < sc_lo  # sub-range entirely inside a tolerance band: penetration only
    sc_lo = np.where(empty, lo, sc_lo)
    sc_hi = np.where(empty, lo - 1.0, sc_hi)
    seg = i_pass * profiles.t0.shape[1] + np.take(i_seg, flat)
    params = np.empty((_N_BOT_COLS + 11, i_pass.size))
    table = params[:_N_BOT_COLS]
    np.take(bots.table_t, np.take(pair_bot, i_pair), axis=1, out=table)
    params[_WX] = table[_PX] - batch.source[i_pass, 0]
    params[_WY] = table[_PY] - batch.source[i_pass, 1]
    params[_UX] = profiles.direction[i_pass, 0]
    params[_UY] = profiles.direction[i_pass, 1]
    params[_SHIFT] = shift[i_pair]
    a = add[i_pair]
    params[_RFA] = table[_R_FAST] + a
    params[_RSA] = table[_R_SLOW] + a
    params[_TK] = np.take(profiles.t0, seg)
    params[_SK] = np.take(profiles.s0, seg)
    params[_VK] = np.take(profiles.v0, seg)
    params[_HK] = 0.5 * np.take(profiles.a, seg)
    n_r = ranges.shape[1]
    jobs = _Jobs(
        pass_index=i_pass.astype(np.int64),
        group=((i_pass * len(bots) + pair_bot[i_pair]) * n_r + rng_idx).astype(np.int64),
        lo=lo,
        hi=hi,
        lo_s=sc_lo,
        hi_s=sc_hi,
        params=params,
        gap=gap_kept,
    )
    return jobs, collected, skipped


def _prunable(cfg: InterceptionConfig, ctx: RatingContext) -> bool:
    """The pruning bound assumes the slow robot is no faster than the fast one."""
    lim = ctx.world.their_limits
    return (
        cfg.slow_vel <= lim.v_max
        and cfg.slow_acc <= lim.acc_max
        and (cfg.slow_reaction_time >= cfg.fast_reaction_time)
    )


def _combine(minima: FloatArray, jobs: _Jobs, n: int, combination: RateCombination) -> FloatArray:
    """Per-pass combination of the job minima (inf where a pass has no job)."""
    if combination is RateCombination.SMALLEST:
        out = np.full(n, np.inf)
        np.minimum.at(out, jobs.pass_index, minima)
        return out
    # first the minimum per (robot, range), then the combination over those
    groups, inverse = np.unique(jobs.group, return_inverse=True)
    per_group = np.full(groups.size, np.inf)
    np.minimum.at(per_group, inverse, minima)
    owner = np.zeros(groups.size, dtype=np.int64)
    owner[inverse] = jobs.pass_index
    intercepted = np.zeros(n, dtype=bool)
    intercepted[owner[per_group <= 0]] = True
    if combination is RateCombination.RECIPROCAL_SUM:
        inv = np.zeros(n)
        np.add.at(inv, owner, 1.0 / np.where(per_group > 0, per_group, 1.0))
        out = np.where(inv > 0, 1.0 / np.where(inv > 0, inv, 1.0), np.inf)
    else:
        prod = np.ones(n)
        np.multiply.at(prod, owner, 1.0 - per_group)
        out = 1.0 - prod
    result: FloatArray = np.where(intercepted, 0.0, out)
    return result


def _accel_bound(ctx: RatingContext) -> float:
    """Bound on the relative acceleration of ball and circle centre [m/s²] (penetration bound)."""
    lim = ctx.world.their_limits
    return abs(ctx.ball.acc_slide) + max(lim.acc_max, ctx.world.our_limits.acc_max) + 1.0


def interception_scores(batch: PassBatch, ctx: RatingContext) -> FloatArray:
    """Plain interception score of every pass (spec §9.3, no zone bonus), (n,) in [0, 1]."""
    n = len(batch)
    if n == 0:
        return np.zeros(0)
    cfg = ctx.config.interception
    profiles = BallProfiles.build(batch, ctx.ball)
    factor = max(0.0, cfg.scoring_factor + ctx.scoring_factor_offset)
    jobs, collected, skipped = _collect_jobs(batch, ctx, profiles, factor)
    raw = skipped
    if jobs.lo.size:
        max_h = float(np.max(jobs.hi + jobs.params[_SHIFT]))
        phase3 = max_h > ctx.intercept.min_cruise_end
        if jobs.gap is not None and jobs.lo.size >= _PRUNE_MIN_JOBS:
            jobs = _prune(jobs, factor, cfg, phase3, n)
        minima = _minimise(jobs, factor, cfg, phase3, n, _accel_bound(ctx))
        raw = np.minimum(raw, _combine(minima, jobs, n, cfg.rate_combination))
    raw = raw - cfg.chip_kick_penalty * batch.is_chip
    result: FloatArray = np.minimum(np.maximum(np.where(collected, raw, 1.0), 0.0), 1.0)
    return result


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
    extra = np.empty((t.size, 11))
    extra[:, 0] = row[_PX] - sub.source[0, 0]
    extra[:, 1] = row[_PY] - sub.source[0, 1]
    extra[:, 2:4] = prof.direction[0]
    extra[:, 4] = prep if marker else 0.0
    add = 0.0 if marker else prep
    extra[:, 5] = row[_R_FAST] + add
    extra[:, 6] = row[_R_SLOW] + add
    extra[:, 7] = prof.t0[0, seg]
    extra[:, 8] = prof.s0[0, seg]
    extra[:, 9] = prof.v0[0, seg]
    extra[:, 10] = 0.5 * prof.a[0, seg]
    params = np.concatenate([np.repeat(row[None], t.size, axis=0), extra], axis=1)
    tc = np.minimum(t, prof.t_rest[0])[:, None]
    factor = max(0.0, cfg.scoring_factor + ctx.scoring_factor_offset)
    ev = _evaluate(np.ascontiguousarray(params.T), tc, factor, cfg, True)
    return ev.score[:, 0], ev.pen[:, 0]
