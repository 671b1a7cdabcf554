"""The array layer of :mod:`heuristics.bang_bang`: part tables, the batched 1-D solver and
evaluator, adaptVel, the α bisection's node tables and the argument checks (the model itself is
:mod:`heuristics._core.bang_bang`)."""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics import _bang_bang_kernels as _kernels
from heuristics._core.bang_bang import ADAPT_VEL_MARGIN
from heuristics._types import FloatArray, IntArray
from heuristics.validation import finite_array

SYNC_ACCURACY = 1e-3
"""|Tx - Ty| [s] at which the 2-D bisection on α stops (spec §4.2)."""
_BISECTION_START_INC = math.pi / 8
_BISECTION_MIN_INC = 1e-7


def _bisection_increments() -> tuple[float, ...]:
    incs = []
    inc = _BISECTION_START_INC
    while inc > _BISECTION_MIN_INC:
        incs.append(inc)
        inc *= 0.5
    return tuple(incs)


_INCREMENTS = _bisection_increments()  # 22 steps, as the reference loop
_INCREMENT_ARRAY = np.array(_INCREMENTS)
_INCREMENT_ARRAY.setflags(write=False)


class BangBangPart(NamedTuple):
    """One constant-acceleration piece of a 1-D trajectory.

    ``t_end`` [s] is the absolute end time of the part, ``acc`` [m/s²] its acceleration, ``v0``
    [m/s] and ``s0`` [m] the state at its start.
    """

    t_end: float
    acc: float
    v0: float
    s0: float


class _Parts(NamedTuple):
    """Struct of arrays for a batch ``B`` of 1-D trajectories (always three parts)."""

    t_end: FloatArray  # (*B, 3), non-decreasing along the last axis
    acc: FloatArray  # (*B, 3)
    v0: FloatArray  # (*B, 3)
    s0: FloatArray  # (*B, 3)
    s_end: FloatArray  # (*B,) final position (the target)
    n_parts: IntArray  # (*B,) 2 (triangular) or 3 (trapezoidal)

    @property
    def total_time(self) -> FloatArray:
        result: FloatArray = self.t_end[..., 2]
        return result

    def reshaped(self, shape: tuple[int, ...]) -> _Parts:
        return _Parts(
            self.t_end.reshape((*shape, 3)),
            self.acc.reshape((*shape, 3)),
            self.v0.reshape((*shape, 3)),
            self.s0.reshape((*shape, 3)),
            self.s_end.reshape(shape),
            self.n_parts.reshape(shape),
        )


# ---------------------------------------------------------------------------------------------
# Core solver and evaluator (array based, broadcasting)
# ---------------------------------------------------------------------------------------------


def _generate_1d(
    s0: FloatArray, s1: FloatArray, v0: FloatArray, v_max: FloatArray, a_max: FloatArray
) -> _Parts:
    """Solve broadcast-compatible 1-D problems (spec §4.1 ``generate``); no adaptVel here.

    One compiled call over the flattened batch
    (:func:`heuristics._core.bang_bang.parts_1d` per problem, see there for the mirroring of
    backward problems).
    """
    s0, s1, v0, v_max, a_max = np.broadcast_arrays(s0, s1, v0, v_max, a_max)
    shape = s0.shape
    flat = [
        np.ascontiguousarray(x, dtype=np.float64).reshape(-1) for x in (s0, s1, v0, v_max, a_max)
    ]
    n = flat[0].shape[0]
    parts = np.empty((4, n, 3))
    s_end = np.empty(n)
    n_parts = np.empty(n, dtype=np.int64)
    _kernels.generate_1d(flat[0], flat[1], flat[2], flat[3], flat[4], parts, s_end, n_parts)
    return _Parts(
        t_end=parts[0].reshape((*shape, 3)),
        acc=parts[1].reshape((*shape, 3)),
        v0=parts[2].reshape((*shape, 3)),
        s0=parts[3].reshape((*shape, 3)),
        s_end=s_end.reshape(shape),
        n_parts=n_parts.reshape(shape),
    )


def _evaluate(parts: _Parts, t: FloatArray, order: int) -> FloatArray:
    """Position (order 0), velocity (1) or acceleration (2) at ``t``, numpy-broadcast vs ``B``:
    one compiled call over the broadcast elements
    (:func:`heuristics._core.bang_bang.axis_position` and its siblings)."""
    batch = parts.s_end.shape
    shape = np.broadcast_shapes(np.shape(t), batch)
    # the PATH_AXIS row layout: part end times, accelerations, start velocities and positions
    rows = np.concatenate(
        [parts.t_end, parts.acc, parts.v0, parts.s0, parts.s_end[..., None]], axis=-1
    )
    rows = np.ascontiguousarray(np.broadcast_to(rows, (*shape, rows.shape[-1])), np.float64)
    tt = np.ascontiguousarray(np.broadcast_to(t, shape), np.float64)
    out = _kernels.evaluate_axes(rows.reshape(-1, rows.shape[-1]), tt.reshape(-1), order)
    return out.reshape(shape)


def _adapt_vel_1d(v0: FloatArray, v_max: FloatArray) -> FloatArray:
    """adaptVel (spec §4.1): snap v0 in (v_max, v_max + 0.2) to v_max (signed comparison)."""
    result: FloatArray = np.where((v0 > v_max) & (v0 < v_max + ADAPT_VEL_MARGIN), v_max, v0)
    return result


def _adapt_vel_2d(v0: FloatArray, v_max: FloatArray) -> FloatArray:
    """2-D adaptVel (spec §4.2): rescale v0 to |v0| = v_max if v_max < |v0| < v_max + 0.2."""
    speed = np.linalg.norm(v0, axis=-1)
    snap = (speed > v_max) & (speed < v_max + ADAPT_VEL_MARGIN)
    scale = np.where(snap, v_max / np.where(snap, speed, 1.0), 1.0)
    result: FloatArray = v0 * scale[..., None]
    return result


def _sync_alpha(
    s0: FloatArray,
    s1: FloatArray,
    v0: FloatArray,
    v_max: FloatArray,
    a_max: FloatArray,
    asynchronous: bool,
) -> tuple[_Parts, _Parts]:
    """Bisection on α (spec §4.2/§4.3), vectorised over the batch; returns (x parts, y parts).

    Each element runs the reference loop: stop as soon as ``|Tx - Ty| < SYNC_ACCURACY``, else
    move α by ``inc`` and halve ``inc`` while ``inc > 1e-7``; the last generated pair is kept.
    The α of each element is found by :func:`_bisect_alpha` (same values bit for bit); the parts
    are built once, for the final α.
    """
    shape = np.broadcast_shapes(s0.shape[:-1], v_max.shape, a_max.shape)
    # x and y of the whole batch in one solver call: axis 0 selects the coordinate.
    s0_xy = np.moveaxis(np.broadcast_to(s0, (*shape, 2)), -1, 0)
    s1_xy = np.moveaxis(np.broadcast_to(s1, (*shape, 2)), -1, 0)
    v0_xy = np.moveaxis(np.broadcast_to(v0, (*shape, 2)), -1, 0)
    alpha_used, _ = _bisect_alpha(
        s0_xy.reshape(2, -1),
        s1_xy.reshape(2, -1),
        v0_xy.reshape(2, -1),
        np.broadcast_to(v_max, shape).reshape(-1),
        np.broadcast_to(a_max, shape).reshape(-1),
        asynchronous,
    )
    parts = _solve_axes(s0_xy, s1_xy, v0_xy, v_max, a_max, alpha_used.reshape(shape), asynchronous)
    return _take_axis(parts, 0), _take_axis(parts, 1)


_TABLE_DEPTH = 16
"""Bisection steps covered by the node tables of :func:`_alpha_tables` (α converges in ~10-13)."""


@functools.cache
def _alpha_tables(asynchronous: bool) -> tuple[FloatArray, FloatArray]:
    """Every α the first ``_TABLE_DEPTH`` bisection steps can visit, and its limit shares.

    The problems all start at π/4 and each step moves α by ``∓ inc``, so the visited values form
    one binary tree shared by every problem (heap order: node ``g`` has the children ``2g + 1``
    (``- inc``) and ``2g + 2`` (``+ inc``)), built here with the loop's own operations. Returns
    ``alpha`` (N,) [rad] and ``share`` (2, N): cos and sin of the (asynchronous: shifted) angle,
    so a bisection round looks its values up instead of evaluating cos/sin per problem.
    """
    alpha = np.empty((1 << _TABLE_DEPTH) - 1)
    alpha[0] = math.pi / 4
    for level in range(_TABLE_DEPTH - 1):
        lo, inc = (1 << level) - 1, _INCREMENTS[level]
        parents = alpha[lo : 2 * lo + 1]
        np.subtract(parents, inc, out=alpha[2 * lo + 1 : 4 * lo + 3 : 2])
        np.add(parents, inc, out=alpha[2 * lo + 2 : 4 * lo + 3 : 2])
    angle = alpha + (math.pi / 2 - alpha) * 0.5 if asynchronous else alpha
    share = np.stack([np.cos(angle), np.sin(angle)])
    for arr in (alpha, share):
        arr.setflags(write=False)
    return alpha, share


def _bisect_alpha(
    s0: FloatArray,
    s1: FloatArray,
    v0: FloatArray,
    v_max: FloatArray,
    a_max: FloatArray,
    asynchronous: bool,
) -> tuple[FloatArray, FloatArray]:
    """The α that the reference loop of :func:`_sync_alpha` ends with, for ``m`` problems,
    and ``max(Tx, Ty)`` there (the total time of the trajectory built with it).

    ``s0``, ``s1``, ``v0`` (2, m) (axis 0: x, y), ``v_max``, ``a_max`` (m,) -> (m,) [rad],
    (m,) [s].

    A compiled loop per problem (:func:`heuristics._bang_bang_kernels.bisect_alpha`): each
    problem runs the reference steps until ``|Tx - Ty| < SYNC_ACCURACY`` or the 22 steps are
    done (:func:`heuristics._core.bang_bang.bisect_one`). For the first ``_TABLE_DEPTH`` steps
    cos α and sin α are looked up in :func:`_alpha_tables`, deeper steps evaluate them.
    """
    # contiguous float64 copies: one compiled specialisation, whatever views come in
    svs = np.array([s0, s1, v0], dtype=np.float64)
    limits = np.array([v_max, a_max], dtype=np.float64)
    share = _alpha_tables(asynchronous)[1]
    if _TABLE_DEPTH < 16:  # (a shallower table: only the tests hand over earlier)
        share = share[:, : (1 << _TABLE_DEPTH) - 1].copy()
        share.setflags(write=False)  # (read-only as the full table: the same specialisation)
    return _kernels.bisect_alpha(svs, limits, asynchronous, _INCREMENT_ARRAY, SYNC_ACCURACY, share)


def _solve_axes(
    s0_xy: FloatArray,
    s1_xy: FloatArray,
    v0_xy: FloatArray,
    v_max: FloatArray,
    a_max: FloatArray,
    alpha: FloatArray,
    asynchronous: bool,
) -> _Parts:
    angle = alpha + (math.pi / 2 - alpha) * 0.5 if asynchronous else alpha
    share = np.stack([np.cos(angle), np.sin(angle)])
    return _generate_1d(s0_xy, s1_xy, v0_xy, v_max * share, a_max * share)


def _merge_parts(mask: NDArray[np.bool_], new: _Parts, old: _Parts) -> _Parts:
    """Rows of ``new`` where ``mask`` (shape B), else rows of ``old``."""
    m3 = mask[..., None]
    return _Parts(
        np.where(m3, new.t_end, old.t_end),
        np.where(m3, new.acc, old.acc),
        np.where(m3, new.v0, old.v0),
        np.where(m3, new.s0, old.s0),
        np.where(mask, new.s_end, old.s_end),
        np.where(mask, new.n_parts, old.n_parts),
    )


def _check_mask(
    mask: ArrayLike, batch: tuple[int, ...], other: tuple[int, ...]
) -> NDArray[np.bool_]:
    arr = np.asarray(mask)
    if arr.dtype != np.bool_ or arr.shape != batch:
        raise ValueError(
            f"mask must be a boolean array of shape {batch}, got {arr.dtype} {arr.shape}"
        )
    if other != batch:
        raise ValueError(f"other must have batch shape {batch}, got {other}")
    return arr


def _take_axis(parts: _Parts, i: int) -> _Parts:
    return _Parts(*(np.array(field[i]) for field in parts))


# ---------------------------------------------------------------------------------------------
# Validation helpers
# ---------------------------------------------------------------------------------------------


def _finite(value: ArrayLike, name: str) -> FloatArray:
    return finite_array(value, name)


def _positive(value: ArrayLike, name: str) -> FloatArray:
    arr = _finite(value, name)
    if not np.all(arr > 0):
        raise ValueError(f"{name} must be > 0, got {value!r}")
    return arr


def _scalar(value: ArrayLike, name: str, positive: bool = False) -> FloatArray:
    arr = _positive(value, name) if positive else _finite(value, name)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be a scalar, got shape {arr.shape}")
    return arr


def _vec2(value: ArrayLike, name: str) -> FloatArray:
    arr = _finite(value, name)
    if arr.shape != (2,):
        raise ValueError(f"{name} must have shape (2,), got {arr.shape}")
    return arr


def _times(t: ArrayLike) -> FloatArray:
    arr = np.asarray(t, dtype=np.float64)
    if np.any(np.isnan(arr)):
        raise ValueError("t must not be NaN")
    return arr


def _align_leading(t: FloatArray, batch: tuple[int, ...]) -> tuple[FloatArray, tuple[int, ...]]:
    """Apply the leading-axes rule: return (t, shape to reshape the batch to for broadcasting)."""
    if t.ndim == 0:
        return t, batch
    if t.ndim < len(batch) or not all(
        tb in (1, b) for tb, b in zip(t.shape[: len(batch)], batch, strict=False)
    ):
        raise ValueError(
            f"t must be a scalar or have leading axes matching the batch shape {batch} "
            f"(t.shape = B + E), got {t.shape}"
        )
    return t, batch + (1,) * (t.ndim - len(batch))
