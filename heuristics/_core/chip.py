"""Chip ball model (spec §3.2) as per-unit-speed hop tables, and the chip kick-speed searches.

A chip kicked at speed ``v`` (elevation fixed) flies ``n`` hops whose times and distances
scale with ``v`` and ``v²``. The tables (built once per ball and chip angle by
``heuristics.kick_speeds._chip_tables``), each ``(max_hops + 1,)``: ``v_thr`` (kick speeds at
which one more hop appears), ``cum_t`` / ``cum_d`` (start time / distance of hop ``j`` per unit
speed and squared speed) and ``hop_v`` (horizontal speed factor during hop ``j``); after the
last hop the ball rolls with ``acc_roll`` (``a_r`` < 0).
"""

from __future__ import annotations

import math

import numpy as np

from heuristics._core.numeric import quadratic_roots, search_left, search_right
from heuristics._jit import njit
from heuristics._types import FloatArray


@njit
def travel(
    d: float,
    kick_speed: float,
    a_r: float,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
) -> tuple[float, float]:
    """Time [s] and speed [m/s] of a chip kicked at ``kick_speed`` [m/s] when it is ``d`` [m]
    along; ``(inf, 0)`` beyond its rest distance."""
    max_hops = v_thr.shape[0] - 1
    v = max(kick_speed, 1e-12)
    n_hops = min(search_left(v_thr, v), max_hops)
    hop = min(search_right(cum_d, d / (v * v)) - 1, n_hops)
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
def search(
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
    """The chip kick-speed searches (spec §6.5) in place on ``v``, ``t``, ``s`` (n,).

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
    j_max = min(search_left(v_thr, v_max) + 1, max_hops)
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
                r1, r2 = quadratic_roots(ct * h - cd, qb, di + 0.0 * qb)
                cand[j] = r1
                cand[nj + j] = r2
                rb = gi * (h - a_r * ct)
                ra = cd - h * ct + 0.5 * a_r * ct * ct
                r1, r2 = quadratic_roots(ra, rb, 0.5 * a_r * gi * gi - di + 0.0 * rb)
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
            tc, sc = travel(di, cv, a_r, v_thr, cum_t, cum_d, hop_v)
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
