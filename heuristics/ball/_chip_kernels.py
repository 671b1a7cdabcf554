"""Compiled kernels of :class:`heuristics.ball.ChipBallTrajectory`: loops over a batch of
chips and query values calling the chip functions of :mod:`heuristics._core.chip`.

A batch is a hop table (n, k, ``chip.HOP_COLS``) and a rolling table (n, ``chip.ROLL_COLS``);
a query is a flat array of values with ``idx``, the chip each value belongs to.
"""

from __future__ import annotations

import numpy as np

from heuristics._core import chip
from heuristics._jit import njit
from heuristics._types import BoolArray, FloatArray, IntArray


@njit
def build(
    kick_pos: FloatArray,
    kick_vel: FloatArray,
    t_in_air: FloatArray,
    spinning: BoolArray,
    prm: FloatArray,
    a_r: float,
) -> tuple[FloatArray, FloatArray]:
    """Hop table (n, k, HOP_COLS) (``k`` the most real hops of any chip) and rolling table
    (n, ROLL_COLS) of the chips ``kick_pos`` (n, 2) [m], ``kick_vel`` (n, 3) [m/s],
    ``t_in_air`` (n,) [s], ``spinning`` (n,); ``prm`` and ``a_r`` as
    :func:`heuristics._core.chip.hop_rows`."""
    n = kick_pos.shape[0]
    k = 0
    for i in range(n):
        k = max(k, chip.hop_count(kick_vel[i, 2], prm))
    hops = np.empty((n, k, chip.HOP_COLS))
    roll = np.empty((n, chip.ROLL_COLS))
    for i in range(n):
        chip.hop_rows(
            kick_pos[i, 0], kick_pos[i, 1], kick_vel[i, 0], kick_vel[i, 1], kick_vel[i, 2],
            t_in_air[i], spinning[i], prm, a_r, hops[i], roll[i],
        )  # fmt: skip
    return hops, roll


@njit
def states(
    hops: FloatArray,
    roll: FloatArray,
    initial: FloatArray,
    idx: IntArray,
    t: FloatArray,
    g: float,
    a_r: float,
    velocity: bool,
) -> FloatArray:
    """(m, 3) position [m] (or velocity [m/s]) of chip ``idx[j]`` at ``t[j]`` [s]; for
    ``t < 0`` the chip's ``initial`` (n, 3) state."""
    m = t.shape[0]
    out = np.empty((m, 3))
    for j in range(m):
        i = idx[j]
        if t[j] < 0:
            out[j, 0], out[j, 1], out[j, 2] = initial[i, 0], initial[i, 1], initial[i, 2]
        else:
            x, y, z = chip.model_state(hops[i], roll[i], t[j], g, a_r, velocity)
            out[j, 0], out[j, 1], out[j, 2] = x, y, z
    return out


@njit
def locate_many(
    hops: FloatArray, roll: FloatArray, idx: IntArray, t: FloatArray
) -> tuple[BoolArray, IntArray]:
    """(m,) in a hop? and the hop index (:func:`heuristics._core.chip.locate`)."""
    m = t.shape[0]
    in_hop = np.empty(m, dtype=np.bool_)
    hop = np.empty(m, dtype=np.int64)
    for j in range(m):
        in_hop[j], hop[j] = chip.locate(hops[idx[j]], roll[idx[j]], t[j])
    return in_hop, hop


@njit
def times_by_dist(
    hops: FloatArray,
    roll: FloatArray,
    offset: FloatArray,
    idx: IntArray,
    d: FloatArray,
    a_r: float,
) -> FloatArray:
    """(m,) time [s] at which chip ``idx[j]`` is ``d[j]`` [m] from its initial position
    (``offset`` (n,): initial position's distance from the current hop's launch)."""
    out = np.empty(d.shape[0])
    for j in range(d.shape[0]):
        i = idx[j]
        out[j] = chip.time_by_dist(hops[i], roll[i], d[j] + offset[i], a_r)
    return out


@njit
def times_by_vel(
    hops: FloatArray, roll: FloatArray, idx: IntArray, v: FloatArray, a_r: float
) -> FloatArray:
    """(m,) :func:`heuristics._core.chip.time_by_vel` of chip ``idx[j]`` at ``v[j]``."""
    out = np.empty(v.shape[0])
    for j in range(v.shape[0]):
        out[j] = chip.time_by_vel(hops[idx[j]], roll[idx[j]], v[j], a_r)
    return out
