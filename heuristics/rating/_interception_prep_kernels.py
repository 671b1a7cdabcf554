"""Compiled kernels of :mod:`heuristics.rating.interception`, the steps before the
minimisation: the ball distance profiles of the passes (flat: slide then roll; chip: hops then
roll, with the interceptable segments), the time ranges a robot can meet each pass in, the
candidate robots and the per-frame robot table (column layout ``ik.PX ..`` of
:mod:`heuristics.rating._interception_kernels`).
"""

from __future__ import annotations

import math

import numpy as np

from heuristics._core import flat, robots
from heuristics._core.numeric import max0 as _max0
from heuristics._core.numeric import pairwise_sum
from heuristics._jit import njit
from heuristics._types import BoolArray, FloatArray, IntArray
from heuristics.rating import _interception_kernels as ik

# ---------------------------------------------------------------------------------------------
# Ball profiles, time ranges and candidate robots (the steps before the minimisation)
# ---------------------------------------------------------------------------------------------


@njit
def profiles(
    src: FloatArray,
    tgt: FloatArray,
    kick_vel: FloatArray,
    ball: FloatArray,
    dz_pow: FloatArray,
    damp: FloatArray,
) -> tuple[
    FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray,
    FloatArray, BoolArray,
]:  # fmt: skip
    """Ball distance profiles of ``n`` passes (see ``interception.BallProfiles``).

    ``src``, ``tgt`` (n, 2) [m], ``kick_vel`` (n, 3) [m/s]; ``ball``: acc_slide, acc_roll
    [m/s²], gravity [m/s²], inertia distribution, hop threshold speed sqrt(2 g h_min) [m/s],
    max interceptable height [m], rolling tolerance [m/s]; ``dz_pow`` (H,) ``dz**j`` of the H
    hops the fastest chip makes, ``damp`` (H + 1,) the xy speed factor after j touchdowns (both
    computed by numpy, whose pow may differ from libm's in the last bit). Returns t0, s0, v0,
    a (n, m), t_rest, s_rest (n,), direction (n, 2), segments (n, m, 2), segment_valid (n, m)
    with m = max(2, H + 1).
    """
    n = src.shape[0]
    a_s, a_r, g, inertia, threshold, h_int, rolling_tol = (
        ball[0], ball[1], ball[2], ball[3], ball[4], ball[5], ball[6],
    )  # fmt: skip
    n_max = dz_pow.shape[0]
    m = max(2, n_max + 1)
    t0 = np.empty((n, m))
    s0 = np.zeros((n, m))
    v0 = np.zeros((n, m))
    acc = np.zeros((n, m))
    t_rest = np.empty(n)
    s_rest = np.empty(n)
    direction = np.empty((n, 2))
    segs = np.zeros((n, m, 2))
    seg_ok = np.zeros((n, m), dtype=np.bool_)
    fly = np.zeros(max(n_max, 1))
    run = np.zeros(max(n_max, 1))
    t_j = np.zeros(max(n_max, 1))
    s_j = np.zeros(max(n_max, 1))
    vz_j = np.zeros(max(n_max, 1))
    for i in range(n):
        kx, ky, kz = kick_vel[i, 0], kick_vel[i, 1], kick_vel[i, 2]
        vxy = math.hypot(kx, ky)
        fx, fy = tgt[i, 0] - src[i, 0], tgt[i, 1] - src[i, 1]
        fb_len = math.hypot(fx, fy)
        if vxy > 1e-12:
            direction[i, 0], direction[i, 1] = kx / vxy, ky / vxy
        elif fb_len > 1e-12:
            direction[i, 0], direction[i, 1] = fx / fb_len, fy / fb_len
        else:
            direction[i, 0], direction[i, 1] = 1.0, 0.0
        chip = kz > 0
        # flat: slide then roll (zero spin: switch speed v0 / (1 + I))
        if vxy < rolling_tol:
            t_sw, v_sw, d_sw = 0.0, vxy, 0.0
        else:
            t_sw, v_sw, d_sw = flat.switch(vxy, a_s, inertia)
        # chip: hops with constant xy speed, then rolling
        vz = kz if chip else 0.0
        n_hops = 0
        n_high = 0
        cum_t = 0.0
        cum_s = 0.0
        for j in range(n_max):
            vz_j[j] = vz * dz_pow[j]
            hopping = chip and vz_j[j] > threshold
            v_j = vxy * damp[j]
            fly[j] = 2 * vz_j[j] / g if hopping else 0.0
            run[j] = v_j * fly[j]
            cum_t = cum_t + fly[j] if j else fly[j]
            cum_s = cum_s + run[j] if j else run[j]
            t_j[j] = cum_t - fly[j]
            s_j[j] = cum_s - run[j]
            if hopping:
                n_hops += 1
                if vz_j[j] * vz_j[j] / (2 * g) > h_int:
                    n_high += 1
        if chip:
            t_roll0 = pairwise_sum(fly, 0, n_max)
            s_roll0 = pairwise_sum(run, 0, n_max)
            v_roll0 = vxy * damp[n_hops]
        else:
            t_roll0, s_roll0, v_roll0 = t_sw, d_sw, v_sw
        t_rest[i] = t_roll0 + v_roll0 / -a_r
        s_rest[i] = s_roll0 + v_roll0 * v_roll0 / (-2 * a_r)
        # segment table: flat [slide, roll]; chip [hop_0 .. hop_k, roll]; unused: t0 = inf
        for c in range(m):
            if chip:
                if c == n_hops:
                    t0[i, c], s0[i, c], v0[i, c], acc[i, c] = t_roll0, s_roll0, v_roll0, a_r
                else:
                    t0[i, c] = t_j[c] if c < n_hops else math.inf
                    s0[i, c] = s_j[c] if c < n_max else 0.0
                    v0[i, c] = vxy * damp[c] if c < n_max else 0.0
            elif c == 0:
                t0[i, c], v0[i, c], acc[i, c] = 0.0, vxy, a_s
            elif c == 1:
                t0[i, c], s0[i, c], v0[i, c], acc[i, c] = t_sw, d_sw, v_sw, a_r
            else:
                t0[i, c] = math.inf
        # interceptable segments. Chip: hops higher than the interceptable height are a
        # prefix; segment j runs from the fall of high hop j-1 (0 for j = 0) to the rise of
        # high hop j, the last one from the fall of the last high hop to rest.
        if chip:
            for c in range(n_high + 1):
                if c > 0:
                    r = math.sqrt(_max0(vz_j[c - 1] * vz_j[c - 1] - 2 * g * h_int))
                    segs[i, c, 0] = t_j[c - 1] + (vz_j[c - 1] + r) / g
                if c == n_high:
                    segs[i, c, 1] = t_rest[i]
                else:
                    r = math.sqrt(_max0(vz_j[c] * vz_j[c] - 2 * g * h_int))
                    segs[i, c, 1] = t_j[c] + (vz_j[c] - r) / g
                seg_ok[i, c] = True
        else:
            segs[i, 0, 1] = t_sw
            segs[i, 1, 0] = t_sw
            segs[i, 1, 1] = t_rest[i]
            seg_ok[i, 0] = seg_ok[i, 1] = True
    return t0, s0, v0, acc, t_rest, s_rest, direction, segs, seg_ok


@njit
def _time_by_dist(
    t0: FloatArray,
    s0: FloatArray,
    v0: FloatArray,
    a: FloatArray,
    t_rest: float,
    s_rest: float,
    d: float,
) -> float:
    """Time [s] at which one pass's ball has travelled ``d`` [m]; inf beyond rest."""
    idx = 0
    for j in range(1, t0.shape[0]):
        if math.isfinite(t0[j]) and d >= s0[j]:
            idx += 1
    tau = flat.segment_time(_max0(d - s0[idx]), v0[idx], a[idx])
    if d > s_rest + 1e-9:
        return math.inf
    result: float = min(t0[idx] + tau, t_rest)
    return result


@njit
def _ray_box(px: float, py: float, ux: float, uy: float, box: FloatArray) -> tuple[float, float]:
    """Parameter interval [enter, exit] of the line ``p + s·u`` inside ``box`` (x_min,
    x_max, y_min, y_max)."""
    enter, exit_ = -math.inf, math.inf
    for ax in range(2):
        p = px if ax == 0 else py
        u = ux if ax == 0 else uy
        lo, hi = box[2 * ax], box[2 * ax + 1]
        if abs(u) < 1e-12:
            inside = p >= lo and p <= hi
            e_ax, x_ax = (-math.inf, math.inf) if inside else (math.inf, -math.inf)
        else:
            a, b = (lo - p) / u, (hi - p) / u
            e_ax, x_ax = min(a, b), max(a, b)
        enter = e_ax if ax == 0 else max(enter, e_ax)
        exit_ = x_ax if ax == 0 else min(exit_, x_ax)
    return enter, exit_


@njit
def time_ranges(
    src: FloatArray,
    duration: FloatArray,
    receiving_speed: FloatArray,
    t0: FloatArray,
    s0: FloatArray,
    v0: FloatArray,
    acc: FloatArray,
    t_rest: FloatArray,
    s_rest: FloatArray,
    direction: FloatArray,
    segs: FloatArray,
    seg_ok: BoolArray,
    boxes: FloatArray,
    receiver_margin: float,
    min_range_duration: float,
) -> tuple[FloatArray, BoolArray]:
    """Interceptable ball-time ranges (n, 2m, 2) [s] and their validity (n, 2m) (spec §9.3
    step 1, see ``interception.time_ranges``); ``boxes`` (2, 4): the field and their penalty
    area as (x_min, x_max, y_min, y_max)."""
    n, m = seg_ok.shape
    ranges = np.zeros((n, 2 * m, 2))
    ok = np.zeros((n, 2 * m), dtype=np.bool_)
    for i in range(n):
        px, py = src[i, 0], src[i, 1]
        ux, uy = direction[i, 0], direction[i, 1]
        f_in, f_out = _ray_box(px, py, ux, uy, boxes[0])
        p_in, p_out = _ray_box(px, py, ux, uy, boxes[1])
        pa_hit = p_in < p_out
        dur = duration[i]
        v_recv = max(receiving_speed[i], 1e-9)
        for c in range(m):
            if not seg_ok[i, c]:
                continue
            d0 = ik._profile_dist(t0[i], s0[i], v0[i], acc[i], t_rest[i], segs[i, c, 0])
            d1 = ik._profile_dist(t0[i], s0[i], v0[i], acc[i], t_rest[i], segs[i, c, 1])
            start = max(d0, max(f_in, 0.0))
            end = min(d1, f_out)
            # left piece: up to the penalty area; right piece: after it
            left_end = min(end, p_in) if pa_hit else end
            right_start = max(start, p_out) if pa_hit else end
            for half in range(2):
                a = start if half == 0 else right_start
                b = left_end if half == 0 else end
                if not b > a:
                    continue
                lo = _time_by_dist(t0[i], s0[i], v0[i], acc[i], t_rest[i], s_rest[i], a)
                hi = _time_by_dist(t0[i], s0[i], v0[i], acc[i], t_rest[i], s_rest[i], b)
                hi = min(hi, dur)
                if lo < dur - receiver_margin / v_recv and abs(hi - lo) > min_range_duration:
                    ranges[i, 2 * c + half, 0] = lo
                    ranges[i, 2 * c + half, 1] = hi
                    ok[i, 2 * c + half] = True
    return ranges, ok


@njit
def _fast_circle(row: FloatArray, t_h: float, r_react: float) -> tuple[float, float]:
    """Fast robot ``row`` at horizon ``t_h`` with reaction ``r_react``: (centre offset
    along its direction, dynamic radius) [m], as ``interception._fast``."""
    tm = _max0(t_h - r_react)
    d_react = row[ik.SPEED] * (t_h - tm)
    f, b = ik._forward_backward(row, tm)
    return d_react + 0.5 * (f + b), 0.5 * (f - b)


@njit
def candidates(
    src: FloatArray,
    tgt: FloatArray,
    horizon: FloatArray,
    shooter: IntArray,
    receiver: IntArray,
    table: FloatArray,
    is_ours: BoolArray,
    index: IntArray,
    radius: float,
    min_dist: float,
    max_dist_own: float,
) -> BoolArray:
    """(n, k) robots considered per pass (spec §9.3 step 2, see ``interception._candidates``);
    ``horizon`` (n,) the pass duration plus the preparation time used [s]."""
    n, k = src.shape[0], table.shape[0]
    out = np.zeros((n, k), dtype=np.bool_)
    for i in range(n):
        sx, sy = src[i, 0], src[i, 1]
        abx, aby = tgt[i, 0] - sx, tgt[i, 1] - sy
        ab2 = max(abx * abx + aby * aby, 1e-18)
        for b in range(k):
            row = table[b]
            if is_ours[b]:
                # shooter and receiver are never obstacles of their own pass
                if index[b] == shooter[i] or index[b] == receiver[i]:
                    continue
                dx, dy = row[ik.PX] - sx, row[ik.PY] - sy
                out[i, b] = math.sqrt(dx * dx + dy * dy) < max_dist_own
                continue
            # opponents: fast circle at the end of the pass touches the pass line
            c_off, r_dyn = _fast_circle(row, horizon[i], row[ik.R_FAST])
            wx = (row[ik.PX] + row[ik.DX] * c_off) - sx
            wy = (row[ik.PY] + row[ik.DY] * c_off) - sy
            lam = min(max((wx * abx + wy * aby) / ab2, 0.0), 1.0)
            qx, qy = wx - lam * abx, wy - lam * aby
            out[i, b] = math.sqrt(qx * qx + qy * qy) < r_dyn + radius + min_dist
    return out


@njit
def _towards_row(
    v0: float, v_max: float, s3: float, a: float, out: FloatArray, c_t1: int, c_h1: int,
    c_t12: int, c_h3: int, c_t3: int, c_v: int,
) -> None:  # fmt: skip
    """:func:`heuristics._core.robots.towards` into ``out`` at the given columns."""
    t1, h1, t12, h3, t3, v = robots.towards(v0, v_max, s3, a)
    out[c_t1], out[c_h1], out[c_t12], out[c_h3], out[c_t3], out[c_v] = t1, h1, t12, h3, t3, v


@njit
def bot_table(
    pos: FloatArray,
    vel: FloatArray,
    v_max: FloatArray,
    acc: FloatArray,
    is_ours: BoolArray,
    conf: FloatArray,
) -> FloatArray:
    """The (k, 23) robot table of ``interception.InterceptionBots`` for ``pos``, ``vel``
    (k, 2) [m, m/s], limits ``v_max``, ``acc`` (k,); ``conf``: fast and slow reaction time
    [s], slow robot v, a, brake [m/s, m/s², m/s²], the bang-bang target distance [m] and the
    adaptVel margin [m/s]."""
    k = pos.shape[0]
    fast_react, slow_react, slow_vel, slow_acc, slow_brk, large, margin = (
        conf[0], conf[1], conf[2], conf[3], conf[4], conf[5], conf[6],
    )  # fmt: skip
    t = np.empty((k, ik.N_BOT_COLS))
    for b in range(k):
        row = t[b]
        vx, vy = vel[b, 0], vel[b, 1]
        speed = math.hypot(vx, vy)
        row[ik.PX], row[ik.PY] = pos[b, 0], pos[b, 1]
        if speed > 1e-9:
            row[ik.DX], row[ik.DY] = vx / speed, vy / speed
        else:
            row[ik.DX], row[ik.DY] = 0.0, 0.0
        row[ik.SPEED] = speed
        row[ik.R_FAST] = math.inf if is_ours[b] else fast_react
        row[ik.R_SLOW] = math.inf if is_ours[b] else slow_react
        # adaptVel (spec §4.1): slightly too fast counts as v_max
        vm = v_max[b]
        v0 = vm if (speed > vm and speed < vm + margin) else speed
        row[ik.V0] = v0
        _towards_row(v0, vm, large, acc[b], row, ik.T1F, ik.H1F, ik.T12F, ik.H3F, ik.T3F, ik.VF)
        _towards_row(v0, vm, -large, acc[b], row, ik.T1B, ik.H1B, ik.T12B, ik.H3B, ik.T3B, ik.VB)
        row[ik.TB] = speed / slow_brk
        row[ik.STOP] = 0.5 * speed * row[ik.TB]
        row[ik.TACC2] = 2.0 * _max0(slow_vel - speed) / slow_acc
    return t
