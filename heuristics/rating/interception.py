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

**Minimisation.** Instead of the release's per-(pass, robot, range) Brent search, all
(pass, robot, range) *jobs* are minimised together: a uniform grid of ``grid_points`` times over
each range, then ``refine_levels`` zoom steps with ``refine_points`` new times in a bracket of
one grid step around (a) the best score and (b) the smallest *penetration* ``|C − P_t| − r_slow``
(so a narrow dip into the slow circle next to a grid point is not missed when the score's
minimum lies elsewhere). Each step is one broadcast evaluation over all jobs. The minimum found
is a global-ish one (Brent finds a local one from its start point), so scores can be slightly
lower than the release's where the score has several basins.

The ball model is evaluated here through a per-pass piecewise-quadratic *distance profile* along
the (straight, in xy) travel line, built from the same :class:`~heuristics.ball.BallParams`
formulas as :mod:`heuristics.ball` (the tests check both agree); the moving-robot circles are
evaluated by a kernel over gathered per-job parameters (the tests check it against
:mod:`heuristics.moving_robot`). Both exist so that the whole rating is a handful of large numpy
calls instead of per-pass object construction.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heuristics.ball import BallParams
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS, Field
from heuristics.passes import PassBatch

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
        grid_points: grid times per range (>= 3).
        refine_points / refine_levels: zoom steps of the minimiser.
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
    grid_points: int = 13
    refine_points: int = 4
    refine_levels: int = 3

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
        if self.grid_points < 3 or self.refine_points < 1 or self.refine_levels < 0:
            raise ValueError(
                "InterceptionConfig needs grid_points >= 3, refine_points >= 1, refine_levels >= 0"
            )

    @property
    def dist_to_robot(self) -> float:
        """Radius of both moving robots: robot + ball + min distance (0.1415 m)."""
        return self.robot_radius + self.ball_radius + self.min_dist_to_robot


# ---------------------------------------------------------------------------------------------
# Moving robots (spec §5), batched over robots and evaluated per job
# ---------------------------------------------------------------------------------------------

# Column layout of the per-robot parameter table (one row per robot).
_PX, _PY, _DX, _DY, _SPEED, _R_FAST, _R_SLOW = range(7)
_FWD = 7  # 10 columns each: v0, v1, a1, a3, t1, t2, t3, t12, s1, T
_BWD = 17
_N_BOT_COLS = 27


def _trapz_params(v0: FloatArray, v1: FloatArray, s3: float, a: FloatArray) -> FloatArray:
    """TRAPZ bang-bang profile (spec §4.1) from 0 at ``v0`` to ``s3`` cruising at ``v1``.

    Valid when the target is far enough for a cruise phase (true for ±20 m and the limits of
    SSL robots). Returns (..., 10): v0, v1, a1, a3, t1, t2, t3, t1+t2, s1, total time.
    """
    a1 = np.where(v0 > v1, -a, a)
    a3 = np.where(v1 > 0, -a, a)
    t1 = (v1 - v0) / a1
    t3 = -v1 / a3
    s1 = 0.5 * (v0 + v1) * t1
    s2 = s3 - 0.5 * v1 * t3
    t2 = np.maximum((s2 - s1) / v1, 0.0)
    return np.stack([v0, v1, a1, a3, t1, t2, t3, t1 + t2, s1, t1 + t2 + t3], axis=-1)


def _trapz_pos(t: FloatArray, p: FloatArray, c: int) -> FloatArray:
    """Position of the TRAPZ profile in columns ``c..c+9`` of ``p`` at times ``t`` >= 0."""
    v0, v1, a1, a3 = p[:, c : c + 1], p[:, c + 1 : c + 2], p[:, c + 2 : c + 3], p[:, c + 3 : c + 4]
    t1, t2, t3 = p[:, c + 4 : c + 5], p[:, c + 5 : c + 6], p[:, c + 6 : c + 7]
    t12 = p[:, c + 7 : c + 8]
    tau1 = np.minimum(t, t1)
    tau2 = np.clip(t - t1, 0.0, t2)
    tau3 = np.clip(t - t12, 0.0, t3)
    result: FloatArray = tau1 * (v0 + 0.5 * a1 * tau1) + v1 * (tau2 + tau3) + 0.5 * a3 * tau3 * tau3
    return result


@dataclass(frozen=True, eq=False)
class InterceptionBots:
    """The interception rater's robots (spec §9: considered bots minus their keeper).

    ``table`` (k, 27): position, unit direction, speed, fast/slow reaction time (``inf`` for own
    robots, which makes both circles their constant-velocity prediction with the bare radius,
    i.e. the binary own-robot rule), and the fast robot's forward/backward bang-bang profiles.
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
        speed = np.hypot(vel[:, 0], vel[:, 1])
        moving = speed > 1e-9
        direction = np.where(moving[:, None], vel / np.where(moving, speed, 1.0)[:, None], 0.0)
        # adaptVel (spec §4.1): slightly too fast counts as v_max
        v0 = np.where((speed > v_max) & (speed < v_max + _ADAPT_VEL_MARGIN), v_max, speed)
        table = np.empty((k, _N_BOT_COLS))
        table[:, _PX : _PY + 1] = pos
        table[:, _DX : _DY + 1] = direction
        table[:, _SPEED] = speed
        ours = np.asarray(is_ours, dtype=bool)
        table[:, _R_FAST] = np.where(ours, np.inf, config.fast_reaction_time)
        table[:, _R_SLOW] = np.where(ours, np.inf, config.slow_reaction_time)
        table[:, _FWD : _FWD + 10] = _trapz_params(v0, v_max, LARGE_DISTANCE, acc_max)
        table[:, _BWD : _BWD + 10] = _trapz_params(v0, -v_max, -LARGE_DISTANCE, acc_max)
        table.setflags(write=False)
        return cls(
            table=table,
            is_ours=ours,
            index=np.asarray(index, dtype=np.int64),
            is_marker=np.asarray(is_marker, dtype=bool) & ~ours,
        )


def _fast_horizon(
    p: FloatArray, t_h: FloatArray, t_add: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Fast (accelerating) robot: (centre offset along dir, radius without robot radius)."""
    t_react = np.minimum(p[:, _R_FAST : _R_FAST + 1] + t_add, t_h)
    t_model = np.maximum(t_h - t_react, 0.0)
    d_react = p[:, _SPEED : _SPEED + 1] * t_react
    fwd = _trapz_pos(t_model, p, _FWD)
    bwd = _trapz_pos(t_model, p, _BWD)
    r_dyn = 0.5 * np.abs(fwd - bwd)
    return d_react + bwd + r_dyn, r_dyn


def _slow_horizon(
    p: FloatArray, t_h: FloatArray, t_add: FloatArray, cfg: InterceptionConfig
) -> tuple[FloatArray, FloatArray]:
    """Slow (stopping) robot (spec §5.3): (centre offset along dir, radius without robot)."""
    v = p[:, _SPEED : _SPEED + 1]
    t_react = np.minimum(p[:, _R_SLOW : _R_SLOW + 1] + t_add, t_h)
    t = np.maximum(t_h - t_react, 0.0)
    d_react = v * t_react
    brk, vl, al = cfg.slow_brk, cfg.slow_vel, cfg.slow_acc
    t_brake = v / brk
    braking = t * (v - 0.5 * brk * t)
    t_rem = np.maximum(t - t_brake, 0.0)
    stop_dist = 0.5 * v * t_brake
    # forward: speed up to the limit and back, cruise, brake to rest at t
    t_ab = np.minimum(t_rem, 2.0 * np.maximum(vl - v, 0.0) / al)
    v_peak = v + 0.5 * al * t_ab
    fwd = stop_dist + t_ab * (v + 0.25 * al * t_ab) + v_peak * (t_rem - t_ab)
    # backward: brake to rest, then the same from rest in the other direction
    t_ab0 = np.minimum(t_rem, 2.0 * vl / al)
    v_peak0 = 0.5 * al * t_ab0
    bwd = stop_dist - (0.5 * v_peak0 * t_ab0 + v_peak0 * (t_rem - t_ab0))
    cannot_stop = t_brake > t
    fwd = np.where(cannot_stop, braking, fwd)
    bwd = np.where(cannot_stop, braking, bwd)
    r_dyn = 0.5 * np.abs(fwd - bwd)
    return d_react + bwd + r_dyn, r_dyn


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

        # chip: hops with constant xy speed, then rolling (no sliding phase for chips)
        vz = np.where(chip, kv[:, 2], 0.0)
        h_int = params.max_interceptable_height
        hop_t0: list[FloatArray] = []
        hop_s0: list[FloatArray] = []
        hop_v: list[FloatArray] = []
        # interceptable segments of the chip in time: [start, rise above h], [fall below h, ...]
        seg_start = np.zeros(n)
        chip_segs: list[tuple[FloatArray, FloatArray, BoolArray]] = []
        t_now = np.zeros(n)
        s_now = np.zeros(n)
        v_now = np.where(chip, vxy, 0.0)
        vz_now = vz.copy()
        first = True
        while True:
            hopping = chip & (vz_now * vz_now / (2 * g) > params.min_hop_height)
            if not hopping.any():
                break
            t_fly = np.where(hopping, 2 * vz_now / g, 0.0)
            hop_t0.append(np.where(hopping, t_now, np.inf))
            hop_s0.append(s_now.copy())
            hop_v.append(v_now.copy())
            high = hopping & (vz_now * vz_now / (2 * g) > h_int)
            root = np.sqrt(np.maximum(vz_now * vz_now - 2 * g * h_int, 0.0))
            rise = t_now + (vz_now - root) / g
            fall = t_now + (vz_now + root) / g
            chip_segs.append((seg_start.copy(), rise, high))
            seg_start = np.where(high, fall, seg_start)
            t_now = t_now + t_fly
            s_now = s_now + v_now * t_fly
            damp = params.chip_damping_xy_first_hop if first else params.chip_damping_xy_other_hops
            v_now = np.where(hopping, v_now * damp, v_now)
            vz_now = np.where(hopping, vz_now * params.chip_damping_z, vz_now)
            first = False
        t_roll0 = np.where(chip, t_now, t_sw)
        s_roll0 = np.where(chip, s_now, d_sw)
        v_roll0 = np.where(chip, v_now, v_sw)
        t_rest = t_roll0 + v_roll0 / -a_r
        s_rest = s_roll0 + v_roll0 * v_roll0 / (-2 * a_r)

        # segment table: flat [slide, roll]; chip [hop_0 .. hop_k, roll]
        n_hops = len(hop_t0)
        m = max(2, n_hops + 1)
        t0 = np.full((n, m), np.inf)
        s0 = np.zeros((n, m))
        v0 = np.zeros((n, m))
        acc = np.zeros((n, m))
        flat = ~chip
        t0[flat, 0], s0[flat, 0], v0[flat, 0], acc[flat, 0] = 0.0, 0.0, vxy[flat], a_s
        t0[flat, 1], s0[flat, 1], v0[flat, 1], acc[flat, 1] = (
            t_sw[flat],
            d_sw[flat],
            v_sw[flat],
            a_r,
        )
        for j in range(n_hops):
            t0[chip, j] = hop_t0[j][chip]
            s0[chip, j] = hop_s0[j][chip]
            v0[chip, j] = hop_v[j][chip]
        # the rolling segment of a chip sits right after its last hop
        n_hop_i = np.zeros(n, dtype=np.int64)
        for j in range(n_hops):
            n_hop_i += np.isfinite(hop_t0[j]).astype(np.int64)
        rows = np.nonzero(chip)[0]
        cols = n_hop_i[rows]
        t0[rows, cols], s0[rows, cols], v0[rows, cols], acc[rows, cols] = (
            t_roll0[rows],
            s_roll0[rows],
            v_roll0[rows],
            a_r,
        )

        # interceptable time segments
        n_seg = max(2, len(chip_segs) + 1)
        segs = np.zeros((n, n_seg, 2))
        valid = np.zeros((n, n_seg), dtype=bool)
        segs[flat, 0] = np.stack([np.zeros(flat.sum()), t_sw[flat]], axis=-1)
        segs[flat, 1] = np.stack([t_sw[flat], t_rest[flat]], axis=-1)
        valid[flat, :2] = True
        # chip: segments while high hops continue, then the last one up to rest
        still_high = chip.copy()
        for j, (start, rise, high) in enumerate(chip_segs):
            use = still_high & high
            segs[use, j, 0], segs[use, j, 1] = start[use], rise[use]
            valid[use, j] = True
            last = still_high & ~high
            segs[last, j, 0], segs[last, j, 1] = start[last], t_rest[last]
            valid[last, j] = True
            still_high = use
        j = len(chip_segs)
        if j < n_seg:
            segs[still_high, j, 0], segs[still_high, j, 1] = (
                seg_start[still_high],
                t_rest[still_high],
            )
            valid[still_high, j] = True
        # a chip too flat to hop at all is rolling from the start
        no_hop = chip & (n_hop_i == 0)
        if no_hop.any():
            segs[no_hop, 0] = np.stack([np.zeros(no_hop.sum()), t_rest[no_hop]], axis=-1)
            valid[no_hop, 0] = True
            valid[no_hop, 1:] = False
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

    def time_by_dist(self, d: FloatArray) -> FloatArray:
        """Time [s] at which each pass's ball has travelled ``d`` (n, X) [m]; inf beyond rest."""
        n = self.t0.shape[0]
        d = np.asarray(d, dtype=np.float64)
        # segment index: last segment whose start distance is <= d (only used segments)
        used = np.isfinite(self.t0)
        s_start = np.where(used, self.s0, np.inf)
        idx = (d[..., None] >= s_start[:, None, 1:]).sum(axis=-1)
        r = np.arange(n)[:, None]
        t0, s0, v0, a = self.t0[r, idx], self.s0[r, idx], self.v0[r, idx], self.a[r, idx]
        x = np.maximum(d - s0, 0.0)
        disc = np.maximum(v0 * v0 + 2 * a * x, 0.0)
        denom = v0 + np.sqrt(disc)
        tau = np.where(denom > 0, 2 * x / np.where(denom > 0, denom, 1.0), 0.0)
        result: FloatArray = np.where(
            d > self.s_rest[:, None] + 1e-9, np.inf, np.minimum(t0 + tau, self.t_rest[:, None])
        )
        return result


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
    idx = (tc[..., None] >= t0[:, None, 1:]).sum(axis=-1)
    flat_idx = idx + (np.arange(t0.shape[0]) * m)[:, None]
    tau = tc - np.take(t0, flat_idx)
    result: FloatArray = np.take(s0, flat_idx) + tau * (
        np.take(v0, flat_idx) + 0.5 * np.take(a, flat_idx) * tau
    )
    return result


# ---------------------------------------------------------------------------------------------
# Time ranges (spec §9.3 step 1)
# ---------------------------------------------------------------------------------------------


def _ray_box(
    origin: FloatArray,
    direction: FloatArray,
    x_min: float,
    x_max: float,
    y_min: float,
    y_max: float,
) -> tuple[FloatArray, FloatArray]:
    """Parameter interval [enter, exit] of the line ``origin + s·direction`` inside a box."""
    enter = np.full(origin.shape[0], -np.inf)
    exit_ = np.full(origin.shape[0], np.inf)
    for axis, lo, hi in ((0, x_min, x_max), (1, y_min, y_max)):
        p, u = origin[:, axis], direction[:, axis]
        par = np.abs(u) < 1e-12
        safe = np.where(par, 1.0, u)
        a, b = (lo - p) / safe, (hi - p) / safe
        inside = (p >= lo) & (p <= hi)
        enter = np.maximum(
            enter, np.where(par, np.where(inside, -np.inf, np.inf), np.minimum(a, b))
        )
        exit_ = np.minimum(
            exit_, np.where(par, np.where(inside, np.inf, -np.inf), np.maximum(a, b))
        )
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
    f_in, f_out = _ray_box(src, u, rect.x_min, rect.x_max, rect.y_min, rect.y_max)
    pa = field.their_penalty_area.rect
    p_in, p_out = _ray_box(src, u, pa.x_min, pa.x_max, pa.y_min, pa.y_max)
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
    pieces = np.stack(
        [np.stack([start, left_end], -1), np.stack([right_start, end], -1)], axis=2
    ).reshape(n, 2 * m, 2)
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
    ranges = np.stack([lo, hi], axis=-1)
    return np.where(ok[..., None], ranges, 0.0), ok


# ---------------------------------------------------------------------------------------------
# The rater
# ---------------------------------------------------------------------------------------------

# per-job parameter columns appended after the robot table
_J_SX, _J_SY, _J_UX, _J_UY, _J_SHIFT, _J_ADD = range(_N_BOT_COLS, _N_BOT_COLS + 6)


@dataclass(frozen=True, eq=False)
class _Jobs:
    """(pass, robot, range) triples to minimise; ``params`` (J, 33) gathered robot/pass data."""

    pass_index: IntArray
    bot_index: IntArray
    lo: FloatArray
    hi: FloatArray
    params: FloatArray
    rows: IntArray


def _evaluate(
    jobs: _Jobs, t: FloatArray, profiles: BallProfiles, factor: float, cfg: InterceptionConfig
) -> tuple[FloatArray, FloatArray]:
    """(score, penetration) of every job at ball times ``t`` (J, X)."""
    p = jobs.params
    t_h = t + p[:, _J_SHIFT : _J_SHIFT + 1]
    t_add = p[:, _J_ADD : _J_ADD + 1]
    c_fast, r_fast = _fast_horizon(p, t_h, t_add)
    c_slow, r_slow = _slow_horizon(p, t_h, t_add, cfg)
    c = 0.5 * (c_fast + c_slow)
    s = profiles.dist_at(t, jobs.rows)
    dx = p[:, _PX : _PX + 1] - p[:, _J_SX : _J_SX + 1] + p[:, _DX : _DX + 1] * c
    dy = p[:, _PY : _PY + 1] - p[:, _J_SY : _J_SY + 1] + p[:, _DY : _DY + 1] * c
    dist = np.hypot(dx - p[:, _J_UX : _J_UX + 1] * s, dy - p[:, _J_UY : _J_UY + 1] * s)
    radius = cfg.dist_to_robot
    pen = dist - r_slow - radius
    span = r_fast - r_slow
    wide = span > 1e-12
    score = np.where(
        wide, pen / np.where(wide, span, 1.0) * factor, np.where(dist > radius, 1.0, 0.0)
    )
    return score, pen


def _minimise(
    jobs: _Jobs, profiles: BallProfiles, factor: float, cfg: InterceptionConfig
) -> FloatArray:
    """Approximate minimum of the score over each job's time range, (J,).

    The score is minimised over the range shrunk by the time tolerance; the penetration over
    the whole range (grid on the shrunk range plus both true ends).
    """
    n_jobs = jobs.lo.shape[0]
    lo, hi = jobs.lo[:, None], jobs.hi[:, None]
    mid = 0.5 * (lo + hi)
    lo_s = np.minimum(lo + cfg.time_tolerance + cfg.relative_time_tolerance * np.abs(lo), mid)
    hi_s = np.maximum(hi - cfg.time_tolerance - cfg.relative_time_tolerance * np.abs(hi), mid)
    g = cfg.grid_points
    t = np.concatenate([lo, lo_s + (hi_s - lo_s) * np.linspace(0.0, 1.0, g), hi], axis=1)
    score, pen = _evaluate(jobs, t, profiles, factor, cfg)
    score[:, 0] = np.inf
    score[:, -1] = np.inf
    r = np.arange(n_jobs)
    i_s = np.argmin(score, axis=1)
    i_p = np.argmin(pen, axis=1)
    best = score[r, i_s]
    centre = np.stack([t[r, i_s], t[r, i_p]], axis=1)  # (J, 2): score bracket, penetration bracket
    value = np.stack([best, pen[r, i_p]], axis=1)
    step_s = (hi_s - lo_s) / (g - 1)  # (J, 1)
    step = np.concatenate([step_s, np.maximum(step_s, lo_s - lo, hi - hi_s)], axis=1)
    bounds_lo = np.concatenate([lo_s, lo], axis=1)[:, :, None]
    bounds_hi = np.concatenate([hi_s, hi], axis=1)[:, :, None]
    k = cfg.refine_points
    offsets = np.linspace(-1.0, 1.0, k + 2)[1:-1]
    for _ in range(cfg.refine_levels):
        tt = np.clip(centre[:, :, None] + step[:, :, None] * offsets, bounds_lo, bounds_hi)
        s2, p2 = _evaluate(jobs, tt.reshape(n_jobs, 2 * k), profiles, factor, cfg)
        s2 = s2.reshape(n_jobs, 2, k)
        p2 = p2.reshape(n_jobs, 2, k)
        # score only counts inside the shrunk range (the penetration bracket may leave it)
        inside = (tt >= lo_s[:, :, None]) & (tt <= hi_s[:, :, None])
        s2 = np.where(inside, s2, np.inf)
        best = np.minimum(best, s2.min(axis=(1, 2)))
        # move each bracket to its best new point if that improves its own objective
        obj = np.stack([s2[:, 0], p2[:, 1]], axis=1)  # (J, 2, k)
        j = np.argmin(obj, axis=2)
        new_val = np.take_along_axis(obj, j[..., None], axis=2)[..., 0]
        new_t = np.take_along_axis(tt, j[..., None], axis=2)[..., 0]
        better = new_val < value
        centre = np.where(better, new_t, centre)
        value = np.where(better, new_val, value)
        step = step * (2.0 / (k + 1))
    # a penetration <= 0 anywhere means the ball passes through the slow circle
    result: FloatArray = np.where(value[:, 1] <= 0, np.minimum(best, 0.0), best)
    return result


def _candidates(batch: PassBatch, ctx: RatingContext, prep: FloatArray) -> BoolArray:
    """(n, k) robots considered per pass (spec §9.3 step 2)."""
    bots = ctx.intercept
    cfg = ctx.config.interception
    p = bots.table
    src, tgt = batch.source, batch.target
    pos = p[:, _PX : _PY + 1]
    own = bots.is_ours
    # shooter and receiver are never obstacles of their own pass
    involved = own[None, :] & (
        (bots.index[None, :] == batch.shooter[:, None])
        | (bots.index[None, :] == batch.receiver[:, None])
    )
    d_src = np.hypot(pos[None, :, 0] - src[:, 0, None], pos[None, :, 1] - src[:, 1, None])
    own_ok = own[None, :] & (d_src < cfg.max_dist_own_bots)
    # opponents: fast circle at the end of the pass touches the pass line
    horizon = (batch.duration + prep)[None, :]  # (1, n) evaluated per robot row
    c_off, r_dyn = _fast_horizon(
        p, np.broadcast_to(horizon, (len(bots), len(batch))), np.zeros((1, 1))
    )
    centre = pos[:, None, :] + p[:, None, _DX : _DY + 1] * c_off[..., None]  # (k, n, 2)
    ab = tgt - src
    ab2 = np.maximum(np.sum(ab * ab, axis=1), 1e-18)
    w = centre - src[None]
    lam = np.clip(np.sum(w * ab[None], axis=2) / ab2, 0.0, 1.0)
    dist = np.hypot(w[..., 0] - lam * ab[None, :, 0], w[..., 1] - lam * ab[None, :, 1])
    opp_ok = (~own)[:, None] & (dist < r_dyn + cfg.dist_to_robot + cfg.min_dist_to_robot)
    result: BoolArray = (own_ok | opp_ok.T) & ~involved
    return result


def _collect_jobs(batch: PassBatch, ctx: RatingContext, profiles: BallProfiles) -> _Jobs:
    cfg = ctx.config.interception
    prep = batch.preparation_time if cfg.consider_preparation_time else np.zeros(len(batch))
    ranges, valid = time_ranges(batch, profiles, ctx.world.field, cfg)
    cand = _candidates(batch, ctx, prep)
    mask = cand[:, :, None] & valid[:, None, :]
    i_pass, i_bot, i_range = np.nonzero(mask)
    marker = ctx.intercept.is_marker[i_bot]
    pp = prep[i_pass]
    extra = np.stack(
        [
            batch.source[i_pass, 0],
            batch.source[i_pass, 1],
            profiles.direction[i_pass, 0],
            profiles.direction[i_pass, 1],
            np.where(marker, pp, 0.0),
            np.where(marker, 0.0, pp),
        ],
        axis=1,
    )
    params = np.concatenate([ctx.intercept.table[i_bot], extra], axis=1)
    return _Jobs(
        pass_index=i_pass.astype(np.int64),
        bot_index=i_bot.astype(np.int64),
        lo=ranges[i_pass, i_range, 0],
        hi=ranges[i_pass, i_range, 1],
        params=params,
        rows=i_pass.astype(np.int64),
    )


def _combine(
    minima: FloatArray, pass_index: IntArray, n: int, combination: RateCombination
) -> tuple[FloatArray, BoolArray]:
    """Per-pass combination of the job minima; returns (raw score, collected-any)."""
    collected = np.bincount(pass_index, minlength=n) > 0
    intercepted = np.zeros(n, dtype=bool)
    np.logical_or.at(intercepted, pass_index, minima <= 0)
    if combination is RateCombination.SMALLEST:
        out = np.full(n, np.inf)
        np.minimum.at(out, pass_index, minima)
    elif combination is RateCombination.RECIPROCAL_SUM:
        inv = np.zeros(n)
        np.add.at(inv, pass_index, 1.0 / np.where(minima > 0, minima, 1.0))
        out = 1.0 / np.where(inv > 0, inv, 1.0)
    else:
        prod = np.ones(n)
        np.multiply.at(prod, pass_index, 1.0 - minima)
        out = 1.0 - prod
    out = np.where(intercepted, 0.0, out)
    return out, collected


def interception_scores(batch: PassBatch, ctx: RatingContext) -> FloatArray:
    """Plain interception score of every pass (spec §9.3, no zone bonus), (n,) in [0, 1]."""
    n = len(batch)
    if n == 0:
        return np.zeros(0)
    cfg = ctx.config.interception
    profiles = BallProfiles.build(batch, ctx.ball)
    jobs = _collect_jobs(batch, ctx, profiles)
    factor = max(0.0, cfg.scoring_factor + ctx.scoring_factor_offset)
    if jobs.lo.shape[0] == 0:
        return np.ones(n)
    minima = _minimise(jobs, profiles, factor, cfg)
    raw, collected = _combine(minima, jobs.pass_index, n, cfg.rate_combination)
    raw = raw - cfg.chip_kick_penalty * batch.is_chip
    result: FloatArray = np.clip(np.where(collected, raw, 1.0), 0.0, 1.0)
    return result


class InterceptionRater:
    """INTERCEPTION with the dynamic adaptation of spec §9.4 (when enabled in the config)."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        from heuristics.rating.dynamic import apply_zone_bonus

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
    cfg = ctx.config.interception
    sub = batch.take([pass_index])
    profiles = BallProfiles.build(sub, ctx.ball)
    prep = sub.preparation_time if cfg.consider_preparation_time else np.zeros(1)
    marker = bool(ctx.intercept.is_marker[bot_index])
    extra = np.array(
        [
            [
                sub.source[0, 0],
                sub.source[0, 1],
                profiles.direction[0, 0],
                profiles.direction[0, 1],
                prep[0] if marker else 0.0,
                0.0 if marker else prep[0],
            ]
        ]
    )
    params = np.concatenate([ctx.intercept.table[[bot_index]], extra], axis=1)
    t = np.asarray(times, dtype=np.float64).reshape(1, -1)
    jobs = _Jobs(
        pass_index=np.zeros(1, np.int64),
        bot_index=np.array([bot_index]),
        lo=t[:, 0],
        hi=t[:, -1],
        params=params,
        rows=np.zeros(1, np.int64),
    )
    factor = max(0.0, cfg.scoring_factor + ctx.scoring_factor_offset)
    score, _ = _evaluate(jobs, t, profiles, factor, cfg)
    result: FloatArray = score[0]
    return result
