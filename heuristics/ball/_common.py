"""Ball model parameters and the shared helpers of the trajectory classes (spec §2.1)."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics._core import flat
from heuristics._types import BoolArray, FloatArray
from heuristics.validation import check_numbers

IntArray = NDArray[np.intp]

DEFAULT_CHIP_ANGLE = math.pi / 4
"""Chip angle of the kicker [rad] (45°, spec §3.4)."""

_ROLLING_SLIP_TOL = flat.ROLLING_SLIP_TOL
_DIST_TOL = flat.DIST_TOL


# ---------------------------------------------------------------------------------------------
# Parameters
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BallParams:
    """Ball model parameters (spec §2.1, Decision 3: a running Sumatra on a Division A field).

    Attributes:
        radius: ball radius r [m].
        acc_slide: deceleration while sliding [m/s²], negative.
        acc_roll: deceleration while rolling [m/s²], negative.
        inertia_distribution: I = J / (m r²), 0.4 (solid) … 0.66 (hollow sphere); sets the
            sliding-to-rolling switch (speed ratio ``1 / (1 + I)`` for a kick without spin).
        chip_damping_xy_first_hop: xy speed factor at the first touchdown of a kick without spin.
        chip_damping_xy_other_hops: xy speed factor at every other touchdown.
        chip_damping_z: vertical speed factor at every touchdown (< 1).
        min_hop_height: hops lower than this [m] are treated as rolling.
        max_interceptable_height: robots can touch the ball below this height [m].
        gravity: g [m/s²], positive.

    The code defaults of the reference (chip dampings 0.8 / 0.85 / 0.47) are
    :meth:`code_defaults`. Unknown keys raise ``TypeError``; bad values ``ValueError``.
    """

    radius: float = 0.0215
    acc_slide: float = -3.0
    acc_roll: float = -0.26
    inertia_distribution: float = 0.5
    chip_damping_xy_first_hop: float = 0.75
    chip_damping_xy_other_hops: float = 0.95
    chip_damping_z: float = 0.5
    min_hop_height: float = 0.01
    max_interceptable_height: float = 0.15
    gravity: float = 9.81

    def __post_init__(self) -> None:
        check_numbers(self)
        for f in fields(self):
            object.__setattr__(self, f.name, float(getattr(self, f.name)))
        checks: dict[str, tuple[bool, str]] = {
            "radius": (self.radius > 0, "> 0"),
            "acc_slide": (self.acc_slide < 0, "< 0 (a deceleration)"),
            "acc_roll": (self.acc_roll < 0, "< 0 (a deceleration)"),
            "inertia_distribution": (self.inertia_distribution > 0, "> 0"),
            "chip_damping_xy_first_hop": (0 < self.chip_damping_xy_first_hop <= 1, "in (0, 1]"),
            "chip_damping_xy_other_hops": (0 < self.chip_damping_xy_other_hops <= 1, "in (0, 1]"),
            # z damping 1 would let a chip hop forever
            "chip_damping_z": (0 < self.chip_damping_z < 1, "in (0, 1)"),
            "min_hop_height": (self.min_hop_height > 0, "> 0"),
            "max_interceptable_height": (self.max_interceptable_height > 0, "> 0"),
            "gravity": (self.gravity > 0, "> 0"),
        }
        for name, (ok, accepted) in checks.items():
            if not ok:
                raise ValueError(f"{name} must be {accepted}, got {getattr(self, name)}")

    @classmethod
    def code_defaults(cls, **overrides: Any) -> BallParams:
        """The reference code defaults: chip dampings 0.8 (xy first), 0.85 (xy other), 0.47 (z)."""
        values: dict[str, Any] = {
            "chip_damping_xy_first_hop": 0.8,
            "chip_damping_xy_other_hops": 0.85,
            "chip_damping_z": 0.47,
        }
        values.update(overrides)
        return cls(**values)

    @property
    def switch_speed_ratio(self) -> float:
        """|v_switch| / |v0| of a flat kick without spin: ``1 / (1 + I)`` (2/3 for I = 0.5)."""
        return 1.0 / (1.0 + self.inertia_distribution)


_DEFAULT_PARAMS = BallParams()


def _params(params: BallParams | None) -> BallParams:
    if params is None:
        return _DEFAULT_PARAMS
    if not isinstance(params, BallParams):
        raise ValueError(f"params must be a BallParams, got {type(params).__name__}")
    return params


# ---------------------------------------------------------------------------------------------
# Input helpers
# ---------------------------------------------------------------------------------------------


def _as_float(value: ArrayLike, name: str) -> FloatArray:
    try:
        return np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {value!r}") from exc


def _as_vectors(value: ArrayLike, dim: int, name: str) -> FloatArray:
    """``value`` as finite float64 of shape ``(..., dim)``."""
    arr = _as_float(value, name)
    if arr.ndim == 0 or arr.shape[-1] != dim:
        raise ValueError(f"{name} must have shape (..., {dim}), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite (no NaN or inf)")
    return arr


def _as_times(value: ArrayLike, name: str = "t") -> FloatArray:
    """Query times: any shape, ±inf allowed, NaN rejected."""
    arr = _as_float(value, name)
    if np.isnan(arr).any():
        raise ValueError(f"{name} must not contain NaN")
    return arr


def _as_nonneg(value: ArrayLike, name: str, *, allow_inf: bool = False) -> FloatArray:
    """Non-negative query values (distances, speeds): any shape."""
    arr = _as_float(value, name)
    if np.isnan(arr).any() or (not allow_inf and np.isinf(arr).any()):
        raise ValueError(f"{name} must be finite (no NaN{'' if allow_inf else ' or inf'})")
    if (arr < 0).any():
        raise ValueError(f"{name} must be >= 0")
    return arr


def _broadcast_batch(name_shapes: list[tuple[str, tuple[int, ...]]]) -> tuple[int, ...]:
    try:
        return np.broadcast_shapes(*(shape for _, shape in name_shapes))
    except ValueError as exc:
        desc = ", ".join(f"{n} {s}" for n, s in name_shapes)
        raise ValueError(f"batch shapes do not broadcast: {desc}") from exc


def _norm(v: FloatArray) -> FloatArray:
    out: FloatArray = np.sqrt(np.sum(v * v, axis=-1))
    return out


def _unit(v: FloatArray) -> FloatArray:
    """Unit vectors along the last axis; the zero vector stays zero."""
    n = _norm(v)[..., None]
    out: FloatArray = np.divide(v, n, out=np.zeros_like(v), where=n > 0)
    return out


def _time_for_dist(speed: FloatArray, acc: FloatArray | float, dist: FloatArray) -> FloatArray:
    """Smallest t >= 0 with ``speed·t + acc·t²/2 = dist`` (caller guarantees it exists).

    Uses ``2d / (v + sqrt(v² + 2ad))`` (no cancellation); 0 where ``v`` and ``d`` are both 0.
    """
    root = np.sqrt(np.maximum(speed * speed + 2.0 * acc * dist, 0.0))
    den = speed + root
    out: FloatArray = np.divide(2.0 * dist, den, out=np.zeros_like(den), where=den > 0)
    return out


def _query(values: FloatArray, batch: tuple[int, ...]) -> tuple[FloatArray, IntArray, FloatArray]:
    """Query values (times, distances, speeds) broadcast against a trajectory batch ``B``, as
    the compiled loops take them: (the values flat (m,), the batch row of each (m,), both
    writable copies, so each kernel has one compiled signature; and the values broadcast to
    ``broadcast(values, B)``, whose shape the results take)."""
    if not batch:  # one trajectory: every value belongs to row 0
        return (
            np.array(values, dtype=np.float64).reshape(-1),
            np.zeros(values.size, np.intp),
            values,
        )
    shape = np.broadcast_shapes(values.shape, batch)
    rows = np.broadcast_to(np.arange(int(np.prod(batch)), dtype=np.intp).reshape(batch), shape)
    full = np.broadcast_to(values, shape)
    return np.array(full, dtype=np.float64).reshape(-1), np.array(rows).reshape(-1), full


def _arr(x: Any) -> FloatArray:
    """Numpy reductions on 0-d inputs return scalars; we always hand out arrays."""
    return np.asarray(x, dtype=np.float64)


# ---------------------------------------------------------------------------------------------
# Segments
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class TrajectorySegments:
    """A padded batch of straight xy travel segments and the time interval of each.

    Attributes:
        times: ``(*B, k, 2)`` (t_start, t_end) [s]; NaN where padded.
        points: ``(*B, k, 2, 2)`` (start xy, end xy) [m]; NaN where padded.
        count: ``(*B,)`` number of valid segments; the valid ones come first, in time order.
    """

    times: FloatArray
    points: FloatArray
    count: IntArray

    @property
    def t_start(self) -> FloatArray:
        """``(*B, k)`` start times [s]."""
        return self.times[..., 0]

    @property
    def t_end(self) -> FloatArray:
        """``(*B, k)`` end times [s]."""
        return self.times[..., 1]

    @property
    def start(self) -> FloatArray:
        """``(*B, k, 2)`` start points [m]."""
        return self.points[..., 0, :]

    @property
    def end(self) -> FloatArray:
        """``(*B, k, 2)`` end points [m]."""
        return self.points[..., 1, :]

    @property
    def valid(self) -> BoolArray:
        """``(*B, k)`` whether the entry is a segment (not padding)."""
        k = self.times.shape[-2]
        out: BoolArray = np.arange(k) < self.count[..., None]
        return out

    def to_list(self) -> list[tuple[float, float, FloatArray, FloatArray]]:
        """One trajectory (``B = ()``): ``[(t_start, t_end, start (2,), end (2,)), ...]``."""
        if self.count.ndim != 0:
            raise ValueError(
                f"to_list needs a single trajectory, got batch shape {self.count.shape}"
            )
        n = int(self.count)
        return [
            (float(self.times[i, 0]), float(self.times[i, 1]), self.points[i, 0], self.points[i, 1])
            for i in range(n)
        ]


def _compact_segments(
    times: FloatArray, points: FloatArray, valid: BoolArray
) -> TrajectorySegments:
    """Move valid entries to the front (stable), NaN the rest."""
    order = np.argsort(~valid, axis=-1, kind="stable")
    valid_c = np.take_along_axis(valid, order, axis=-1)
    times_c = np.take_along_axis(times, order[..., None], axis=-2)
    points_c = np.take_along_axis(points, order[..., None, None], axis=-3)
    times_c = np.where(valid_c[..., None], times_c, np.nan)
    points_c = np.where(valid_c[..., None, None], points_c, np.nan)
    count = np.sum(valid_c, axis=-1).astype(np.intp)
    return TrajectorySegments(times=times_c, points=points_c, count=np.asarray(count))
