"""The flat two-phase ball (spec §2.2, §2.3): :class:`FlatBallTrajectory`."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from heuristics._types import BoolArray, FloatArray
from heuristics.ball._common import (
    _DIST_TOL,
    _ROLLING_SLIP_TOL,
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
    _time_for_dist,
    _unit,
)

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
