"""Compiled kernel of the pass tracker's fit score (:mod:`heuristics.tracking`).

Every frame after a kick the tracker compares the observed ball with each candidate plan's
predicted ball (flat or chip model of :mod:`heuristics.ball`) and combines the mean error with
the kick-direction angle. As numpy this is one batched ``pos_at`` per kick type per frame (some
forty tiny array calls for a chip) plus a dozen array calls on a handful of plans; the kernel
does the same per plan:

* the prediction at the new samples' ages: for a flat plan the slide-then-roll polynomial of
  ``FlatBallTrajectory.pos_at``, for a chip the hop-table lookup of
  ``ChipBallTrajectory._model_pos`` (hop index = number of touchdowns at or before the age, the
  hop's straight xy flight, else the rolling phase), error over tolerance appended to ``ratio``;
* the mean of a plan's ratios with numpy's pairwise summation (:func:`pairwise_sum`, the
  algorithm of ``np.add.reduce`` along a contiguous row), so it equals ``np.mean``;
* the angle score ``relative(|normalize_angle(plan - observed direction)|, max change, 0)``
  (``np.round`` there is ``np.rint``) and ``np.minimum`` with the position score (ties give the
  second operand, NaN propagates, as numpy does).

The ball models are the core's (:mod:`heuristics._core`); the tests compare the fit scores
with the trajectory classes on random plans and ages. The plans' models travel in one table:
numba's dispatch costs about 0.3 µs per argument, as much as the arithmetic of a frame.
"""

from __future__ import annotations

import math

import numpy as np

from heuristics._core import flat
from heuristics._core.numeric import pairwise_sum
from heuristics._jit import njit
from heuristics._types import FloatArray

# Columns of the model table, one row per plan.
COL_CHIP = 0
"""1.0 for a chip, 0.0 for a flat kick."""
COL_HOP_COUNT = 1
"""Chip: number of real hops (as a float)."""
COL_DIR = 2
"""Kick direction of the plan [rad]."""
COL_FLAT = 3
"""Flat model, 12 columns: p0 (2), v0 (2), a_slide (2), t_switch, t_rest, v_switch (2),
a_roll (2)."""
COL_ROLL = 15
"""Chip rolling phase, 7 columns: start xy (2), direction (2), speed, start time, duration."""
COL_INIT = 22
"""Chip: xy reported before the kick (2 columns)."""
COL_HOPS = 24
"""Chip hop table from here, 7 columns per hop: touchdown time (+inf on padding), launch
time, flight time, launch xy (2), xy velocity (2)."""
HOP_COLUMNS = 7

# Entries of the parameter vector.
PARAM_KICK_TIME, PARAM_KICK_X, PARAM_KICK_Y = 0, 1, 2
PARAM_TOL, PARAM_TOL_PER_M, PARAM_ACC_ROLL = 3, 4, 5
PARAM_DIRECTION, PARAM_MAX_ANGLE = 6, 7
N_PARAMS = 8


@njit
def position_fit_kernel(
    model: FloatArray,
    obs: FloatArray,
    params: FloatArray,
    ratio: FloatArray,
    col0: int,
    out: FloatArray,
) -> None:
    """Score new samples and return every plan's fit.

    ``model`` (P, 24 + 7·H): the plans' ball models and directions (column layout above).
    ``obs`` (k, 3): the new samples, time [s], ball x, y [m]. ``params`` (8,): kick time [s],
    kick x, y [m], position tolerance [m], tolerance per metre travelled, the chip model's
    acc_roll [m/s²], observed kick direction [rad], maximum kick angle change [rad].
    ``ratio`` (P, >= col0 + k): columns ``col0 .. col0 + k - 1`` get the samples' error over
    tolerance (the earlier columns are the earlier samples). ``out`` (P,): the fit scores,
    ``min(angle score, 1 - relative(mean ratio, 0, 1))``.
    """
    n_plans = model.shape[0]
    n_hops = (model.shape[1] - COL_HOPS) // HOP_COLUMNS
    kick_time, kick_x, kick_y = params[PARAM_KICK_TIME], params[PARAM_KICK_X], params[PARAM_KICK_Y]
    tol0, tol_per_m = params[PARAM_TOL], params[PARAM_TOL_PER_M]
    acc_roll = params[PARAM_ACC_ROLL]
    for j in range(obs.shape[0]):
        t = obs[j, 0] - kick_time
        ox, oy = obs[j, 1], obs[j, 2]
        dx, dy = ox - kick_x, oy - kick_y
        tol = tol0 + tol_per_m * math.sqrt(dx * dx + dy * dy)
        for i in range(n_plans):
            m = model[i]
            if m[COL_CHIP] == 0.0:
                f = COL_FLAT
                t_switch, t_rest = m[f + 6], m[f + 7]
                s = min(max(t, 0.0), t_switch)
                tau = min(max(t, t_switch), t_rest) - t_switch
                px = m[f] + flat.along(m[f + 2], m[f + 4], s)
                px = px + flat.along(m[f + 8], m[f + 10], tau)
                py = m[f + 1] + flat.along(m[f + 3], m[f + 5], s)
                py = py + flat.along(m[f + 9], m[f + 11], tau)
            elif t < 0:
                px, py = m[COL_INIT], m[COL_INIT + 1]
            else:
                idx = 0
                for h in range(n_hops):
                    if m[COL_HOPS + HOP_COLUMNS * h] <= t:
                        idx += 1
                if idx < m[COL_HOP_COUNT]:
                    b = COL_HOPS + HOP_COLUMNS * idx
                    tau = min(max(t - m[b + 1], 0.0), m[b + 2])
                    px = m[b + 3] + m[b + 5] * tau
                    py = m[b + 4] + m[b + 6] * tau
                else:
                    r = COL_ROLL
                    tau_r = min(max(t - m[r + 5], 0.0), m[r + 6])
                    along = flat.along(m[r + 4], acc_roll, tau_r)
                    px = m[r] + m[r + 2] * along
                    py = m[r + 1] + m[r + 3] * along
            ex, ey = px - ox, py - oy
            ratio[i, col0 + j] = math.sqrt(ex * ex + ey * ey) / tol
    n = col0 + obs.shape[0]
    direction, max_angle = params[PARAM_DIRECTION], params[PARAM_MAX_ANGLE]
    lo, hi = min(max_angle, 0.0), max(max_angle, 0.0)
    for i in range(n_plans):
        pos_fit = 1.0 - (min(max(pairwise_sum(ratio[i], 0, n) / n, 0.0), 1.0) - 0.0) / 1.0
        a = model[i, COL_DIR] - direction
        angle = abs(a - np.rint(a / (2 * np.pi) - 1e-6) * 2 * np.pi)
        den = 0.0 - max_angle
        # (max_angle 0: numpy's 0 / 0, NaN)
        angle_fit = (min(max(angle, lo), hi) - max_angle) / den if den != 0.0 else math.nan
        if angle_fit != angle_fit or angle_fit < pos_fit:
            out[i] = angle_fit
        else:
            out[i] = pos_fit
