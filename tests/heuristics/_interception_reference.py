"""The numpy implementations the compiled interception kernels replaced (test references).

Copied from ``heuristics/rating/interception.py`` before the kernels (git 9c71287); the tests
of ``test_kernels_a.py`` check that the kernels give the same values bit for bit.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from heuristics.ball import BallParams
from heuristics.geometry import Field
from heuristics.passes import PassBatch
from heuristics.rating.context import RatingContext
from heuristics.rating.interception import (
    _ADAPT_VEL_MARGIN,
    _DX,
    _DY,
    _H1B,
    _H1F,
    _H3B,
    _H3F,
    _N_BOT_COLS,
    _PX,
    _PY,
    _R_FAST,
    _R_SLOW,
    _ROLLING_TOL,
    _SPEED,
    _STOP,
    _T1B,
    _T1F,
    _T3B,
    _T3F,
    _T12B,
    _T12F,
    _TACC2,
    _TB,
    _V0,
    _VB,
    _VF,
    LARGE_DISTANCE,
    BallProfiles,
    InterceptionConfig,
    _col,
    _count_reached,
    _fast,
)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]


def _norm(x: FloatArray, y: FloatArray) -> FloatArray:
    result: FloatArray = np.sqrt(x * x + y * y)
    return result


def reference_profiles(batch: PassBatch, params: BallParams) -> BallProfiles:
    """The former numpy ``BallProfiles.build``."""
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
    n_max = int(np.ceil(np.log(threshold / vz_max) / np.log(dz))) + 1 if vz_max > threshold else 0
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
    fall_pad = np.concatenate([np.zeros((n, 1)), fall, np.zeros((n, n_seg - n_max - 1))], axis=1)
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
    return BallProfiles(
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


def _time_by_dist(self: BallProfiles, d: FloatArray) -> FloatArray:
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


def reference_time_ranges(
    batch: PassBatch, profiles: BallProfiles, field: Field, config: InterceptionConfig
) -> tuple[FloatArray, BoolArray]:
    """The former numpy ``time_ranges`` (spec §9.3 step 1).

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
    times = _time_by_dist(profiles, np.where(ok[..., None], pieces, 0.0).reshape(n, 4 * m))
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


def reference_candidates(batch: PassBatch, ctx: RatingContext, prep: FloatArray) -> BoolArray:
    """The former numpy ``_candidates`` (spec §9.3 step 2)."""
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


def reference_bot_table(
    pos: FloatArray,
    vel: FloatArray,
    is_ours: BoolArray,
    v_max: FloatArray,
    acc_max: FloatArray,
    config: InterceptionConfig,
) -> FloatArray:
    """The former numpy table of ``InterceptionBots.build``."""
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
    return t
