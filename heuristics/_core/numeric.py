"""Numeric helpers of the model core: numpy's pairwise sum, table search, quadratic roots."""

from __future__ import annotations

import math

import numpy as np

from heuristics._jit import njit
from heuristics._types import FloatArray

_PW_BLOCKSIZE = 128


@njit
def max0(x: float) -> float:
    """``np.maximum(x, 0.0)`` (NaN stays NaN)."""
    return 0.0 if x < 0.0 else x


@njit
def _block_sum(a: FloatArray, lo: int, n: int) -> float:
    """numpy's pairwise sum of ``a[lo : lo + n]`` for ``n <= 128`` (one block)."""
    if n < 8:
        res: float = 0.0
        for i in range(lo, lo + n):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    while i < n - (n % 8):
        b = lo + i
        r0 += a[b]
        r1 += a[b + 1]
        r2 += a[b + 2]
        r3 += a[b + 3]
        r4 += a[b + 4]
        r5 += a[b + 5]
        r6 += a[b + 6]
        r7 += a[b + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < n:
        res += a[lo + i]
        i += 1
    return res


@njit
def _left_part(n: int) -> int:
    """Size of the first half when numpy splits ``n > 128`` values (a multiple of 8)."""
    n2 = n // 2
    return n2 - n2 % 8


@njit
def pairwise_sum(a: FloatArray, lo: int, n: int) -> float:
    """Sum of ``a[lo : lo + n]`` in numpy's pairwise order (``np.add.reduce`` of a contiguous
    float64 row: 8 interleaved partial sums per block of up to 128 values, above that the sum
    of the two halves), so compiled means equal numpy's. The halving uses an explicit stack,
    not recursion (numba's disk cache of a recursive function crashes when loaded)."""
    if n <= _PW_BLOCKSIZE:
        return _block_sum(a, lo, n)
    depth = 64  # halving n > 128 down to blocks takes < 64 levels for any int64 n
    st_lo = np.empty(depth, np.int64)
    st_n = np.empty(depth, np.int64)
    st_right = np.zeros(depth, np.bool_)  # the frame's left half is summed, right pending
    st_left = np.empty(depth)
    sp = 0
    st_lo[0], st_n[0], st_right[0] = lo, n, False
    while True:
        if st_n[sp] > _PW_BLOCKSIZE:
            n2 = _left_part(st_n[sp])
            sp += 1
            st_lo[sp], st_n[sp], st_right[sp] = st_lo[sp - 1], n2, False
            continue
        v = _block_sum(a, st_lo[sp], st_n[sp])
        while True:  # hand the value to the parents
            if sp == 0:
                return v
            sp -= 1
            if not st_right[sp]:
                st_left[sp] = v
                st_right[sp] = True
                n2 = _left_part(st_n[sp])
                sp += 1
                st_lo[sp], st_n[sp], st_right[sp] = st_lo[sp - 1] + n2, st_n[sp - 1] - n2, False
                break
            v = st_left[sp] + v


@njit
def search_left(table: FloatArray, x: float) -> int:
    """``np.searchsorted(table, x)`` (side="left") of a sorted table."""
    i = 0
    while i < table.shape[0] and table[i] < x:
        i += 1
    return i


@njit
def search_right(table: FloatArray, x: float) -> int:
    """``np.searchsorted(table, x, side="right")`` of a sorted table."""
    i = 0
    while i < table.shape[0] and table[i] <= x:
        i += 1
    return i


@njit
def quadratic_roots(a: float, b: float, c: float) -> tuple[float, float]:
    """Both real roots of ``a x² + b x + c`` (NaN where there is none), computed the stable
    way (``q = -(b + sign(b)·sqrt(disc)) / 2``; roots ``q / a`` and ``c / q``); ``|a| < 1e-14``:
    the linear root ``-c / b`` and NaN."""
    disc = b * b - 4.0 * a * c
    sq = math.sqrt(disc) if disc >= 0 else math.nan
    sign = 1.0 if b >= 0 else -1.0
    q = -0.5 * (b + sign * sq)
    if abs(a) < 1e-14:
        r1 = -c / (b if b != 0 else math.nan)
        return r1, math.nan
    r2 = c / q if q != 0 else math.nan
    return q / a, r2
