"""Compiled kernel of the pass tracker's position score (:mod:`heuristics.tracking`).

Every frame after a kick the tracker compares the observed ball with each candidate plan's
predicted ball (flat or chip model of :mod:`heuristics.ball`). As numpy this is one batched
``pos_at`` per kick type per frame, some forty tiny array calls for a chip; the kernel evaluates
the same closed forms per plan and sample: for a flat plan the slide-then-roll polynomial of
``FlatBallTrajectory.pos_at``, for a chip the hop-table lookup of
``ChipBallTrajectory._model_pos`` (hop index = number of touchdowns at or before the age, the
hop's straight xy flight, else the rolling phase). Same IEEE operations in the same order (no
fastmath), so the ratios equal the numpy formulation bit for bit;
``tests/heuristics/test_tracking_kernels.py`` checks that on random plans and ages.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._jit import njit

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]

N_FLAT_COLUMNS = 12
"""Columns of the flat table: p0 (2), v0 (2), a_slide (2), t_switch, t_rest, v_switch (2),
a_roll (2)."""
N_ROLL_COLUMNS = 7
"""Columns of the chip rolling table: roll start xy (2), roll direction (2), roll speed, roll
start time, roll duration."""


@njit
def position_ratio_kernel(
    chip: IntArray,
    flat: FloatArray,
    hop_t_land: FloatArray,
    hop_t_launch: FloatArray,
    hop_t_fly: FloatArray,
    hop_pos: FloatArray,
    hop_vel: FloatArray,
    hop_count: IntArray,
    roll: FloatArray,
    init_pos: FloatArray,
    obs: FloatArray,
    params: FloatArray,
    out: FloatArray,
    col0: int,
) -> None:
    """``out[i, col0 + j]``: plan ``i``'s prediction error at sample ``j`` over the tolerance.

    Plans (P rows): ``chip`` (P,) 1 for a chip, 0 for a flat kick; ``flat`` (P, 12) the flat
    model (see ``N_FLAT_COLUMNS``; unused on chip rows); the chip model padded to H hops:
    ``hop_t_land`` (P, H) touchdown times (+inf on padding), ``hop_t_launch``, ``hop_t_fly``
    (P, H), ``hop_pos``, ``hop_vel`` (P, H, 2) launch xy and xy velocity, ``hop_count`` (P,),
    ``roll`` (P, 7) the rolling phase (see ``N_ROLL_COLUMNS``), ``init_pos`` (P, 2) the xy
    reported before the kick. ``obs`` (k, 3): sample time [s], ball x, y [m]. ``params``: kick
    time [s], kick x, y [m], position tolerance [m], tolerance per metre travelled, the chip
    model's acc_roll [m/s²]. ``out`` (P, >= col0 + k) is written in place.
    """
    n_plans = chip.shape[0]
    n_hops = hop_t_land.shape[1]
    kick_time, kick_x, kick_y = params[0], params[1], params[2]
    tol0, tol_per_m, acc_roll = params[3], params[4], params[5]
    for j in range(obs.shape[0]):
        t = obs[j, 0] - kick_time
        ox, oy = obs[j, 1], obs[j, 2]
        dx, dy = ox - kick_x, oy - kick_y
        tol = tol0 + tol_per_m * math.sqrt(dx * dx + dy * dy)
        for i in range(n_plans):
            if chip[i] == 0:
                t_switch, t_rest = flat[i, 6], flat[i, 7]
                s = min(max(t, 0.0), t_switch)
                tau = min(max(t, t_switch), t_rest) - t_switch
                px = (
                    flat[i, 0]
                    + s * (flat[i, 2] + 0.5 * flat[i, 4] * s)
                    + tau * (flat[i, 8] + 0.5 * flat[i, 10] * tau)
                )
                py = (
                    flat[i, 1]
                    + s * (flat[i, 3] + 0.5 * flat[i, 5] * s)
                    + tau * (flat[i, 9] + 0.5 * flat[i, 11] * tau)
                )
            elif t < 0:
                px, py = init_pos[i, 0], init_pos[i, 1]
            else:
                idx = 0
                for h in range(n_hops):
                    if hop_t_land[i, h] <= t:
                        idx += 1
                if idx < hop_count[i]:
                    tau = min(max(t - hop_t_launch[i, idx], 0.0), hop_t_fly[i, idx])
                    px = hop_pos[i, idx, 0] + hop_vel[i, idx, 0] * tau
                    py = hop_pos[i, idx, 1] + hop_vel[i, idx, 1] * tau
                else:
                    tau_r = min(max(t - roll[i, 5], 0.0), roll[i, 6])
                    along = roll[i, 4] * tau_r + 0.5 * acc_roll * tau_r * tau_r
                    px = roll[i, 0] + roll[i, 2] * along
                    py = roll[i, 1] + roll[i, 3] * along
            ex, ey = px - ox, py - oy
            out[i, col0 + j] = math.sqrt(ex * ex + ey * ey) / tol
