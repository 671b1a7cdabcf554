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

from heuristics._core.flat import DIST_TOL, segment_time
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


# ---- the chip of a given launch (position, velocity): ChipBallTrajectory --------------------

# columns of a hop row (:func:`hop_rows`): launch time, flight time, touchdown time (inf on
# padding), launch xy, xy velocity, vertical launch speed, xy speed, distance from the launch
# of the current hop at the hop's start and end (inf on padding), real hop (1.0) or padding
H_T0, H_FLY, H_LAND, H_X, H_Y, H_VX, H_VY, H_VZ, H_SPEED, H_D0, H_D1, H_REAL = range(12)
HOP_COLS = 12
# columns of a rolling row: start time, position, speed, direction, duration, rest time,
# length, rest position, distance from the launch of the current hop at its start, real hops
R_T0, R_X, R_Y, R_SPEED, R_UX, R_UY, R_DUR, R_REST, R_LEN, R_PX, R_PY, R_D0, R_COUNT = range(13)
ROLL_COLS = 13


@njit
def hop_count(vz: float, prm: FloatArray) -> int:
    """Number of real hops (higher than ``min_hop_height``) of a hop launched with vertical
    speed ``vz`` [m/s]; ``prm``: gravity, min_hop_height, and the dampings (see
    :func:`hop_rows`)."""
    g, min_hop, damp_z = prm[0], prm[1], prm[4]
    n = 0
    while vz * vz / (2.0 * g) > min_hop:
        n += 1
        vz = vz * damp_z
    return n


@njit
def hop_rows(
    kx: float,
    ky: float,
    vx: float,
    vy: float,
    vz: float,
    t_in_air: float,
    spinning: bool,
    prm: FloatArray,
    a_r: float,
    hops: FloatArray,
    roll: FloatArray,
) -> None:
    """The hops (spec §3.2) of a chip launched at ``(kx, ky)`` [m] with ``(vx, vy, vz)``
    [m/s] ``t_in_air`` [s] before t = 0, into ``hops`` (k, HOP_COLS) (the real ones first,
    then padding) and its rolling phase into ``roll`` (ROLL_COLS,).

    ``prm``: gravity [m/s²], min_hop_height [m], xy damping of the first touchdown (only a
    ball without spin: ``spinning`` False), of every other one, z damping; ``a_r`` acc_roll
    [m/s², negative]. Each touchdown multiplies the xy velocity and ``vz`` by the dampings;
    hops lower than min_hop_height are not modelled (the ball rolls from the last real
    touchdown on)."""
    g, min_hop = prm[0], prm[1]
    px, py = kx, ky
    t_now = -t_in_air
    active = True
    n_real = 0
    cum = 0.0
    for j in range(hops.shape[0]):
        real = active and vz * vz / (2.0 * g) > min_hop
        t_fly = 2.0 * vz / g if real else 0.0
        row = hops[j]
        row[H_T0], row[H_FLY], row[H_X], row[H_Y] = t_now, t_fly, px, py
        row[H_VX], row[H_VY], row[H_VZ] = vx, vy, vz if real else 0.0
        speed = math.sqrt(vx * vx + vy * vy)
        part = speed * t_fly
        cum = cum + part
        row[H_SPEED], row[H_D0] = speed, cum - part
        row[H_LAND] = t_now + t_fly if real else math.inf
        row[H_D1] = cum if real else math.inf
        row[H_REAL] = 1.0 if real else 0.0
        px = px + vx * t_fly
        py = py + vy * t_fly
        t_now = t_now + t_fly
        if real:
            n_real += 1
            damp = prm[2] if (n_real == 1 and not spinning) else prm[3]
            vx, vy = vx * damp, vy * damp
            vz = vz * prm[4]
        active = real
    speed = math.sqrt(vx * vx + vy * vy)
    ux, uy = (vx / speed, vy / speed) if speed > 0 else (0.0, 0.0)
    length = speed * speed / (-2.0 * a_r)
    roll[R_T0], roll[R_X], roll[R_Y], roll[R_SPEED], roll[R_UX], roll[R_UY] = (
        t_now, px, py, speed, ux, uy,
    )  # fmt: skip
    roll[R_DUR] = speed / -a_r
    roll[R_REST] = t_now + roll[R_DUR]
    roll[R_LEN] = length
    roll[R_PX], roll[R_PY] = px + ux * length, py + uy * length
    roll[R_D0] = cum
    roll[R_COUNT] = n_real


@njit
def locate(hops: FloatArray, roll: FloatArray, t: float) -> tuple[bool, int]:
    """(in a hop at ``t`` [s]?, the hop's index, clipped to the table) of a chip's rows."""
    k = hops.shape[0]
    if k == 0:
        return False, 0
    idx = 0
    for j in range(k):
        if hops[j, H_LAND] <= t:
            idx += 1
    return idx < roll[R_COUNT], min(idx, k - 1)


@njit
def _clip(x: float, lo: float, hi: float) -> float:
    return min(max(x, lo), hi)


@njit
def model_state(
    hops: FloatArray, roll: FloatArray, t: float, g: float, a_r: float, velocity: bool
) -> tuple[float, float, float]:
    """Position [m] (or, with ``velocity``, velocity [m/s]) at ``t >= 0`` [s] of a chip's
    rows (:func:`hop_rows`): ballistic in a hop, rolling with ``a_r`` after the last one."""
    in_hop, j = locate(hops, roll, t)
    if in_hop:
        row = hops[j]
        tau = _clip(t - row[H_T0], 0.0, row[H_FLY])
        if velocity:
            return row[H_VX], row[H_VY], row[H_VZ] - g * tau
        z = row[H_VZ] * tau - 0.5 * g * tau * tau
        return row[H_X] + row[H_VX] * tau, row[H_Y] + row[H_VY] * tau, max(z, 0.0)
    tau_r = _clip(t - roll[R_T0], 0.0, roll[R_DUR])
    if velocity:
        speed = 0.0 if t - roll[R_T0] >= roll[R_DUR] else roll[R_SPEED] + a_r * tau_r
        return roll[R_UX] * speed, roll[R_UY] * speed, 0.0
    along = roll[R_SPEED] * tau_r + 0.5 * a_r * tau_r * tau_r
    return roll[R_X] + roll[R_UX] * along, roll[R_Y] + roll[R_UY] * along, 0.0


@njit
def time_by_dist(hops: FloatArray, roll: FloatArray, dk: float, a_r: float) -> float:
    """Time [s] at which a chip is ``dk`` [m] (xy) from the launch of its current hop; inf
    beyond its rest distance (+ :data:`heuristics._core.flat.DIST_TOL`)."""
    k = hops.shape[0]
    idx = 0
    for j in range(k):
        if hops[j, H_D1] <= dk:
            idx += 1
    if k > 0 and idx < roll[R_COUNT]:
        row = hops[min(idx, k - 1)]
        speed = row[H_SPEED]
        along = dk - row[H_D0]
        result: float = row[H_T0] + (along / speed if speed > 0 else 0.0)
        return result
    if dk <= roll[R_D0] + roll[R_LEN] + DIST_TOL:
        rolled = _clip(dk - roll[R_D0], 0.0, roll[R_LEN])
        t_roll: float = roll[R_T0] + segment_time(rolled, roll[R_SPEED], a_r)
        return t_roll
    return math.inf


@njit
def time_by_vel(hops: FloatArray, roll: FloatArray, v: float, a_r: float) -> float:
    """Time [s] at which a chip's xy speed has dropped to ``v`` [m/s] (spec §3.3): the launch
    of the first real hop slower than ``v``, else in the rolling phase; not before 0."""
    for j in range(hops.shape[0]):
        if hops[j, H_REAL] > 0.0 and hops[j, H_SPEED] < v:
            launch: float = max(hops[j, H_T0], 0.0)
            return launch
    speed = roll[R_SPEED]
    t = roll[R_T0] if speed < v else roll[R_T0] + (speed - v) / -a_r
    result: float = max(t, 0.0)
    return result
