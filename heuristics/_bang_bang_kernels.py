"""Compiled kernels of :mod:`heuristics.bang_bang`: the 2-D α bisection (spec §4.2/§4.3).

One loop per problem instead of whole-array numpy steps: a frame's bisections are tens to a few
hundred problems of up to 22 steps, which cost ~1 µs of numpy dispatch per operation and round
but only tens of nanoseconds compiled. The arithmetic is the numpy version's operation for
operation (IEEE, no fast-math), so α and the total times are the same bit for bit; the tests
compare against the plain reference loop.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._jit import njit

FloatArray = NDArray[np.float64]


@njit
def _axis_time(
    s0: float, s1: float, v0: float, h: float, q: float, dist: float, vm: float, a: float
) -> float:
    """Total time of one 1-D trajectory (``_total_time_1d``'s operations; ``h = ½ v0 |v0|``,
    ``q = ½ v0²``, ``dist = s1 − s0``; mirroring by ``d = ±1`` as the numpy bisection)."""
    d = math.copysign(1.0, s1 - (s0 + h / a))
    x0 = s0 * d
    xt = s1 * d
    u0 = v0 * d
    t_up = abs(vm - u0) / a
    s_up = x0 + 0.5 * (u0 + vm) * t_up
    t_brake = vm / a
    brake_dist = 0.5 * vm * t_brake
    if s_up + brake_dist >= xt:
        r = (d * (a * dist) + q) / (a * a)
        tri_t2 = math.sqrt(r if r > 0.0 else 0.0)
        t1 = (a * tri_t2 - u0) / a
        return (t1 if t1 > 0.0 else 0.0) + tri_t2
    t2 = (xt - brake_dist - s_up) / vm
    return (t_up + (t2 if t2 > 0.0 else 0.0)) + t_brake


@njit
def _bisect_one(
    sx: float,
    sy: float,
    ex: float,
    ey: float,
    vx: float,
    vy: float,
    vm0: float,
    am0: float,
    asynchronous: bool,
    increments: FloatArray,
    accuracy: float,
    share_table: FloatArray,
) -> tuple[float, float, float]:
    """The reference bisection loop for one problem: (α [rad], Tx, Ty [s]) of its last step."""
    hx, hy = 0.5 * vx * abs(vx), 0.5 * vy * abs(vy)
    qx, qy = 0.5 * vx * vx, 0.5 * vy * vy
    dx, dy = ex - sx, ey - sy
    n_steps = increments.shape[0]
    n_table = share_table.shape[1]
    alpha = math.pi / 4
    node = 0
    tx = ty = 0.0
    for step in range(n_steps):
        if node < n_table:
            c, s = share_table[0, node], share_table[1, node]
        else:
            angle = alpha + (math.pi / 2 - alpha) * 0.5 if asynchronous else alpha
            c, s = math.cos(angle), math.sin(angle)
        tx = _axis_time(sx, ex, vx, hx, qx, dx, vm0 * c, am0 * c)
        ty = _axis_time(sy, ey, vy, hy, qy, dy, vm0 * s, am0 * s)
        if not abs(tx - ty) >= accuracy or step == n_steps - 1:
            break
        inc = increments[step]
        if tx > ty:
            alpha = alpha - inc
            node = 2 * node + 1
        else:
            alpha = alpha + inc
            node = 2 * node + 2
    return alpha, tx, ty


@njit
def _nan_max(a: float, b: float) -> float:
    """``np.maximum(a, b)`` (NaN propagates)."""
    if a != a or b != b:
        return math.nan
    return max(a, b)


@njit
def bisect_alpha(
    svs: FloatArray,
    limits: FloatArray,
    asynchronous: bool,
    increments: FloatArray,
    accuracy: float,
    share_table: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """α of the reference bisection loop and ``max(Tx, Ty)`` there, for ``m`` problems.

    ``svs`` (3, 2, m): ``s0``, ``s1`` [m], ``v0`` [m/s] (axis 1: x, y); ``limits`` (2, m):
    ``v_max`` [m/s], ``a_max`` [m/s²]; ``increments`` the loop's step sizes [rad];
    ``share_table`` (2, N) cos and sin of the (asynchronous: shifted) angle at every node of
    the first ``log2(N + 1)`` steps' tree (heap order, see ``bang_bang._alpha_tables``),
    looked up instead of evaluated. Returns (m,) α [rad] and (m,) total times [s].
    """
    m = limits.shape[1]
    alpha_out = np.empty(m)
    total_out = np.empty(m)
    for j in range(m):
        alpha, tx, ty = _bisect_one(
            svs[0, 0, j],
            svs[0, 1, j],
            svs[1, 0, j],
            svs[1, 1, j],
            svs[2, 0, j],
            svs[2, 1, j],
            limits[0, j],
            limits[1, j],
            asynchronous,
            increments,
            accuracy,
            share_table,
        )
        alpha_out[j] = alpha
        total_out[j] = _nan_max(tx, ty)
    return alpha_out, total_out


@njit
def _parts_1d(
    s0: float, s1: float, v0: float, v_max: float, a: float, out: FloatArray
) -> tuple[float, int]:
    """One 1-D trajectory (``bang_bang._generate_1d``'s operations): writes the part end
    times, accelerations, start velocities and start positions into ``out`` (4, 3); returns
    (final position, number of parts)."""
    s_stop = s0 + 0.5 * v0 * abs(v0) / a
    d = 1.0 if s_stop <= s1 else -1.0
    x0, xt, u0 = d * s0, d * s1, d * v0
    t_up = abs(v_max - u0) / a
    s_up = x0 + 0.5 * (u0 + v_max) * t_up
    t_brake = v_max / a
    if s_up + 0.5 * v_max * t_brake >= xt:
        # triangular: accelerate with +a to the peak v1, brake with -a to rest at the target
        tri_t2 = math.sqrt(max((a * (xt - x0) + 0.5 * u0 * u0) / (a * a), 0.0))
        tri_v1 = a * tri_t2
        tri_t1 = max((tri_v1 - u0) / a, 0.0)
        tri_s1 = x0 + 0.5 * (u0 + tri_v1) * tri_t1
        t1, t2 = tri_t1, tri_t1 + tri_t2
        t3 = t2
        acc = (a, -a, 0.0)
        vel = (u0, tri_v1, 0.0)
        pos = (x0, tri_s1, tri_s1 + 0.5 * tri_v1 * tri_t2)
        n_parts = 2
    else:
        # trapezoidal: reach +v_max (accelerating, or braking if above it), cruise, brake
        trap_s2 = xt - 0.5 * v_max * t_brake
        t1 = t_up
        t2 = t_up + max((trap_s2 - s_up) / v_max, 0.0)
        t3 = t2 + t_brake
        acc = (-a if u0 > v_max else a, 0.0, -a)
        vel = (u0, v_max, v_max)
        pos = (x0, s_up, trap_s2)
        n_parts = 3
    out[0, 0], out[0, 1], out[0, 2] = t1, t2, t3
    for k in range(3):
        # (+ 0.0 turns -0.0 into 0.0, as the numpy version)
        out[1, k] = d * acc[k] + 0.0
        out[2, k] = d * vel[k] + 0.0
        out[3, k] = d * pos[k] + 0.0
    return s1 + 0.0, n_parts


@njit
def sync_paths(
    s0: FloatArray,
    s1: FloatArray,
    v0: FloatArray,
    v_max: float,
    a_max: float,
    increments: FloatArray,
    accuracy: float,
    share_table: FloatArray,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Synchronous 2-D trajectories of ``k`` problems: ``s0``, ``s1``, ``v0`` (k, 2), scalar
    limits; 2-D adaptVel, α bisection and the parts at the final α.

    Returns ``parts`` (4, 2, k, 3) (part end times, accelerations, start velocities, start
    positions per axis x, y), ``ends`` (2, 2, k) (final position, number of parts) and the
    total times (k,) [s]; the same values as ``bang_bang.BangBang2DBatch`` bit for bit.
    """
    k = s0.shape[0]
    parts = np.empty((4, 2, k, 3))
    ends = np.empty((2, 2, k))
    total = np.empty(k)
    out = np.empty((4, 3))
    for j in range(k):
        vx, vy = v0[j, 0], v0[j, 1]
        speed = math.sqrt(vx * vx + vy * vy)
        if speed > v_max and speed < v_max + 0.2:  # 2-D adaptVel
            scale = v_max / speed
            vx, vy = vx * scale, vy * scale
        alpha = _bisect_one(
            s0[j, 0], s0[j, 1], s1[j, 0], s1[j, 1], vx, vy, v_max, a_max, False,
            increments, accuracy, share_table,
        )[0]  # fmt: skip
        share = (math.cos(alpha), math.sin(alpha))
        vel = (vx, vy)
        for ax in range(2):
            s_end, n_parts = _parts_1d(
                s0[j, ax], s1[j, ax], vel[ax], v_max * share[ax], a_max * share[ax], out
            )
            parts[:, ax, j, :] = out
            ends[0, ax, j] = s_end
            ends[1, ax, j] = n_parts
        total[j] = _nan_max(parts[0, 0, j, 2], parts[0, 1, j, 2])
    return parts, ends, total


@njit
def positions(parts: FloatArray, ends: FloatArray, t: FloatArray) -> FloatArray:
    """(2, k, m) x and y [m] of :func:`sync_paths`' trajectories at ``t`` (k, m) [s]
    (``bang_bang._evaluate`` order 0; ``t`` clamped at 0, at rest after the last part)."""
    k, m = t.shape
    result = np.empty((2, k, m))
    for ax in range(2):
        for j in range(k):
            te0, te1, te2 = parts[0, ax, j, 0], parts[0, ax, j, 1], parts[0, ax, j, 2]
            for x in range(m):
                tau = max(t[j, x], 0.0)
                if tau < te0:
                    q, start = 0, 0.0
                elif tau < te1:
                    q, start = 1, te0
                elif tau < te2:
                    q, start = 2, te1
                else:
                    result[ax, j, x] = ends[0, ax, j]
                    continue
                dt = tau - start
                acc = parts[1, ax, j, q]
                result[ax, j, x] = parts[3, ax, j, q] + (parts[2, ax, j, q] + 0.5 * acc * dt) * dt
    return result
