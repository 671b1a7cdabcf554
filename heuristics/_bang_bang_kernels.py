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
    ``v_max`` [m/s], ``a_max`` [m/s²];
    ``increments`` the loop's step sizes [rad]; ``share_table`` (2, N) cos and sin of the
    (asynchronous: shifted) angle at every node of the first ``log2(N + 1)`` steps' tree (heap
    order, see ``bang_bang._alpha_tables``), looked up instead of evaluated. Returns (m,) α
    [rad] and (m,) total times [s].
    """
    s0, s1, v0 = svs[0], svs[1], svs[2]
    m = limits.shape[1]
    n_steps = increments.shape[0]
    n_table = share_table.shape[1]
    alpha_out = np.empty(m)
    total_out = np.empty(m)
    for j in range(m):
        sx, sy = s0[0, j], s0[1, j]
        ex, ey = s1[0, j], s1[1, j]
        vx, vy = v0[0, j], v0[1, j]
        hx, hy = 0.5 * vx * abs(vx), 0.5 * vy * abs(vy)
        qx, qy = 0.5 * vx * vx, 0.5 * vy * vy
        dx, dy = ex - sx, ey - sy
        vm0, am0 = limits[0, j], limits[1, j]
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
        alpha_out[j] = alpha
        total_out[j] = max(tx, ty) if not (tx != tx or ty != ty) else math.nan
    return alpha_out, total_out
