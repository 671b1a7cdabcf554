"""Calibrated ball model (spec §2, §3): flat two-phase ball, chipped ball with hops, inverses.

SI units throughout (m, s, m/s, m/s², rad, rad/s); the spec's mm figures are converted here.

Batch convention (docs/internals.md, "ball.py — batch convention"). Both trajectory classes
accept a *batch* of initial states: ``pos`` of shape ``(*B, 2)`` (chip ``from_state``: ``(*B, 3)``)
and ``vel`` of shape ``(*B, 2)`` (chip: ``(*B, 3)``); the inputs broadcast against each other and
``B = ()`` is the single-trajectory case. Every query broadcasts its argument (``t``, ``d``, ``v``)
against ``B`` with numpy rules:

* ``pos_at(t)``, ``vel_at(t)``, ``acc_at(t)``: ``broadcast(t.shape, B) + (2,)`` (chip: ``+ (3,)``);
* ``spin_at(t)``: ``broadcast(t.shape, B) + (2,)``; ``abs_vel_at(t)``, ``dist_at(t)``,
  ``is_interceptable_at(t)``, ``is_rolling_at(t)``: ``broadcast(t.shape, B)``;
* ``time_by_dist(d)``, ``abs_vel_by_dist(d)``: ``broadcast(d.shape, B)``; ``time_by_vel(v)``:
  ``broadcast(v.shape, B)``;
* properties ``time_at_rest (*B,)``, ``final_pos (*B, 2)`` (chip ``(*B, 3)``), chip
  ``touchdown_locations (*B, n_hops, 2)`` (NaN padding);
* segments (``travel_segments``, ``rolling_segment``, ``interceptable_segments(height)``) are a
  :class:`TrajectorySegments`: ``times (*B, k, 2)`` = (t_start, t_end), ``points (*B, k, 2, 2)``
  = (start xy, end xy), ``count (*B,)``; valid entries first, NaN padding.

To evaluate ``n`` trajectories at ``m`` times each, build the batch with ``B = (n, 1)`` and pass
``t`` of shape ``(m,)`` (same times for all) or ``(n, m)``. Scalar results are 0-d arrays.
Times may be ±inf (t < 0 gives the initial state with zero acceleration, t = inf the rest
state); NaN and negative distances or speeds raise ``ValueError``.

The flat model is evaluated without any Python loop. The chip model precomputes, per trajectory, a
padded hop table of shape ``(*B, n_hops)`` with a loop over the hop index only (a handful of
hops); queries then gather from that table.

Also here: single-ball factories :func:`trajectory_from_kick`, :func:`trajectory_from_state`
(spec §3.5) and the consultant inverses (spec §2.4, §3.4), vectorised over their array
arguments: ``flat_kick_speed_for_dist``, ``flat_time_for_kick``, ``flat_vel_for_kick``,
``flat_vel_for_kick_by_time``, ``chip_kick_vel``, ``chip_kick_speed_for_touchdown``,
``chip_kick_speed_for_peak_height``, ``chip_time_for_kick``, ``chip_vel_for_kick``,
``chip_vel_for_kick_by_time``, ``chip_min_distance_over``, ``chip_max_distance_over``.

Conventions kept from the reference model (spec Decision 2): the flat-ball switch from sliding to
rolling is derived from the inertia distribution (not from the unused ``kSwitch`` 0.64), chip
``abs_vel`` means the horizontal (xy) speed, and the acceleration reported after the ball came to
rest is the rolling deceleration vector (the direction of the last motion).

Numerical conventions of our own (not quirks, just cleaner numerics than the reference):

* the inverses use the cancellation-free form ``t = 2d / (v + sqrt(v² + 2ad))`` and omit the
  reference's ``+1e-6 s`` nudge of rolling-phase times and its snap of rolling times below 1 ms
  to 0, so that ``time_by_dist(dist_at(t)) == t`` up to rounding (the spec's reference times in
  the rolling phase are therefore 1 µs larger than ours; the tests account for it explicitly);
* a distance counts as reachable up to 1 nm beyond the rest distance (``_DIST_TOL``) so that the
  rest point itself is not reported unreachable because of rounding.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
IntArray = NDArray[np.intp]

DEFAULT_CHIP_ANGLE = math.pi / 4
"""Chip angle of the kicker [rad] (45°, spec §3.4)."""

_ROLLING_SLIP_TOL = 1e-5
"""|contact-point velocity| [m/s] below which a ball counts as already rolling (spec: 0.01 mm/s)."""
_DIST_TOL = 1e-9
"""Distances [m] up to this much beyond the rest distance still count as reachable."""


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
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise ValueError(f"{f.name} must be a real number, got {value!r}")
            value = float(value)
            if not math.isfinite(value):
                raise ValueError(f"{f.name} must be finite, got {value}")
            object.__setattr__(self, f.name, value)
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


# ---------------------------------------------------------------------------------------------
# Flat ball
# ---------------------------------------------------------------------------------------------


class FlatBallTrajectory:
    """Flat (straight-kick) ball with a sliding and a rolling phase (spec §2.2, §2.3).

    ``FlatBallTrajectory(pos, vel, spin=None, params=None)``: ``pos`` ``(*B, 2)`` [m], ``vel``
    ``(*B, 2)`` [m/s], ``spin`` ``(*B, 2)`` [rad/s] (positive spin goes with positive linear
    velocity: a rolling ball has ``spin = vel / r``; ``None`` = no spin). The three broadcast to
    the batch shape ``B``. Prefer :meth:`from_kick` (no spin) and :meth:`from_rolling`.

    While sliding the ball decelerates with ``acc_slide`` against the slip of its contact point
    until the contact point sticks (for a kick without spin after ``|v0|·I / ((1 + I)·|acc_slide|)``
    at speed ``|v0| / (1 + I)``); then it rolls with ``acc_roll`` until it stops.

    The distance and speed inverses (``time_by_dist``, ``time_by_vel``, ...) treat the sliding
    phase as a straight deceleration along ``vel``: exact without spin, for a rolling ball and
    for spin parallel to ``vel``; approximate for side spin (the sliding path then curves).
    """

    def __init__(
        self,
        pos: ArrayLike,
        vel: ArrayLike,
        spin: ArrayLike | None = None,
        params: BallParams | None = None,
    ) -> None:
        self.params = _params(params)
        p0 = _as_vectors(pos, 2, "pos")
        v0 = _as_vectors(vel, 2, "vel")
        w0 = np.zeros(2) if spin is None else _as_vectors(spin, 2, "spin")
        if p0.shape == v0.shape == w0.shape == (2,):
            self._init_single(p0, v0, w0)
            return
        shape = _broadcast_batch(
            [("pos", p0.shape[:-1]), ("vel", v0.shape[:-1]), ("spin", w0.shape[:-1])]
        )
        self._shape = shape
        self._p0: FloatArray = np.array(np.broadcast_to(p0, (*shape, 2)))
        self._v0: FloatArray = np.array(np.broadcast_to(v0, (*shape, 2)))
        self._w0: FloatArray = np.array(np.broadcast_to(w0, (*shape, 2)))

        prm = self.params
        r, a_s, a_r, inertia = prm.radius, prm.acc_slide, prm.acc_roll, prm.inertia_distribution
        slip = self._v0 - self._w0 * r
        slip_speed = _norm(slip)
        rolling = (slip_speed < _ROLLING_SLIP_TOL)[..., None]
        self._speed0: FloatArray = _norm(self._v0)
        self._a_slide: FloatArray = np.where(rolling, _unit(self._v0) * a_r, _unit(slip) * a_s)
        self._a_slide_spin: FloatArray = np.where(
            rolling, self._a_slide / r, self._a_slide / (r * inertia)
        )
        # The slip shrinks at |acc_slide|·(1 + 1/I); this is the reference's component ratio
        # slideVel / aSlideVec written with norms (the two vectors are parallel).
        self._t_switch: FloatArray = np.where(
            rolling[..., 0], 0.0, slip_speed * (inertia / (1.0 + inertia)) / -a_s
        )
        ts = self._t_switch[..., None]
        self._v_switch: FloatArray = self._v0 + self._a_slide * ts
        self._p_switch: FloatArray = self._p0 + self._v0 * ts + 0.5 * self._a_slide * ts * ts
        self._speed_switch: FloatArray = _norm(self._v_switch)
        self._u_switch: FloatArray = _unit(self._v_switch)
        self._a_roll: FloatArray = self._u_switch * a_r
        self._t_roll: FloatArray = self._speed_switch / -a_r
        self._t_rest: FloatArray = self._t_switch + self._t_roll
        self._d_switch: FloatArray = 0.5 * (self._speed0 + self._speed_switch) * self._t_switch
        self._d_roll: FloatArray = self._speed_switch * self._speed_switch / (-2.0 * a_r)
        self._p_rest: FloatArray = self._p_switch + self._u_switch * self._d_roll[..., None]
        # mean rate of change of the speed while sliding (= acc_slide without spin)
        self._a_slide_along: FloatArray = np.divide(
            self._speed_switch - self._speed0,
            self._t_switch,
            out=np.full(shape, a_s),
            where=self._t_switch > 0,
        )

    def _init_single(self, p0: FloatArray, v0: FloatArray, w0: FloatArray) -> None:
        """``__init__`` for one ball (batch shape ``()``), in Python floats: the same IEEE
        operations in the same order as the array code (a frame builds one such trajectory,
        where the array code's ~40 tiny numpy calls cost more than the physics)."""
        prm = self.params
        r, a_s, a_r, inertia = prm.radius, prm.acc_slide, prm.acc_roll, prm.inertia_distribution
        px, py = float(p0[0]), float(p0[1])
        vx, vy = float(v0[0]), float(v0[1])
        wx, wy = float(w0[0]), float(w0[1])
        sx, sy = vx - wx * r, vy - wy * r
        slip_speed = math.sqrt(sx * sx + sy * sy)
        rolling = slip_speed < _ROLLING_SLIP_TOL
        speed0 = math.sqrt(vx * vx + vy * vy)
        if rolling:
            ux, uy = (vx / speed0, vy / speed0) if speed0 > 0 else (0.0, 0.0)
            ax, ay = ux * a_r, uy * a_r
            spin_x, spin_y = ax / r, ay / r
            t_switch = 0.0
        else:
            ux, uy = (sx / slip_speed, sy / slip_speed) if slip_speed > 0 else (0.0, 0.0)
            ax, ay = ux * a_s, uy * a_s
            spin_x, spin_y = ax / (r * inertia), ay / (r * inertia)
            t_switch = slip_speed * (inertia / (1.0 + inertia)) / -a_s
        ts = t_switch
        vsx, vsy = vx + ax * ts, vy + ay * ts
        psx = px + vx * ts + 0.5 * ax * ts * ts
        psy = py + vy * ts + 0.5 * ay * ts * ts
        speed_switch = math.sqrt(vsx * vsx + vsy * vsy)
        if speed_switch > 0:
            usx, usy = vsx / speed_switch, vsy / speed_switch
        else:
            usx, usy = 0.0, 0.0
        t_roll = speed_switch / -a_r
        d_roll = speed_switch * speed_switch / (-2.0 * a_r)
        self._shape = ()
        self._p0 = np.array([px, py])
        self._v0 = np.array([vx, vy])
        self._w0 = np.array([wx, wy])
        self._speed0 = np.asarray(speed0, dtype=np.float64)
        self._a_slide = np.array([ax, ay])
        self._a_slide_spin = np.array([spin_x, spin_y])
        self._t_switch = np.asarray(t_switch, dtype=np.float64)
        self._v_switch = np.array([vsx, vsy])
        self._p_switch = np.array([psx, psy])
        self._speed_switch = np.asarray(speed_switch, dtype=np.float64)
        self._u_switch = np.array([usx, usy])
        self._a_roll = np.array([usx * a_r, usy * a_r])
        self._t_roll = np.asarray(t_roll, dtype=np.float64)
        self._t_rest = np.asarray(t_switch + t_roll, dtype=np.float64)
        self._d_switch = np.asarray(0.5 * (speed0 + speed_switch) * t_switch, dtype=np.float64)
        self._d_roll = np.asarray(d_roll, dtype=np.float64)
        self._p_rest = np.array([psx + usx * d_roll, psy + usy * d_roll])
        along = (speed_switch - speed0) / t_switch if t_switch > 0 else a_s
        self._a_slide_along = np.asarray(along, dtype=np.float64)

    # ---- construction -----------------------------------------------------------------------

    @classmethod
    def from_kick(
        cls,
        pos: ArrayLike,
        vel: ArrayLike,
        params: BallParams | None = None,
        spin: ArrayLike | None = None,
    ) -> FlatBallTrajectory:
        """A ball kicked at ``pos`` ``(*B, 2)`` with ``vel`` ``(*B, 2)``; no spin unless given."""
        return cls(pos, vel, spin, params)

    @classmethod
    def from_rolling(
        cls, pos: ArrayLike, vel: ArrayLike, params: BallParams | None = None
    ) -> FlatBallTrajectory:
        """A ball already rolling (spin = vel / r, so no sliding phase)."""
        prm = _params(params)
        v = _as_vectors(vel, 2, "vel")
        return cls(pos, v, v / prm.radius, prm)

    def with_adjusted_initial_pos(self, pos_now: ArrayLike, t: ArrayLike) -> FlatBallTrajectory:
        """The same motion shifted so that the ball is at ``pos_now`` ``(*B, 2)`` at the finite
        time ``t`` (broadcasting against ``B``); spec §2.3 ``withAdjustedInitialPos``."""
        p_now = _as_vectors(pos_now, 2, "pos_now")
        tt = _as_times(t)
        if not np.all(np.isfinite(tt)):
            raise ValueError("t must be finite")
        shift = p_now - self.pos_at(tt)
        return FlatBallTrajectory(self._p0 + shift, self._v0, self._w0, self.params)

    def __getitem__(self, index: Any) -> FlatBallTrajectory:
        """Select trajectories of the batch with numpy indexing on the batch axes."""
        return FlatBallTrajectory(self._p0[index], self._v0[index], self._w0[index], self.params)

    # ---- properties -------------------------------------------------------------------------

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """The batch shape ``B``."""
        return self._shape

    @property
    def initial_pos(self) -> FloatArray:
        """``(*B, 2)`` [m]."""
        return self._p0

    @property
    def initial_vel(self) -> FloatArray:
        """``(*B, 2)`` [m/s]."""
        return self._v0

    @property
    def initial_spin(self) -> FloatArray:
        """``(*B, 2)`` [rad/s]."""
        return self._w0

    @property
    def t_switch(self) -> FloatArray:
        """``(*B,)`` time the ball starts rolling [s] (0 if it already rolls)."""
        return _arr(self._t_switch)

    @property
    def pos_switch(self) -> FloatArray:
        """``(*B, 2)`` position where rolling starts [m]."""
        return self._p_switch

    @property
    def vel_switch(self) -> FloatArray:
        """``(*B, 2)`` velocity when rolling starts [m/s]."""
        return self._v_switch

    @property
    def dist_switch(self) -> FloatArray:
        """``(*B,)`` distance travelled while sliding [m]."""
        return _arr(self._d_switch)

    @property
    def time_at_rest(self) -> FloatArray:
        """``(*B,)`` time the ball stops [s]."""
        return _arr(self._t_rest)

    @property
    def final_pos(self) -> FloatArray:
        """``(*B, 2)`` rest position [m]."""
        return self._p_rest

    @property
    def dist_at_rest(self) -> FloatArray:
        """``(*B,)`` total travel distance [m]."""
        return _arr(self._d_switch + self._d_roll)

    @property
    def travel_segments(self) -> TrajectorySegments:
        """``[p0 → p_switch, p_switch → p_rest]`` with times ``[0, t_switch], [t_switch, t_rest]``.

        Only the second one when the ball already rolls (``t_switch = 0``); shapes
        ``times (*B, 2, 2)``, ``points (*B, 2, 2, 2)`` (see :class:`TrajectorySegments`).
        """
        zeros = np.zeros(self._shape)
        times = np.stack(
            [np.stack([zeros, self._t_switch], -1), np.stack([self._t_switch, self._t_rest], -1)],
            axis=-2,
        )
        points = np.stack(
            [
                np.stack([self._p0, self._p_switch], -2),
                np.stack([self._p_switch, self._p_rest], -2),
            ],
            axis=-3,
        )
        valid = np.stack([self._t_switch > 0, np.ones(self._shape, dtype=bool)], axis=-1)
        return _compact_segments(times, points, valid)

    def interceptable_segments(self, height: float | None = None) -> TrajectorySegments:
        """A flat ball is always reachable: the :attr:`travel_segments` (``height`` is ignored)."""
        del height
        return self.travel_segments

    @property
    def rolling_segment(self) -> TrajectorySegments:
        """``p_switch → p_rest`` with times ``[t_switch, t_rest]`` (k = 1)."""
        times = np.stack([self._t_switch, self._t_rest], axis=-1)[..., None, :]
        points = np.stack([self._p_switch, self._p_rest], axis=-2)[..., None, :, :]
        return TrajectorySegments(
            times=times, points=points, count=np.ones(self._shape, dtype=np.intp)
        )

    def is_interceptable_at(self, t: ArrayLike) -> BoolArray:
        """Always True for a flat ball, ``broadcast(t, B)``."""
        tt, _, _ = self._phase_times(t)
        return np.ones(tt.shape, dtype=bool)

    def is_rolling_at(self, t: ArrayLike) -> BoolArray:
        """Whether the ball rolls (``t >= t_switch``; also at rest), ``broadcast(t, B)``."""
        tt, _, _ = self._phase_times(t)
        out: BoolArray = tt >= self._t_switch
        return out

    # ---- state at time t ----------------------------------------------------------------------

    def _phase_times(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """(t, time spent sliding, time spent rolling), each ``broadcast(t, B)``."""
        tt = _as_times(t)
        if self._shape:  # (one ball: t already has the broadcast shape)
            shape = np.broadcast_shapes(tt.shape, self._shape)
            tt = np.broadcast_to(tt, shape)
        # np.clip's values (t is never NaN here, and t_switch <= t_rest), without its dispatch
        s = np.minimum(np.maximum(tt, 0.0), self._t_switch)
        tau = np.minimum(np.maximum(tt, self._t_switch), self._t_rest) - self._t_switch
        return tt, s, tau

    def pos_at(self, t: ArrayLike) -> FloatArray:
        """Position [m], ``broadcast(t, B) + (2,)``; the initial position for t < 0."""
        _, s, tau = self._phase_times(t)
        s2, tau2 = s[..., None], tau[..., None]
        out: FloatArray = (
            self._p0
            + s2 * (self._v0 + 0.5 * self._a_slide * s2)
            + tau2 * (self._v_switch + 0.5 * self._a_roll * tau2)
        )
        return out

    def vel_at(self, t: ArrayLike) -> FloatArray:
        """Velocity [m/s], ``broadcast(t, B) + (2,)``; 0 after rest."""
        tt, s, tau = self._phase_times(t)
        v = self._v0 + self._a_slide * s[..., None] + self._a_roll * tau[..., None]
        out: FloatArray = np.where((tt >= self._t_rest)[..., None], 0.0, v)
        return out

    def acc_at(self, t: ArrayLike) -> FloatArray:
        """Acceleration [m/s²], ``broadcast(t, B) + (2,)``: 0 for t < 0, the rolling
        deceleration vector also after rest (reference convention)."""
        tt, _, _ = self._phase_times(t)
        tt2 = tt[..., None]
        out: FloatArray = np.where(
            tt2 < 0, 0.0, np.where(tt2 < self._t_switch[..., None], self._a_slide, self._a_roll)
        )
        return out

    def spin_at(self, t: ArrayLike) -> FloatArray:
        """Spin [rad/s], ``broadcast(t, B) + (2,)`` (``vel / r`` once rolling)."""
        tt, _, _ = self._phase_times(t)
        tt2 = tt[..., None]
        sliding = self._w0 - self._a_slide_spin * tt2
        rolling = self.vel_at(t) / self.params.radius
        out: FloatArray = np.where(
            tt2 < 0, self._w0, np.where(tt2 < self._t_switch[..., None], sliding, rolling)
        )
        return out

    def abs_vel_at(self, t: ArrayLike) -> FloatArray:
        """Speed [m/s], ``broadcast(t, B)``."""
        return _arr(_norm(self.vel_at(t)))

    def dist_at(self, t: ArrayLike) -> FloatArray:
        """Distance from the initial position [m], ``broadcast(t, B)``."""
        return _arr(_norm(self.pos_at(t) - self._p0))

    # ---- inverses -----------------------------------------------------------------------------

    def time_by_dist(self, d: ArrayLike) -> FloatArray:
        """Time [s] at which the ball is ``d`` [m] from its initial position, ``broadcast(d, B)``;
        ``inf`` where the ball stops before (spec §2.3)."""
        dd = _as_nonneg(d, "d", allow_inf=True)
        shape = np.broadcast_shapes(dd.shape, self._shape)
        dd = np.broadcast_to(dd, shape)
        sliding = dd < self._d_switch
        t_slide = _time_for_dist(self._speed0, self._a_slide_along, np.minimum(dd, self._d_switch))
        p = np.clip(dd - self._d_switch, 0.0, self._d_roll)
        t_roll = self._t_switch + _time_for_dist(self._speed_switch, self.params.acc_roll, p)
        reachable = dd <= self._d_switch + self._d_roll + _DIST_TOL
        return _arr(np.where(sliding, t_slide, np.where(reachable, t_roll, np.inf)))

    def time_by_pos(self, p: ArrayLike) -> FloatArray:
        """``time_by_dist(|p - p0|)`` for points ``p`` ``(..., 2)`` assumed on the travel line."""
        pp = _as_vectors(p, 2, "p")
        return self.time_by_dist(_norm(pp - self._p0))

    def time_by_vel(self, v: ArrayLike) -> FloatArray:
        """Time [s] at which the speed has dropped to ``v`` [m/s], ``broadcast(v, B)``: 0 if ``v``
        exceeds the initial speed, ``time_at_rest`` for ``v = 0`` (spec §2.3)."""
        vv = _as_nonneg(v, "v")
        shape = np.broadcast_shapes(vv.shape, self._shape)
        vv = np.broadcast_to(vv, shape)
        t_slide = (self._speed0 - vv) / -self.params.acc_slide
        t_roll = self._t_switch + (self._speed_switch - vv) / -self.params.acc_roll
        out = np.where(vv > self._speed0, 0.0, np.where(vv > self._speed_switch, t_slide, t_roll))
        return _arr(out)

    def abs_vel_by_dist(self, d: ArrayLike) -> FloatArray:
        """Speed [m/s] when the ball is ``d`` [m] from its start, ``broadcast(d, B)``; 0 where
        unreachable."""
        return self.abs_vel_at(self.time_by_dist(d))

    def pos_by_vel(self, v: ArrayLike) -> FloatArray:
        """Position where the speed has dropped to ``v``, ``broadcast(v, B) + (2,)``."""
        return self.pos_at(self.time_by_vel(v))


# ---------------------------------------------------------------------------------------------
# Chip ball
# ---------------------------------------------------------------------------------------------


class ChipBallTrajectory:
    """Chipped ball: ballistic hops with damped touchdowns, then rolling (spec §3.1–§3.3).

    Prefer :meth:`from_kick` and :meth:`from_state`. The constructor describes the *current hop*:
    ``kick_pos`` ``(*B, 2)`` [m] and ``kick_vel`` ``(*B, 3)`` [m/s] are the launch point and
    velocity of that hop, launched ``t_in_air`` ``(*B,)`` [s] before t = 0; ``spin`` ``(*B, 2)``
    [rad/s] (``None`` = no spin) picks the xy damping of the first touchdown:
    ``chip_damping_xy_first_hop`` only for a ball without spin, ``chip_damping_xy_other_hops``
    otherwise (after a touchdown the spin is ``v_xy / r``). ``initial_pos`` ``(*B, 3)`` and
    ``initial_vel`` ``(*B, 3)`` are the state reported for t < 0 (default: the model at t = 0).

    Hops lower than ``min_hop_height`` are not modelled: from the last real touchdown on the ball
    rolls with ``acc_roll`` (no sliding phase). Positions, velocities, accelerations have 3
    components (z up); speeds and distances are horizontal (xy).

    Hop table (padded to ``n_hops``, the largest number of real hops in the batch; padding has
    ``hop_valid`` False): ``hop_t_launch``, ``hop_t_fly``, ``hop_vz`` ``(*B, n_hops)``,
    ``hop_pos`` (launch xy), ``hop_vel_xy`` ``(*B, n_hops, 2)``. It is built by a loop over the
    hop index only, vectorised over the batch.
    """

    def __init__(
        self,
        kick_pos: ArrayLike,
        kick_vel: ArrayLike,
        params: BallParams | None = None,
        spin: ArrayLike | None = None,
        t_in_air: ArrayLike = 0.0,
        initial_pos: ArrayLike | None = None,
        initial_vel: ArrayLike | None = None,
    ) -> None:
        self.params = _params(params)
        kp = _as_vectors(kick_pos, 2, "kick_pos")
        kv = _as_vectors(kick_vel, 3, "kick_vel")
        w0 = np.zeros(2) if spin is None else _as_vectors(spin, 2, "spin")
        tia = _as_float(t_in_air, "t_in_air")
        if not np.all(np.isfinite(tia)) or (tia < 0).any():
            raise ValueError("t_in_air must be finite and >= 0")
        if (kv[..., 2] < 0).any():
            raise ValueError("kick_vel must have z >= 0 (the launch of a hop goes up)")
        named = [
            ("kick_pos", kp.shape[:-1]),
            ("kick_vel", kv.shape[:-1]),
            ("spin", w0.shape[:-1]),
            ("t_in_air", tia.shape),
        ]
        ip = iv = None
        if initial_pos is not None:
            ip = _as_vectors(initial_pos, 3, "initial_pos")
            named.append(("initial_pos", ip.shape[:-1]))
        if initial_vel is not None:
            iv = _as_vectors(initial_vel, 3, "initial_vel")
            named.append(("initial_vel", iv.shape[:-1]))
        shape = _broadcast_batch(named)
        self._shape = shape
        self._kick_pos: FloatArray = np.array(np.broadcast_to(kp, (*shape, 2)))
        self._kick_vel: FloatArray = np.array(np.broadcast_to(kv, (*shape, 3)))
        self._spin0: FloatArray = np.array(np.broadcast_to(w0, (*shape, 2)))
        self._t_in_air: FloatArray = np.array(np.broadcast_to(tia, shape))
        self._build_hops()
        if ip is None:
            ip = self._model_pos(np.zeros(shape))
        if iv is None:
            iv = self._model_vel(np.zeros(shape))
        self._init_pos: FloatArray = np.array(np.broadcast_to(ip, (*shape, 3)))
        self._init_vel: FloatArray = np.array(np.broadcast_to(iv, (*shape, 3)))

    def _build_hops(self) -> None:
        prm = self.params
        g, shape = prm.gravity, self._shape
        pos = self._kick_pos.copy()
        vxy = self._kick_vel[..., :2].copy()
        vz = self._kick_vel[..., 2].copy()
        t_now = -self._t_in_air
        spinning = np.any(self._spin0 != 0, axis=-1)
        active = np.ones(shape, dtype=bool)
        rows: list[
            tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, BoolArray]
        ] = []
        # One iteration per hop index (vertical speed shrinks geometrically: a handful of hops).
        while True:
            real = active & (vz * vz / (2.0 * g) > prm.min_hop_height)
            if not real.any():
                break
            t_fly = np.where(real, 2.0 * vz / g, 0.0)
            rows.append((t_now, pos, vxy, np.where(real, vz, 0.0), t_fly, real))
            pos = pos + vxy * t_fly[..., None]
            t_now = t_now + t_fly
            # after the first touchdown the ball spins (v_xy / r) unless it has no xy speed, in
            # which case the xy factor multiplies zero anyway
            first = ~spinning if len(rows) == 1 else np.zeros(shape, dtype=bool)
            damp_xy = np.where(first, prm.chip_damping_xy_first_hop, prm.chip_damping_xy_other_hops)
            vxy = np.where(real[..., None], vxy * damp_xy[..., None], vxy)
            vz = np.where(real, vz * prm.chip_damping_z, vz)
            active = real
        n = len(rows)
        if n:
            self._hop_t_launch: FloatArray = np.stack([r[0] for r in rows], axis=-1)
            self._hop_pos: FloatArray = np.stack([r[1] for r in rows], axis=-2)
            self._hop_vel_xy: FloatArray = np.stack([r[2] for r in rows], axis=-2)
            self._hop_vz: FloatArray = np.stack([r[3] for r in rows], axis=-1)
            self._hop_t_fly: FloatArray = np.stack([r[4] for r in rows], axis=-1)
            self._hop_valid: BoolArray = np.stack([r[5] for r in rows], axis=-1)
        else:
            self._hop_t_launch = np.zeros((*shape, 0))
            self._hop_pos = np.zeros((*shape, 0, 2))
            self._hop_vel_xy = np.zeros((*shape, 0, 2))
            self._hop_vz = np.zeros((*shape, 0))
            self._hop_t_fly = np.zeros((*shape, 0))
            self._hop_valid = np.zeros((*shape, 0), dtype=bool)
        self._n_hops = n
        self._hop_count: IntArray = np.sum(self._hop_valid, axis=-1).astype(np.intp)
        self._hop_speed: FloatArray = _norm(self._hop_vel_xy)
        # touchdown times; +inf on padding so that "touchdown <= t" counts real hops only
        self._hop_t_land: FloatArray = np.where(
            self._hop_valid, self._hop_t_launch + self._hop_t_fly, np.inf
        )
        parts = self._hop_speed * self._hop_t_fly
        self._hop_dist_part: FloatArray = parts
        self._roll_t0: FloatArray = t_now
        self._roll_pos: FloatArray = pos
        self._roll_speed: FloatArray = _norm(vxy)
        self._roll_dir: FloatArray = _unit(vxy)
        self._roll_dur: FloatArray = self._roll_speed / -prm.acc_roll
        self._t_rest: FloatArray = t_now + self._roll_dur
        self._roll_len: FloatArray = self._roll_speed * self._roll_speed / (-2.0 * prm.acc_roll)
        self._p_rest: FloatArray = pos + self._roll_dir * self._roll_len[..., None]
        # distances along the xy line measured from the kick point (initial pos handled in the
        # distance queries by subtracting the offset of the current hop)
        cum = np.cumsum(parts, axis=-1)
        self._hop_dist_end_kick: FloatArray = np.where(self._hop_valid, cum, np.inf)
        self._hop_dist_start_kick: FloatArray = cum - parts
        self._roll_dist0_kick: FloatArray = cum[..., -1] if n else np.zeros(shape, dtype=np.float64)

    # ---- construction -----------------------------------------------------------------------

    @classmethod
    def from_kick(
        cls,
        pos: ArrayLike,
        vel3: ArrayLike,
        params: BallParams | None = None,
        spin: ArrayLike | None = None,
    ) -> ChipBallTrajectory:
        """A chip kicked from the ground at ``pos`` ``(*B, 2)`` with ``vel3`` ``(*B, 3)``
        (``vz >= 0``); no spin unless given (so the first touchdown uses the first-hop damping)."""
        p = _as_vectors(pos, 2, "pos")
        v = _as_vectors(vel3, 3, "vel3")
        if (v[..., 2] < 0).any():
            raise ValueError("vel3 must have z >= 0 for a kick from the ground")
        p3 = np.concatenate([p, np.zeros((*p.shape[:-1], 1))], axis=-1)
        return cls(p, v, params, spin, 0.0, initial_pos=p3, initial_vel=v)

    @classmethod
    def from_state(
        cls,
        pos3: ArrayLike,
        vel3: ArrayLike,
        params: BallParams | None = None,
        spin: ArrayLike | None = None,
    ) -> ChipBallTrajectory:
        """A ball currently at ``pos3`` ``(*B, 3)`` (z >= 0) moving with ``vel3`` ``(*B, 3)``.

        The launch of the current hop is reconstructed (spec §3.1): ``vz_kick = sqrt(vz² + 2gz)``,
        launched ``(vz_kick - vz) / g`` ago from ``pos_xy - vel_xy·(that time)``. Pass the current
        ``spin`` (``vel_xy / r`` after any touchdown) to get the later-hop damping right.
        """
        prm = _params(params)
        p = _as_vectors(pos3, 3, "pos3")
        v = _as_vectors(vel3, 3, "vel3")
        if (p[..., 2] < 0).any():
            raise ValueError("pos3 must have z >= 0")
        g = prm.gravity
        vz_kick = np.sqrt(v[..., 2] ** 2 + 2.0 * g * p[..., 2])
        tau = (vz_kick - v[..., 2]) / g
        shape = np.broadcast_shapes(p.shape[:-1], v.shape[:-1])
        kick_pos = p[..., :2] - v[..., :2] * tau[..., None]
        kick_vel = np.concatenate(
            [np.broadcast_to(v[..., :2], (*shape, 2)), vz_kick[..., None]], axis=-1
        )
        return cls(kick_pos, kick_vel, prm, spin, tau, initial_pos=p, initial_vel=v)

    def __getitem__(self, index: Any) -> ChipBallTrajectory:
        """Select trajectories of the batch with numpy indexing on the batch axes."""
        return ChipBallTrajectory(
            self._kick_pos[index],
            self._kick_vel[index],
            self.params,
            self._spin0[index],
            self._t_in_air[index],
            initial_pos=self._init_pos[index],
            initial_vel=self._init_vel[index],
        )

    # ---- properties -------------------------------------------------------------------------

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """The batch shape ``B``."""
        return self._shape

    @property
    def initial_pos(self) -> FloatArray:
        """``(*B, 3)`` position at t = 0 [m]."""
        return self._init_pos

    @property
    def initial_vel(self) -> FloatArray:
        """``(*B, 3)`` velocity at t = 0 [m/s]."""
        return self._init_vel

    @property
    def kick_pos(self) -> FloatArray:
        """``(*B, 2)`` launch point of the current hop [m]."""
        return self._kick_pos

    @property
    def kick_vel(self) -> FloatArray:
        """``(*B, 3)`` launch velocity of the current hop [m/s]."""
        return self._kick_vel

    @property
    def t_in_air(self) -> FloatArray:
        """``(*B,)`` time since the launch of the current hop [s]."""
        return _arr(self._t_in_air)

    @property
    def n_hops(self) -> int:
        """Padded length of the hop table (the most real hops of any trajectory)."""
        return self._n_hops

    @property
    def hop_count(self) -> IntArray:
        """``(*B,)`` number of real hops (higher than ``min_hop_height``)."""
        return np.asarray(self._hop_count)

    @property
    def hop_valid(self) -> BoolArray:
        """``(*B, n_hops)`` whether the table entry is a real hop."""
        return self._hop_valid

    @property
    def hop_t_launch(self) -> FloatArray:
        """``(*B, n_hops)`` launch times [s] (negative for the current hop of a state)."""
        return self._hop_t_launch

    @property
    def hop_t_fly(self) -> FloatArray:
        """``(*B, n_hops)`` flight times [s] (0 on padding)."""
        return self._hop_t_fly

    @property
    def hop_pos(self) -> FloatArray:
        """``(*B, n_hops, 2)`` launch points [m]."""
        return self._hop_pos

    @property
    def hop_vel_xy(self) -> FloatArray:
        """``(*B, n_hops, 2)`` xy velocity during each hop [m/s]."""
        return self._hop_vel_xy

    @property
    def hop_vz(self) -> FloatArray:
        """``(*B, n_hops)`` vertical launch speed [m/s] (0 on padding)."""
        return self._hop_vz

    @property
    def hop_heights(self) -> FloatArray:
        """``(*B, n_hops)`` peak heights ``vz² / 2g`` [m], NaN on padding."""
        h = self._hop_vz**2 / (2.0 * self.params.gravity)
        return np.where(self._hop_valid, h, np.nan)

    @property
    def time_at_rest(self) -> FloatArray:
        """``(*B,)`` time the ball stops [s]."""
        return _arr(self._t_rest)

    @property
    def final_pos(self) -> FloatArray:
        """``(*B, 3)`` rest position [m] (z = 0)."""
        return np.concatenate([self._p_rest, np.zeros((*self._shape, 1))], axis=-1)

    @property
    def touchdown_locations(self) -> FloatArray:
        """``(*B, n_hops, 2)`` xy landing points of the real hops [m], in order, NaN-padded.

        For a reconstructed state the first one is the landing of the current hop. A single
        trajectory gives ``(n_touchdowns, 2)`` without padding.
        """
        land = self._hop_pos + self._hop_vel_xy * self._hop_t_fly[..., None]
        return np.where(self._hop_valid[..., None], land, np.nan)

    @property
    def touchdown_times(self) -> FloatArray:
        """``(*B, n_hops)`` landing times [s], NaN-padded."""
        return np.where(self._hop_valid, self._hop_t_land, np.nan)

    @property
    def rolling_segment(self) -> TrajectorySegments:
        """Last touchdown → rest with times ``[t_last_touchdown, t_rest]`` (k = 1); the initial
        position and t = 0 if the ball does not hop at all."""
        has_hops = self._hop_count > 0
        start = np.where(has_hops[..., None], self._roll_pos, self._init_pos[..., :2])
        t0 = np.where(has_hops, np.maximum(self._roll_t0, 0.0), 0.0)
        times = np.stack([t0, self._t_rest], axis=-1)[..., None, :]
        points = np.stack([start, self._p_rest], axis=-2)[..., None, :, :]
        return TrajectorySegments(
            times=times, points=points, count=np.ones(self._shape, dtype=np.intp)
        )

    @property
    def travel_segments(self) -> TrajectorySegments:
        """The whole xy travel line: initial position → rest, ``[0, t_rest]`` (k = 1)."""
        times = np.stack([np.zeros(self._shape), self._t_rest], axis=-1)[..., None, :]
        points = np.stack([self._init_pos[..., :2], self._p_rest], axis=-2)[..., None, :, :]
        return TrajectorySegments(
            times=times, points=points, count=np.ones(self._shape, dtype=np.intp)
        )

    def interceptable_segments(self, height: float | None = None) -> TrajectorySegments:
        """The parts of the path (from t = 0 on) below ``height`` [m] (default
        ``max_interceptable_height``), spec §3.3.

        Returns ``times (*B, k, 2)`` (t_start, t_end) and ``points (*B, k, 2, 2)`` xy, valid
        entries first, NaN padding, with ``k = 1 + (most hops above height)``. The last segment
        always ends at rest. Hops lower than ``height`` are entirely interceptable.
        """
        h = self.params.max_interceptable_height if height is None else height
        if isinstance(h, bool) or not isinstance(h, numbers.Real) or not 0 < h < math.inf:
            raise ValueError(f"height must be a finite number > 0 [m], got {height!r}")
        g = self.params.gravity
        vz = self._hop_vz
        high = self._hop_valid & (vz * vz / (2.0 * g) > h)
        n_high = np.sum(high, axis=-1)
        k_high = int(np.max(n_high, initial=0))
        vz = vz[..., :k_high]
        root = np.sqrt(np.maximum(vz * vz - 2.0 * g * h, 0.0))
        launch_t = self._hop_t_launch[..., :k_high]
        launch_p = self._hop_pos[..., :k_high, :]
        vxy = self._hop_vel_xy[..., :k_high, :]
        t_up = launch_t + (vz - root) / g  # rises above h
        t_down = np.maximum(launch_t + (vz + root) / g, 0.0)  # falls below h (not before now)
        p_up = launch_p + vxy * (t_up - launch_t)[..., None]
        p_down = launch_p + vxy * (t_down - launch_t)[..., None]

        p_now = self._init_pos[..., :2]
        zeros = np.zeros(self._shape)
        # entry j: start = (0, now) for j = 0, else the fall of hop j-1; end = the rise of hop j,
        # or the rest point for j = n_high
        start_t = np.concatenate([zeros[..., None], t_down], axis=-1)
        start_p = np.concatenate([p_now[..., None, :], p_down], axis=-2)
        end_t = np.concatenate([t_up, zeros[..., None]], axis=-1)
        end_p = np.concatenate([p_up, zeros[..., None, None] + p_now[..., None, :]], axis=-2)
        j = np.arange(k_high + 1)
        last = j == n_high[..., None]
        end_t = np.where(last, self._t_rest[..., None], end_t)
        end_p = np.where(last[..., None], self._p_rest[..., None, :], end_p)
        valid = (j < n_high[..., None]) & (end_t > 0) | last
        times = np.stack([start_t, end_t], axis=-1)
        points = np.stack([start_p, end_p], axis=-2)
        return _compact_segments(times, points, valid)

    # ---- state at time t ----------------------------------------------------------------------

    def _locate(self, t: FloatArray) -> tuple[FloatArray, BoolArray, IntArray]:
        """(t broadcast to S = broadcast(t, B), in a hop?, hop index clipped to the table)."""
        shape = np.broadcast_shapes(t.shape, self._shape)
        tt = np.broadcast_to(t, shape)
        if self._n_hops == 0:
            return tt, np.zeros(shape, dtype=bool), np.zeros(shape, dtype=np.intp)
        idx = np.sum(self._hop_t_land <= tt[..., None], axis=-1)
        in_hop = idx < self._hop_count
        return tt, in_hop, np.minimum(idx, self._n_hops - 1)

    def _gather(self, table: NDArray[Any], idx: IntArray) -> NDArray[Any]:
        """``table[..., idx, ...]`` for a hop table ``(*B, n_hops, *rest)`` and ``idx`` (S)."""
        rest = table.shape[len(self._shape) + 1 :]
        full = np.broadcast_to(table, (*idx.shape, self._n_hops, *rest))
        ix = idx.reshape(idx.shape + (1,) * (1 + len(rest)))
        return np.take_along_axis(full, ix, axis=idx.ndim).reshape(idx.shape + rest)

    def _hop_tau(self, tt: FloatArray, idx: IntArray) -> FloatArray:
        """Time since the launch of hop ``idx``, clipped to the hop (keeps ±inf out)."""
        tau = tt - self._gather(self._hop_t_launch, idx)
        out: FloatArray = np.clip(tau, 0.0, self._gather(self._hop_t_fly, idx))
        return out

    def _rolling_tau(self, tt: FloatArray) -> FloatArray:
        out: FloatArray = np.clip(tt - self._roll_t0, 0.0, self._roll_dur)
        return out

    def _model_pos(self, tt: FloatArray) -> FloatArray:
        """Model position at t >= 0 (no t < 0 handling), ``S + (3,)``."""
        tt, in_hop, idx = self._locate(tt)
        tau_r = self._rolling_tau(tt)[..., None]
        roll_xy = self._roll_pos + self._roll_dir * (
            self._roll_speed[..., None] * tau_r + 0.5 * self.params.acc_roll * tau_r * tau_r
        )
        if self._n_hops == 0:
            return np.concatenate([roll_xy, np.zeros((*tt.shape, 1))], axis=-1)
        tau = self._hop_tau(tt, idx)
        vz = self._gather(self._hop_vz, idx)
        hop_xy = (
            self._gather(self._hop_pos, idx) + self._gather(self._hop_vel_xy, idx) * tau[..., None]
        )
        hop_z = np.maximum(vz * tau - 0.5 * self.params.gravity * tau * tau, 0.0)
        xy = np.where(in_hop[..., None], hop_xy, roll_xy)
        z = np.where(in_hop, hop_z, 0.0)
        return np.concatenate([xy, z[..., None]], axis=-1)

    def _model_vel(self, tt: FloatArray) -> FloatArray:
        tt, in_hop, idx = self._locate(tt)
        tau_r = self._rolling_tau(tt)
        speed = np.where(
            tt - self._roll_t0 >= self._roll_dur,
            0.0,
            self._roll_speed + self.params.acc_roll * tau_r,
        )
        roll_xy = self._roll_dir * speed[..., None]
        if self._n_hops == 0:
            return np.concatenate([roll_xy, np.zeros((*tt.shape, 1))], axis=-1)
        tau = self._hop_tau(tt, idx)
        hop_vz = self._gather(self._hop_vz, idx) - self.params.gravity * tau
        xy = np.where(in_hop[..., None], self._gather(self._hop_vel_xy, idx), roll_xy)
        z = np.where(in_hop, hop_vz, 0.0)
        return np.concatenate([xy, z[..., None]], axis=-1)

    def pos_at(self, t: ArrayLike) -> FloatArray:
        """Position [m], ``broadcast(t, B) + (3,)``; the initial position for t < 0."""
        tt = _as_times(t)
        p = self._model_pos(tt)
        neg = np.broadcast_to(tt, p.shape[:-1]) < 0
        return np.where(neg[..., None], self._init_pos, p)

    def vel_at(self, t: ArrayLike) -> FloatArray:
        """Velocity [m/s], ``broadcast(t, B) + (3,)``; the initial velocity for t < 0, 0 at rest."""
        tt = _as_times(t)
        v = self._model_vel(tt)
        neg = np.broadcast_to(tt, v.shape[:-1]) < 0
        return np.where(neg[..., None], self._init_vel, v)

    def acc_at(self, t: ArrayLike) -> FloatArray:
        """Acceleration [m/s²], ``broadcast(t, B) + (3,)``: ``(0, 0, -g)`` in a hop, the rolling
        deceleration vector while rolling and after rest, 0 for t < 0."""
        tt, in_hop, _ = self._locate(_as_times(t))
        roll = np.concatenate(
            [self._roll_dir * self.params.acc_roll, np.zeros((*self._shape, 1))], axis=-1
        )
        fly = np.array([0.0, 0.0, -self.params.gravity])
        acc = np.where(in_hop[..., None], fly, roll)
        return np.where((tt < 0)[..., None], 0.0, acc)

    def spin_at(self, t: ArrayLike) -> FloatArray:
        """Spin [rad/s], ``broadcast(t, B) + (2,)``: the given spin during the current hop and
        for t < 0, ``v_xy / r`` after the first touchdown."""
        tt, in_hop, idx = self._locate(_as_times(t))
        spin = self.vel_at(tt)[..., :2] / self.params.radius
        first_hop = (in_hop & (idx == 0)) | (tt < 0)
        return np.where(first_hop[..., None], self._spin0, spin)

    def abs_vel_at(self, t: ArrayLike) -> FloatArray:
        """Horizontal speed [m/s], ``broadcast(t, B)``."""
        return _arr(_norm(self.vel_at(t)[..., :2]))

    def dist_at(self, t: ArrayLike) -> FloatArray:
        """Horizontal distance from the initial position [m], ``broadcast(t, B)``."""
        return _arr(_norm(self.pos_at(t)[..., :2] - self._init_pos[..., :2]))

    def is_interceptable_at(self, t: ArrayLike) -> BoolArray:
        """``z(t) < max_interceptable_height``, ``broadcast(t, B)``."""
        out: BoolArray = self.pos_at(t)[..., 2] < self.params.max_interceptable_height
        return out

    def is_rolling_at(self, t: ArrayLike) -> BoolArray:
        """``z(t) < min_hop_height``, ``broadcast(t, B)``."""
        out: BoolArray = self.pos_at(t)[..., 2] < self.params.min_hop_height
        return out

    # ---- inverses -----------------------------------------------------------------------------

    def time_by_dist(self, d: ArrayLike) -> FloatArray:
        """Time [s] at which the ball is the horizontal distance ``d`` [m] from its initial
        position, ``broadcast(d, B)``; ``inf`` where it stops before (spec §3.3)."""
        dd = _as_nonneg(d, "d", allow_inf=True)
        shape = np.broadcast_shapes(dd.shape, self._shape)
        dd = np.broadcast_to(dd, shape)
        # distances below are measured from the launch of the current hop
        dk = dd + _norm(self._init_pos[..., :2] - self._kick_pos)
        p = np.clip(dk - self._roll_dist0_kick, 0.0, self._roll_len)
        t_roll = self._roll_t0 + _time_for_dist(self._roll_speed, self.params.acc_roll, p)
        reachable = dk <= self._roll_dist0_kick + self._roll_len + _DIST_TOL
        t_roll = np.where(reachable, t_roll, np.inf)
        if self._n_hops == 0:
            return _arr(t_roll)
        idx = np.sum(self._hop_dist_end_kick <= dk[..., None], axis=-1)
        in_hop = idx < self._hop_count
        idx = np.minimum(idx, self._n_hops - 1)
        speed = self._gather(self._hop_speed, idx)
        along = dk - self._gather(self._hop_dist_start_kick, idx)
        t_hop = self._gather(self._hop_t_launch, idx) + np.divide(
            along, speed, out=np.zeros_like(along), where=speed > 0
        )
        return _arr(np.where(in_hop, t_hop, t_roll))

    def time_by_vel(self, v: ArrayLike) -> FloatArray:
        """Time [s] at which the horizontal speed has dropped to ``v`` [m/s] (spec §3.3),
        ``broadcast(v, B)``: the launch of the first hop slower than ``v`` (clamped to 0 for the
        current hop of a state), else the time in the rolling phase."""
        vv = _as_nonneg(v, "v")
        shape = np.broadcast_shapes(vv.shape, self._shape)
        vv = np.broadcast_to(vv, shape)
        t_roll = np.where(
            self._roll_speed < vv,
            self._roll_t0,
            self._roll_t0 + (self._roll_speed - vv) / -self.params.acc_roll,
        )
        if self._n_hops == 0:
            return _arr(np.maximum(t_roll, 0.0))
        slower = self._hop_valid & (self._hop_speed < vv[..., None])
        has = np.any(slower, axis=-1)
        first = np.argmax(slower, axis=-1)
        t_hop = self._gather(self._hop_t_launch, first)
        return _arr(np.maximum(np.where(has, t_hop, t_roll), 0.0))

    def abs_vel_by_dist(self, d: ArrayLike) -> FloatArray:
        """Horizontal speed [m/s] at horizontal distance ``d`` [m], ``broadcast(d, B)``; 0 where
        unreachable."""
        return self.abs_vel_at(self.time_by_dist(d))

    def pos_by_vel(self, v: ArrayLike) -> FloatArray:
        """Position where the horizontal speed has dropped to ``v``, ``broadcast(v, B) + (3,)``."""
        return self.pos_at(self.time_by_vel(v))


# ---------------------------------------------------------------------------------------------
# Factories (spec §3.5), one ball
# ---------------------------------------------------------------------------------------------

_IN_AIR_TOL = 1e-3
"""|z| [m], |vz| [m/s] from which a ball state counts as airborne (spec §3.5: 1e-3)."""


def trajectory_from_kick(
    pos: ArrayLike, vel3: ArrayLike, params: BallParams | None = None
) -> FlatBallTrajectory | ChipBallTrajectory:
    """One ball kicked without spin at ``pos`` (2,) with ``vel3`` (3,) [m/s]: a chip if
    ``vz > 0``, else flat (spec §3.5 ``createTrajectoryFromKickedBallWithoutSpin``)."""
    p = _as_vectors(pos, 2, "pos")
    v = _as_vectors(vel3, 3, "vel3")
    if p.shape != (2,) or v.shape != (3,):
        raise ValueError(f"pos must be (2,) and vel3 (3,), got {p.shape} and {v.shape}")
    if v[2] > 0:
        return ChipBallTrajectory.from_kick(p, v, params)
    return FlatBallTrajectory.from_kick(p, v[:2], params)


def trajectory_from_state(
    pos3: ArrayLike,
    vel3: ArrayLike,
    params: BallParams | None = None,
    spin: ArrayLike | None = None,
) -> FlatBallTrajectory | ChipBallTrajectory:
    """One observed ball at ``pos3`` (3,) with ``vel3`` (3,): a chip trajectory if it is in
    the air (``z >= 1e-3 m`` or ``|vz| >= 1e-3 m/s``), else flat (spec §3.5
    ``createTrajectoryFromState``). ``spin`` (2,) [rad/s], ``None`` = no spin; pass
    ``vel / r`` (or use :meth:`FlatBallTrajectory.from_rolling`) for a ball seen rolling."""
    p = _as_vectors(pos3, 3, "pos3")
    v = _as_vectors(vel3, 3, "vel3")
    if p.shape != (3,) or v.shape != (3,):
        raise ValueError(f"pos3 and vel3 must be (3,), got {p.shape} and {v.shape}")
    if p[2] <= -_IN_AIR_TOL:
        raise ValueError(f"pos3 must have z >= 0, got {p[2]}")
    if p[2] >= _IN_AIR_TOL or abs(v[2]) >= _IN_AIR_TOL:
        return ChipBallTrajectory.from_state(
            np.maximum(p, [-np.inf, -np.inf, 0.0]), v, params, spin
        )
    return FlatBallTrajectory(p[:2], v[:2], spin, params)


# ---------------------------------------------------------------------------------------------
# Consultants (inverses), vectorised over their array arguments
# ---------------------------------------------------------------------------------------------


def flat_kick_speed_for_dist(
    distance: ArrayLike, end_vel: ArrayLike, params: BallParams | None = None
) -> FloatArray:
    """Kick speed [m/s] (no spin) so that the ball has speed ``end_vel`` [m/s] after ``distance``
    [m] (spec §2.4 ``getInitVelForDist``). Broadcasts ``distance`` against ``end_vel``."""
    prm = _params(params)
    d = _as_nonneg(distance, "distance")
    ve = _as_nonneg(end_vel, "end_vel")
    a_s, a_r, k = prm.acc_slide, prm.acc_roll, prm.switch_speed_ratio
    v0 = np.sqrt(ve * ve - 2.0 * a_s * d)
    v0_rolling = np.sqrt((a_s * ve * ve - 2.0 * a_r * a_s * d) / (a_s * k * k - a_r * k * k + a_r))
    return _arr(np.where(k * v0 > ve, v0_rolling, v0))


def flat_time_for_kick(
    distance: ArrayLike, kick_speed: ArrayLike, params: BallParams | None = None
) -> FloatArray:
    """Travel time [s] of a flat kick (no spin) of ``kick_speed`` [m/s] over ``distance`` [m];
    ``inf`` if it stops before. Broadcasts the two arguments."""
    d = _as_nonneg(distance, "distance", allow_inf=True)
    v = _as_nonneg(kick_speed, "kick_speed")
    shape = np.broadcast_shapes(d.shape, v.shape)
    vel = np.stack([np.broadcast_to(v, shape), np.zeros(shape)], axis=-1)
    return FlatBallTrajectory.from_kick(np.zeros(2), vel, params).time_by_dist(d)


def flat_vel_for_kick_by_time(
    kick_speed: ArrayLike, t: ArrayLike, params: BallParams | None = None
) -> FloatArray:
    """Speed [m/s] at time ``t`` [s] of a flat kick (no spin) of ``kick_speed`` [m/s]."""
    v = _as_nonneg(kick_speed, "kick_speed")
    tt = _as_times(t)
    shape = np.broadcast_shapes(v.shape, tt.shape)
    vel = np.stack([np.broadcast_to(v, shape), np.zeros(shape)], axis=-1)
    return FlatBallTrajectory.from_kick(np.zeros(2), vel, params).abs_vel_at(tt)


def flat_vel_for_kick(
    distance: ArrayLike, kick_speed: ArrayLike, params: BallParams | None = None
) -> FloatArray:
    """Speed [m/s] of a flat kick (no spin) of ``kick_speed`` when it has travelled
    ``distance`` [m]; 0 where it stops before."""
    d = _as_nonneg(distance, "distance", allow_inf=True)
    v = _as_nonneg(kick_speed, "kick_speed")
    shape = np.broadcast_shapes(d.shape, v.shape)
    vel = np.stack([np.broadcast_to(v, shape), np.zeros(shape)], axis=-1)
    return FlatBallTrajectory.from_kick(np.zeros(2), vel, params).abs_vel_by_dist(d)


def _check_chip_angle(chip_angle: float) -> float:
    if isinstance(chip_angle, bool) or not isinstance(chip_angle, numbers.Real):
        raise ValueError(f"chip_angle must be a real number [rad], got {chip_angle!r}")
    a = float(chip_angle)
    if not 0 < a < math.pi / 2:
        raise ValueError(f"chip_angle must be in (0, pi/2) rad, got {a}")
    return a


def chip_kick_vel(
    direction_xy: ArrayLike, speed: ArrayLike, chip_angle: float = DEFAULT_CHIP_ANGLE
) -> FloatArray:
    """Chip kick velocity ``(..., 3)`` [m/s]: ``speed·cos α`` along ``direction_xy`` ``(..., 2)``
    (zero direction → no xy part) and ``speed·sin α`` up (spec §3.4 ``speedToVel``)."""
    a = _check_chip_angle(chip_angle)
    u = _unit(_as_vectors(direction_xy, 2, "direction_xy"))
    s = _as_nonneg(speed, "speed")[..., None]
    shape = np.broadcast_shapes(u.shape, s.shape)
    xy = np.broadcast_to(u * s * math.cos(a), shape)
    z = np.broadcast_to(s * math.sin(a), (*shape[:-1], 1))
    return np.concatenate([xy, z], axis=-1)


def chip_kick_speed_for_touchdown(
    distance: ArrayLike,
    touchdown_index: ArrayLike,
    chip_angle: float = DEFAULT_CHIP_ANGLE,
    params: BallParams | None = None,
) -> FloatArray:
    """Chip kick speed [m/s] (no spin) whose touchdown number ``touchdown_index`` (0 = first)
    lies ``distance`` [m] away (spec §3.4 ``getInitVelForDistAtTouchdown``).

    Like the reference it ignores ``min_hop_height``: for large indices the real ball may
    already roll. Broadcasts ``distance`` against ``touchdown_index``.
    """
    prm = _params(params)
    a = _check_chip_angle(chip_angle)
    d = _as_nonneg(distance, "distance")
    n_arr = np.asarray(touchdown_index)
    if n_arr.dtype.kind not in "iu" or (n_arr < 0).any():
        raise ValueError(f"touchdown_index must be integers >= 0, got {touchdown_index!r}")
    n = n_arr.astype(np.float64)
    # Σ_{i=0..n} dxy_i·dz^i with dxy_0 = 1, dxy_i = first·other^(i-1): a geometric series
    q = prm.chip_damping_xy_other_hops * prm.chip_damping_z
    f = 1.0 + prm.chip_damping_xy_first_hop * prm.chip_damping_z * (1.0 - q**n) / (1.0 - q)
    return _arr(np.sqrt(d * prm.gravity / 2.0 / (f * math.cos(a) * math.sin(a))))


def chip_kick_speed_for_peak_height(
    height: ArrayLike, chip_angle: float = DEFAULT_CHIP_ANGLE, params: BallParams | None = None
) -> FloatArray:
    """Chip kick speed [m/s] whose first hop peaks at ``height`` [m]: ``sqrt(2gh) / sin α``."""
    prm = _params(params)
    a = _check_chip_angle(chip_angle)
    h = _as_nonneg(height, "height")
    return _arr(np.sqrt(2.0 * prm.gravity * h) / math.sin(a))


def _over_chip_terms(
    kick_speed: ArrayLike, height: ArrayLike, chip_angle: float, params: BallParams | None
) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    prm = _params(params)
    a = _check_chip_angle(chip_angle)
    v = _as_nonneg(kick_speed, "kick_speed")
    h = _as_nonneg(height, "height")
    vz, vxy = v * math.sin(a), v * math.cos(a)
    disc = vz * vz - 2.0 * prm.gravity * h
    reachable = disc >= 0
    root = np.sqrt(np.maximum(disc, 0.0))
    return vz, vxy, root, np.asarray(reachable)


def chip_min_distance_over(
    kick_speed: ArrayLike,
    height: ArrayLike,
    chip_angle: float = DEFAULT_CHIP_ANGLE,
    params: BallParams | None = None,
) -> FloatArray:
    """Horizontal distance [m] at which the first hop of a chip rises above ``height`` [m];
    ``inf`` if it never does (spec §3.4 ``getMinimumDistanceToOverChip``)."""
    g = _params(params).gravity
    vz, vxy, root, ok = _over_chip_terms(kick_speed, height, chip_angle, params)
    return _arr(np.where(ok, vxy * (vz - root) / g, np.inf))


def chip_max_distance_over(
    kick_speed: ArrayLike,
    height: ArrayLike,
    chip_angle: float = DEFAULT_CHIP_ANGLE,
    params: BallParams | None = None,
) -> FloatArray:
    """Horizontal distance [m] at which the first hop falls below ``height`` [m] again; 0 if it
    never rises above it (spec §3.4 ``getMaximumDistanceToOverChip``)."""
    g = _params(params).gravity
    vz, vxy, root, ok = _over_chip_terms(kick_speed, height, chip_angle, params)
    return _arr(np.where(ok, vxy * (vz + root) / g, 0.0))


def _chip_from_speed(
    kick_speed: FloatArray, shape: tuple[int, ...], chip_angle: float, params: BallParams | None
) -> ChipBallTrajectory:
    a = _check_chip_angle(chip_angle)
    v = np.broadcast_to(kick_speed, shape)
    vel = np.stack([v * math.cos(a), np.zeros(shape), v * math.sin(a)], axis=-1)
    return ChipBallTrajectory.from_kick(np.zeros(2), vel, params)


def chip_time_for_kick(
    distance: ArrayLike,
    kick_speed: ArrayLike,
    chip_angle: float = DEFAULT_CHIP_ANGLE,
    params: BallParams | None = None,
) -> FloatArray:
    """Time [s] until a chip of ``kick_speed`` [m/s] (no spin) has covered the horizontal
    ``distance`` [m]; ``inf`` if it stops before."""
    d = _as_nonneg(distance, "distance", allow_inf=True)
    v = _as_nonneg(kick_speed, "kick_speed")
    shape = np.broadcast_shapes(d.shape, v.shape)
    return _chip_from_speed(v, shape, chip_angle, params).time_by_dist(d)


def chip_vel_for_kick(
    distance: ArrayLike,
    kick_speed: ArrayLike,
    chip_angle: float = DEFAULT_CHIP_ANGLE,
    params: BallParams | None = None,
) -> FloatArray:
    """Horizontal speed [m/s] of a chip of ``kick_speed`` when it has covered ``distance`` [m]."""
    d = _as_nonneg(distance, "distance", allow_inf=True)
    v = _as_nonneg(kick_speed, "kick_speed")
    shape = np.broadcast_shapes(d.shape, v.shape)
    return _chip_from_speed(v, shape, chip_angle, params).abs_vel_by_dist(d)


def chip_vel_for_kick_by_time(
    kick_speed: ArrayLike,
    t: ArrayLike,
    chip_angle: float = DEFAULT_CHIP_ANGLE,
    params: BallParams | None = None,
) -> FloatArray:
    """Horizontal speed [m/s] at time ``t`` [s] of a chip of ``kick_speed`` [m/s] (no spin)."""
    v = _as_nonneg(kick_speed, "kick_speed")
    tt = _as_times(t)
    shape = np.broadcast_shapes(v.shape, tt.shape)
    return _chip_from_speed(v, shape, chip_angle, params).abs_vel_at(tt)
