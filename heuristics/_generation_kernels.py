"""Compiled kernel of the candidate-target lists (:func:`heuristics.generation.candidate_targets`).

The numpy formulation compared every random draw with every other draw of its receiver at once
((k, n, n) arrays) and resolved the sequential spacing rule in rounds; at the pipeline's sizes
its ~50 array calls were the cost. The kernel walks each receiver's list in order, which is the
rule itself (``tests/heuristics/test_generation.py`` compares it with a plain loop and with
the numpy formulation).
"""

from __future__ import annotations

import math

import numpy as np

from heuristics._jit import njit
from heuristics._types import BoolArray, FloatArray, IntArray


@njit
def candidate_lists_kernel(
    dx: FloatArray,
    dy: FloatArray,
    fixed_all: FloatArray,
    fixed_spacing: FloatArray,
    n_old: IntArray,
    fixed_ok: BoolArray,
    draw_ok: BoolArray,
    limit: int,
    min_d2: float,
    kinds: IntArray,
    out_points: FloatArray,
    out_row: IntArray,
    out_kind: IntArray,
) -> int:
    """Each receiver's targets in order: its old targets (at most ``limit``), its centre (if
    room is left) and the random draws shown (spec §7.4 spacing rule).

    ``dx``, ``dy`` (k, n) the draws; ``fixed_all`` (k, w, 2) old targets then the centre (NaN
    padding), ``fixed_spacing`` the same with the fixed targets that impose no spacing set to
    NaN; ``n_old`` (k,); ``fixed_ok`` (k, w) fixed targets that take a slot; ``draw_ok`` (k, n)
    draws that take a slot when kept (the others are shown without one); ``kinds`` (3,) the
    kind codes (previous good, centre, random). A draw is kept if it takes a slot, is at least
    ``sqrt(min_d2)`` from every spacing fixed target and every draw kept before it; the scan
    stops at the first draw met with the room (``limit`` minus the slot-taking fixed targets
    among the first ``limit``) filled. Writes the points (M, 2), receiver row and kind (M,);
    returns M (the outputs must hold ``k (w + n)`` entries).
    """
    k, n = dx.shape
    w = fixed_all.shape[1]
    kept = np.empty(n, dtype=np.int64)
    m = 0
    for i in range(k):
        no = n_old[i]
        for j in range(w):
            if j < min(no, limit) or (j == no and no < limit):
                out_points[m, 0] = fixed_all[i, j, 0]
                out_points[m, 1] = fixed_all[i, j, 1]
                out_row[m] = i
                out_kind[m] = kinds[0] if j < no else kinds[1]
                m += 1
        room = limit
        for j in range(min(w, limit)):
            if fixed_ok[i, j]:
                room -= 1
        n_kept = 0
        for j in range(n):
            if n_kept >= room:
                break
            x = dx[i, j]
            y = dy[i, j]
            show = not draw_ok[i, j]
            if not show:
                far = True
                for q in range(w):
                    ex = x - fixed_spacing[i, q, 0]
                    ey = y - fixed_spacing[i, q, 1]
                    if ex**2 + ey**2 < min_d2:
                        far = False
                        break
                if far:
                    for p in range(n_kept):
                        q = kept[p]
                        ex = x - dx[i, q]
                        ey = y - dy[i, q]
                        if ex**2 + ey**2 < min_d2:
                            far = False
                            break
                if far:
                    kept[n_kept] = j
                    n_kept += 1
                    show = True
            if show:
                out_points[m, 0] = x
                out_points[m, 1] = y
                out_row[m] = i
                out_kind[m] = kinds[2]
                m += 1
    return m


@njit
def interception_spots_kernel(
    pos: FloatArray, r_pos: FloatArray, reach: float, spots: FloatArray, dist: FloatArray
) -> None:
    """Where each robot's centre must be to touch the ball with its dribbler at each sample.

    ``pos`` (m, 2) ball samples, ``r_pos`` (c, 2) robots; writes ``spots`` (c·m, 2) (robot-major)
    ``reach`` from the ball towards the robot, and ``dist`` (c, m) robot-ball distances.
    """
    c = r_pos.shape[0]
    m = pos.shape[0]
    for i in range(c):
        for j in range(m):
            sx = r_pos[i, 0] - pos[j, 0]
            sy = r_pos[i, 1] - pos[j, 1]
            d = math.hypot(sx, sy)
            dist[i, j] = d
            safe = d if d > 1e-9 else 1.0
            spots[i * m + j, 0] = pos[j, 0] + sx / safe * reach
            spots[i * m + j, 1] = pos[j, 1] + sy / safe * reach


@njit
def first_interception_kernel(
    times: FloatArray, low: BoolArray, t_robot: FloatArray, dist: FloatArray, reach: float
) -> tuple[int, float, bool]:
    """The earliest interception (see :func:`heuristics.generation.interception`).

    ``times`` (m,) samples, ``low`` (m,) the ball low enough there, ``t_robot`` (c, m) each
    robot's time to its spot (0 where it touches the ball already: ``dist <= reach``). Per
    robot the first feasible sample (``times >= t_robot`` and low), refined by interpolating
    the slack's zero crossing towards the previous sample (if that one is low). Returns (robot
    index, time, True); without any feasible sample (robot first at the last sample, its
    arrival there, False).
    """
    c, m = t_robot.shape
    best = -1
    t_best = math.inf
    for i in range(c):
        for j in range(m):
            t_j = 0.0 if dist[i, j] <= reach else t_robot[i, j]
            s1 = times[j] - t_j
            if not (s1 >= 0 and low[j]):
                continue
            t_hit = times[j]
            if j > 0:
                t_p = 0.0 if dist[i, j - 1] <= reach else t_robot[i, j - 1]
                s0 = times[j - 1] - t_p
                frac = -s0 / (s1 - s0) if s1 - s0 > 0 else 1.0
                if low[j - 1]:
                    t_hit = times[j - 1] + min(max(frac, 0.0), 1.0) * (times[j] - times[j - 1])
            if best < 0 or t_hit < t_best:
                best = i
                t_best = t_hit
            break
    if best >= 0:
        return best, t_best, True
    last = 0
    t_last = math.inf
    for i in range(c):
        t_i = 0.0 if dist[i, m - 1] <= reach else t_robot[i, m - 1]
        if i == 0 or t_i < t_last:
            last = i
            t_last = t_i
    return last, max(t_last, times[m - 1]), False
