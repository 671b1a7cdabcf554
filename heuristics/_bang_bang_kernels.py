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

from heuristics._core.bang_bang import (
    PATH_AXIS,
    adapt_speed,
    axis_acceleration,
    axis_position,
    axis_velocity,
    bisect_one,
    nan_max,
    parts_1d,
)
from heuristics._jit import njit
from heuristics._types import FloatArray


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
        alpha, tx, ty = bisect_one(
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
        total_out[j] = nan_max(tx, ty)
    return alpha_out, total_out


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
        vx, vy = adapt_speed(v0[j, 0], v0[j, 1], v_max)
        alpha = bisect_one(
            s0[j, 0], s0[j, 1], s1[j, 0], s1[j, 1], vx, vy, v_max, a_max, False,
            increments, accuracy, share_table,
        )[0]  # fmt: skip
        share = (math.cos(alpha), math.sin(alpha))
        vel = (vx, vy)
        for ax in range(2):
            s_end, n_parts = parts_1d(
                s0[j, ax], s1[j, ax], vel[ax], v_max * share[ax], a_max * share[ax], out
            )
            parts[:, ax, j, :] = out
            ends[0, ax, j] = s_end
            ends[1, ax, j] = n_parts
        total[j] = nan_max(parts[0, 0, j, 2], parts[0, 1, j, 2])
    return parts, ends, total


@njit
def flat_paths(parts: FloatArray, ends: FloatArray) -> FloatArray:
    """(k, 2·PATH_AXIS) rows of :func:`sync_paths`' ``parts`` (4, 2, k, 3) and ``ends``
    (2, 2, k): per axis the part end times, accelerations, start velocities, start positions
    and the final position (the layout :func:`heuristics._core.bang_bang.axis_position`
    reads)."""
    k = parts.shape[2]
    rows = np.empty((k, 2 * PATH_AXIS))
    for j in range(k):
        for ax in range(2):
            o = ax * PATH_AXIS
            for c in range(4):
                for q in range(3):
                    rows[j, o + 3 * c + q] = parts[c, ax, j, q]
            rows[j, o + 12] = ends[0, ax, j]
    return rows


@njit
def positions(rows: FloatArray, t: FloatArray) -> FloatArray:
    """(2, k, m) x and y [m] of the trajectories ``rows`` (k, 2·PATH_AXIS) (see
    :func:`flat_paths`) at ``t`` (k, m) [s] (``bang_bang._evaluate`` order 0; ``t`` clamped at
    0, at rest after the last part)."""
    k, m = t.shape
    result = np.empty((2, k, m))
    for ax in range(2):
        for j in range(k):
            for x in range(m):
                result[ax, j, x] = axis_position(rows[j], ax * PATH_AXIS, t[j, x])
    return result


@njit
def generate_1d(
    s0: FloatArray,
    s1: FloatArray,
    v0: FloatArray,
    v_max: FloatArray,
    a_max: FloatArray,
    parts: FloatArray,
    s_end: FloatArray,
    n_parts: NDArray[np.int64],
) -> None:
    """:func:`heuristics._core.bang_bang.parts_1d` of ``n`` problems (all (n,)): ``parts``
    (4, n, 3) part end times, accelerations, start velocities, start positions; ``s_end``,
    ``n_parts`` (n,)."""
    out = np.empty((4, 3))
    for j in range(s0.shape[0]):
        s_end[j], n_parts[j] = parts_1d(s0[j], s1[j], v0[j], v_max[j], a_max[j], out)
        parts[:, j, :] = out


@njit
def evaluate_axes(rows: FloatArray, t: FloatArray, order: int) -> FloatArray:
    """Position [m] (``order`` 0), velocity [m/s] (1) or acceleration [m/s²] (2) of ``n``
    1-D trajectories ``rows`` (n, PATH_AXIS) (the layout of :func:`flat_paths`) at ``t`` (n,)
    [s]: :func:`heuristics._core.bang_bang.axis_position` and its siblings per element."""
    n = t.shape[0]
    out = np.empty(n)
    for j in range(n):
        if order == 0:
            out[j] = axis_position(rows[j], 0, t[j])
        elif order == 1:
            out[j] = axis_velocity(rows[j], 0, t[j])
        else:
            out[j] = axis_acceleration(rows[j], 0, t[j])
    return out
