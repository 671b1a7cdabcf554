"""The flat two-phase ball (spec §2.2, §2.3): :class:`FlatBallTrajectory`."""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from heuristics._core import flat
from heuristics._types import BoolArray, FloatArray
from heuristics.ball import _flat_kernels as _kernels
from heuristics.ball._common import (
    BallParams,
    TrajectorySegments,
    _arr,
    _as_nonneg,
    _as_times,
    _as_vectors,
    _broadcast_batch,
    _compact_segments,
    _norm,
    _params,
    _query,
)


@functools.lru_cache(maxsize=16)
def _param_vector(params: BallParams) -> FloatArray:
    """The flat-ball parameters of :func:`heuristics._core.flat.state_row`: radius [m],
    acc_slide, acc_roll [m/s²], inertia distribution."""
    return np.array([params.radius, params.acc_slide, params.acc_roll, params.inertia_distribution])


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
        if p0.shape == v0.shape == w0.shape == (2,):  # one ball: no broadcasting to do
            one = [np.array(x, dtype=np.float64).reshape(1, 2) for x in (p0, v0, w0)]
            table = _kernels.build(one[0], one[1], one[2], _param_vector(self.params))
            self._set_table(table.reshape(flat.STATE_COLS))
            return
        shape = _broadcast_batch(
            [("pos", p0.shape[:-1]), ("vel", v0.shape[:-1]), ("spin", w0.shape[:-1])]
        )
        flat2 = [
            np.array(np.broadcast_to(x, (*shape, 2)), dtype=np.float64).reshape(-1, 2)
            for x in (p0, v0, w0)
        ]
        table = _kernels.build(flat2[0], flat2[1], flat2[2], _param_vector(self.params))
        self._set_table(table.reshape((*shape, flat.STATE_COLS)))

    def _set_table(self, table: FloatArray) -> None:
        """Keep the state rows ``table`` (*B, STATE_COLS) (see :func:`flat.state_row`)."""
        self._table = table
        self._shape: tuple[int, ...] = table.shape[:-1]
        # the rows as one contiguous (n, STATE_COLS) table for the kernels
        self._flat_rows = np.array(table, dtype=np.float64).reshape(-1, flat.STATE_COLS)

    @classmethod
    def _from_table(cls, table: FloatArray, params: BallParams) -> FlatBallTrajectory:
        obj = cls.__new__(cls)
        obj.params = params
        obj._set_table(table)
        return obj

    def state_columns(self, columns: tuple[int, ...]) -> FloatArray:
        """``(*B, len(columns))`` the given columns of the state rows (the column numbers of
        :mod:`heuristics._core.flat`, e.g. ``flat.T_SW``), for kernels that take them."""
        out: FloatArray = self._table[..., list(columns)]
        return out

    def _col(self, c: int) -> FloatArray:
        return _arr(self._table[..., c])

    def _vec(self, c: int) -> FloatArray:
        out: FloatArray = self._table[..., c : c + 2]
        return out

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
        return FlatBallTrajectory(
            self.initial_pos + shift, self.initial_vel, self.initial_spin, self.params
        )

    def __getitem__(self, index: Any) -> FlatBallTrajectory:
        """Select trajectories of the batch with numpy indexing on the batch axes."""
        rows = np.asarray(self._table[index], dtype=np.float64)
        if rows.ndim == 0 or rows.shape[-1] != flat.STATE_COLS:
            raise IndexError(f"index {index!r} must select along the batch axes {self._shape}")
        return FlatBallTrajectory._from_table(rows, self.params)

    # ---- properties -------------------------------------------------------------------------

    @property
    def batch_shape(self) -> tuple[int, ...]:
        """The batch shape ``B``."""
        return self._shape

    @property
    def initial_pos(self) -> FloatArray:
        """``(*B, 2)`` [m]."""
        return self._vec(flat.P0X)

    @property
    def initial_vel(self) -> FloatArray:
        """``(*B, 2)`` [m/s]."""
        return self._vec(flat.V0X)

    @property
    def initial_spin(self) -> FloatArray:
        """``(*B, 2)`` [rad/s]."""
        return self._vec(flat.W0X)

    @property
    def t_switch(self) -> FloatArray:
        """``(*B,)`` time the ball starts rolling [s] (0 if it already rolls)."""
        return self._col(flat.T_SW)

    @property
    def pos_switch(self) -> FloatArray:
        """``(*B, 2)`` position where rolling starts [m]."""
        return self._vec(flat.PSX)

    @property
    def vel_switch(self) -> FloatArray:
        """``(*B, 2)`` velocity when rolling starts [m/s]."""
        return self._vec(flat.VSX)

    @property
    def dist_switch(self) -> FloatArray:
        """``(*B,)`` distance travelled while sliding [m]."""
        return self._col(flat.D_SW)

    @property
    def time_at_rest(self) -> FloatArray:
        """``(*B,)`` time the ball stops [s]."""
        return self._col(flat.T_REST)

    @property
    def final_pos(self) -> FloatArray:
        """``(*B, 2)`` rest position [m]."""
        return self._vec(flat.PRX)

    @property
    def dist_at_rest(self) -> FloatArray:
        """``(*B,)`` total travel distance [m]."""
        return _arr(self._table[..., flat.D_SW] + self._table[..., flat.D_ROLL])

    @property
    def travel_segments(self) -> TrajectorySegments:
        """``[p0 → p_switch, p_switch → p_rest]`` with times ``[0, t_switch], [t_switch, t_rest]``.

        Only the second one when the ball already rolls (``t_switch = 0``); shapes
        ``times (*B, 2, 2)``, ``points (*B, 2, 2, 2)`` (see :class:`TrajectorySegments`).
        """
        t_sw, t_rest = self._col(flat.T_SW), self._col(flat.T_REST)
        p0, p_sw, p_rest = self.initial_pos, self.pos_switch, self.final_pos
        times = np.stack(
            [np.stack([np.zeros(self._shape), t_sw], -1), np.stack([t_sw, t_rest], -1)], axis=-2
        )
        points = np.stack([np.stack([p0, p_sw], -2), np.stack([p_sw, p_rest], -2)], axis=-3)
        valid = np.stack([t_sw > 0, np.ones(self._shape, dtype=bool)], axis=-1)
        return _compact_segments(times, points, valid)

    def interceptable_segments(self, height: float | None = None) -> TrajectorySegments:
        """A flat ball is always reachable: the :attr:`travel_segments` (``height`` is ignored)."""
        del height
        return self.travel_segments

    @property
    def rolling_segment(self) -> TrajectorySegments:
        """``p_switch → p_rest`` with times ``[t_switch, t_rest]`` (k = 1)."""
        times = np.stack([self._col(flat.T_SW), self._col(flat.T_REST)], axis=-1)[..., None, :]
        points = np.stack([self.pos_switch, self.final_pos], axis=-2)[..., None, :, :]
        return TrajectorySegments(
            times=times, points=points, count=np.ones(self._shape, dtype=np.intp)
        )

    def is_interceptable_at(self, t: ArrayLike) -> BoolArray:
        """Always True for a flat ball, ``broadcast(t, B)``."""
        return np.ones(np.broadcast_shapes(_as_times(t).shape, self._shape), dtype=bool)

    def is_rolling_at(self, t: ArrayLike) -> BoolArray:
        """Whether the ball rolls (``t >= t_switch``; also at rest), ``broadcast(t, B)``."""
        tt = _as_times(t)
        out: BoolArray = (
            np.broadcast_to(tt, np.broadcast_shapes(tt.shape, self._shape))
            >= (self._table[..., flat.T_SW])
        )
        return out

    # ---- state at time t: compiled loops over heuristics._core.flat -------------------------

    def _vectors(self, t: ArrayLike, what: int) -> FloatArray:
        tt, rows, full = _query(_as_times(t), self._shape)
        out = _kernels.vectors(self._flat_rows, rows, tt, what, self.params.radius)
        return out.reshape((*full.shape, 2))

    def pos_at(self, t: ArrayLike) -> FloatArray:
        """Position [m], ``broadcast(t, B) + (2,)``; the initial position for t < 0."""
        return self._vectors(t, 0)

    def vel_at(self, t: ArrayLike) -> FloatArray:
        """Velocity [m/s], ``broadcast(t, B) + (2,)``; 0 after rest."""
        return self._vectors(t, 1)

    def acc_at(self, t: ArrayLike) -> FloatArray:
        """Acceleration [m/s²], ``broadcast(t, B) + (2,)``: 0 for t < 0, the rolling
        deceleration vector also after rest (reference convention)."""
        return self._vectors(t, 2)

    def spin_at(self, t: ArrayLike) -> FloatArray:
        """Spin [rad/s], ``broadcast(t, B) + (2,)`` (``vel / r`` once rolling)."""
        return self._vectors(t, 3)

    def abs_vel_at(self, t: ArrayLike) -> FloatArray:
        """Speed [m/s], ``broadcast(t, B)``."""
        return _arr(_norm(self.vel_at(t)))

    def dist_at(self, t: ArrayLike) -> FloatArray:
        """Distance from the initial position [m], ``broadcast(t, B)``."""
        return _arr(_norm(self.pos_at(t) - self.initial_pos))

    # ---- inverses -----------------------------------------------------------------------------

    def time_by_dist(self, d: ArrayLike) -> FloatArray:
        """Time [s] at which the ball is ``d`` [m] from its initial position, ``broadcast(d, B)``;
        ``inf`` where the ball stops before (spec §2.3)."""
        dd, rows, full = _query(_as_nonneg(d, "d", allow_inf=True), self._shape)
        return _kernels.times_by_dist(self._flat_rows, rows, dd, self.params.acc_roll).reshape(
            full.shape
        )

    def time_by_pos(self, p: ArrayLike) -> FloatArray:
        """``time_by_dist(|p - p0|)`` for points ``p`` ``(..., 2)`` assumed on the travel line."""
        pp = _as_vectors(p, 2, "p")
        return self.time_by_dist(_norm(pp - self.initial_pos))

    def time_by_vel(self, v: ArrayLike) -> FloatArray:
        """Time [s] at which the speed has dropped to ``v`` [m/s], ``broadcast(v, B)``: 0 if ``v``
        exceeds the initial speed, ``time_at_rest`` for ``v = 0`` (spec §2.3)."""
        vv, rows, full = _query(_as_nonneg(v, "v"), self._shape)
        prm = self.params
        out = _kernels.times_by_vel(self._flat_rows, rows, vv, prm.acc_slide, prm.acc_roll)
        return out.reshape(full.shape)

    def abs_vel_by_dist(self, d: ArrayLike) -> FloatArray:
        """Speed [m/s] when the ball is ``d`` [m] from its start, ``broadcast(d, B)``; 0 where
        unreachable."""
        return self.abs_vel_at(self.time_by_dist(d))

    def pos_by_vel(self, v: ArrayLike) -> FloatArray:
        """Position where the speed has dropped to ``v``, ``broadcast(v, B) + (2,)``."""
        return self.pos_at(self.time_by_vel(v))
