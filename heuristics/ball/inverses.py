"""Single-ball factories (spec §3.5) and the consultant inverses (spec §2.4, §3.4)."""

from __future__ import annotations

import math
import numbers

import numpy as np
from numpy.typing import ArrayLike

from heuristics._types import BoolArray, FloatArray
from heuristics.ball._common import (
    DEFAULT_CHIP_ANGLE,
    BallParams,
    _arr,
    _as_nonneg,
    _as_times,
    _as_vectors,
    _params,
    _unit,
)
from heuristics.ball.chip import ChipBallTrajectory
from heuristics.ball.flat import FlatBallTrajectory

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
