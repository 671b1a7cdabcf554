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


@njit
def contact_free(
    data: FloatArray,
    robot_rows: IntArray,
    col_pos: int,
    col_vel: int,
    ball_x: float,
    ball_y: float,
    ball_vx: float,
    ball_vy: float,
    ball_dv: float,
    kick_dv: float,
    armed: NDArray[np.bool_],
    holder: int,
    keeps_ball: bool,
    segments: FloatArray,
    robot_radius: float,
    ball_radius: float,
    dt: float,
    acc_bound: float,
    margin: float,
    free: NDArray[np.bool_],
    detached: NDArray[np.bool_],
) -> int:
    """Which bodies can touch nothing during the next frame of ``dt`` [s].

    Bodies: the robots (rows ``robot_rows`` of the read-out ``data``, circles of
    ``robot_radius`` [m], each velocity changing by at most ``acc_bound`` [m/s²], its joint's
    force limit, while nothing touches it), the ball (a circle of ``ball_radius`` at
    (``ball_x``, ``ball_y``) with velocity (``ball_vx``, ``ball_vy``) [m/s] changing by at most
    ``ball_dv`` [m/s] in the frame, or that plus ``kick_dv`` if a robot has a kick ``armed``
    (n,), as a kick may send it off in any direction) and the static walls
    (``segments`` (k, 5): end points x0, y0, x1, y1 and radius [m]). Two bodies cannot touch
    when they stay more than ``margin`` [m] apart however far they can close: their relative
    velocity and its largest change.

    Fills ``free`` (n,): robot ``g`` can touch no robot, wall or ball (even a kicked one), and
    is not the ball's ``holder`` (-1: none; its ball is placed at it every substep).
    Returns bit 1: no two bodies can touch at all, leaving out the holder's contact with the
    ball when it ``keeps_ball`` all frame (a held ball is none) and counting no kick (one fired
    mid-frame switches the solver back before its ball moves); bit 2: ``free`` differs from
    ``detached`` (n,).
    """
    n = robot_rows.shape[0]
    accel = acc_bound * dt * dt  # two robots' velocity changes, each (1/2) acc dt²
    for i in range(n):
        free[i] = True
    for i in range(n):  # robot with robot, robot with wall
        ri = robot_rows[i]
        xi, yi = data[ri, col_pos], data[ri, col_pos + 1]
        vxi, vyi = data[ri, col_vel], data[ri, col_vel + 1]
        for j in range(i + 1, n):
            rj = robot_rows[j]
            closing = math.hypot(data[rj, col_vel] - vxi, data[rj, col_vel + 1] - vyi) * dt
            reach = 2.0 * robot_radius + closing + accel + margin
            dx, dy = data[rj, col_pos] - xi, data[rj, col_pos + 1] - yi
            if dx * dx + dy * dy <= reach * reach:
                free[i] = False
                free[j] = False
        travel = math.hypot(vxi, vyi) * dt + 0.5 * accel
        if _near_segment(xi, yi, robot_radius + travel + margin, segments):
            free[i] = False
    quiet = True
    any_armed = False
    for i in range(n):
        quiet = quiet and free[i]
        any_armed = any_armed or armed[i]
    if not any_armed:
        kick_dv = 0.0
    for i in range(n):  # robot with ball
        ri = robot_rows[i]
        dx, dy = ball_x - data[ri, col_pos], ball_y - data[ri, col_pos + 1]
        relative = math.hypot(ball_vx - data[ri, col_vel], ball_vy - data[ri, col_vel + 1])
        base = robot_radius + ball_radius + 0.5 * accel + margin
        ball2 = dx * dx + dy * dy
        reach = base + (relative + ball_dv + kick_dv) * dt
        if ball2 <= reach * reach:
            free[i] = False
            reach = base + (relative + ball_dv) * dt
            if not (i == holder and keeps_ball) and ball2 <= reach * reach:
                quiet = False
    if holder >= 0:
        free[holder] = False
    changed = 0
    for i in range(n):
        if free[i] != detached[i]:
            changed = 2
    if quiet:
        reach = ball_radius + (math.hypot(ball_vx, ball_vy) + ball_dv) * dt + margin
        quiet = not _near_segment(ball_x, ball_y, reach, segments)
    return changed + (1 if quiet else 0)


@njit
def advance_free_robots(
    start: FloatArray,
    end: FloatArray,
    robot_rows: IntArray,
    control_rows: IntArray,
    free: NDArray[np.bool_],
    col_pos: int,
    col_vel: int,
    col_ang: int,
    col_w: int,
    controls: FloatArray,
    w_col_vel: int,
    w_col_w: int,
    steps: FloatArray,
    last_step: float,
    mass: float,
    moment: float,
    max_force: float,
    max_torque: float,
    impulses: FloatArray,
) -> None:
    """The frame of the robots ``free`` (n,) whose joints are out of the solver: what pymunk
    makes of a body pulled by its pivot and gear joint alone, step by step.

    From the frame's start read-out ``start`` (n_bodies, stride), the control bodies'
    velocities in the write buffer ``controls`` and the joints' accumulated impulses
    ``impulses`` (n, 3) (pivot x, y [N s], gear [N m s]), for each step ``h`` of ``steps`` [s]
    (``last_step``: the space's step before them, 0 if none): the position and angle move with
    the current velocities (pymunk integrates positions first); the warm start applies the
    accumulated impulse scaled by ``h`` / previous step; the joint then solves the velocity
    difference to the control body, the accumulated impulse clamped to ``max_force`` h /
    ``max_torque`` h. With one dynamic body one iteration settles it (a second sees the same
    unclamped sum). Writes the end state into the free robots' rows of ``end`` and their
    accumulated impulses back into ``impulses`` (the warm start when the joints rejoin).
    """
    for g in range(robot_rows.shape[0]):
        if not free[g]:
            continue
        row, crow = robot_rows[g], control_rows[g]
        px, py = start[row, col_pos], start[row, col_pos + 1]
        vx, vy = start[row, col_vel], start[row, col_vel + 1]
        a, w = start[row, col_ang], start[row, col_w]
        cvx, cvy = controls[crow, w_col_vel], controls[crow, w_col_vel + 1]
        cw = controls[crow, w_col_w]
        jx, jy, jw = impulses[g, 0], impulses[g, 1], impulses[g, 2]
        previous = last_step
        for k in range(steps.shape[0]):
            h = steps[k]
            coef = 0.0 if previous == 0.0 else h / previous
            previous = h
            px += vx * h
            py += vy * h
            a += w * h
            # translation: warm start, then the clamped accumulated impulse
            vx += jx * coef / mass
            vy += jy * coef / mass
            nx, ny = jx + mass * (cvx - vx), jy + mass * (cvy - vy)
            limit = max_force * h
            length2 = nx * nx + ny * ny
            if length2 > limit * limit:
                scale = limit / math.sqrt(length2)
                nx, ny = nx * scale, ny * scale
            vx += (nx - jx) / mass
            vy += (ny - jy) / mass
            jx, jy = nx, ny
            # rotation, the same with the gear joint
            w += jw * coef / moment
            limit = max_torque * h
            nw = min(max(jw + moment * (cw - w), -limit), limit)
            w += (nw - jw) / moment
            jw = nw
        end[row, col_pos], end[row, col_pos + 1] = px, py
        end[row, col_vel], end[row, col_vel + 1] = vx, vy
        end[row, col_ang], end[row, col_w] = a, w
        impulses[g, 0], impulses[g, 1], impulses[g, 2] = jx, jy, jw


@njit
def _near_segment(x: float, y: float, reach: float, segments: FloatArray) -> bool:
    """Whether (x, y) is within ``reach`` [m] of one of the capsules ``segments`` (k, 5)."""
    for k in range(segments.shape[0]):
        x0, y0, x1, y1, radius = segments[k]
        ex, ey = x1 - x0, y1 - y0
        length2 = ex * ex + ey * ey
        t = 0.0 if length2 == 0.0 else ((x - x0) * ex + (y - y0) * ey) / length2
        t = min(max(t, 0.0), 1.0)
        dx, dy = x - (x0 + t * ex), y - (y0 + t * ey)
        limit = reach + radius
        if dx * dx + dy * dy <= limit * limit:
            return True
    return False


@njit
def min_dist2(pos: FloatArray, x: float, y: float) -> float:
    """The smallest squared distance [m²] from (x, y) to the points ``pos`` (n, 2), n >= 1:
    ``min((pos[:, 0] - x)² + (pos[:, 1] - y)²)``, each term with numpy's operations (the
    same bits as that expression; one call instead of five array operations)."""
    best = math.inf
    for i in range(pos.shape[0]):
        dx = pos[i, 0] - x
        dy = pos[i, 1] - y
        d2 = dx * dx + dy * dy
        if d2 < best:
            best = d2
    return best
