"""Compiled kernel of the ``IsReachable`` point check (:func:`heuristics.filters.is_reachable`).

The numpy formulation sampled every receiver path on a (targets, samples) grid and tested the
area rules, the other robots and the ball in some forty array calls; at the pipeline's few
dozen targets their dispatch was the cost. The kernel runs the same comparisons per target
(with the same bounding-box pre-selection of robots), so its booleans are those of the numpy
formulation; ``tests/heuristics/test_filter_kernels.py`` compares both on random inputs.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from heuristics._jit import njit

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int64]


@njit
def reachable_kernel(
    px: FloatArray,
    py: FloatArray,
    t: FloatArray,
    times: FloatArray,
    total: FloatArray,
    receivers: IntArray,
    robots: FloatArray,
    vels: FloatArray,
    opponent: BoolArray,
    rows: IntArray,
    rects: FloatArray,
    ball_x: FloatArray,
    ball_y: FloatArray,
    moving_ball: bool,
    params: FloatArray,
    out: BoolArray,
) -> None:
    """``out[i]``: target ``i``'s sampled path ``px``, ``py`` (k, m) at times ``t`` (k, m) passes.

    ``times`` (m,) the sample times, ``total`` (k,) the path durations (``t = min(times,
    total)``); ``robots``/``vels`` (n, 2) every robot (constant velocity), ``opponent`` (n,),
    ``rows`` (n,) their rows (a target's own ``receivers[i]`` row is skipped); ``rects`` (12,)
    x_min, x_max, y_min, y_max of the allowed field, our and their grown penalty areas. The
    ball: with ``moving_ball`` its positions at ``times`` then at ``total`` (m + k,) in
    ``ball_x``/``ball_y``, else its position (1,). ``params``: robot clearance, opponent
    horizon, ball clearance squared.
    """
    k, m = px.shape
    n = robots.shape[0]
    clear = params[0]
    horizon = params[1]
    ball_clear2 = params[2]
    clear2 = clear * clear
    total_max = -np.inf
    for i in range(k):
        total_max = max(total_max, total[i])
    t_end = min(times[m - 1], total_max)
    # the robots' swept boxes grown by the clearance (opponents only up to the horizon)
    r_lo = np.empty((n, 2))
    r_hi = np.empty((n, 2))
    for j in range(n):
        sweep = min(t_end, horizon) if opponent[j] else t_end
        for c in range(2):
            a = robots[j, c]
            b = robots[j, c] + vels[j, c] * sweep
            r_lo[j, c] = min(a, b) - clear
            r_hi[j, c] = max(a, b) + clear
    for i in range(k):
        ok = True
        x_lo = np.inf
        x_hi = -np.inf
        y_lo = np.inf
        y_hi = -np.inf
        for s in range(m):
            x = px[i, s]
            y = py[i, s]
            x_lo = min(x_lo, x)
            x_hi = max(x_hi, x)
            y_lo = min(y_lo, y)
            y_hi = max(y_hi, y)
            if not (rects[0] <= x <= rects[1] and rects[2] <= y <= rects[3]):
                ok = False
                break
            if rects[4] <= x <= rects[5] and rects[6] <= y <= rects[7]:
                ok = False
                break
            if rects[8] <= x <= rects[9] and rects[10] <= y <= rects[11]:
                ok = False
                break
            if moving_ball:
                if times[s] < total[i]:
                    bx = ball_x[s]
                    by = ball_y[s]
                else:
                    bx = ball_x[m + i]
                    by = ball_y[m + i]
            else:
                bx = ball_x[0]
                by = ball_y[0]
            dx = x - bx
            dy = y - by
            if not dx * dx + dy * dy >= ball_clear2:
                ok = False
                break
        if ok:
            for j in range(n):
                if rows[j] == receivers[i]:
                    continue
                if not (
                    x_lo <= r_hi[j, 0]
                    and x_hi >= r_lo[j, 0]
                    and y_lo <= r_hi[j, 1]
                    and y_hi >= r_lo[j, 1]
                ):
                    continue
                for s in range(m):
                    tt = t[i, s]
                    if opponent[j] and tt > horizon + 1e-9:
                        continue
                    rx = robots[j, 0] + vels[j, 0] * tt
                    ry = robots[j, 1] + vels[j, 1] * tt
                    ex = px[i, s] - rx
                    ey = py[i, s] - ry
                    if ex * ex + ey * ey < clear2:
                        ok = False
                        break
                if not ok:
                    break
        out[i] = ok
