"""Compiled kernels of the robot skills (:mod:`ssl_env.skills`).

:func:`flat_path` and :func:`chip_path` sample the ball's path (the core's flat model,
:mod:`heuristics._core.flat`; the chip hop table of ``ChipBallTrajectory``) and
:func:`first_reachable` finds, per robot, the first sample it can reach in time
(:func:`heuristics._core.robots.accelerating_time`), for :func:`ssl_env.skills.intercept_points`.
``tests/ssl_env/test_skills_fast.py`` checks them against the trajectory classes.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._core import flat, robots
from heuristics._jit import njit

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@njit
def flat_path(times: FloatArray, coeffs: FloatArray) -> FloatArray:
    """Ball positions (m, 2) [m] at ``times`` (m,) [s] of the two-phase flat model.

    ``coeffs`` (14,): pos x, y; vel x, y; sliding acceleration x, y; t_s (end of sliding);
    p_s x, y (position then); rolling heading x, y; rolling speed; t_rest; acc_roll."""
    px, py, vx, vy, ax, ay = coeffs[0], coeffs[1], coeffs[2], coeffs[3], coeffs[4], coeffs[5]
    t_s, sx, sy, hx, hy = coeffs[6], coeffs[7], coeffs[8], coeffs[9], coeffs[10]
    speed, t_rest, acc_roll = coeffs[11], coeffs[12], coeffs[13]
    out = np.empty((times.shape[0], 2))
    for i in range(times.shape[0]):
        t = times[i]
        if t < t_s:
            ts = min(t, t_s)
            out[i, 0] = px + flat.along(vx, ax, ts)
            out[i, 1] = py + flat.along(vy, ay, ts)
        else:
            along = flat.along(speed, acc_roll, min(max(t, t_s), t_rest) - t_s)
            out[i, 0] = sx + hx * along
            out[i, 1] = sy + hy * along
    return out


@njit
def first_reachable(
    path: FloatArray,
    times: FloatArray,
    low: BoolArray,
    robot_pos: FloatArray,
    robot_vel: FloatArray,
    limits: FloatArray,
) -> tuple[FloatArray, FloatArray]:
    """Per robot the first path sample it can reach in time, as ``(points (k, 2), times (k,))``.

    ``path`` (m, 2) [m] at ``times`` (m,) [s]; ``low`` (m,): the ball is low enough there;
    ``robot_pos``, ``robot_vel`` (k, 2); ``limits`` (5,): v_max, acc_max, reaction time, and
    the |x| / |y| limits of the ball centre (samples from the first one beyond them on are
    dropped, keeping at least one). No reachable sample: the last one kept."""
    v_max, acc_max, reaction = limits[0], limits[1], limits[2]
    x_lim, y_lim = limits[3], limits[4]
    m = times.shape[0]
    last = m
    for j in range(m):
        if not (abs(path[j, 0]) <= x_lim and abs(path[j, 1]) <= y_lim):
            last = j
            break
    m = max(last, 1)
    k = robot_pos.shape[0]
    points = np.empty((k, 2))
    when = np.empty(k)
    for i in range(k):
        rx, ry = robot_pos[i, 0], robot_pos[i, 1]
        wx, wy = robot_vel[i, 0], robot_vel[i, 1]
        first = m - 1
        for j in range(m):
            dx, dy = path[j, 0] - rx, path[j, 1] - ry
            dist = math.hypot(dx, dy)
            safe = max(dist, 1e-9)
            v0 = (dx * wx + dy * wy) / safe
            reach = robots.accelerating_time(dist, v0, v_max, acc_max)
            if reach + reaction <= times[j] and low[j]:
                first = j
                break
        points[i, 0], points[i, 1] = path[first, 0], path[first, 1]
        when[i] = times[first]
    return points, when


@njit
def chip_path(times: FloatArray, hops: FloatArray, roll: FloatArray) -> FloatArray:
    """Ball positions (m, 3) [m] at ``times`` (m,) [s] of one chip
    (:meth:`heuristics.ball.ChipBallTrajectory.pos_at`).

    ``hops`` (n, 7), one row per real hop: launch time, flight time, launch x, y, xy velocity
    x, y, vertical launch speed; ``roll`` (12,): rolling start time, rolling duration, rolling
    start x, y, direction x, y, speed, acc_roll, gravity, position at t < 0 x, y, z."""
    t0, dur, rpx, rpy, dx, dy = roll[0], roll[1], roll[2], roll[3], roll[4], roll[5]
    speed, half_g = roll[6], 0.5 * roll[8]
    n = hops.shape[0]
    out = np.empty((times.shape[0], 3))
    for i in range(times.shape[0]):
        t = times[i]
        if t < 0:
            out[i, 0], out[i, 1], out[i, 2] = roll[9], roll[10], roll[11]
            continue
        along = flat.along(speed, roll[7], min(max(t - t0, 0.0), dur))
        out[i, 0], out[i, 1], out[i, 2] = rpx + dx * along, rpy + dy * along, 0.0
        if n == 0:
            continue
        idx = 0
        for h in range(n):
            if hops[h, 0] + hops[h, 1] <= t:
                idx += 1
        if idx < n:
            tau = min(max(t - hops[idx, 0], 0.0), hops[idx, 1])
            vz = hops[idx, 6]
            out[i, 0] = hops[idx, 2] + hops[idx, 4] * tau
            out[i, 1] = hops[idx, 3] + hops[idx, 5] * tau
            out[i, 2] = max(vz * tau - half_g * tau * tau, 0.0)
    return out
