"""Compiled kernel of the phase-table selection (:func:`heuristics.selection.select`).

The phase loop tests a few thresholds per phase on some tens of passes; as numpy calls and
Python mapping look-ups that was most of the selection's time. The kernel runs the same table,
encoded as arrays by :func:`heuristics.selection._encode_phases`, with the same comparisons and
tie rules (``tests/heuristics/test_selection.py`` compares it with the Python loop).
"""

from __future__ import annotations

import math

from heuristics._jit import njit
from heuristics._types import BoolArray, FloatArray, IntArray

_BIG = 1.7976931348623157e308  # np.nan_to_num's replacement of ±inf


@njit
def _key(x: float) -> float:
    """``np.nan_to_num(x, nan=-inf)``: NaN → −inf, ±inf → ±largest float."""
    if math.isnan(x):
        return -math.inf
    if x == math.inf:
        return _BIG
    if x == -math.inf:
        return -_BIG
    return x


@njit
def select_kernel(
    scores: FloatArray,
    continues: BoolArray,
    is_chip: BoolArray,
    phase_flags: IntArray,
    mins: FloatArray,
    min_start: IntArray,
    anys: FloatArray,
    any_start: IntArray,
    picks: IntArray,
    pick_start: IntArray,
    grouping_factor: float,
    mask: BoolArray,
) -> tuple[int, int]:
    """The first phase with an admissible pass and the pass it picks: (phase, pass), (-1, -1)
    if none, or (phase, -2) when grouping leaves no candidate (NaN scores: the caller falls back
    to the Python loop, which raises as before).

    ``scores`` (n, R) in the encoded column order; ``continues``, ``is_chip`` (n,);
    ``phase_flags`` (P, 3): chip_only, grouping, phase-score column (-1: none); ``mins`` rows
    (column, threshold, relaxed threshold, has relaxed) of phase ``p`` at
    ``min_start[p]:min_start[p + 1]``; ``anys`` rows (column, threshold); ``picks`` the
    pick-order columns. ``mask`` (n,) is scratch space.
    """
    n = scores.shape[0]
    for p in range(phase_flags.shape[0]):
        n_ok = 0
        for i in range(n):
            ok = not (phase_flags[p, 0] and not is_chip[i])
            j = min_start[p]
            while ok and j < min_start[p + 1]:
                col = int(mins[j, 0])
                limit = mins[j, 2] if mins[j, 3] > 0 and continues[i] else mins[j, 1]
                ok = scores[i, col] > limit
                j += 1
            if ok and any_start[p + 1] > any_start[p]:
                any_ok = False
                for j in range(any_start[p], any_start[p + 1]):
                    if scores[i, int(anys[j, 0])] > anys[j, 1]:
                        any_ok = True
                        break
                ok = any_ok
            mask[i] = ok
            if ok:
                n_ok += 1
        if n_ok == 0:
            continue
        ps = phase_flags[p, 2]
        if phase_flags[p, 1] and ps >= 0:
            best = -math.inf
            first = True
            for i in range(n):
                if mask[i]:
                    s = scores[i, ps]
                    if math.isnan(s):
                        best = math.nan
                        break
                    if first or s > best:
                        best = s
                        first = False
            n_cand = 0
            for i in range(n):
                if mask[i]:
                    s = scores[i, ps]
                    mask[i] = (s > grouping_factor * best) or (s == best)
                    if mask[i]:
                        n_cand += 1
            if n_cand == 0:
                return p, -2
        chosen = -1
        for i in range(n):
            if not mask[i]:
                continue
            if chosen < 0:
                chosen = i
                continue
            # lexicographic max of the pick order; equal keys: the higher index
            better = True
            for j in range(pick_start[p], pick_start[p + 1]):
                a = _key(scores[i, picks[j]])
                b = _key(scores[chosen, picks[j]])
                if a > b:
                    break
                if a < b:
                    better = False
                    break
            if better:
                chosen = i
        return p, chosen
    return -1, -1
