"""Compiled kernels of :class:`heuristics.ball.FlatBallTrajectory`: loops over a batch of
balls and query values calling the flat-ball state functions of :mod:`heuristics._core.flat`.

A batch is a table of state rows (n, ``flat.STATE_COLS``); a query is a flat array of values
with ``idx``, the row each value belongs to (the trajectory class broadcasts the batch and
the query shapes into these).
"""

from __future__ import annotations

import numpy as np

from heuristics._core import flat
from heuristics._jit import njit
from heuristics._types import FloatArray, IntArray


@njit
def build(p0: FloatArray, v0: FloatArray, w0: FloatArray, prm: FloatArray) -> FloatArray:
    """State rows (n, STATE_COLS) of the balls ``p0`` [m], ``v0`` [m/s], ``w0`` [rad/s]
    (n, 2); ``prm``: radius [m], acc_slide, acc_roll [m/s²], inertia distribution."""
    n = p0.shape[0]
    table = np.empty((n, flat.STATE_COLS))
    for i in range(n):
        flat.state_row(p0[i, 0], p0[i, 1], v0[i, 0], v0[i, 1], w0[i, 0], w0[i, 1], prm, table[i])
    return table


@njit
def vectors(
    table: FloatArray, idx: IntArray, t: FloatArray, what: int, radius: float
) -> FloatArray:
    """(m, 2) position [m] (``what`` 0), velocity [m/s] (1), acceleration [m/s²] (2) or spin
    [rad/s] (3) of ball ``idx[j]`` at ``t[j]`` [s] (m,); ``radius`` [m] for the spin."""
    m = t.shape[0]
    out = np.empty((m, 2))
    for j in range(m):
        row = table[idx[j]]
        if what == 0:
            x, y = flat.state_position(row, t[j])
        elif what == 1:
            x, y = flat.state_velocity(row, t[j])
        elif what == 2:
            x, y = flat.state_acceleration(row, t[j])
        else:
            x, y = flat.state_spin(row, t[j], radius)
        out[j, 0] = x
        out[j, 1] = y
    return out


@njit
def times_by_dist(table: FloatArray, idx: IntArray, d: FloatArray, a_r: float) -> FloatArray:
    """(m,) :func:`heuristics._core.flat.state_time_by_dist` of ball ``idx[j]`` at ``d[j]``."""
    out = np.empty(d.shape[0])
    for j in range(d.shape[0]):
        out[j] = flat.state_time_by_dist(table[idx[j]], d[j], a_r)
    return out


@njit
def times_by_vel(
    table: FloatArray, idx: IntArray, v: FloatArray, a_s: float, a_r: float
) -> FloatArray:
    """(m,) :func:`heuristics._core.flat.state_time_by_vel` of ball ``idx[j]`` at ``v[j]``."""
    out = np.empty(v.shape[0])
    for j in range(v.shape[0]):
        out[j] = flat.state_time_by_vel(table[idx[j]], v[j], a_s, a_r)
    return out
