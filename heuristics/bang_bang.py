"""Time-optimal bang-bang trajectories (Purwin & D'Andrea), spec §4 and §6.4, in SI units.

A 1-D trajectory drives a point from ``s0`` [m] with velocity ``v0`` [m/s] to rest at ``s1`` in
minimum time under ``|v| <= v_max`` and ``|a| <= a_max`` (accelerating while ``|v0| > v_max`` is
not allowed; the trajectory first brakes down to the limit). It consists of up to three *parts*,
each of constant acceleration: accelerate (or brake) to a peak velocity, cruise, brake to rest. A
triangular profile has two parts; this module always stores three and pads a triangular profile
with a zero-length third part (``n_parts`` says how many are real).

A 2-D trajectory runs two 1-D trajectories on x and y that share the limits: x gets
``(v_max cos α, a_max cos α)``, y ``(v_max sin α, a_max sin α)``, with α found by bisection so
that both axes arrive together (spec §4.2). The asynchronous variant (§4.3) solves in a frame
rotated onto a *primary direction* and hands more of the limits to the perpendicular axis, so the
robot first gets onto the line through the target.

The model is stated once, in the core (:mod:`heuristics._core.bang_bang`: one 1-D solution,
one α bisection); this module is its typed, batched front. :func:`_generate_1d` solves any
number of 1-D problems in one compiled call, the 2-D α bisection (:func:`_bisect_alpha`) is a
compiled loop per problem (:mod:`heuristics._bang_bang_kernels`), and the scalar classes
(:class:`BangBang1D`, :class:`BangBang2D`) are batches of shape ``()``, so the scalar and the
batched solvers share one code path. :func:`bang_bang_2d_time` returns the times without
building the parts (the pass pipeline calls it every frame).

Time arguments. ``t`` [s] is clamped at 0 (negative times evaluate the initial state); after
``total_time`` a trajectory is at rest at its target. Batch classes take ``t`` as a scalar or as an
array whose *leading* axes match the batch shape ``B`` (``t.shape = B + E``, each leading axis
equal to the batch axis or 1); results have shape ``B + E`` (1-D) or ``B + E + (2,)`` (2-D). So a
batch of ``n`` trajectories evaluated at ``t`` of shape ``(n, m)`` gives ``(n, m, 2)`` positions.

Units: m, m/s, m/s², s; angles in rad. Computed in float64 (spec decision 4; the reference Java
uses float32, agreement is ~1e-6).
"""

from __future__ import annotations

from typing import Any, NamedTuple, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics import _bang_bang_kernels as _kernels
from heuristics._bang_bang_solver import (
    _INCREMENT_ARRAY,
    SYNC_ACCURACY,
    BangBangPart,
    _adapt_vel_1d,
    _adapt_vel_2d,
    _align_leading,
    _alpha_tables,
    _bisect_alpha,
    _check_mask,
    _evaluate,
    _finite,
    _generate_1d,
    _merge_parts,
    _Parts,
    _positive,
    _scalar,
    _sync_alpha,
    _times,
    _vec2,
)
from heuristics._types import FloatArray, IntArray

# ---------------------------------------------------------------------------------------------
# 1-D
# ---------------------------------------------------------------------------------------------


class BangBang1DBatch:
    """A batch of 1-D bang-bang trajectories (spec §4.1), batch shape ``B``.

    ``s0``, ``s1`` [m], ``v0`` [m/s], ``v_max`` [m/s] and ``a_max`` [m/s²] broadcast against each
    other to ``B``; limits must be > 0 and everything finite, else ``ValueError``. adaptVel
    (``v_max < v0 < v_max + 0.2`` gives ``v0 := v_max``) is applied here.

    Evaluation: ``t`` [s] is a scalar or has shape ``B + E`` (leading axes aligned with the
    batch, see the module docstring); results have shape ``B + E``.
    """

    def __init__(
        self, s0: ArrayLike, s1: ArrayLike, v0: ArrayLike, v_max: ArrayLike, a_max: ArrayLike
    ) -> None:
        s0_, s1_, v0_ = _finite(s0, "s0"), _finite(s1, "s1"), _finite(v0, "v0")
        vm, am = _positive(v_max, "v_max"), _positive(a_max, "a_max")
        try:
            s0_, s1_, v0_, vm, am = np.broadcast_arrays(s0_, s1_, v0_, vm, am)
        except ValueError as exc:
            raise ValueError(
                "s0, s1, v0, v_max, a_max must broadcast to one batch shape, got "
                f"{[np.shape(x) for x in (s0, s1, v0, v_max, a_max)]}"
            ) from exc
        self._parts = _generate_1d(s0_, s1_, _adapt_vel_1d(v0_, vm), vm, am)
        self._wrap = False

    @classmethod
    def _from_parts(cls, parts: _Parts, wrap: bool = False) -> BangBang1DBatch:
        obj = cls.__new__(cls)
        obj._parts = parts
        obj._wrap = wrap
        return obj

    @classmethod
    def orientation(
        cls,
        a0: ArrayLike,
        a1: ArrayLike,
        w0: ArrayLike,
        w_max: ArrayLike,
        alpha_max: ArrayLike,
    ) -> BangBang1DBatch:
        """Rotations from angle ``a0`` to ``a1`` [rad] the short way round (spec §4.1).

        ``w0`` [rad/s], ``w_max`` [rad/s], ``alpha_max`` [rad/s²]. The target is
        ``a0 + normalize(a1 - normalize(a0))``; positions are returned normalised to (-pi, pi],
        velocities and accelerations unchanged.
        """
        a0_ = _finite(a0, "a0")
        a1_ = _finite(a1, "a1")
        target = a0_ + _normalize_angle(a1_ - _normalize_angle(a0_))
        obj = cls(a0_, target, w0, w_max, alpha_max)
        obj._wrap = True
        return obj

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """The batch shape ``B``."""
        return self._parts.s_end.shape

    def merged(self, mask: ArrayLike, other: BangBang1DBatch) -> BangBang1DBatch:
        """A batch taking ``other``'s trajectories where ``mask`` (bool, shape ``B``) is true.

        Lets a controller re-plan only the robots whose command changed. Both batches must be
        of the same kind (orientation or not).
        """
        m = _check_mask(mask, self.batch_shape, other.batch_shape)
        if other._wrap != self._wrap:
            raise ValueError("other must be of the same kind (orientation or position)")
        return BangBang1DBatch._from_parts(_merge_parts(m, other._parts, self._parts), self._wrap)

    @property
    def total_time(self) -> FloatArray:
        """Time to arrive at rest [s], shape ``B``."""
        return self._parts.total_time

    @property
    def n_parts(self) -> IntArray:
        """2 (triangular profile) or 3 (trapezoidal), shape ``B``."""
        return self._parts.n_parts

    @property
    def part_end_times(self) -> FloatArray:
        """Absolute end time of each part [s], ``B + (3,)`` (part 3 zero-length if n_parts 2)."""
        return self._parts.t_end

    @property
    def part_accelerations(self) -> FloatArray:
        """Acceleration of each part [m/s²], ``B + (3,)``."""
        return self._parts.acc

    @property
    def part_velocities(self) -> FloatArray:
        """Velocity at the start of each part [m/s], ``B + (3,)``."""
        return self._parts.v0

    @property
    def part_positions(self) -> FloatArray:
        """Position at the start of each part [m], ``B + (3,)``."""
        return self._parts.s0

    @property
    def final_position(self) -> FloatArray:
        """Where the trajectory comes to rest [m], shape ``B`` (the target up to rounding)."""
        if self._wrap:
            return _normalize_angle(self._parts.s_end)
        return self._parts.s_end

    def _eval(self, t: ArrayLike, order: int) -> FloatArray:
        tt, shape = _align_leading(_times(t), self.batch_shape)
        result = _evaluate(self._parts.reshaped(shape), tt, order)
        if order == 0 and self._wrap:
            return _normalize_angle(result)
        return result

    def position(self, t: ArrayLike) -> FloatArray:
        """Position [m] (or angle [rad] in (-pi, pi] for orientations) at ``t`` [s]."""
        return self._eval(t, 0)

    def velocity(self, t: ArrayLike) -> FloatArray:
        """Velocity [m/s] at ``t`` [s]."""
        return self._eval(t, 1)

    def acceleration(self, t: ArrayLike) -> FloatArray:
        """Acceleration [m/s²] at ``t`` [s] (0 after arrival)."""
        return self._eval(t, 2)


class BangBang1D:
    """One 1-D bang-bang trajectory from ``s0`` to rest at ``s1`` (contract, spec §4.1).

    Arguments are scalars: positions [m], ``v0`` [m/s], ``v_max`` [m/s] > 0, ``a_max`` [m/s²] > 0.
    The constructor applies adaptVel (``v_max < v0 < v_max + 0.2`` gives ``v0 := v_max``; as in the
    reference the comparison is on the signed ``v0``). ``position(t)`` etc. return a float for a
    scalar ``t`` and an array of ``t``'s shape for an array.
    """

    def __init__(self, s0: float, s1: float, v0: float, v_max: float, a_max: float) -> None:
        self._batch = BangBang1DBatch(
            _scalar(s0, "s0"),
            _scalar(s1, "s1"),
            _scalar(v0, "v0"),
            _scalar(v_max, "v_max", positive=True),
            _scalar(a_max, "a_max", positive=True),
        )

    @classmethod
    def _wrapping(cls, batch: BangBang1DBatch) -> BangBang1D:
        obj = cls.__new__(cls)
        obj._batch = batch
        return obj

    @classmethod
    def orientation(
        cls, a0: float, a1: float, w0: float, w_max: float, alpha_max: float
    ) -> BangBang1D:
        """Rotation from ``a0`` to ``a1`` [rad] the short way (spec §4.1, ``orientation``).

        ``w0`` [rad/s], ``w_max`` [rad/s] > 0, ``alpha_max`` [rad/s²] > 0. Positions are returned
        normalised to (-pi, pi].
        """
        return cls._wrapping(
            BangBang1DBatch.orientation(
                _scalar(a0, "a0"),
                _scalar(a1, "a1"),
                _scalar(w0, "w0"),
                _scalar(w_max, "w_max", positive=True),
                _scalar(alpha_max, "alpha_max", positive=True),
            )
        )

    @property
    def total_time(self) -> float:
        """Time to arrive at rest [s]."""
        return float(self._batch.total_time)

    @property
    def parts(self) -> tuple[BangBangPart, ...]:
        """The 2 (triangular) or 3 (trapezoidal) parts, in time order."""
        p = self._batch._parts
        return tuple(
            BangBangPart(float(p.t_end[i]), float(p.acc[i]), float(p.v0[i]), float(p.s0[i]))
            for i in range(int(p.n_parts))
        )

    @property
    def final_position(self) -> float:
        """Where the trajectory comes to rest [m] (the target up to rounding)."""
        return float(self._batch.final_position)

    @overload
    def position(self, t: float) -> float: ...
    @overload
    def position(self, t: NDArray[Any]) -> FloatArray: ...
    def position(self, t: float | NDArray[Any]) -> float | FloatArray:
        """Position [m] at ``t`` [s] (scalar -> float, array -> array of the same shape)."""
        return _unwrap_scalar(t, self._batch.position(t))

    @overload
    def velocity(self, t: float) -> float: ...
    @overload
    def velocity(self, t: NDArray[Any]) -> FloatArray: ...
    def velocity(self, t: float | NDArray[Any]) -> float | FloatArray:
        """Velocity [m/s] at ``t`` [s]."""
        return _unwrap_scalar(t, self._batch.velocity(t))

    @overload
    def acceleration(self, t: float) -> float: ...
    @overload
    def acceleration(self, t: NDArray[Any]) -> FloatArray: ...
    def acceleration(self, t: float | NDArray[Any]) -> float | FloatArray:
        """Acceleration [m/s²] at ``t`` [s]."""
        return _unwrap_scalar(t, self._batch.acceleration(t))

    def __repr__(self) -> str:
        return f"BangBang1D(total_time={self.total_time:.6f}, parts={self.parts})"


def _unwrap_scalar(t: float | NDArray[Any], value: FloatArray) -> float | FloatArray:
    if np.ndim(t) == 0 and not isinstance(t, np.ndarray):
        return float(value)
    return value


def _normalize_angle(angle: FloatArray) -> FloatArray:
    """Spec §1.4 normalizeAngle: ``a - round(a / 2pi - 1e-6) * 2pi`` in (-pi, pi]."""
    result: FloatArray = angle - np.round(angle / (2 * np.pi) - 1e-6) * 2 * np.pi
    return result


# ---------------------------------------------------------------------------------------------
# 2-D
# ---------------------------------------------------------------------------------------------


class BangBang2DBatch:
    """A batch of synchronous 2-D bang-bang trajectories (spec §4.2), batch shape ``B``.

    ``s0``, ``s1`` [m] and ``v0`` [m/s] have shape ``B + (2,)``; ``v_max`` [m/s] and ``a_max``
    [m/s²] are scalars or broadcast against ``B`` (e.g. ``(n,)``). 2-D adaptVel is applied. The
    α bisection runs for the whole batch at once (22 fixed steps at most, no loop over elements).

    Evaluation: ``t`` [s] scalar or shape ``B + E``; ``position(t)`` etc. return ``B + E + (2,)``.
    ``total_time`` is ``max(Tx, Ty)``, shape ``B``.
    """

    def __init__(
        self, s0: ArrayLike, s1: ArrayLike, v0: ArrayLike, v_max: ArrayLike, a_max: ArrayLike
    ) -> None:
        s0_, s1_, v0_, vm, am = _check_2d(s0, s1, v0, v_max, a_max)
        self._init(s0_, s1_, v0_, vm, am, primary_direction=None)

    @classmethod
    def _trusted(
        cls, s0: FloatArray, s1: FloatArray, v0: FloatArray, v_max: float, a_max: float
    ) -> BangBang2DBatch:
        """The batch for trusted inputs (internal callers): ``s0``, ``s1``, ``v0`` finite float64
        ``(n, 2)``, positive scalar limits. Skips the argument checks; the same trajectories."""
        shape = s0.shape[:-1]
        obj = cls.__new__(cls)
        obj._init(
            s0,
            s1,
            v0,
            np.broadcast_to(np.float64(v_max), shape),
            np.broadcast_to(np.float64(a_max), shape),
            primary_direction=None,
        )
        return obj

    def _init(
        self,
        s0: FloatArray,
        s1: FloatArray,
        v0: FloatArray,
        v_max: FloatArray,
        a_max: FloatArray,
        primary_direction: FloatArray | None,
    ) -> None:
        shape = s0.shape[:-1]
        v0 = _adapt_vel_2d(v0, v_max)
        if primary_direction is None:
            self._cos = np.ones(shape)
            self._sin = np.zeros(shape)
            self._origin = np.zeros((*shape, 2))
            x, y = _sync_alpha(s0, s1, v0, v_max, a_max, asynchronous=False)
        else:
            angle = np.arctan2(primary_direction[..., 1], primary_direction[..., 0])
            self._cos = np.broadcast_to(np.cos(angle), shape).copy()
            self._sin = np.broadcast_to(np.sin(angle), shape).copy()
            self._origin = s0.copy()
            delta = self._to_local(s1 - s0)
            x, y = _sync_alpha(np.zeros_like(s0), delta, self._to_local(v0), v_max, a_max, True)
        self._x, self._y = x, y

    def _to_local(self, vec: FloatArray) -> FloatArray:
        c, s = self._cos, self._sin
        return np.stack([c * vec[..., 0] + s * vec[..., 1], -s * vec[..., 0] + c * vec[..., 1]], -1)

    @classmethod
    def asynchronous(
        cls,
        s0: ArrayLike,
        s1: ArrayLike,
        v0: ArrayLike,
        v_max: ArrayLike,
        a_max: ArrayLike,
        primary_direction: ArrayLike,
    ) -> BangBang2DBatch:
        """Asynchronous trajectories (spec §4.3); ``primary_direction`` ``B + (2,)``, non-zero.

        The problem is solved in a frame whose x axis is the primary direction (``x``/``y``
        report that frame); the perpendicular axis gets the larger share of the limits.
        """
        s0_, s1_, v0_, vm, am = _check_2d(s0, s1, v0, v_max, a_max)
        pd = _finite(primary_direction, "primary_direction")
        if pd.ndim == 0 or pd.shape[-1] != 2:
            raise ValueError(f"primary_direction must have shape (..., 2), got {pd.shape}")
        try:
            pd = np.broadcast_to(pd, s0_.shape)
        except ValueError as exc:
            raise ValueError(
                f"primary_direction shape {pd.shape} does not match s0 shape {s0_.shape}"
            ) from exc
        if np.any(np.all(pd == 0.0, axis=-1)):
            raise ValueError("primary_direction must be a non-zero vector")
        obj = cls.__new__(cls)
        obj._init(s0_, s1_, v0_, vm, am, primary_direction=pd)
        return obj

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """The batch shape ``B``."""
        return self._x.s_end.shape

    def merged(self, mask: ArrayLike, other: BangBang2DBatch) -> BangBang2DBatch:
        """A batch taking ``other``'s trajectories where ``mask`` (bool, shape ``B``) is true.

        Lets the simulator re-plan only the robots whose command changed (sync or async alike).
        """
        m = _check_mask(mask, self.batch_shape, other.batch_shape)
        obj = BangBang2DBatch.__new__(BangBang2DBatch)
        obj._x = _merge_parts(m, other._x, self._x)
        obj._y = _merge_parts(m, other._y, self._y)
        obj._cos = np.where(m, other._cos, self._cos)
        obj._sin = np.where(m, other._sin, self._sin)
        obj._origin = np.where(m[..., None], other._origin, self._origin)
        return obj

    @property
    def total_time(self) -> FloatArray:
        """Time to arrive at rest [s], ``max(Tx, Ty)``, shape ``B``."""
        result: FloatArray = np.maximum(self._x.total_time, self._y.total_time)
        return result

    @property
    def total_time_to_primary_direction(self) -> FloatArray:
        """Async: time until the robot is on the line through the target (the y axis), ``B``."""
        return self._y.total_time

    @property
    def x(self) -> BangBang1DBatch:
        """The x-axis trajectory (of the rotated frame for async trajectories)."""
        return BangBang1DBatch._from_parts(self._x)

    @property
    def y(self) -> BangBang1DBatch:
        """The y-axis trajectory (perpendicular to the primary direction for async)."""
        return BangBang1DBatch._from_parts(self._y)

    def _eval(self, t: ArrayLike, order: int) -> FloatArray:
        tt, shape = _align_leading(_times(t), self.batch_shape)
        lx = _evaluate(self._x.reshaped(shape), tt, order)
        ly = _evaluate(self._y.reshaped(shape), tt, order)
        c, s = self._cos.reshape(shape), self._sin.reshape(shape)
        out = np.stack([c * lx - s * ly, s * lx + c * ly], axis=-1)
        if order == 0:
            out = out + self._origin.reshape((*shape, 2))
        return out

    def position(self, t: ArrayLike) -> FloatArray:
        """Position [m] at ``t`` [s], shape ``B + E + (2,)``."""
        return self._eval(t, 0)

    def velocity(self, t: ArrayLike) -> FloatArray:
        """Velocity [m/s] at ``t`` [s], shape ``B + E + (2,)``."""
        return self._eval(t, 1)

    def acceleration(self, t: ArrayLike) -> FloatArray:
        """Acceleration [m/s²] at ``t`` [s], shape ``B + E + (2,)``."""
        return self._eval(t, 2)


def _check_2d(
    s0: ArrayLike, s1: ArrayLike, v0: ArrayLike, v_max: ArrayLike, a_max: ArrayLike
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    arrays = []
    for value, name in ((s0, "s0"), (s1, "s1"), (v0, "v0")):
        arr = _finite(value, name)
        if arr.ndim == 0 or arr.shape[-1] != 2:
            raise ValueError(f"{name} must have shape (..., 2), got {arr.shape}")
        arrays.append(arr)
    vm, am = _positive(v_max, "v_max"), _positive(a_max, "a_max")
    try:
        shape = np.broadcast_shapes(*(a.shape[:-1] for a in arrays), vm.shape, am.shape)
    except ValueError as exc:
        raise ValueError(
            "s0, s1, v0 (..., 2) and v_max, a_max must broadcast to one batch shape, got "
            f"{[np.shape(x) for x in (s0, s1, v0, v_max, a_max)]}"
        ) from exc
    s0_, s1_, v0_ = (np.broadcast_to(a, (*shape, 2)) for a in arrays)
    return s0_, s1_, v0_, np.broadcast_to(vm, shape), np.broadcast_to(am, shape)


class BangBang2D:
    """One synchronous 2-D bang-bang trajectory (contract, spec §4.2).

    ``s0``, ``s1`` [m] and ``v0`` [m/s] shape (2,); ``v_max`` [m/s] and ``a_max`` [m/s²] positive
    scalars. The constructor applies the 2-D adaptVel (|v0| in (v_max, v_max + 0.2) is rescaled to
    v_max). ``position(t)`` etc. return shape (2,) for a scalar ``t`` and ``t.shape + (2,)`` for
    an array. Use :meth:`asynchronous` for spec §4.3.
    """

    def __init__(
        self, s0: ArrayLike, s1: ArrayLike, v0: ArrayLike, v_max: float, a_max: float
    ) -> None:
        self._batch = BangBang2DBatch(
            _vec2(s0, "s0"),
            _vec2(s1, "s1"),
            _vec2(v0, "v0"),
            _scalar(v_max, "v_max", positive=True),
            _scalar(a_max, "a_max", positive=True),
        )

    @classmethod
    def asynchronous(
        cls,
        s0: ArrayLike,
        s1: ArrayLike,
        v0: ArrayLike,
        v_max: float,
        a_max: float,
        primary_direction: ArrayLike,
    ) -> BangBang2D:
        """Asynchronous trajectory (spec §4.3): gets onto the line through ``s1`` along
        ``primary_direction`` (shape (2,), non-zero) first. ``x``/``y`` are in the rotated frame.
        """
        obj = cls.__new__(cls)
        obj._batch = BangBang2DBatch.asynchronous(
            _vec2(s0, "s0"),
            _vec2(s1, "s1"),
            _vec2(v0, "v0"),
            _scalar(v_max, "v_max", positive=True),
            _scalar(a_max, "a_max", positive=True),
            _vec2(primary_direction, "primary_direction"),
        )
        return obj

    @property
    def total_time(self) -> float:
        """Time to arrive at rest [s], ``max(Tx, Ty)``."""
        return float(self._batch.total_time)

    @property
    def total_time_to_primary_direction(self) -> float:
        """Async: time to reach the line through the target along the primary direction [s]."""
        return float(self._batch.total_time_to_primary_direction)

    @property
    def x(self) -> BangBang1D:
        """The x-axis 1-D trajectory (rotated frame for async)."""
        return BangBang1D._wrapping(self._batch.x)

    @property
    def y(self) -> BangBang1D:
        """The y-axis 1-D trajectory (perpendicular to the primary direction for async)."""
        return BangBang1D._wrapping(self._batch.y)

    def position(self, t: ArrayLike) -> FloatArray:
        """Position [m] at ``t`` [s]: (2,) or ``t.shape + (2,)``."""
        return self._batch.position(t)

    def velocity(self, t: ArrayLike) -> FloatArray:
        """Velocity [m/s] at ``t`` [s]: (2,) or ``t.shape + (2,)``."""
        return self._batch.velocity(t)

    def acceleration(self, t: ArrayLike) -> FloatArray:
        """Acceleration [m/s²] at ``t`` [s]: (2,) or ``t.shape + (2,)``."""
        return self._batch.acceleration(t)

    def __repr__(self) -> str:
        return f"BangBang2D(total_time={self.total_time:.6f})"


def bang_bang_2d_time(
    s0: ArrayLike, s1: ArrayLike, v0: ArrayLike, v_max: ArrayLike, a_max: ArrayLike
) -> FloatArray:
    """Total times [s] of synchronous 2-D trajectories: ``s0``, ``s1``, ``v0`` (n, 2) (or any
    ``B + (2,)``), limits scalar or broadcasting against ``B`` -> shape ``B``.

    Equal to ``BangBang2DBatch(...).total_time`` bit for bit, without building the parts."""
    s0_, s1_, v0_, vm, am = _check_2d(s0, s1, v0, v_max, a_max)
    return _times_2d(s0_, s1_, v0_, vm, am)


def _times_2d(
    s0_: FloatArray, s1_: FloatArray, v0_: FloatArray, vm: FloatArray, am: FloatArray
) -> FloatArray:
    """:func:`bang_bang_2d_time` for checked inputs: ``B + (2,)`` arrays, limits of shape ``B``
    (internal callers pass ``np.broadcast_to(limit, B)``)."""
    shape = s0_.shape[:-1]
    v0_ = _adapt_vel_2d(v0_, vm)
    _, total = _bisect_alpha(
        s0_.reshape(-1, 2).T,  # (2, n) views; _bisect_alpha copies them contiguously
        s1_.reshape(-1, 2).T,
        v0_.reshape(-1, 2).T,
        vm.reshape(-1),
        am.reshape(-1),
        asynchronous=False,
    )
    return total.reshape(shape)


class SyncPaths(NamedTuple):
    """Synchronous 2-D trajectories of trusted inputs as two stacked 1-D axes (internal).

    ``parts`` holds both axes with a leading axis 2 (x, y), ``total_time`` (k,) [s]. The same
    trajectories as :class:`BangBang2DBatch` bit for bit, for callers that only sample
    positions (the pipeline's ``IsReachable``). ``packed`` (4, 2, k, 3) and ``ends`` (2, 2, k)
    are the compiled solver's arrays that ``parts`` views (see
    :func:`heuristics._bang_bang_kernels.sync_paths`)."""

    parts: _Parts
    total_time: FloatArray
    packed: FloatArray
    ends: FloatArray

    def positions(self, t: FloatArray) -> FloatArray:
        """(2, k, m) x and y [m] at ``t`` (k, m) [s] (the batch's ``position(t)`` moved to the
        front axis; up to the sign of zero, which the batch's ``+ origin`` turns positive)."""
        t = np.array(t, dtype=np.float64)
        return _kernels.positions(self.rows(), t)

    def rows(self) -> FloatArray:
        """(k, 26) the trajectories as flat rows, x axis then y axis (part end times,
        accelerations, start velocities, start positions, final position; the layout of
        :func:`heuristics._core.bang_bang.axis_position`)."""
        return _kernels.flat_paths(self.packed, self.ends)


def _sync_paths_trusted(
    s0: FloatArray, s1: FloatArray, v0: FloatArray, v_max: float, a_max: float
) -> SyncPaths:
    """:class:`SyncPaths` for finite float64 ``s0``, ``s1``, ``v0`` (k, 2) and positive scalar
    limits (no argument checks): adaptVel, α bisection and the parts in one compiled loop
    (:func:`heuristics._bang_bang_kernels.sync_paths`, the operations of
    :class:`BangBang2DBatch`)."""
    packed, ends, total = _kernels.sync_paths(
        np.array(s0, dtype=np.float64),
        np.array(s1, dtype=np.float64),
        np.array(v0, dtype=np.float64),
        float(v_max),
        float(a_max),
        _INCREMENT_ARRAY,
        SYNC_ACCURACY,
        _alpha_tables(False)[1],
    )
    parts = _Parts(packed[0], packed[1], packed[2], packed[3], ends[0], ends[1].astype(np.int64))
    return SyncPaths(parts, total, packed, ends)


# ---------------------------------------------------------------------------------------------
# Rotation time (spec §6.4)
# ---------------------------------------------------------------------------------------------


def rotation_time(
    v0: ArrayLike, s0: ArrayLike, s2: ArrayLike, v_max: ArrayLike, a_max: ArrayLike
) -> FloatArray:
    """Time [s] to *reach* angle ``s2`` from ``s0`` [rad] with angular velocity ``v0`` [rad/s]
    (no stop at the end), under ``v_max`` [rad/s] and ``a_max`` [rad/s²] (spec §6.4).

    All arguments broadcast; the result has the broadcast shape. The robot accelerates towards
    the target up to ±v_max and cruises. Deviation from the reference: an angle difference of
    exactly 0 takes 0 s (the reference formula falls into its cruise branch and returns a
    positive time there, while any difference of ±1e-12 gives ~0 s).
    """
    v0_, s0_, s2_ = _finite(v0, "v0"), _finite(s0, "s0"), _finite(s2, "s2")
    vm, am = _positive(v_max, "v_max"), _positive(a_max, "a_max")
    return _rotation_time_trusted(v0_, s0_, s2_, vm, am)


def _rotation_time_trusted(
    v0_: FloatArray | float,
    s0_: FloatArray | float,
    s2_: FloatArray,
    vm: FloatArray | float,
    am: FloatArray | float,
) -> FloatArray:
    """:func:`rotation_time` for finite float64 arguments and positive limits (no checks)."""
    s = _normalize_angle(s2_ - s0_)
    v1 = np.where(s >= 0, vm, -vm)
    a = np.where(v0_ < v1, am, -am)
    t1 = (v1 - v0_) / a
    s1 = 0.5 * (v0_ + v1) * t1
    accelerating = (s > 0) == (s1 > s)
    q = np.sqrt(np.maximum(2 * a * s + v0_ * v0_, 0.0))
    t_acc = np.maximum(-(q + v0_) / a, (q - v0_) / a)
    t_cruise = t1 + np.abs((s - s1) / v1)
    result: FloatArray = np.where(s == 0.0, 0.0, np.where(accelerating, t_acc, t_cruise))
    return result
