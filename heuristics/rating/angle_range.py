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

* GOAL_KICK (§9.5): ``min(relative(rate(target) − rate(source), 0, 0.5), rate(target))`` – the
  improvement of the shot by passing, full marks at +0.5.
* REDIRECT_GOAL_KICK (§9.6): over the uncovered ranges (score ``s_r``, goal point ``G``) from
  the target, the best ``min(relative(s_r − rate(source), 0, 0.5), s_r) · (1 − relative(angle,
  0.9, 1.2))`` with ``angle`` the redirect angle ∠(source − target, G − target). The paper says
  "1 below 50°, 0 above 70°"; the defaults are the release's 0.9 rad (51.6°) and 1.2 rad
  (68.8°), options of :class:`RedirectConfig`.
* FINISHER (§9.7): see :class:`FinisherRater` (an approximation of the release's dribbling
  shape).

Everything is vectorised over passes (origins × robots).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heuristics.ball import BallParams
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS, Field
from heuristics.passes import PassBatch
from heuristics.rating.interception import _DX, _DY, _R_FAST, _T12B, _T12F, _col, _fast

if TYPE_CHECKING:
    from heuristics.rating.context import RatingContext

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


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


def _check(obj: object, positive: tuple[str, ...], non_negative: tuple[str, ...]) -> None:
    name = type(obj).__name__
    for key in positive:
        value = getattr(obj, key)
        if not np.isfinite(value) or value <= 0:
            raise ValueError(f"{name}.{key} must be > 0 and finite, got {value!r}")
    for key in non_negative:
        value = getattr(obj, key)
        if not np.isfinite(value) or value < 0:
            raise ValueError(f"{name}.{key} must be >= 0 and finite, got {value!r}")


@dataclass(frozen=True)
class AngleRangeConfig:
    """AngleRangeRater and MovingObstacleGen parameters (spec §9.5), SI units."""

    max_horizon: float = 2.0
    time_for_bot_to_react: float = 0.12
    probably_a_goal_angle: float = 0.3
    max_opponent_reaction_vel: float = 1.5
    time_before_reaction_usage_factor: float = 0.1
    none_optimal_drive_factor: float = 1.0
    kick_speed: float = 6.5
    obstacle_reaction_time: float = 0.1
    obstacle_radius: float = ROBOT_RADIUS + BALL_RADIUS
    reaction_field_margin: float = 4 * ROBOT_RADIUS

    def __post_init__(self) -> None:
        _check(
            self,
            ("probably_a_goal_angle", "max_opponent_reaction_vel", "kick_speed"),
            (
                "max_horizon",
                "time_for_bot_to_react",
                "time_before_reaction_usage_factor",
                "none_optimal_drive_factor",
                "obstacle_reaction_time",
                "obstacle_radius",
                "reaction_field_margin",
            ),
        )


@dataclass(frozen=True)
class GoalKickConfig:
    """GoalRater parameters (spec §9.5); see the module docstring for the quirk fix."""

    best_improvement: float = 0.5
    time_to_kick_factor: float = 0.5
    exclude_shooter_and_receiver: bool = True

    def __post_init__(self) -> None:
        _check(self, ("best_improvement",), ("time_to_kick_factor",))


@dataclass(frozen=True)
class RedirectConfig:
    """ReflectorRater parameters (spec §9.6): angles [rad], improvement for full marks.

    The redirect-angle factor is 1 below ``min_critical_angle`` and 0 above
    ``max_critical_angle``. The paper says 50° / 70°; the defaults are the release's code values
    0.9 rad (51.6°) / 1.2 rad (68.8°). ``RedirectConfig(np.radians(50), np.radians(70))`` gives
    the paper's.
    """

    min_critical_angle: float = 0.9
    max_critical_angle: float = 1.2
    best_improvement: float = 0.5

    def __post_init__(self) -> None:
        _check(self, ("best_improvement", "max_critical_angle"), ("min_critical_angle",))
        if self.min_critical_angle >= self.max_critical_angle:
            raise ValueError(
                "RedirectConfig.min_critical_angle must be below max_critical_angle, got "
                f"{self.min_critical_angle} >= {self.max_critical_angle}"
            )


@dataclass(frozen=True)
class FinisherConfig:
    """FinisherRater parameters (spec §9.7) and the shape approximation [m]."""

    best_improvement: float = 0.5
    penalty_factor: float = 0.8
    sampling_step: float = 0.2
    max_dribbling_length: float = 0.87
    corner_radius: float = 0.6
    side_margin: float = 2 * ROBOT_RADIUS
    side_band: float = 1.0
    front_margin: float = 3 * ROBOT_RADIUS - BALL_RADIUS
    front_band: float = 1.9
    on_shape_tolerance: float = ROBOT_RADIUS

    def __post_init__(self) -> None:
        _check(
            self,
            ("best_improvement", "sampling_step", "corner_radius"),
            (
                "penalty_factor",
                "max_dribbling_length",
                "side_margin",
                "side_band",
                "front_margin",
                "front_band",
                "on_shape_tolerance",
            ),
        )


# ---------------------------------------------------------------------------------------------
# Angle ranges
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class UncoveredRanges:
    """Uncovered angle ranges of ``N`` origins, padded to ``m`` per origin.

    ``offset`` / ``width`` (N, m) [rad] relative to ``reference`` (N,) [rad, field frame];
    ``valid`` (N, m); ``score`` (N, m) = min(width / probably-a-goal angle, 1) (0 if invalid);
    ``target`` (N, m, 2) the goal points [m]; ``full_width`` (N,) the goal's angular width.
    """

    offset: FloatArray
    width: FloatArray
    valid: BoolArray
    score: FloatArray
    target: FloatArray
    reference: FloatArray
    full_width: FloatArray

    @property
    def best(self) -> FloatArray:
        """(N,) best range score (0 where nothing is uncovered)."""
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
    """:func:`uncovered_ranges` with the circle centres as x and y arrays (N, k)."""
    n = o.shape[0]
    pa, pb = np.asarray(post_a, dtype=np.float64), np.asarray(post_b, dtype=np.float64)
    va, vb = pa - o, pb - o
    la, lb = np.hypot(va[:, 0], va[:, 1]), np.hypot(vb[:, 0], vb[:, 1])
    ratio = la / np.maximum(la + lb, 1e-12)
    bis = pa + (pb - pa) * ratio[:, None]
    ref = np.arctan2(bis[:, 1] - o[:, 1], bis[:, 0] - o[:, 0])
    ang_a = _wrap(np.arctan2(va[:, 1], va[:, 0]) - ref)
    ang_b = _wrap(np.arctan2(vb[:, 1], vb[:, 0]) - ref)
    full_lo, full_hi = np.minimum(ang_a, ang_b), np.maximum(ang_a, ang_b)

    k = np.shape(radii)[-1]
    r = np.asarray(radii, dtype=np.float64).reshape(n, k)
    act = np.asarray(active, dtype=bool).reshape(n, k)
    wx, wy = c_x - o[:, 0, None], c_y - o[:, 1, None]
    d = _norm(wx, wy)
    blocked_all: BoolArray = np.any(act & (d <= r), axis=1)
    use = act & (d > r) & (d <= np.maximum(la, lb)[:, None] + r)
    # only circles that reach into the cone origin → goal can cover part of it; the angles
    # are computed for those (row, col) pairs only
    # (tested on the usable circles only, as flat indices in row order)
    cand = np.flatnonzero(use)
    u_row = cand // k
    u_wx, u_wy, u_d, u_r = wx.take(cand), wy.take(cand), d.take(cand), r.take(cand)
    vax, vay, vbx, vby = va[u_row, 0], va[u_row, 1], vb[u_row, 0], vb[u_row, 1]
    cab = vax * vby - vay * vbx
    caw = vax * u_wy - vay * u_wx
    cwb = u_wx * vby - u_wy * vbx
    inside = (caw * cab >= 0) & (cwb * cab >= 0)
    near_a = np.where(
        vax * u_wx + vay * u_wy > 0, np.abs(caw) / np.maximum(la, 1e-12).take(u_row), u_d
    )
    near_b = np.where(
        vbx * u_wx + vby * u_wy > 0, np.abs(cwb) / np.maximum(lb, 1e-12).take(u_row), u_d
    )
    flat = cand[inside | (near_a <= u_r) | (near_b <= u_r)]
    rows = flat // k
    gx, gy = pb - pa
    g2 = gx * gx + gy * gy
    # covered ranges compacted per row: only the relevant circles get a column (at thousands of
    # origins most circles are irrelevant, and the sort below is the largest single step)
    per_row = np.bincount(rows, minlength=n)
    n_cols = int(per_row.max(initial=0))
    lo = np.full((n, n_cols), np.inf)
    hi = np.full((n, n_cols), np.inf)
    if rows.size:
        # 1-D takes on the flat indices are much cheaper than 2-D fancy indexing; ``flat``
        # lists each row's circles in order: rank = position minus the row's start
        row_start = np.cumsum(per_row) - per_row
        slot = rows * n_cols + (np.arange(rows.size) - row_start.take(rows))
        cr, dr = np.take(r, flat), np.take(d, flat)
        cwx, cwy = np.take(wx, flat), np.take(wy, flat)
        ox, oy = np.take(o[:, 0], rows), np.take(o[:, 1], rows)
        cx, cy = cwx + ox, cwy + oy
        half = np.arcsin(_clip(cr / dr, 0.0, 1.0))
        theta = np.arctan2(cwy, cwx)
        t_len = np.sqrt(np.maximum(dr * dr - cr * cr, 0.0))
        # circle/goal-segment intersections (for tangent points behind the goal line)
        fx, fy = cx - pa[0], cy - pa[1]
        proj = (fx * gx + fy * gy) / g2
        perp2 = np.maximum(fx * fx + fy * fy - proj * proj * g2, 0.0)
        chord = np.sqrt(np.maximum(cr * cr - perp2, 0.0) / g2)
        hits_goal = (cr * cr >= perp2) & (proj + chord >= 0) & (proj - chord <= 1)
        ref_rows = np.take(ref, rows)
        # both tangents at once, (2, R): right (−) and left (+) edge
        ang = theta + np.array([[-1.0], [1.0]]) * half
        # a tangent point behind the goal line (origin → tangent point crosses the goal
        # segment) is replaced by the circle ∩ goal point nearest to it; only circles that
        # meet the goal segment can have one
        hit = np.flatnonzero(hits_goal)
        if hit.size:
            h_ox, h_oy, h_len = ox[hit], oy[hit], t_len[hit]
            h_ang = ang[:, hit]
            tx, ty = h_ox + h_len * np.cos(h_ang), h_oy + h_len * np.sin(h_ang)
            ex, ey = tx - h_ox, ty - h_oy
            den = ex * gy - ey * gx
            okd = np.abs(den) > 1e-12
            qx, qy = pa[0] - h_ox, pa[1] - h_oy
            u = np.where(okd, (qx * gy - qy * gx) / np.where(okd, den, 1.0), -1.0)
            v = np.where(okd, (qx * ey - qy * ex) / np.where(okd, den, 1.0), -1.0)
            behind = okd & (u > 0) & (u < 1) & (v >= 0) & (v <= 1)
            s1 = _clip(proj[hit] - chord[hit], 0.0, 1.0)
            s2 = _clip(proj[hit] + chord[hit], 0.0, 1.0)
            i1x, i1y = pa[0] + s1 * gx, pa[1] + s1 * gy
            i2x, i2y = pa[0] + s2 * gx, pa[1] + s2 * gy
            first = _norm(i1x - tx, i1y - ty) <= _norm(i2x - tx, i2y - ty)
            nx, ny = np.where(first, i1x, i2x), np.where(first, i1y, i2y)
            ang[:, hit] = np.where(behind, np.arctan2(ny - h_oy, nx - h_ox), h_ang)
        e1, e2 = _wrap(ang - ref_rows)
        mid = 0.5 * (e1 + e2)
        width = np.abs(e2 - e1)
        keep = (width > 0) & (width < np.pi)
        np.put(lo, slot, np.where(keep, mid - 0.5 * width, np.inf))
        np.put(hi, slot, np.where(keep, mid + 0.5 * width, np.inf))
    order = np.argsort(lo, axis=1)
    # flat takes: take_along_axis builds its index grid in Python
    order += (np.arange(n) * lo.shape[1])[:, None]
    lo = np.take(lo, order)
    hi = np.take(hi, order)
    reach = np.where(np.isfinite(hi), hi, -np.inf)
    for j in range(1, reach.shape[1]):  # running maximum (accumulate is slow on short rows)
        np.maximum(reach[:, j - 1], reach[:, j], out=reach[:, j])
    # gaps: before the first range, between ranges, after the last (covered ranges sorted by
    # their left edge; gap i ends where range i starts, the one after the last at the post)
    n_cov = np.isfinite(lo).sum(axis=1)[:, None]
    gap = np.arange(lo.shape[1] + 1)[None, :]
    starts = np.concatenate([full_lo[:, None], reach], axis=1)
    ends = np.concatenate([lo, full_hi[:, None]], axis=1)
    ends = np.where(gap < n_cov, ends, full_hi[:, None])
    g_lo = np.maximum(starts, full_lo[:, None])
    g_hi = np.minimum(ends, full_hi[:, None])
    valid = (gap <= n_cov) & (g_hi > g_lo + 1e-12) & ~blocked_all[:, None]
    g_lo = np.where(valid, g_lo, 0.0)
    g_hi = np.where(valid, g_hi, 0.0)
    offset = 0.5 * (g_lo + g_hi)
    w = g_hi - g_lo
    score = np.where(valid, np.minimum(w / goal_angle, 1.0), 0.0)
    # goal point: the ray at reference + offset meets the goal line (valid ranges only)
    target = np.zeros((*offset.shape, 2))
    vr, vc = np.nonzero(valid)
    if vr.size:
        ray = ref[vr] + offset[vr, vc]
        rx, ry = np.cos(ray), np.sin(ray)
        den = rx * gy - ry * gx
        okd = np.abs(den) > 1e-12
        qx, qy = pa[0] - o[vr, 0], pa[1] - o[vr, 1]
        u = np.where(okd, (qx * gy - qy * gx) / np.where(okd, den, 1.0), 0.0)
        target[vr, vc, 0] = o[vr, 0] + u * rx
        target[vr, vc, 1] = o[vr, 1] + u * ry
    full_width = np.where(blocked_all, 0.0, full_hi - full_lo)
    return UncoveredRanges(offset, w, valid, score, target, ref, full_width)


# ---------------------------------------------------------------------------------------------
# Obstacles and the per-batch cache
# ---------------------------------------------------------------------------------------------


def _flat_time_for_kick(d: FloatArray, v0: float, ball: BallParams) -> FloatArray:
    """Travel time [s] of a flat kick at ``v0`` [m/s] over distances ``d`` [m] (inf if short)."""
    a_s, a_r, inertia = ball.acc_slide, ball.acc_roll, ball.inertia_distribution
    t_sw = v0 * inertia / ((1 + inertia) * -a_s)
    v_sw = v0 / (1 + inertia)
    d_sw = 0.5 * (v0 + v_sw) * t_sw
    slide = 2 * d / (v0 + np.sqrt(np.maximum(v0 * v0 + 2 * a_s * d, 0.0)))
    p = d - d_sw
    disc = v_sw * v_sw + 2 * a_r * p
    roll = t_sw + 2 * p / (v_sw + np.sqrt(np.maximum(disc, 0.0)))
    result: FloatArray = np.where(d < d_sw, slide, np.where(disc >= 0, roll, np.inf))
    return result


def _min_cruise_end(table: FloatArray) -> float:
    if table.shape[0] == 0:
        return np.inf
    return float(min(table[:, _T12F].min(), table[:, _T12B].min()))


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
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """:func:`obstacle_circles` with the centres as x and y arrays (N, k): (N, k, 2) arrays
    make numpy loop over their last axis of length 2."""
    cfg = ctx.config.angle_range
    bots = ctx.bots
    n, k = origins.shape[0], len(bots)
    if k == 0:
        return np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 0)), np.zeros((n, 0), dtype=bool)
    speed = np.hypot(bots.vel[:, 0], bots.vel[:, 1])
    inside = ctx.world.field.is_inside(bots.pos, margin=cfg.reaction_field_margin)
    react = np.where(inside, relative(speed, 0.0, cfg.max_opponent_reaction_vel), 0.0)
    t_r = time_to_kick[:, None] * react[None, :] + cfg.time_for_bot_to_react  # (N, k)
    px = bots.pos[:, 0] + bots.vel[:, 0] * t_r
    py = bots.pos[:, 1] + bots.vel[:, 1] * t_r
    # our robots get the horizon 0 (just their body): centre (px, py), radius the obstacle
    # radius, exactly what the moving-robot formulas give at 0; only opponents are evaluated
    opp = np.flatnonzero(~bots.is_ours)
    c_x, c_y = px, py
    radius = np.full((n, k), cfg.obstacle_radius)
    if opp.size:
        o_px, o_py, o_tr = px[:, opp], py[:, opp], t_r[:, opp]
        dist = _norm(o_px - origins[:, 0, None], o_py - origins[:, 1, None])
        shot = _flat_time_for_kick(dist, cfg.kick_speed, ctx.ball)
        h = np.maximum(
            0.0,
            cfg.none_optimal_drive_factor * shot
            + cfg.time_before_reaction_usage_factor * o_tr
            - cfg.time_for_bot_to_react,
        )
        horizon = np.minimum(cfg.max_horizon, h)
        # accelerating moving robots at (px, py) with the current velocity (the bang-bang
        # constants depend on the robot only, so one table row per robot serves every origin)
        table = ctx.obstacle_table[opp]
        long = bool(horizon.max(initial=0.0) > _min_cruise_end(table))
        c_off, r_dyn = _fast(table, horizon.T, _col(table, _R_FAST), long)  # (k_opp, N)
        c_off = c_off.T
        c_x, c_y = px.copy(), py.copy()
        c_x[:, opp] = o_px + table[:, _DX] * c_off
        c_y[:, opp] = o_py + table[:, _DY] * c_off
        radius[:, opp] = r_dyn.T + cfg.obstacle_radius
    active = np.ones((n, k), dtype=bool) if exclude is None else ~exclude
    return c_x, c_y, radius, active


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
    c_x, c_y, radius, active = _obstacle_circles_xy(o, ttk, ctx, exclude)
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
    involved = _involved(batch, ctx)
    exclude = None if involved is None else involved[owner]
    return rate_multiple(points, ttk, ctx, exclude)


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
    """Samples every ``sampling_step`` along the finisher shape within reach of the target."""
    cfg = ctx.config.finisher
    shape = FinisherShape.for_targets(batch.target, ctx.world.field, cfg)
    rows = np.flatnonzero(shape.distance(batch.target) <= cfg.on_shape_tolerance)
    if rows.size == 0:
        empty = np.zeros(0, dtype=np.int64)
        return _FinisherSamples(rows, empty, np.zeros((0, 2)))
    sub = FinisherShape(shape.half_length, shape.x1[rows], shape.w[rows], shape.corner[rows])
    n_samples = int(np.ceil(float(sub.length.max()) / cfg.sampling_step)) + 1
    s = np.arange(n_samples)[None, :] * cfg.sampling_step
    pts = sub.point_at(np.broadcast_to(s, (rows.size, n_samples)))
    near = (s <= sub.length[:, None]) & (
        _norm(pts[..., 0] - batch.target[rows, 0, None], pts[..., 1] - batch.target[rows, 1, None])
        <= cfg.max_dribbling_length
    )
    i_row, i_sample = np.nonzero(near)
    return _FinisherSamples(rows, i_row, pts[i_row, i_sample])


def _shared_ranges(batch: PassBatch, ctx: RatingContext) -> _SharedRanges:
    """Sources, targets and finisher samples rated in one batched call (cached per batch).

    One :func:`rate_multiple` over all origins instead of one per rater: at tens of passes the
    cost is the number of numpy calls, not the data. Each origin's row is computed
    independently, so the results equal separate calls.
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
    )


# ---------------------------------------------------------------------------------------------
# Raters
# ---------------------------------------------------------------------------------------------


class GoalKickRater:
    """GOAL_KICK (spec §9.5): improvement of the shot chance from source to target."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        if len(batch) == 0:
            return np.zeros(0)
        src, tgt = _source_target_ranges(batch, ctx)
        s_src, s_tgt = src.best, tgt.best
        gain = relative(s_tgt - s_src, 0.0, ctx.config.goal_kick.best_improvement)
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
        s_src = src.best[:, None]
        gain = np.minimum(relative(tgt.score - s_src, 0.0, cfg.best_improvement), tgt.score)
        angle = redirect_angle(batch.source[:, None, :], batch.target[:, None, :], tgt.target)
        reflect = 1.0 - relative(angle, cfg.min_critical_angle, cfg.max_critical_angle)
        value = np.where(tgt.valid, reflect * gain, 0.0)
        result: FloatArray = value.max(axis=1, initial=0.0)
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
