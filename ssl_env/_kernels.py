"""Compiled per-frame kernels of the simulation (:mod:`ssl_env.physics`).

Each physics frame evaluates the bang-bang control law of every robot (about 30 tiny numpy
operations for a handful of robots, ~1 µs of dispatch each) and writes the control bodies'
velocities into pymunk's batch buffer. :func:`control_into` does all of it in one compiled call.
The braking curve is the core's :func:`heuristics._core.bang_bang.frame_speed`;
``tests/ssl_env/test_physics.py`` checks the law's properties on random states.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._core.bang_bang import frame_speed
from heuristics._jit import njit

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

_TWO_PI = 2.0 * math.pi


@njit
def control_into(
    data: FloatArray,
    robot_rows: IntArray,
    control_rows: IntArray,
    col_pos: int,
    col_vel: int,
    col_ang: int,
    col_w: int,
    target: FloatArray,
    target_ori: FloatArray,
    v_cap: FloatArray,
    acc: FloatArray,
    brk: FloatArray,
    w_max: FloatArray,
    alpha: FloatArray,
    dt: float,
    out: FloatArray,
    w_col_vel: int,
    w_col_w: int,
) -> None:
    """Fill pymunk's write buffer ``out`` (n_bodies, stride) for one frame.

    ``data`` (n_bodies, read stride) is the read-out of every body; robot ``g``'s dynamic body
    is row ``robot_rows[g]``, its kinematic control body row ``control_rows[g]``. Every body
    keeps its velocity and angular velocity, except the control bodies, which get the
    bang-bang command towards ``target`` (n, 2) / ``target_ori`` (n,) under the limits (n,)
    ``v_cap``, ``acc``, ``brk`` [m/s, m/s²], ``w_max``, ``alpha`` [rad/s, rad/s²] for the next
    ``dt`` [s] (see the reference functions in :mod:`ssl_env.physics`).
    """
    for b in range(data.shape[0]):
        out[b, w_col_vel] = data[b, col_vel]
        out[b, w_col_vel + 1] = data[b, col_vel + 1]
        out[b, w_col_w] = data[b, col_w]
    for g in range(robot_rows.shape[0]):
        row = robot_rows[g]
        px, py = data[row, col_pos], data[row, col_pos + 1]
        vx, vy = data[row, col_vel], data[row, col_vel + 1]
        # translation: towards the target on the discrete braking curve, change limited by
        # acc (brk when slowing down)
        ex, ey = target[g, 0] - px, target[g, 1] - py
        dist = math.hypot(ex, ey)
        a = acc[g]
        speed = frame_speed(dist, a, dt)
        speed = min(speed, v_cap[g])
        speed = min(speed, dist / dt)
        scale = speed / max(dist, 1e-12)
        cx, cy = ex * scale - vx, ey * scale - vy
        limit = (brk[g] if speed < math.hypot(vx, vy) else a) * dt
        factor = min(1.0, limit / max(math.hypot(cx, cy), 1e-12))
        crow = control_rows[g]
        out[crow, w_col_vel] = vx + cx * factor
        out[crow, w_col_vel + 1] = vy + cy * factor
        # rotation: the same law on the wrapped angle error
        angle, w = data[row, col_ang], data[row, col_w]
        err = (target_ori[g] - angle + math.pi) % _TWO_PI - math.pi
        mag = abs(err)
        al = alpha[g]
        spin = min(min(frame_speed(mag, al, dt), w_max[g]), mag / dt)
        sign = 1.0 if err > 0.0 else (-1.0 if err < 0.0 else 0.0)
        step = al * dt
        change = min(max(sign * spin - w, -step), step)
        out[crow, w_col_w] = w + change
