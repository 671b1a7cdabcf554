"""Compiled kernels of the pass creator's kick speeds (:mod:`heuristics.passes`).

The closed-form kick-speed searches of :mod:`heuristics.passes` (straight ``minTravel``, chip
``maxEnd`` and ``minTravel``) are a few dozen numpy calls on arrays of some tens of passes each;
their dispatch is the cost. These kernels evaluate the same formulas, in the same order of
floating-point operations, one pass at a time: :func:`kick_speeds_kernel` returns what
``_create_passes_trusted`` computed per pass (kick speed, travel time, arrival speed). The tests
(``tests/heuristics/test_passes_kernels.py``) compare them with the numpy functions.

:func:`pen_area_soon_kernel` (``NotReachingOurPenAreaSoon`` of :mod:`heuristics.filters`)
lives here because it times the ball with these models: numba's disk cache does not notice a
change of a compiled callee in another module, so kernels call only kernels of their module.

``flat`` parameter vector: acc_slide, acc_roll, inertia_distribution. ``chip`` tables: the
per-unit-speed hop tables of :func:`heuristics.passes._chip_tables` (thresholds, cumulative
times, cumulative distances, hop speeds), each ``(_MAX_HOPS + 1,)``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._jit import njit

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@njit
def flat_travel_1(d: float, v0: float, flat: FloatArray) -> tuple[float, float]:
    """:func:`heuristics.passes.flat_travel` for one pass: (time [s], speed [m/s])."""
    a_s = flat[0]
    a_r = flat[1]
    inertia = flat[2]
    k_s = 1.0 / (1.0 + inertia)
    t_switch = v0 * inertia / ((1.0 + inertia) * -a_s)
    v_switch = v0 * k_s
    d_switch = 0.5 * (v0 + v_switch) * t_switch
    d_rest = d_switch + v_switch * v_switch / (-2.0 * a_r)
    if d <= 0:
        return 0.0, v0
    if d < d_switch:
        q_s = math.sqrt(max(v0 * v0 + 2.0 * a_s * d, 0.0))
        return (q_s - v0) / a_s, q_s
    if d <= d_rest:
        rem = d - d_switch
        q_r = math.sqrt(max(v_switch * v_switch + 2.0 * a_r * rem, 0.0))
        return t_switch + (q_r - v_switch) / a_r, q_r
    return math.inf, 0.0


@njit
def flat_speed_for_distance_1(d: float, ve: float, flat: FloatArray) -> float:
    """:func:`heuristics.passes.flat_speed_for_distance` for one pass [m/s]."""
    a_s = flat[0]
    a_r = flat[1]
    k_s = 1.0 / (1.0 + flat[2])
    v0 = math.sqrt(ve * ve - 2.0 * a_s * d)
    if k_s * v0 > ve:
        return math.sqrt(
            (a_s * ve * ve - 2.0 * a_r * a_s * d) / (a_s * k_s**2 - a_r * k_s**2 + a_r)
        )
    return v0


@njit
def flat_min_travel_1(d: float, desired: float, t: float, flat: FloatArray) -> float:
    """:func:`heuristics.passes._flat_min_travel` for one pass [m/s]."""
    a_s = flat[0]
    a_r = flat[1]
    inertia = flat[2]
    k_s = 1.0 / (1.0 + inertia)
    c = inertia / ((1.0 + inertia) * -a_s)
    safe_t = t if t > 0 else 1.0
    v_slide = (d - 0.5 * a_s * t * t) / safe_t
    qa = 0.5 * c * (1.0 - k_s) + 0.5 * a_r * c * c
    qb = t * (k_s - a_r * c)
    qc = 0.5 * a_r * t * t - d
    disc = qb * qb - 4.0 * qa * qc
    v_roll = (-qb + math.sqrt(max(disc, 0.0))) / (2.0 * qa)
    tau = t - c * v_roll
    if t <= c * v_slide:
        solved = v_slide
    elif disc >= 0 and tau >= 0 and tau <= k_s * v_roll / -a_r + 1e-12:
        solved = v_roll
    else:
        solved = math.inf
    t_desired, _ = flat_travel_1(d, desired, flat)
    if t_desired < t and math.isfinite(solved):
        nudged: float = min(solved * (1.0 - 1e-12), desired)
        return nudged
    return desired


@njit
def _search_left(table: FloatArray, x: float) -> int:
    """``np.searchsorted(table, x)`` (side="left") of a sorted table."""
    i = 0
    while i < table.shape[0] and table[i] < x:
        i += 1
    return i


@njit
def _search_right(table: FloatArray, x: float) -> int:
    """``np.searchsorted(table, x, side="right")`` of a sorted table."""
    i = 0
    while i < table.shape[0] and table[i] <= x:
        i += 1
    return i


@njit
def chip_travel_1(
    d: float,
    kick_speed: float,
    a_r: float,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
) -> tuple[float, float]:
    """:func:`heuristics.passes.chip_travel` for one pass: (time [s], speed [m/s])."""
    max_hops = v_thr.shape[0] - 1
    v = max(kick_speed, 1e-12)
    n_hops = min(_search_left(v_thr, v), max_hops)
    hop = min(_search_right(cum_d, d / (v * v)) - 1, n_hops)
    speed = v * hop_v[hop]
    rem = d - v * v * cum_d[hop]
    t_start = v * cum_t[hop]
    if hop == n_hops:
        q2 = speed * speed + 2.0 * a_r * rem
        if q2 >= 0.0:
            q = math.sqrt(q2)
            return t_start + (q - speed) / a_r, q
        return math.inf, math.sqrt(0.0)
    return t_start + rem / speed, speed


@njit
def _roots(a: float, b: float, c: float) -> tuple[float, float]:
    """Both roots as :func:`heuristics.passes._quadratic_roots` gives them (NaN if none)."""
    disc = b * b - 4.0 * a * c
    sq = math.sqrt(disc) if disc >= 0 else math.nan
    sign = 1.0 if b >= 0 else -1.0
    q = -0.5 * (b + sign * sq)
    if abs(a) < 1e-14:
        r1 = -c / (b if b != 0 else math.nan)
        return r1, math.nan
    r2 = c / q if q != 0 else math.nan
    return q / a, r2


@njit
def chip_search_kernel(
    distance: FloatArray,
    v: FloatArray,
    t: FloatArray,
    s: FloatArray,
    goal: FloatArray,
    a_r: float,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
    by_time: bool,
) -> None:
    """:func:`heuristics.passes._chip_search` in place on ``v``, ``t``, ``s`` (n,).

    ``by_time``: ``minTravel`` (``goal`` the minimum time), else ``maxEnd`` (``goal`` the
    largest arrival speed). The candidate hop count ``j_max`` is the batch's, as in numpy.
    """
    n = distance.shape[0]
    max_hops = v_thr.shape[0] - 1
    v_max = -math.inf
    any_need = False
    for i in range(n):
        need = t[i] < goal[i] if by_time else s[i] > goal[i]
        if need:
            any_need = True
            v_max = max(v_max, v[i])
    if not any_need:
        return
    j_max = min(_search_left(v_thr, v_max) + 1, max_hops)
    nj = j_max + 1
    n_exact = 4 * nj if by_time else 2 * nj
    n_cols = n_exact + nj + j_max
    cand = np.empty(n_cols)
    for i in range(n):
        gi = goal[i]
        need = t[i] < gi if by_time else s[i] > gi
        if not need:
            continue
        di = distance[i]
        vd = v[i]
        for j in range(nj):
            h = hop_v[j]
            ct = cum_t[j]
            cd = cum_d[j]
            if by_time:
                qb = -gi * h
                r1, r2 = _roots(ct * h - cd, qb, di + 0.0 * qb)
                cand[j] = r1
                cand[nj + j] = r2
                rb = gi * (h - a_r * ct)
                ra = cd - h * ct + 0.5 * a_r * ct * ct
                r1, r2 = _roots(ra, rb, 0.5 * a_r * gi * gi - di + 0.0 * rb)
                cand[2 * nj + j] = r1
                cand[3 * nj + j] = r2
            else:
                cand[j] = gi / h
                cand[nj + j] = math.sqrt((gi * gi - 2.0 * a_r * di) / (h * h - 2.0 * a_r * cd))
            cand[n_exact + j] = v_thr[j]
        for j in range(j_max):
            cand[n_exact + nj + j] = math.sqrt(di / cum_d[j + 1])
        tol = 1e-6 * max(1.0, gi)
        best = -math.inf
        found = False
        b_v = 0.0
        b_t = 0.0
        b_s = 0.0
        for col in range(n_cols):
            cv = cand[col] * (1.0 - 1e-10)
            if not (math.isfinite(cv) and cv > 0 and cv <= vd):
                continue
            tc, sc = chip_travel_1(di, cv, a_r, v_thr, cum_t, cum_d, hop_v)
            exact = col < n_exact
            if by_time:
                ok = math.isfinite(tc) and tc >= gi and (not exact or tc - gi <= tol)
            else:
                ok = sc <= gi and (not exact or gi - sc <= tol)
            if ok and cv > best:
                best = cv
                found = True
                b_v, b_t, b_s = cv, tc, sc
        if found:
            v[i] = b_v
            t[i] = b_t
            s[i] = b_s


@njit
def kick_speeds_kernel(
    dist: FloatArray,
    chip: BoolArray,
    min_dur: FloatArray,
    flat: FloatArray,
    straight_params: FloatArray,
    chip_params: FloatArray,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
    speed: FloatArray,
    duration: FloatArray,
    recv_speed: FloatArray,
) -> None:
    """Kick speed, travel time and arrival speed of every pass (n,), as
    ``_create_passes_trusted`` computes them with the default closed-form searches.

    ``straight_params``: receiving_speed_straight, straight cap. ``chip_params``: the chip's
    first-guess factor ``f·cos·sin`` of :func:`heuristics.passes.chip_speed_for_touchdown`,
    gravity, receiving_speed_chip, chip cap.
    """
    n = dist.shape[0]
    a_r = flat[1]
    ve = straight_params[0]
    cap_s = straight_params[1]
    n_chip = 0
    for i in range(n):
        if chip[i]:
            n_chip += 1
            continue
        d = dist[i]
        desired = flat_speed_for_distance_1(d, ve, flat)
        v = flat_min_travel_1(d, desired, min_dur[i], flat)
        v = min(v, cap_s)
        speed[i] = v
        duration[i], recv_speed[i] = flat_travel_1(d, v, flat)
    if n_chip == 0:
        return
    idx = np.empty(n_chip, dtype=np.int64)
    m = 0
    for i in range(n):
        if chip[i]:
            idx[m] = i
            m += 1
    factor = chip_params[0]
    g = chip_params[1]
    cap_c = chip_params[3]
    d_c = np.empty(n_chip)
    v_c = np.empty(n_chip)
    t_c = np.empty(n_chip)
    s_c = np.empty(n_chip)
    goal = np.empty(n_chip)
    t_min = np.empty(n_chip)
    for q in range(n_chip):
        d = dist[idx[q]]
        d_c[q] = d
        v = math.sqrt(d * g / 2.0 / factor)
        v_c[q] = v
        t_c[q], s_c[q] = chip_travel_1(d, v, a_r, v_thr, cum_t, cum_d, hop_v)
        goal[q] = chip_params[2]
        t_min[q] = min_dur[idx[q]]
    chip_search_kernel(d_c, v_c, t_c, s_c, goal, a_r, v_thr, cum_t, cum_d, hop_v, False)
    chip_search_kernel(d_c, v_c, t_c, s_c, t_min, a_r, v_thr, cum_t, cum_d, hop_v, True)
    for q in range(n_chip):
        i = idx[q]
        if v_c[q] > cap_c:
            v = min(v_c[q], cap_c)
            speed[i] = v
            duration[i], recv_speed[i] = chip_travel_1(d_c[q], v, a_r, v_thr, cum_t, cum_d, hop_v)
        else:
            speed[i] = v_c[q]
            duration[i] = t_c[q]
            recv_speed[i] = s_c[q]


@njit
def passes_to_targets_kernel(
    origin: FloatArray,
    targets: FloatArray,
    receivers: NDArray[np.int64],
    min_dur: FloatArray,
    prep: FloatArray,
    redirect: BoolArray,
    shooter: int,
    impact: float,
    flat: FloatArray,
    straight_params: FloatArray,
    chip_params: FloatArray,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
    creation: FloatArray,
    out_src: FloatArray,
    out_tgt: FloatArray,
    out_kv: FloatArray,
    out_s: FloatArray,
    out_i: NDArray[np.int64],
    out_b: BoolArray,
    reasons: NDArray[np.int8],
) -> int:
    """A straight and a chip pass from ``origin`` (2,) per target (k, 2), as
    ``create_passes_to_targets`` builds them (requests ordered target 0 straight, target 0
    chip, target 1 straight, ...), with the default closed-form kick speeds.

    ``receivers``, ``min_dur``, ``prep``, ``redirect`` (k,) per target; ``creation``:
    min_receiving_speed, straight_duration_slack, cos and sin of the chip angle. Writes the
    (2k,) ``reasons`` (0 accepted, else the rejection code) and, for the m accepted passes in
    order, ``out_src``, ``out_tgt`` (2k, 2), ``out_kv`` (2k, 3) the kick velocity, ``out_s``
    (5, 2k) rows kick speed, duration, receiving speed, preparation time, impact time,
    ``out_i`` (2, 2k) rows shooter, receiver and ``out_b`` (2k,) redirect. Returns m.
    """
    k = targets.shape[0]
    n = 2 * k
    dist = np.empty(n)
    chip = np.empty(n, dtype=np.bool_)
    t_min = np.empty(n)
    for i in range(n):
        j = i // 2
        dx = targets[j, 0] - origin[0]
        dy = targets[j, 1] - origin[1]
        dist[i] = math.hypot(dx, dy)
        chip[i] = i % 2 == 1
        t_min[i] = min_dur[j]
    speed = np.zeros(n)
    duration = np.zeros(n)
    recv_speed = np.zeros(n)
    kick_speeds_kernel(
        dist,
        chip,
        t_min,
        flat,
        straight_params,
        chip_params,
        v_thr,
        cum_t,
        cum_d,
        hop_v,
        speed,
        duration,
        recv_speed,
    )
    min_recv = creation[0]
    slack_straight = creation[1]
    cos_a = creation[2]
    sin_a = creation[3]
    m = 0
    for i in range(n):
        j = i // 2
        slack = 0.0 if chip[i] else slack_straight
        code = 0
        if recv_speed[i] < min_recv:
            code = 2
        if duration[i] + slack < t_min[i]:
            code = 1
        if dist[i] < 1e-6:
            code = 3
        reasons[i] = code
        if code != 0:
            continue
        dx = targets[j, 0] - origin[0]
        dy = targets[j, 1] - origin[1]
        safe = dist[i] if dist[i] > 0 else 1.0
        v = speed[i]
        horizontal = (cos_a if chip[i] else 1.0) * v
        out_src[m, 0] = origin[0]
        out_src[m, 1] = origin[1]
        out_tgt[m, 0] = targets[j, 0]
        out_tgt[m, 1] = targets[j, 1]
        out_kv[m, 0] = dx / safe * horizontal
        out_kv[m, 1] = dy / safe * horizontal
        out_kv[m, 2] = sin_a * v if chip[i] else 0.0
        out_s[0, m] = v
        out_s[1, m] = duration[i]
        out_s[2, m] = recv_speed[i]
        out_s[3, m] = prep[j]
        out_s[4, m] = impact
        out_i[0, m] = shooter
        out_i[1, m] = receivers[j]
        out_b[m] = redirect[j]
        m += 1
    return m


@njit
def pen_area_soon_kernel(
    ball: FloatArray,
    sources: FloatArray,
    targets: FloatArray,
    kick_speed: FloatArray,
    chip: BoolArray,
    segments: FloatArray,
    reach: float,
    min_duration: float,
    flat: FloatArray,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
    out: BoolArray,
) -> None:
    """``NotReachingOurPenAreaSoon`` (spec §8.3) per pass into ``out`` (n,).

    The half-line from ``ball`` (2,) through each target (cut at ``reach`` m) is intersected
    with the ``segments`` (3, 2, 2) of our penalty area; a pass fails when the ball, kicked
    from its source at its speed, reaches a crossing in less than ``min_duration``. ``chip``
    (n,) passes are timed with the chip model (the hop tables ``v_thr``, ``cum_t``, ``cum_d``,
    ``hop_v`` of :func:`heuristics.passes._chip_tables`), the others with the flat model
    (``flat``: acc_slide, acc_roll, inertia).
    """
    bx = ball[0]
    by = ball[1]
    for i in range(targets.shape[0]):
        out[i] = True
        dx = targets[i, 0] - bx
        dy = targets[i, 1] - by
        norm = math.hypot(dx, dy)
        if not norm > 1e-9:
            continue
        fx = bx + dx / norm * reach
        fy = by + dy / norm * reach
        d0 = fx - bx
        d1 = fy - by
        for e in range(segments.shape[0]):
            q0x = segments[e, 0, 0]
            q0y = segments[e, 0, 1]
            e0 = segments[e, 1, 0] - q0x
            e1 = segments[e, 1, 1] - q0y
            w0 = q0x - bx
            w1 = q0y - by
            den = d0 * e1 - d1 * e0
            if abs(den) < 1e-12:
                continue
            s = (w0 * e1 - w1 * e0) / den
            u = (w0 * d1 - w1 * d0) / den
            if not (s >= 0 and s <= 1 and u >= 0 and u <= 1):
                continue
            cx = bx + s * (fx - bx)
            cy = by + s * (fy - by)
            dist = math.hypot(cx - sources[i, 0], cy - sources[i, 1])
            if chip[i]:
                t, _ = chip_travel_1(dist, kick_speed[i], flat[1], v_thr, cum_t, cum_d, hop_v)
            else:
                t, _ = flat_travel_1(dist, kick_speed[i], flat)
            if t < min_duration:
                out[i] = False
