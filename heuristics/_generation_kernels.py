"""Compiled kernel of the candidate-target lists (:func:`heuristics.generation.candidate_targets`).

The numpy formulation compared every random draw with every other draw of its receiver at once
((k, n, n) arrays) and resolved the sequential spacing rule in rounds; at the pipeline's sizes
its ~50 array calls were the cost. The kernel walks each receiver's list in order, which is the
rule itself (``tests/heuristics/test_generation.py`` compares it with a plain loop and with
the numpy formulation).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from heuristics._jit import njit

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.int64]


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
