"""The chipped ball with hops (spec §3.1–§3.3): :class:`ChipBallTrajectory`."""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from heuristics._core import chip
from heuristics._types import BoolArray, FloatArray
from heuristics.ball import _chip_kernels as _kernels
from heuristics.ball._common import (
    BallParams,
    IntArray,
    TrajectorySegments,
    _arr,
    _as_float,
    _as_nonneg,
    _as_times,
    _as_vectors,
    _broadcast_batch,
    _compact_segments,
    _norm,
    _params,
    _query,
)


def _hop_params(params: BallParams) -> FloatArray:
    """The hop parameters of :func:`heuristics._core.chip.hop_rows`: gravity [m/s²],
    min_hop_height [m], the xy dampings of the first and the other touchdowns, z damping."""
    return np.array(
        [
            params.gravity,
            params.min_hop_height,
            params.chip_damping_xy_first_hop,
            params.chip_damping_xy_other_hops,
            params.chip_damping_z,
        ]
    )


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
        """The hop and rolling tables (:func:`heuristics._core.chip.hop_rows` per chip, one
        compiled call) and the per-column views the properties and segments read."""
        prm, shape = self.params, self._shape
        spinning = np.any(self._spin0 != 0, axis=-1)
        hops, roll = _kernels.build(
            np.array(self._kick_pos, dtype=np.float64).reshape(-1, 2),
            np.array(self._kick_vel, dtype=np.float64).reshape(-1, 3),
            np.array(self._t_in_air, dtype=np.float64).reshape(-1),
            np.array(spinning, dtype=np.bool_).reshape(-1),
            _hop_params(prm),
            prm.acc_roll,
        )
        n = hops.shape[1]
        self._hops: FloatArray = hops
        self._roll: FloatArray = roll
        h = hops.reshape((*shape, n, chip.HOP_COLS))
        r = roll.reshape((*shape, chip.ROLL_COLS))
        self._n_hops: int = int(n)
        self._hop_t_launch: FloatArray = h[..., chip.H_T0]
        self._hop_t_fly: FloatArray = h[..., chip.H_FLY]
        self._hop_t_land: FloatArray = h[..., chip.H_LAND]
        self._hop_pos: FloatArray = h[..., chip.H_X : chip.H_Y + 1]
        self._hop_vel_xy: FloatArray = h[..., chip.H_VX : chip.H_VY + 1]
        self._hop_vz: FloatArray = h[..., chip.H_VZ]
        self._hop_speed: FloatArray = h[..., chip.H_SPEED]
        self._hop_valid: BoolArray = h[..., chip.H_REAL] > 0.0
        self._hop_count: IntArray = r[..., chip.R_COUNT].astype(np.intp)
        self._roll_t0: FloatArray = r[..., chip.R_T0]
        self._roll_pos: FloatArray = r[..., chip.R_X : chip.R_Y + 1]
        self._roll_dir: FloatArray = r[..., chip.R_UX : chip.R_UY + 1]
        self._roll_speed: FloatArray = r[..., chip.R_SPEED]
        self._roll_dur: FloatArray = r[..., chip.R_DUR]
        self._t_rest: FloatArray = r[..., chip.R_REST]
        self._p_rest: FloatArray = r[..., chip.R_PX : chip.R_PY + 1]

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

    def _states(self, tt: FloatArray, initial: FloatArray, velocity: bool) -> FloatArray:
        q, rows, full = _query(tt, self._shape)
        start = np.array(initial, dtype=np.float64).reshape(-1, 3)
        prm = self.params
        out = _kernels.states(
            self._hops, self._roll, start, rows, q, prm.gravity, prm.acc_roll, velocity
        )
        return out.reshape((*full.shape, 3))

    def _locate(self, t: FloatArray) -> tuple[FloatArray, BoolArray, IntArray]:
        """(t broadcast to S = broadcast(t, B), in a hop?, hop index clipped to the table)."""
        q, rows, full = _query(t, self._shape)
        in_hop, idx = _kernels.locate_many(self._hops, self._roll, rows, q)
        return full, in_hop.reshape(full.shape), idx.reshape(full.shape)

    def _model_pos(self, tt: FloatArray) -> FloatArray:
        """Model position at t >= 0 (for the default initial position), ``S + (3,)``."""
        return self._states(np.maximum(tt, 0.0), np.zeros((*self._shape, 3)), False)

    def _model_vel(self, tt: FloatArray) -> FloatArray:
        """Model velocity at t >= 0 (for the default initial velocity), ``S + (3,)``."""
        return self._states(np.maximum(tt, 0.0), np.zeros((*self._shape, 3)), True)

    def pos_at(self, t: ArrayLike) -> FloatArray:
        """Position [m], ``broadcast(t, B) + (3,)``; the initial position for t < 0."""
        return self._states(_as_times(t), self._init_pos, False)

    def vel_at(self, t: ArrayLike) -> FloatArray:
        """Velocity [m/s], ``broadcast(t, B) + (3,)``; the initial velocity for t < 0, 0 at rest."""
        return self._states(_as_times(t), self._init_vel, True)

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
        dd, rows, full = _query(_as_nonneg(d, "d", allow_inf=True), self._shape)
        # distances in the core are measured from the launch of the current hop
        offset = np.array(_norm(self._init_pos[..., :2] - self._kick_pos)).reshape(-1)
        a_r = self.params.acc_roll
        return _kernels.times_by_dist(self._hops, self._roll, offset, rows, dd, a_r).reshape(
            full.shape
        )

    def time_by_vel(self, v: ArrayLike) -> FloatArray:
        """Time [s] at which the horizontal speed has dropped to ``v`` [m/s] (spec §3.3),
        ``broadcast(v, B)``: the launch of the first hop slower than ``v`` (clamped to 0 for the
        current hop of a state), else the time in the rolling phase."""
        vv, rows, full = _query(_as_nonneg(v, "v"), self._shape)
        out = _kernels.times_by_vel(self._hops, self._roll, rows, vv, self.params.acc_roll)
        return out.reshape(full.shape)

    def abs_vel_by_dist(self, d: ArrayLike) -> FloatArray:
        """Horizontal speed [m/s] at horizontal distance ``d`` [m], ``broadcast(d, B)``; 0 where
        unreachable."""
        return self.abs_vel_at(self.time_by_dist(d))

    def pos_by_vel(self, v: ArrayLike) -> FloatArray:
        """Position where the horizontal speed has dropped to ``v``, ``broadcast(v, B) + (3,)``."""
        return self.pos_at(self.time_by_vel(v))
