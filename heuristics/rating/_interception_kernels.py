"""Compiled kernels of :mod:`heuristics.rating.interception`: the whole minimisation.

One call rates a batch: it collects the (pass, robot, range piece) jobs, skips and prunes the
ones that provably cannot lower their pass's result, evaluates every job on its grid, picks the
jobs to refine, refines them with the zoom brackets and combines the minima per pass (the
algorithm of :mod:`heuristics.rating.interception`'s docstring). As numpy this was ~1,500 small
array calls per frame; compiled it is a few loops over the jobs. The steps before it (ball
profiles, time ranges, candidate robots, the robot table) are
:mod:`heuristics.rating._interception_prep_kernels`.

The arithmetic is written operation for operation as the formulas of
:func:`heuristics.rating.interception._fast` / ``_slow`` and the former numpy minimiser (IEEE,
no fast-math), so results are the same to the last bit; the tests compare :func:`evaluate`
with the plain formulas and the rater with a dense time grid. One deliberate difference: a
piece entirely inside a tolerance band (no scored part) is gridded over itself, penetration
only; the numpy minimiser gridded it from its start back to start − 1 s and counted the scores
there (the ball of the piece's segment extrapolated to before the piece, at times down to
below 0), which could rate an opponent the ball flies over as intercepting.

Job parameters are rows of ``params`` (J, N_PARAMS): the robot-table columns of
``interception._PX .. _VB`` (0–22), then the columns below.
"""

from __future__ import annotations

import math

import numpy as np

from heuristics._core import flat, robots
from heuristics._core.bang_bang import PATH_AXIS, axis_position
from heuristics._core.numeric import max0 as _max0
from heuristics._jit import njit
from heuristics._types import BoolArray, FloatArray, IntArray

# robot-table columns (interception.py defines the same indices)
(
    PX,
    PY,
    DX,
    DY,
    SPEED,
    R_FAST,
    R_SLOW,
    V0,
    VF,
    T1F,
    H1F,
    T12F,
    H3F,
    T3F,
    T1B,
    H1B,
    T12B,
    H3B,
    T3B,
    TB,
    STOP,
    TACC2,
    VB,
) = range(23)
N_BOT_COLS = 23
# per-job columns: robot minus source, pass direction, horizon shift / reaction offsets, the
# ball segment (start time, distance, speed, acc/2)
WX, WY, UX, UY, SHIFT, RFA, RSA, TK, SK, VK, HK = range(N_BOT_COLS, N_BOT_COLS + 11)
# then an own robot's known trajectory (issue 13 §1): its row + 1 in the ``paths`` table
# (heuristics._core.bang_bang.PATH_COLS layout: flag, x axis, y axis), 0 = none known
PATH = N_BOT_COLS + 11
N_PARAMS = PATH + 1

# entries of the ``conf`` vector handed to :func:`rate`
(
    C_FACTOR,
    C_RADIUS,
    C_SLOW_ACC,
    C_SLOW_VEL,
    C_SLOW_BRK,
    C_TOL,
    C_REL_TOL,
    C_CHIP_PENALTY,
    C_REFINE_MARGIN,
    C_ACCEL_BOUND,
) = range(10)
N_CONF = 10

SMALLEST, RECIPROCAL_SUM, COUNTER_PROBABILITY = 0, 1, 2
"""Combination codes of :func:`rate`."""


@njit
def evaluate(
    p: FloatArray, t: float, factor: float, radius: float, al: float, slow_vel: float, brk: float
) -> tuple[float, float, float, float, float, float]:
    """(score, penetration, dx, dy, r_slow, span) of one job with parameters ``p``
    (N_PARAMS,) at ball time ``t`` [s]; ``radius`` = robot + ball + clearance [m], ``al`` /
    ``slow_vel`` / ``brk`` the slow robot's limits. The final braking phase of the fast robot
    is added where a horizon reaches it (exactly neutral elsewhere). (A job with a known path:
    :func:`evaluate_path`.)"""
    th = t + p[SHIFT]
    # fast robot (interception._fast)
    tm = _max0(th - p[RFA])
    d_fast = (th - tm) * p[SPEED]
    f, bk = _forward_backward(p, tm)
    c = (f + bk) * 0.5 + d_fast
    r_fast = (f - bk) * 0.5
    # slow robot (interception._slow)
    v = p[SPEED]
    t_b = p[TB]
    tm = _max0(th - p[RSA])
    d_slow = (th - tm) * v
    t_rem = _max0(tm - t_b)
    t_ab = min(t_rem, p[TACC2])
    hump = ((0.25 * al) * t_ab + v) * t_ab + ((0.5 * al) * t_ab + v) * (t_rem - t_ab)
    t_ab0 = min(t_rem, 2.0 * slow_vel / al)
    back = t_ab0 * (0.5 * al) * (t_rem - t_ab0 * 0.5)
    if t_b > tm:
        centre = (v - tm * (0.5 * brk)) * tm + d_slow
        r_slow = 0.0
    else:
        centre = ((hump - back) * 0.5 + p[STOP]) + d_slow
        r_slow = (hump + back) * 0.5
    c = (c + centre) * 0.5
    tau = t - p[TK]
    s_ball = (p[HK] * tau + p[VK]) * tau + p[SK]
    dx = p[DX] * c + p[WX] - p[UX] * s_ball
    dy = p[DY] * c + p[WY] - p[UY] * s_ball
    dist = math.sqrt(dx * dx + dy * dy)
    pen = dist - r_slow - radius
    span = r_fast - r_slow
    # (binary where both circles coincide)
    score = factor / span * pen if span > 1e-12 else (1.0 if dist > radius else 0.0)
    return score, pen, dx, dy, r_slow, span


@njit
def evaluate_path(
    p: FloatArray, t: float, radius: float, paths: FloatArray
) -> tuple[float, float, float, float, float, float]:
    """:func:`evaluate` of a job with a known path (own robot, ``p[PATH] > 0``: row
    ``p[PATH] − 1`` of ``paths`` (k, PATH_COLS)): the robot on its bang-bang trajectory, the
    score binary (the own-robot rule, both circles the bare robot). Kept apart from
    :func:`evaluate` so that the hot path of jobs without one compiles as before."""
    th = t + p[SHIFT]
    path = paths[int(p[PATH]) - 1]
    tau = t - p[TK]
    s_ball = (p[HK] * tau + p[VK]) * tau + p[SK]
    dx = (axis_position(path, 1, th) - p[PX]) + p[WX] - p[UX] * s_ball
    dy = (axis_position(path, 1 + PATH_AXIS, th) - p[PY]) + p[WY] - p[UY] * s_ball
    dist = math.sqrt(dx * dx + dy * dy)
    return (1.0 if dist > radius else 0.0), dist - radius, dx, dy, 0.0, 0.0


@njit
def evaluate_job(
    p: FloatArray,
    t: float,
    factor: float,
    radius: float,
    al: float,
    slow_vel: float,
    brk: float,
    paths: FloatArray,
) -> tuple[float, float, float, float, float, float]:
    """:func:`evaluate_path` for a job with a known path, else :func:`evaluate`."""
    if p[PATH] > 0.0:
        return evaluate_path(p, t, radius, paths)
    return evaluate(p, t, factor, radius, al, slow_vel, brk)


@njit
def evaluate_many(
    params: FloatArray, t: FloatArray, conf: FloatArray, paths: FloatArray
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """:func:`evaluate` of jobs ``params`` (J, N_PARAMS) at times ``t`` (J, X) with the own
    robots' known paths ``paths``: six (J, X) arrays (score, penetration, dx, dy, r_slow,
    span). For the tests and score functions."""
    n_jobs, n_t = t.shape
    out = np.empty((6, n_jobs, n_t))
    for j in range(n_jobs):
        for x in range(n_t):
            r = evaluate_job(
                params[j],
                t[j, x],
                conf[C_FACTOR],
                conf[C_RADIUS],
                conf[C_SLOW_ACC],
                conf[C_SLOW_VEL],
                conf[C_SLOW_BRK],
                paths,
            )
            for q in range(6):
                out[q, j, x] = r[q]
    return out[0], out[1], out[2], out[3], out[4], out[5]


@njit
def _profile_dist(
    t0: FloatArray, s0: FloatArray, v0: FloatArray, a: FloatArray, t_rest: float, t: float
) -> float:
    """Distance [m] along the travel line at time ``t`` of one pass's profile (m segments)."""
    tc = min(t, t_rest)
    idx = 0
    for j in range(1, t0.shape[0]):
        if tc >= t0[j]:
            idx += 1
    result: float = s0[idx] + flat.along(v0[idx], a[idx], tc - t0[idx])
    return result


@njit
def _start_time(p: FloatArray, lo: float, hi: float) -> float:
    """The release's Brent start point: the ball time at the point of the pass line closest
    to the robot, clipped to [lo, hi]."""
    x = p[WX] * p[UX] + p[WY] * p[UY] - p[SK]
    v_k = p[VK]
    denom = v_k + math.sqrt(_max0(v_k * v_k + 4.0 * p[HK] * x))
    t0 = p[TK] + 2.0 * x / (denom if denom > 1e-12 else 1e-12)
    result: float = min(max(t0, lo), hi)
    return result


@njit
def _forward_backward(row: FloatArray, tm: float) -> tuple[float, float]:
    """Distances [m] the fast robot ``row`` (robot-table columns) covers in ``tm`` [s] after
    its reaction time when accelerating forwards along / backwards against its velocity (spec
    §5.2: :func:`heuristics._core.robots.reach_towards` towards ±20 m)."""
    v0 = row[V0]
    f = robots.reach_towards(tm, v0, row[T1F], row[H1F], row[VF], row[T12F], row[H3F], row[T3F])
    b = robots.reach_towards(tm, v0, row[T1B], row[H1B], -row[VB], row[T12B], row[H3B], row[T3B])
    return f, b


@njit
def _fast_radius(row: FloatArray, t_h: float) -> float:
    """Dynamic radius of the fast robot ``row`` (robot table) at horizon ``t_h`` [s]."""
    tm = _max0(t_h - row[R_FAST])
    f, b = _forward_backward(row, tm)
    result: float = 0.5 * (f - b)
    return result


@njit
def _reach(path: FloatArray, o: int, t: float) -> float:
    """Upper bound [m] of how far the axis ``path[o : o + PATH_AXIS]`` moves from its start
    in ``t`` [s]: its start speed times ``t`` plus its largest acceleration times ``t²/2``."""
    a = max(abs(path[o + 3]), abs(path[o + 4]), abs(path[o + 5]))
    result: float = (abs(path[o + 6]) + 0.5 * a * t) * t
    return result


@njit
def _argmin(x: FloatArray, start: int, stop: int) -> int:
    """``start + np.argmin(x[start:stop])`` (the first minimum; a NaN counts as minimal)."""
    best = start
    for i in range(start + 1, stop):
        if x[i] < x[best] or (x[i] != x[i] and x[best] == x[best]):
            best = i
    return best


@njit
def _min(x: FloatArray, start: int, stop: int) -> float:
    """``np.min(x[start:stop])`` (NaN propagates)."""
    m = x[start]
    for i in range(start + 1, stop):
        v = x[i]
        if v < m or v != v:
            m = v
    result: float = m
    return result


@njit
def rate(
    src: FloatArray,
    is_chip: BoolArray,
    prep: FloatArray,
    t0: FloatArray,
    s0: FloatArray,
    v0: FloatArray,
    acc: FloatArray,
    t_rest: FloatArray,
    direction: FloatArray,
    ranges: FloatArray,
    valid: BoolArray,
    cand: BoolArray,
    table: FloatArray,
    paths: FloatArray,
    is_ours: BoolArray,
    is_marker: BoolArray,
    conf: FloatArray,
    grid: FloatArray,
    offsets: FloatArray,
    spread: FloatArray,
    refine_steps: int,
    combination: int,
    skip: bool,
    prune_min_jobs: int,
) -> tuple[FloatArray, IntArray]:
    """Plain interception scores (n,) of ``n`` passes (spec §9.3, before the zone bonus), and
    counts (4,) of the jobs: kept after the skip bound, skipped, pruned, refined (for tests).

    Passes: ``src`` (n, 2) [m], ``is_chip``, ``prep`` (n,) the preparation time used [s];
    ball profiles ``t0``, ``s0``, ``v0``, ``acc`` (n, m) (segment start time [s], distance
    [m], speed [m/s], acceleration [m/s²]; unused segments start at inf), ``t_rest`` (n,),
    ``direction`` (n, 2); time ranges ``ranges`` (n, r, 2) [s] with ``valid`` (n, r);
    candidate robots ``cand`` (n, k); robot table ``table`` (k, 23), own robots' known
    trajectories ``paths`` (k, PATH_COLS) (flag column 0), ``is_ours``, ``is_marker`` (k,).
    ``conf`` (N_CONF,) the scalar settings (C_* indices), ``grid`` the grid fractions (g,),
    ``offsets`` (p,) / ``spread`` (p − 1,) the zoom brackets' fractions, ``combination`` a code
    (SMALLEST ...), ``skip`` whether the skip bound applies (SMALLEST, factor > 0, slow robot no
    faster than the fast one), ``prune_min_jobs`` the job count from which on the pass upper
    bound prunes.
    """
    n = src.shape[0]
    n_seg = t0.shape[1]
    n_rng = ranges.shape[1]
    n_bots = table.shape[0]
    factor = conf[C_FACTOR]
    radius = conf[C_RADIUS]
    al, slow_vel, brk = conf[C_SLOW_ACC], conf[C_SLOW_VEL], conf[C_SLOW_BRK]
    tol, rel_tol = conf[C_TOL], conf[C_REL_TOL]
    chip_penalty = conf[C_CHIP_PENALTY]
    inf = math.inf

    # ---- sub-ranges: every valid range split at the ball-profile segment boundaries
    sub_lo = np.zeros((n, n_rng * n_seg))
    sub_hi = np.zeros((n, n_rng * n_seg))
    sub_rng = np.zeros((n, n_rng * n_seg), dtype=np.int64)
    sub_seg = np.zeros((n, n_rng * n_seg), dtype=np.int64)
    sub_ball = np.zeros((n, n_rng * n_seg, 4))
    n_sub = np.zeros(n, dtype=np.int64)
    collected = np.zeros(n, dtype=np.bool_)
    n_jobs_max = 0
    for i in range(n):
        any_valid = False
        c = 0
        for r in range(n_rng):
            if not valid[i, r]:
                continue
            any_valid = True
            for j in range(n_seg):
                if j + 1 < n_seg and math.isfinite(t0[i, j + 1]):
                    seg_end = t0[i, j + 1]
                else:
                    seg_end = t_rest[i]
                lo = max(ranges[i, r, 0], t0[i, j])
                hi = min(ranges[i, r, 1], seg_end)
                if hi > lo + 1e-12:
                    sub_lo[i, c] = lo
                    sub_hi[i, c] = hi
                    sub_rng[i, c] = r
                    sub_seg[i, c] = j
                    if skip:  # the ball at both ends of the piece (for the skip bound)
                        d_lo = _profile_dist(t0[i], s0[i], v0[i], acc[i], t_rest[i], lo)
                        d_hi = _profile_dist(t0[i], s0[i], v0[i], acc[i], t_rest[i], hi)
                        ball_ax = src[i, 0] + d_lo * direction[i, 0]
                        ball_ay = src[i, 1] + d_lo * direction[i, 1]
                        sub_ball[i, c, 0] = ball_ax
                        sub_ball[i, c, 1] = ball_ay
                        sub_ball[i, c, 2] = (src[i, 0] + d_hi * direction[i, 0]) - ball_ax
                        sub_ball[i, c, 3] = (src[i, 1] + d_hi * direction[i, 1]) - ball_ay
                    c += 1
        n_sub[i] = c
        n_cand = 0
        for b in range(n_bots):
            if cand[i, b]:
                n_cand += 1
        collected[i] = any_valid and n_cand > 0
        n_jobs_max += n_cand * c

    # ---- jobs, minus those the skip bound shows cannot lower their pass's result
    params = np.empty((n_jobs_max, N_PARAMS))
    j_pass = np.empty(n_jobs_max, dtype=np.int64)
    j_group = np.empty(n_jobs_max, dtype=np.int64)
    j_lo = np.empty(n_jobs_max)
    j_hi = np.empty(n_jobs_max)
    j_lo_s = np.empty(n_jobs_max)
    j_hi_s = np.empty(n_jobs_max)
    j_pen = np.empty(n_jobs_max, dtype=np.bool_)
    j_gap = np.empty(n_jobs_max)
    skipped = np.full(n, inf)
    n_jobs = 0
    n_skipped = 0
    for i in range(n):
        if n_sub[i] == 0:
            continue
        sx, sy = src[i, 0], src[i, 1]
        ux, uy = direction[i, 0], direction[i, 1]
        cut = 1.0 + chip_penalty if is_chip[i] else 1.0
        kappa = max(1.0, cut / factor) if skip else 1.0
        pp = prep[i]
        for b in range(n_bots):
            if not cand[i, b]:
                continue
            row = table[b]
            known = is_ours[b] and paths[b, 0] > 0.0
            marker = is_marker[b]
            shift = pp if marker else 0.0
            add = pp - shift
            for c in range(n_sub[i]):
                lo, hi = sub_lo[i, c], sub_hi[i, c]
                r = sub_rng[i, c]
                rl, rh = ranges[i, r, 0], ranges[i, r, 1]
                gap = inf
                if skip:
                    # ball piece farther than κ·r_fast(end) from the bounding circle of the
                    # centre path (centre offset in [0, v·t]): the score stays >= the cut-off
                    ax, ay = sub_ball[i, c, 0], sub_ball[i, c, 1]
                    ex, ey = sub_ball[i, c, 2], sub_ball[i, c, 3]
                    th = hi + shift
                    if known:
                        # a known path stays within |v0| t + max|a| t² / 2 of its start per axis
                        mx, my = row[PX], row[PY]
                        path = paths[b]
                        half = math.hypot(_reach(path, 1, th), _reach(path, 1 + PATH_AXIS, th))
                    else:
                        half = 0.5 * row[SPEED] * th
                        mx = row[PX] + row[DX] * half
                        my = row[PY] + row[DY] * half
                    r_dyn = 0.0 if is_ours[b] else _fast_radius(row, th)
                    e2 = ex * ex + ey * ey
                    lam = ((mx - ax) * ex + (my - ay) * ey) / (e2 if e2 > 0 else 1.0)
                    lam = min(max(lam, 0.0), 1.0)
                    qx, qy = mx - ax - lam * ex, my - ay - lam * ey
                    gap = math.sqrt(qx * qx + qy * qy) - half
                    if gap >= kappa * (radius + r_dyn):
                        # a skipped part where both circles coincide (own robots; normal
                        # opponents during our preparation) still scores exactly 1
                        if is_ours[b] or (not marker and max(lo, rl + tol) < pp):
                            skipped[i] = 1.0
                        n_skipped += 1
                        continue
                tl = tol + rel_tol * abs(rl)
                tr = tol + rel_tol * abs(rh)
                sc_lo = max(lo, rl + tl)
                sc_hi = min(hi, rh - tr)
                if rh - rl <= tl + tr:  # shorter than both tolerances: its middle only
                    mid = min(max(0.5 * (rl + rh), lo), hi)
                    sc_lo = sc_hi = mid
                # a piece entirely inside a tolerance band has no scored part (sc_hi < sc_lo):
                # only its penetration counts (the grid then spans the piece itself)
                pen_only = sc_hi < sc_lo
                q = params[n_jobs]
                q[:N_BOT_COLS] = row
                q[WX] = row[PX] - sx
                q[WY] = row[PY] - sy
                q[UX] = ux
                q[UY] = uy
                q[SHIFT] = shift
                q[RFA] = row[R_FAST] + add
                q[RSA] = row[R_SLOW] + add
                seg = sub_seg[i, c]
                q[TK] = t0[i, seg]
                q[SK] = s0[i, seg]
                q[VK] = v0[i, seg]
                q[HK] = 0.5 * acc[i, seg]
                q[PATH] = b + 1.0 if known else 0.0
                j_pass[n_jobs] = i
                j_group[n_jobs] = b * n_rng + r
                j_lo[n_jobs], j_hi[n_jobs] = lo, hi
                j_lo_s[n_jobs], j_hi_s[n_jobs] = sc_lo, sc_hi
                j_pen[n_jobs] = pen_only
                j_gap[n_jobs] = gap
                n_jobs += 1

    g = grid.shape[0]
    n_t = g + 3
    keep = np.ones(n_jobs, dtype=np.bool_)
    counts = np.zeros(4, dtype=np.int64)
    counts[0] = n_jobs
    counts[1] = n_skipped
    # ---- prune: drop jobs whose lower bound exceeds a score their pass already reaches (its
    # score at any job's start point, a grid time of that job); changes no result
    if skip and n_jobs >= prune_min_jobs:
        upper = np.full(n, inf)
        lower = np.empty(n_jobs)
        num = np.empty(n_jobs)
        for e in range(n_jobs):
            q = params[e]
            ts = _start_time(q, j_lo[e], j_hi[e])
            if q[PATH] > 0.0:
                s = evaluate_path(q, ts, radius, paths)[0]
                ev = evaluate_path(q, j_hi[e], radius, paths)
            else:
                s = evaluate(q, ts, factor, radius, al, slow_vel, brk)[0]
                ev = evaluate(q, j_hi[e], factor, radius, al, slow_vel, brk)
            if ts >= j_lo_s[e] and ts <= j_hi_s[e] and s < upper[j_pass[e]]:
                upper[j_pass[e]] = s
            r_slow = ev[4]
            r_fast = ev[5] + r_slow
            # (1e-9: rounding of the centre-path bound)
            num[e] = j_gap[e] - radius - r_slow - 1e-9
            low = factor * num[e] / r_fast if r_fast > 1e-12 else 1.0
            lower[e] = min(low, 1.0)
        for e in range(n_jobs):
            if num[e] > 0 and lower[e] > upper[j_pass[e]]:
                keep[e] = False
                counts[2] += 1

    # ---- grid: g times over the scored part, both true ends and the start point, and the
    # bounds between grid times (linearised relative motion minus a curvature term)
    accel = conf[C_ACCEL_BOUND]
    times = np.empty((n_jobs, n_t))
    lam_g = np.empty((n_jobs, n_t - 2))
    best = np.full(n_jobs, inf)
    grid_best = np.full(n_jobs, inf)
    i_s = np.zeros(n_jobs, dtype=np.int64)
    i_b = np.zeros(n_jobs, dtype=np.int64)
    i_sb = np.zeros(n_jobs, dtype=np.int64)
    bound_min = np.full(n_jobs, inf)
    sbound_min = np.full(n_jobs, inf)
    sc = np.empty(n_t)
    pen = np.empty(n_t)
    gx = np.empty(n_t)
    gy = np.empty(n_t)
    grs = np.empty(n_t)
    gsp = np.empty(n_t)
    bound = np.empty(n_t - 2)
    sbound = np.empty(n_t - 2)
    for e in range(n_jobs):
        if not keep[e]:
            continue
        q = params[e]
        lo, hi, lo_s, hi_s = j_lo[e], j_hi[e], j_lo_s[e], j_hi_s[e]
        pen_only = j_pen[e]
        # The grid spans the scored part; a piece without one spans the piece itself and its
        # scores do not count. (Fix: the former code gridded such a piece from lo back to
        # lo - 1 s and counted the scores there: the ball of this piece's segment extrapolated
        # to before the piece, e.g. on the ground under a chip's flight, at times down to < 0.)
        g_lo, g_hi = lo_s, hi_s
        if pen_only:
            g_lo, g_hi = lo, hi
        tt = times[e]
        tt[0] = lo
        for x in range(g):
            tt[1 + x] = (g_hi - g_lo) * grid[x] + g_lo
        tt[g + 1] = hi
        tt[g + 2] = _start_time(q, lo, hi)
        if q[PATH] > 0.0:
            for x in range(n_t):
                sc[x], pen[x], gx[x], gy[x], grs[x], gsp[x] = evaluate_path(q, tt[x], radius, paths)
        else:
            for x in range(n_t):
                sc[x], pen[x], gx[x], gy[x], grs[x], gsp[x] = evaluate(
                    q, tt[x], factor, radius, al, slow_vel, brk
                )
        sc[0] = inf
        sc[g + 1] = inf
        if pen_only:
            for x in range(1, g + 1):
                sc[x] = inf
        if not (tt[g + 2] >= lo_s and tt[g + 2] <= hi_s):
            sc[g + 2] = inf
        i_s[e] = _argmin(sc, 0, n_t)
        b_e = _min(sc, 0, n_t)
        grid_best[e] = b_e
        if _min(pen, 0, n_t) <= 0:
            b_e = min(b_e, 0.0)
        best[e] = b_e
        for x in range(n_t - 2):
            ax, ay, bx, by = gx[x], gy[x], gx[x + 1], gy[x + 1]
            ex, ey = bx - ax, by - ay
            e2 = ex * ex + ey * ey
            lam = min(max(-(ax * ex + ay * ey) / (e2 if e2 > 0 else 1.0), 0.0), 1.0)
            qx, qy = ax + lam * ex, ay + lam * ey
            lam_g[e, x] = lam
            h = tt[x + 1] - tt[x]
            bd = (
                math.sqrt(qx * qx + qy * qy)
                - max(grs[x], grs[x + 1])
                - radius
                - 0.125 * accel * h * h
            )
            bound[x] = bd
            if bd < 0:
                sbound[x] = bd
            else:
                span_max = max(gsp[x], gsp[x + 1])
                sbound[x] = factor * bd / max(span_max, 1e-12) if span_max > 1e-12 else 1.0
        i_b[e] = _argmin(bound, 0, n_t - 2)
        i_sb[e] = _argmin(sbound, 0, n_t - 2)
        bound_min[e] = _min(bound, 0, n_t - 2)
        # (no score to bound without a scored part)
        sbound_min[e] = inf if pen_only else _min(sbound, 0, n_t - 2)

    # ---- which jobs to refine: near their pass's best, or where a bound lets the score dip
    # below it, or the penetration bound reaches 0
    intercepted = np.zeros(n, dtype=np.bool_)
    pass_best = np.full(n, inf)
    for e in range(n_jobs):
        if keep[e]:
            if best[e] <= 0:
                intercepted[j_pass[e]] = True
            if best[e] < pass_best[j_pass[e]] or best[e] != best[e]:
                pass_best[j_pass[e]] = best[e]
    n_pts = offsets.shape[0]
    shrink = 2.0 / (n_pts - 1) if n_pts > 2 else 0.5
    tr = np.empty(3 * n_pts)
    for e in range(n_jobs):
        if not keep[e] or refine_steps == 0:
            continue
        i = j_pass[e]
        if intercepted[i]:
            continue
        if j_pen[e]:
            need = False  # no score to refine: only its penetration bound can call for it
        elif combination == SMALLEST:
            cut = min(pass_best[i], 1.0 + chip_penalty)
            need = best[e] <= pass_best[i] + conf[C_REFINE_MARGIN] or sbound_min[e] < cut
        else:
            need = math.isfinite(best[e])
        if not (need or bound_min[e] <= 0):
            continue
        counts[3] += 1
        q = params[e]
        known_path = q[PATH] > 0.0
        lo, hi, lo_s, hi_s = j_lo[e], j_hi[e], j_lo_s[e], j_hi_s[e]
        pen_only = j_pen[e]
        ts = times[e]
        # two score brackets: around the grid minimum (half-width one grid step) and around
        # the closest approach in the interval with the smallest score bound (half-width:
        # that interval); the penetration bracket around the closest approach in the
        # interval with the smallest bound
        a1 = i_s[e]
        ia = i_sb[e]
        ta, tb = ts[ia], ts[ia + 1]
        c_s0, c_s1 = ts[a1], ta + lam_g[e, ia] * (tb - ta)
        v_s0, v_s1 = grid_best[e], inf
        h_s0, h_s1 = (hi_s - lo_s) / (g - 1), abs(tb - ta)
        ib = i_b[e]
        pa, pb = ts[ib], ts[ib + 1]
        c_p = pa + lam_g[e, ib] * (pb - pa)
        h_p = pb - pa
        v_p = inf
        sub_best = best[e]
        # (a piece without a scored part: the penetration bracket only)
        x_first = 2 * n_pts if pen_only else 0
        for step in range(refine_steps):
            if not pen_only:
                for x in range(n_pts):
                    tr[x] = min(max(h_s0 * offsets[x] + c_s0, lo_s), hi_s)
                    tr[n_pts + x] = min(max(h_s1 * offsets[x] + c_s1, lo_s), hi_s)
            if step == 0:
                tr[2 * n_pts] = c_p
                for x in range(n_pts - 1):
                    tr[2 * n_pts + 1 + x] = h_p * spread[x] + pa
                n_tr = 3 * n_pts
            else:
                for x in range(n_pts - 1):
                    tr[2 * n_pts + x] = min(max(h_p * offsets[1 + x] + c_p, lo), hi)
                n_tr = 3 * n_pts - 1
            j0, v0_new = -1, inf
            j1, v1_new = -1, inf
            jp, vp_new = -1, inf
            step_min = inf
            for x in range(x_first, n_tr):
                if known_path:
                    s, pn = evaluate_path(q, tr[x], radius, paths)[:2]
                else:
                    s, pn = evaluate(q, tr[x], factor, radius, al, slow_vel, brk)[:2]
                if not (tr[x] >= lo_s and tr[x] <= hi_s):
                    s = inf
                if s < step_min or s != s:
                    step_min = s
                if x < n_pts:
                    if j0 < 0 or s < v0_new or (s != s and v0_new == v0_new):
                        j0, v0_new = x, s
                elif x < 2 * n_pts:
                    if j1 < 0 or s < v1_new or (s != s and v1_new == v1_new):
                        j1, v1_new = x, s
                elif jp < 0 or pn < vp_new or (pn != pn and vp_new == vp_new):
                    jp, vp_new = x, pn
            sub_best = min(sub_best, step_min) if step_min == step_min else step_min
            # move each bracket to its best point and shrink it
            if v0_new < v_s0:
                c_s0, v_s0 = tr[j0], v0_new
            if v1_new < v_s1:
                c_s1, v_s1 = tr[j1], v1_new
            if vp_new < v_p:
                c_p, v_p = tr[jp], vp_new
            h_s0 *= shrink
            h_s1 *= shrink
            h_p *= 0.5 if step == 0 else shrink
        if v_p <= 0:
            sub_best = min(sub_best, 0.0)
        best[e] = sub_best

    # ---- combination per pass
    out = np.full(n, inf)
    if combination == SMALLEST:
        for e in range(n_jobs):
            if keep[e] and best[e] < out[j_pass[e]]:
                out[j_pass[e]] = best[e]
    else:
        per_group = np.full((n, n_bots * n_rng), inf)
        has = np.zeros((n, n_bots * n_rng), dtype=np.bool_)
        for e in range(n_jobs):
            if keep[e]:
                i, grp = j_pass[e], j_group[e]
                has[i, grp] = True
                if best[e] < per_group[i, grp]:
                    per_group[i, grp] = best[e]
        for i in range(n):
            hit = False
            inv = 0.0
            prod = 1.0
            seen = False
            for grp in range(n_bots * n_rng):
                if not has[i, grp]:
                    continue
                seen = True
                v = per_group[i, grp]
                if v <= 0:
                    hit = True
                inv += 1.0 / (v if v > 0 else 1.0)
                prod *= 1.0 - v
            if not seen:
                continue
            if hit:
                out[i] = 0.0
            elif combination == RECIPROCAL_SUM:
                out[i] = 1.0 / inv if inv > 0 else inf
            else:
                out[i] = 1.0 - prod
    result = np.empty(n)
    for i in range(n):
        raw = min(skipped[i], out[i])
        raw = raw - (chip_penalty if is_chip[i] else 0.0)
        result[i] = min(max(raw if collected[i] else 1.0, 0.0), 1.0)
    return result, counts
