"""Compiled steps of the constant-velocity Kalman filters of :mod:`ssl_env.league.filter`.

They live in a ``_*kernels.py`` file so that the package's kernel cache (:mod:`heuristics._jit`)
sees edits of them.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._jit import njit

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]


def _wrap(x: float) -> float:
    """:func:`wrap_angle` for one float, for the kernels."""
    return (x + math.pi) % (2 * math.pi) - math.pi


_wrap_jit = njit(_wrap)


@njit
def update(
    pos: FloatArray,
    vel: FloatArray,
    cov: FloatArray,
    time: FloatArray,
    alive: BoolArray,
    slots: IntArray,
    t: float,
    z: FloatArray,
    r2: float,
    q2: float,
    v2: float,
    gate: float,
    angular: bool,
) -> int:
    """The predict and update step of the module docstring for each slot, in place."""
    dim = pos.shape[1]
    restarted = 0
    innovation = np.empty(dim)
    for j in range(slots.shape[0]):
        i = slots[j]
        fresh = not alive[i]
        dt = 0.0 if fresh else t - time[i]
        if dt < 0.0:
            continue  # late measurement
        a, b, c = cov[i, 0], cov[i, 1], cov[i, 2]
        dt2 = dt * dt
        qdt2 = q2 * dt2
        a = a + dt * (2.0 * b + dt * c) + qdt2 * dt2 / 4.0
        b = b + dt * (c + qdt2 / 2.0)
        c = c + qdt2
        far = False
        for d in range(dim):
            e = z[j, d] - (pos[i, d] + vel[i, d] * dt)
            if angular:
                e = _wrap_jit(e)
            innovation[d] = e
            if abs(e) > gate:
                far = True
        if fresh or far:
            for d in range(dim):
                pos[i, d] = z[j, d]
                vel[i, d] = 0.0
            cov[i, 0], cov[i, 1], cov[i, 2] = r2, 0.0, v2
            restarted += 1
        else:
            s = a + r2
            k0, k1 = a / s, b / s
            for d in range(dim):
                p = pos[i, d] + vel[i, d] * dt + k0 * innovation[d]
                pos[i, d] = _wrap_jit(p) if angular else p
                vel[i, d] = vel[i, d] + k1 * innovation[d]
            cov[i, 0], cov[i, 1], cov[i, 2] = a * r2 / s, b * r2 / s, c - b * k1
        time[i] = t
        alive[i] = True
    return restarted


@njit
def predict(
    pos: FloatArray,
    vel: FloatArray,
    cov: FloatArray,
    time: FloatArray,
    slots: IntArray,
    t: float,
    q2: float,
    angular: bool,
    out_p: FloatArray,
    out_v: FloatArray,
    out_std: FloatArray,
) -> None:
    """Extrapolation of each slot to ``t`` into the ``out_*`` arrays."""
    dim = pos.shape[1]
    for j in range(slots.shape[0]):
        i = slots[j]
        dt = max(t - time[i], 0.0)
        for d in range(dim):
            p = pos[i, d] + vel[i, d] * dt
            out_p[j, d] = _wrap_jit(p) if angular else p
            out_v[j, d] = vel[i, d]
        a, b, c = cov[i, 0], cov[i, 1], cov[i, 2]
        dt2 = dt * dt
        out_std[j] = math.sqrt(a + 2.0 * dt * b + dt2 * c + q2 * dt2 * dt2 / 4.0)


__all__ = ["predict", "update"]
