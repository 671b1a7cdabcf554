"""Time-optimal 1-D and 2-D trajectories (spec §4, Purwin & D'Andrea): bang-bang control.

A 1-D trajectory from ``s0`` with speed ``v0`` to rest at ``s1`` under ``|v| <= v_max``,
``|a| <= a`` is two (triangular) or three (trapezoidal) constant-acceleration parts. Backward
problems are mirrored (``s, v -> -s, -v``), solved forward and mirrored back, which is exact in
floating point. The 2-D problem splits the limits between the axes by the angle α (``v_max
cos α``, ``v_max sin α``) found by bisection so that both axes arrive together (spec §4.2/§4.3).
"""

from __future__ import annotations

import math

from heuristics._jit import njit
from heuristics._types import FloatArray

ADAPT_VEL_MARGIN = 0.2
"""adaptVel (spec §4.1/§4.2): initial speeds in (v_max, v_max + 0.2) count as v_max [m/s]."""


@njit
def axis_time(
    s0: float, s1: float, v0: float, h: float, q: float, dist: float, vm: float, a: float
) -> float:
    """Total time [s] of one 1-D trajectory (no adaptVel) from ``s0`` at ``v0`` to rest at
    ``s1`` under ``vm``, ``a``; the caller passes ``h = ½ v0 |v0|``, ``q = ½ v0²`` and ``dist =
    s1 − s0`` (shared by the bisection's steps)."""
    d = math.copysign(1.0, s1 - (s0 + h / a))
    x0 = s0 * d
    xt = s1 * d
    u0 = v0 * d
    t_up = abs(vm - u0) / a
    s_up = x0 + 0.5 * (u0 + vm) * t_up
    t_brake = vm / a
    brake_dist = 0.5 * vm * t_brake
    if s_up + brake_dist >= xt:
        r = (d * (a * dist) + q) / (a * a)
        tri_t2 = math.sqrt(r if r > 0.0 else 0.0)
        t1 = (a * tri_t2 - u0) / a
        return (t1 if t1 > 0.0 else 0.0) + tri_t2
    t2 = (xt - brake_dist - s_up) / vm
    return (t_up + (t2 if t2 > 0.0 else 0.0)) + t_brake


@njit
def bisect_one(
    sx: float,
    sy: float,
    ex: float,
    ey: float,
    vx: float,
    vy: float,
    vm0: float,
    am0: float,
    asynchronous: bool,
    increments: FloatArray,
    accuracy: float,
    share_table: FloatArray,
) -> tuple[float, float, float]:
    """The α bisection of one 2-D problem (spec §4.2/§4.3): (α [rad], Tx, Ty [s]) of its last
    step. It stops when ``|Tx - Ty| < accuracy`` or after ``len(increments)`` steps of
    ``∓ increments[step]``; ``share_table`` (2, N) holds cos/sin of the angle at every node of
    the first steps' tree (heap order), deeper steps evaluate them."""
    hx, hy = 0.5 * vx * abs(vx), 0.5 * vy * abs(vy)
    qx, qy = 0.5 * vx * vx, 0.5 * vy * vy
    dx, dy = ex - sx, ey - sy
    n_steps = increments.shape[0]
    n_table = share_table.shape[1]
    alpha = math.pi / 4
    node = 0
    tx = ty = 0.0
    for step in range(n_steps):
        if node < n_table:
            c, s = share_table[0, node], share_table[1, node]
        else:
            angle = alpha + (math.pi / 2 - alpha) * 0.5 if asynchronous else alpha
            c, s = math.cos(angle), math.sin(angle)
        tx = axis_time(sx, ex, vx, hx, qx, dx, vm0 * c, am0 * c)
        ty = axis_time(sy, ey, vy, hy, qy, dy, vm0 * s, am0 * s)
        if not abs(tx - ty) >= accuracy or step == n_steps - 1:
            break
        inc = increments[step]
        if tx > ty:
            alpha = alpha - inc
            node = 2 * node + 1
        else:
            alpha = alpha + inc
            node = 2 * node + 2
    return alpha, tx, ty


@njit
def nan_max(a: float, b: float) -> float:
    """``np.maximum(a, b)`` (NaN propagates)."""
    if a != a or b != b:
        return math.nan
    return max(a, b)


@njit
def parts_1d(
    s0: float, s1: float, v0: float, v_max: float, a: float, out: FloatArray
) -> tuple[float, int]:
    """One 1-D trajectory (no adaptVel): writes the part end times [s], accelerations
    [m/s²], start velocities [m/s] and start positions [m] into ``out`` (4, 3); returns
    (final position [m], number of parts). Arrival is exact: a trajectory at rest reports the
    target itself."""
    s_stop = s0 + 0.5 * v0 * abs(v0) / a
    d = 1.0 if s_stop <= s1 else -1.0
    x0, xt, u0 = d * s0, d * s1, d * v0
    t_up = abs(v_max - u0) / a
    s_up = x0 + 0.5 * (u0 + v_max) * t_up
    t_brake = v_max / a
    if s_up + 0.5 * v_max * t_brake >= xt:
        # triangular: accelerate with +a to the peak v1, brake with -a to rest at the target
        tri_t2 = math.sqrt(max((a * (xt - x0) + 0.5 * u0 * u0) / (a * a), 0.0))
        tri_v1 = a * tri_t2
        tri_t1 = max((tri_v1 - u0) / a, 0.0)
        tri_s1 = x0 + 0.5 * (u0 + tri_v1) * tri_t1
        t1, t2 = tri_t1, tri_t1 + tri_t2
        t3 = t2
        acc = (a, -a, 0.0)
        vel = (u0, tri_v1, 0.0)
        pos = (x0, tri_s1, tri_s1 + 0.5 * tri_v1 * tri_t2)
        n_parts = 2
    else:
        # trapezoidal: reach +v_max (accelerating, or braking if above it), cruise, brake
        trap_s2 = xt - 0.5 * v_max * t_brake
        t1 = t_up
        t2 = t_up + max((trap_s2 - s_up) / v_max, 0.0)
        t3 = t2 + t_brake
        acc = (-a if u0 > v_max else a, 0.0, -a)
        vel = (u0, v_max, v_max)
        pos = (x0, s_up, trap_s2)
        n_parts = 3
    out[0, 0], out[0, 1], out[0, 2] = t1, t2, t3
    for k in range(3):
        # (+ 0.0 turns -0.0 into 0.0, as the numpy version)
        out[1, k] = d * acc[k] + 0.0
        out[2, k] = d * vel[k] + 0.0
        out[3, k] = d * pos[k] + 0.0
    return s1 + 0.0, n_parts


@njit
def adapt_speed(vx: float, vy: float, v_max: float) -> tuple[float, float]:
    """2-D adaptVel (spec §4.2): ``(vx, vy)`` rescaled to ``|v| = v_max`` where ``v_max < |v| <
    v_max + 0.2``."""
    speed = math.sqrt(vx * vx + vy * vy)
    if speed > v_max and speed < v_max + ADAPT_VEL_MARGIN:
        scale = v_max / speed
        return vx * scale, vy * scale
    return vx, vy


@njit
def frame_speed(dist: float, a: float, dt: float) -> float:
    """Speed [m/s] from which a robot ``dist`` [m] from its target stops on it braking with
    ``a`` [m/s²] in frames of ``dt`` [s]: the discrete braking curve ``v² / (2a) + v dt / 2 =
    dist`` (the per-frame control law of the simulation; also for angles)."""
    half = 0.5 * dt * a
    return math.sqrt(half * half + 2.0 * a * dist) - half


PATH_AXIS = 13
"""Columns of one axis of a flat trajectory row: part end times (3) [s], accelerations (3)
[m/s²], start velocities (3) [m/s], start positions (3) [m], final position [m]."""
PATH_COLS = 1 + 2 * PATH_AXIS
"""Columns of a robot path row: a flag (1.0 = known trajectory, 0.0 = unknown), then the x and
the y axis (:data:`PATH_AXIS` each, from column 1 and ``1 + PATH_AXIS``)."""


@njit
def axis_part(p: FloatArray, o: int, t: float) -> tuple[int, float]:
    """The part of the 1-D trajectory stored flat in ``p[o : o + PATH_AXIS]`` that holds time
    ``t`` [s] (clamped at 0) and the time since that part began [s]; part ``-1`` (and 0.0)
    after the last part, when the trajectory is at rest on its final position."""
    tau = max(t, 0.0)
    if tau < p[o]:
        return 0, tau - 0.0
    if tau < p[o + 1]:
        return 1, tau - p[o]
    if tau < p[o + 2]:
        return 2, tau - p[o + 1]
    return -1, 0.0


@njit
def axis_position(p: FloatArray, o: int, t: float) -> float:
    """Position [m] at ``t`` [s] of the 1-D trajectory stored flat in ``p[o : o + PATH_AXIS]``
    (``t`` clamped at 0; at rest on its final position after the last part)."""
    q, dt = axis_part(p, o, t)
    if q < 0:
        end: float = p[o + 12]
        return end
    acc = p[o + 3 + q]
    result: float = p[o + 9 + q] + (p[o + 6 + q] + 0.5 * acc * dt) * dt
    return result


@njit
def axis_velocity(p: FloatArray, o: int, t: float) -> float:
    """Velocity [m/s] at ``t`` [s] of the trajectory ``p[o : o + PATH_AXIS]`` (0 at rest)."""
    q, dt = axis_part(p, o, t)
    if q < 0:
        return 0.0
    result: float = p[o + 6 + q] + p[o + 3 + q] * dt
    return result


@njit
def axis_acceleration(p: FloatArray, o: int, t: float) -> float:
    """Acceleration [m/s²] at ``t`` [s] of the trajectory ``p[o : o + PATH_AXIS]`` (0 at
    rest)."""
    q, _ = axis_part(p, o, t)
    if q < 0:
        return 0.0
    result: float = p[o + 3 + q]
    return result
