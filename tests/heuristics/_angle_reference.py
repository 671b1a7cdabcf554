"""Numpy reference formulation of the goal-kick angle ranges and moving obstacles.

This is the vectorised numpy code that :mod:`heuristics.rating.angle_range` ran before its
compiled kernels (:mod:`heuristics.rating._angle_kernels`); the kernel tests compare against it.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from heuristics.ball import BallParams
from heuristics.passes import PassBatch
from heuristics.rating.angle_range import (
    FinisherShape,
    UncoveredRanges,
    _clip,
    _FinisherSamples,
    _norm,
    _wrap,
    relative,
)
from heuristics.rating.context import RatingContext
from heuristics.rating.interception import _DX, _DY, _R_FAST, _T12B, _T12F, _col, _fast

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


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


def uncovered_reference(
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


def obstacle_circles_reference(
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


def finisher_samples_reference(batch: PassBatch, ctx: RatingContext) -> _FinisherSamples:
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


def redirect_reference(batch: PassBatch, ctx: RatingContext) -> FloatArray:
    """REDIRECT_GOAL_KICK as the numpy formulation computed it."""
    from heuristics.rating.angle_range import _source_target_ranges, redirect_angle

    cfg = ctx.config.redirect
    src, tgt = _source_target_ranges(batch, ctx)
    s_src = src.best[:, None]
    gain = np.minimum(relative(tgt.score - s_src, 0.0, cfg.best_improvement), tgt.score)
    angle = redirect_angle(batch.source[:, None, :], batch.target[:, None, :], tgt.target)
    reflect = 1.0 - relative(angle, cfg.min_critical_angle, cfg.max_critical_angle)
    value = np.where(tgt.valid, reflect * gain, 0.0)
    result: FloatArray = value.max(axis=1, initial=0.0)
    return result
