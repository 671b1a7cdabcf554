"""The numpy formulation of :mod:`ssl_env.skills` before the plain-float / compiled rewrite
(commit ba4fcfd): the functions the rewrite changed, kept as they were, as the reference the tests
compare the fast skills with bit for bit (``tests/ssl_env/test_skills_fast.py``); the helpers it
left unchanged are imported from the package. Not used by the package."""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics.ball import BallParams, ChipBallTrajectory
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS, Field
from heuristics.passes import KickType
from heuristics.world import WorldState
from ssl_env.physics import KickCommand, RobotCommand
from ssl_env.skills import (  # unchanged by the rewrite: shared, not copied
    SkillConfig,
    _angle,
    _cfg,
    _front,
    _point,
    _receiving,
    _robot,
    _unit,
    keep_out_of_penalty_areas,
    reach_times,
)

FloatArray = NDArray[np.float64]


# The parameters are the package's own (same fields and defaults as at ba4fcfd).
_DEFAULT = SkillConfig()
_BALL = BallParams()
_DRIBBLER_REACH = BALL_RADIUS
"""Centre of a ball touching the dribbler is this far in front of the flat face [m]."""


@functools.lru_cache(maxsize=32)
def _area_bounds(field: Field, margin: float) -> tuple[float, float, float, float]:
    """(x of the grown +x area's front edge, its half width, wall x / y limits for centres)."""
    grown = field.their_penalty_area.with_margin(ROBOT_RADIUS + margin)
    walls = field.rect_with_boundary.with_margin(-ROBOT_RADIUS)
    return grown.front_x, grown.width / 2, walls.x_max, walls.y_max


def legal_target(
    field: Field, x: float, y: float, is_keeper: bool, margin: float
) -> tuple[float, float]:
    """Scalar fast path of :func:`keep_out_of_penalty_areas` for one point (same result)."""
    front, half_w, x_max, y_max = _area_bounds(field, margin)
    if abs(y) <= half_w:
        if x >= front:  # the opponent's area (or behind it)
            if x - front <= half_w - abs(y):
                x = front
            else:
                y = half_w if y >= 0 else -half_w
        elif x <= -front and not is_keeper:  # the own area, keepers excepted
            if -front - x <= half_w - abs(y):
                x = -front
            else:
                y = half_w if y >= 0 else -half_w
    return min(max(x, -x_max), x_max), min(max(y, -y_max), y_max)


def _segment_hits_box(
    p: tuple[float, float], q: tuple[float, float], box: tuple[float, float, float, float]
) -> bool:
    """Whether the segment p→q meets the box (x_min, x_max, y_min, y_max) (Liang–Barsky)."""
    t0, t1 = 0.0, 1.0
    dx, dy = q[0] - p[0], q[1] - p[1]
    for step, low, high, start in ((dx, box[0], box[1], p[0]), (dy, box[2], box[3], p[1])):
        if abs(step) < 1e-12:
            if not low <= start <= high:
                return False
            continue
        a, b = (low - start) / step, (high - start) / step
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
        if t0 > t1:
            return False
    return True


def route_around_penalty_areas(
    field: Field,
    pos: tuple[float, float],
    target: tuple[float, float],
    is_keeper: bool,
    margin: float,
) -> tuple[float, float]:
    """The next point to drive to from ``pos`` towards the (legal) ``target``: ``target``
    itself, or, when the straight way crosses a forbidden penalty area (grown by robot radius
    + ``margin``), the nearer front corner of that area (so robots go around, not through)."""
    front, half_w, _, _ = _area_bounds(field, margin)
    far = field.half_length + field.boundary_width + 1.0
    boxes = [(1.0, (front, far, -half_w, half_w))]
    if not is_keeper:
        boxes.append((-1.0, (-far, -front, -half_w, half_w)))
    for sign, box in boxes:
        inside = box[0] < pos[0] < box[1] and box[2] < pos[1] < box[3]
        core = (box[0] + 0.01, box[1] - 0.01, box[2] + 0.01, box[3] - 0.01)  # edges are legal
        if inside or not _segment_hits_box(pos, target, core):
            continue
        corner_x = sign * (front - 0.05)
        corners = [(corner_x, side * (half_w + 0.05)) for side in (1.0, -1.0)]
        routes = [[c] for c in corners] + [corners, corners[::-1]]
        best: tuple[float, tuple[float, float]] | None = None
        for route in routes:
            points = [pos, *route, target]
            legs = list(itertools.pairwise(points))
            if any(_segment_hits_box(a, b, core) for a, b in legs):
                continue
            length = sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in legs)
            first = route[0]
            if math.hypot(first[0] - pos[0], first[1] - pos[1]) < 0.05 and len(route) > 1:
                first = route[1]  # already at the corner: on to the next one
            if best is None or length < best[0]:
                best = (length, first)
        if best is not None:
            return best[1]
    return target


def _legal(world: WorldState, robot: int, target: FloatArray, config: SkillConfig) -> FloatArray:
    keeper = world.our_keeper is not None and robot == world.our_keeper
    x, y = legal_target(world.field, float(target[0]), float(target[1]), keeper, config.area_margin)
    pos = world.our_pos[robot]
    wx, wy = route_around_penalty_areas(
        world.field, (float(pos[0]), float(pos[1])), (x, y), keeper, config.area_margin
    )
    return np.array([wx, wy])


def ball_at_dribbler(world: WorldState, robot: int, tolerance: float = 0.03) -> bool:
    """Whether robot ``robot`` holds the ball (``world.ball_handler``) or the ball centre lies
    within ``tolerance`` [m] of where a ball touching its dribbler would be."""
    r = _robot(world, robot)
    if world.ball_handler == r and world.ball_z == 0.0:
        touching = world.kicker_pos(True, _DRIBBLER_REACH)[r]
        return bool(np.hypot(*(world.ball_pos - touching)) < max(tolerance, 0.05))
    touching = world.kicker_pos(True, _DRIBBLER_REACH)[r]
    return bool(np.hypot(*(world.ball_pos - touching)) < tolerance) and world.ball_z < 0.05


def move_to(
    world: WorldState,
    robot: int,
    target: ArrayLike,
    orientation: float | None = None,
    *,
    dribble: bool = False,
    max_speed: float | None = None,
    config: SkillConfig | None = None,
) -> RobotCommand:
    """Drive to ``target`` (2,) facing ``orientation`` [rad] (default: face the ball), kept
    out of forbidden penalty areas and inside the walls."""
    cfg = _cfg(config)
    r = _robot(world, robot)
    goal = _legal(world, r, _point(target, "target"), cfg)
    if orientation is None:
        orientation = _angle(world.ball_pos - world.our_pos[r])
    cap = area_speed_cap(world, r, goal)
    if cap is not None:
        max_speed = cap if max_speed is None else min(max_speed, cap)
    return RobotCommand(
        (float(goal[0]), float(goal[1])),
        float(orientation),
        dribble=dribble,
        max_speed=max_speed,
    )


def area_speed_cap(world: WorldState, robot: int, goal: FloatArray) -> float | None:
    """Speed cap [m/s] so robot ``robot`` can still brake (``brk_max``) before touching a
    penalty area it may not enter, when it heads towards one (``None``: no cap needed).

    Targets are kept outside, but a fast robot whose target jumps along an area's edge would
    otherwise overshoot into it."""
    pos, vel = world.our_pos[robot], world.our_vel[robot]
    f = world.field
    front = f.half_length - f.penalty_area_depth - ROBOT_RADIUS
    half_w = f.penalty_area_width / 2 + ROBOT_RADIUS
    keeper = world.our_keeper is not None and robot == world.our_keeper
    cap: float | None = None
    for sign in (1.0, -1.0) if not keeper else (1.0,):
        x = sign * float(pos[0])
        nearest = np.array([sign * max(x, front), min(max(float(pos[1]), -half_w), half_w)])
        gap = pos - nearest
        dist = float(np.hypot(gap[0], gap[1]))
        if dist > 1.0 or dist < 1e-9:
            continue
        towards = -gap / dist
        if float(towards @ vel) <= 0 and float(towards @ (goal - pos)) <= 0:
            continue
        room = max(dist - 0.06, 0.0)
        limit = max(math.sqrt(2.0 * world.our_limits.brk_max * room), 0.3)
        cap = limit if cap is None else min(cap, limit)
    return cap


def kick_to(
    world: WorldState,
    robot: int,
    target: ArrayLike,
    kick: KickType,
    speed: float,
    config: SkillConfig | None = None,
) -> RobotCommand:
    """Get the ball and kick it towards ``target`` (2,) at ``speed`` [m/s].

    A rolling ball is intercepted first. Without the ball: drive to a point behind it on the
    target line (going around it if needed), then push onto it slowly with the kicker armed and
    the dribbler on; with no room behind it (wall, forbidden area), take it front first. With
    the ball at the dribbler: turn towards the target; the kicker fires once aligned (physics:
    ``kick_orientation_tolerance``).
    """
    cfg = _cfg(config)
    r = _robot(world, robot)
    goal = _point(target, "target")
    if not isinstance(kick, KickType):
        raise ValueError(f"kick must be a KickType, got {kick!r}")
    armed = KickCommand(kick, float(speed))
    ball, pos = world.ball_pos, world.our_pos[r]
    if ball_at_dribbler(world, r):
        # aim from the ball (it leaves the dribbler along the heading), unless it is too close
        aim_from = ball if float(np.hypot(*(goal - ball))) > 0.3 else pos
        facing = _angle(goal - aim_from)
        return RobotCommand((float(pos[0]), float(pos[1])), facing, dribble=True, kick=armed)
    if world.ball_speed > cfg.moving_ball_speed:
        cmd = intercept_ball(world, r, config=cfg)
        return RobotCommand(cmd.target_pos, cmd.target_orientation, dribble=True)
    direction = _unit(goal - ball)
    facing = _angle(direction)
    front = _front(world) + _DRIBBLER_REACH
    rel = pos - ball
    along = float(rel @ direction)
    lateral = float(abs(rel[0] * direction[1] - rel[1] * direction[0]))
    behind = ball - direction * (front + cfg.approach_distance)
    keeper = world.our_keeper is not None and r == world.our_keeper
    reachable = legal_target(world.field, float(behind[0]), float(behind[1]), keeper, 0.0)
    if float(np.hypot(reachable[0] - behind[0], reachable[1] - behind[1])) > 0.02:
        # no room behind the ball (a wall or an area): take it front first, then turn with it
        cmd = intercept_ball(world, r, config=cfg)
        return RobotCommand(
            cmd.target_pos, cmd.target_orientation, dribble=True, max_speed=cmd.max_speed
        )
    angle_error = abs(
        math.remainder(float(world.our_orientation[r]) - facing, 2 * math.pi)  # type: ignore[index]
    )
    if (
        along < -front + 0.02
        and lateral < cfg.align_tolerance
        and angle_error < cfg.align_tolerance
    ):
        onto = ball - direction * (front - 0.02)
        return RobotCommand(
            (float(onto[0]), float(onto[1])),
            facing,
            dribble=True,
            kick=armed,
            max_speed=cfg.ball_approach_speed,
        )
    if along > -front and lateral < ROBOT_RADIUS + BALL_RADIUS + 0.05:
        # on the wrong side of the ball: go around it, not through it
        side = np.array([-direction[1], direction[0]])
        if float(rel @ side) < 0:
            side = -side
        around = ball + side * (ROBOT_RADIUS + cfg.approach_distance)
        return move_to(world, r, around, facing, config=cfg)
    return move_to(world, r, behind, facing, config=cfg)


def receive_at(
    world: WorldState, robot: int, target: ArrayLike, config: SkillConfig | None = None
) -> RobotCommand:
    """Wait at ``target`` (2,) facing the ball with the dribbler on, to capture it; when the
    ball rolls this way, stand on its path (the target projected onto the ball's line) so the
    dribbler meets it. The opponent's penalty area is kept at ``receive_area_margin``."""
    cfg = _cfg(config)
    r = _robot(world, robot)
    spot = _point(target, "target")
    ball = world.ball_pos
    facing = _angle(ball - spot)
    if world.ball_speed > cfg.moving_ball_speed:
        heading = _unit(world.ball_vel)
        along = float((spot - ball) @ heading)
        if along > 0:
            on_path = ball + heading * along
            if float(np.hypot(*(on_path - spot))) < 1.0:
                facing = _angle(-heading)
                spot = on_path + heading * (_front(world) + _DRIBBLER_REACH)
    return move_to(world, r, spot, facing, dribble=True, config=_receiving(cfg))


def redirect_at(
    world: WorldState,
    robot: int,
    target: ArrayLike,
    next_target: ArrayLike,
    speed: float,
    kick: KickType = KickType.STRAIGHT,
    config: SkillConfig | None = None,
) -> RobotCommand:
    """Stand so the dribbler is at ``target`` (2,) facing ``next_target`` (2,), with a
    one-touch kick at ``speed`` [m/s] armed (physics kicks on contact); the opponent's penalty
    area is kept at ``receive_area_margin``."""
    cfg = _cfg(config)
    r = _robot(world, robot)
    spot = _point(target, "target")
    out = _unit(_point(next_target, "next_target") - spot)
    if world.ball_speed > cfg.moving_ball_speed:
        heading = _unit(world.ball_vel)
        along = float((spot - world.ball_pos) @ heading)
        if along > 0:
            on_path = world.ball_pos + heading * along
            if float(np.hypot(*(on_path - spot))) < 0.5:
                spot = on_path
    centre = spot - out * (_front(world) + _DRIBBLER_REACH)
    goal = _legal(world, r, centre, _receiving(cfg))
    return RobotCommand(
        (float(goal[0]), float(goal[1])),
        _angle(out),
        kick=KickCommand(kick, float(speed)),
        redirect=True,
    )


def _flat_path(
    pos: FloatArray, vel: FloatArray, spin_r: FloatArray, params: BallParams
) -> tuple[Callable[[FloatArray], FloatArray], float]:
    """The flat two-phase model (spec §2.2) of a ball at ``pos`` with ``vel`` and spin ``spin_r``
    (ω·r, [m/s]), as a cheap function of times (m,) -> (m, 2), and its time at rest [s].

    Same equations as :class:`heuristics.ball.FlatBallTrajectory` without its batch machinery
    (skills call this every frame for one ball)."""
    slip = vel - spin_r
    slip_n = float(np.hypot(slip[0], slip[1]))
    if slip_n > 1e-5:
        t_s = slip_n / (-params.acc_slide * (1.0 + 1.0 / params.inertia_distribution))
        acc = slip / slip_n * params.acc_slide
    else:
        t_s, acc = 0.0, np.zeros(2)
    v_s = vel + acc * t_s
    p_s = pos + vel * t_s + 0.5 * acc * t_s * t_s
    speed = float(np.hypot(v_s[0], v_s[1]))
    heading = v_s / speed if speed > 0 else np.zeros(2)
    t_rest = t_s + speed / -params.acc_roll

    def path(t: FloatArray) -> FloatArray:
        ts = np.minimum(t, t_s)[:, None]
        tau = (np.clip(t, t_s, t_rest) - t_s)[:, None]
        sliding = pos + vel * ts + 0.5 * acc * ts * ts
        rolling = p_s + heading * (speed * tau + 0.5 * params.acc_roll * tau * tau)
        result: FloatArray = np.where((t < t_s)[:, None], sliding, rolling)
        return result

    return path, t_rest


def intercept_points(
    ball_pos: ArrayLike,
    ball_vel: ArrayLike,
    robot_pos: ArrayLike,
    robot_vel: ArrayLike,
    v_max: float,
    acc_max: float,
    params: BallParams,
    horizon: float = 4.0,
    dt: float = 0.05,
    reaction_time: float = 0.0,
    field: Field | None = None,
    ball_z: float = 0.0,
    ball_vel_z: float = 0.0,
    ball_spin: ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Earliest reachable points on the rolling ball's predicted path, vectorised over robots.

    The ball follows the flat model from ``ball_pos`` (2,), ``ball_vel`` (2,) (rolling, or
    sliding first with ``ball_spin`` (2,) [rad/s] below ``ball_vel / radius``);
    ``robot_pos``, ``robot_vel`` (k, 2). For each robot, the first sampled ball time ``t``
    (step ``dt`` up to ``horizon``) at which the robot can be there (:func:`reach_times` with
    ``v_max``, ``acc_max`` plus ``reaction_time``) wins; if none is reachable, the ball's
    position at the end of the horizon (its rest point if it stops before). With ``field``,
    points beyond the field walls are not considered. A ball in the air (``ball_z`` > 0 or
    ``ball_vel_z`` > 0) follows the chip model instead (``ball_spin`` (2,) [rad/s] as from
    ``WorldState.ball_spin``), and only points below ``max_interceptable_height`` count.
    Returns ``(points (k, 2), times (k,))`` (``times``: when the ball gets there).
    """
    bp, bv = _point(ball_pos, "ball_pos"), _point(ball_vel, "ball_vel")
    rp = np.asarray(robot_pos, dtype=np.float64).reshape(-1, 2)
    rv = np.asarray(robot_vel, dtype=np.float64).reshape(-1, 2)
    if rv.shape != rp.shape:
        raise ValueError(f"robot_vel must have shape {rp.shape}, got {rv.shape}")
    flying = ball_z > 0.0 or ball_vel_z > 0.0
    if flying:
        spin = None if ball_spin is None else np.asarray(ball_spin, dtype=np.float64)
        traj = ChipBallTrajectory.from_state(
            np.array([bp[0], bp[1], max(ball_z, 0.0)]),
            np.array([bv[0], bv[1], ball_vel_z]),
            params,
            spin=spin if spin is not None and np.any(spin) else None,
        )
        t_rest = float(traj.time_at_rest)
        times = np.minimum(np.arange(0.0, min(horizon, t_rest) + dt, dt), min(horizon, t_rest))
        path3 = traj.pos_at(times)
        path = path3[:, :2]
    else:
        spin_r = (
            bv if ball_spin is None else np.asarray(ball_spin, dtype=np.float64) * params.radius
        )
        path_fn, t_rest = _flat_path(bp, bv, spin_r, params)
        times = np.minimum(np.arange(0.0, min(horizon, t_rest) + dt, dt), min(horizon, t_rest))
        path = path_fn(times)
    if field is not None:
        walls = field.rect_with_boundary
        inside = (np.abs(path[:, 0]) <= walls.x_max - BALL_RADIUS) & (
            np.abs(path[:, 1]) <= walls.y_max - BALL_RADIUS
        )
        last = int(np.argmin(inside)) if not inside.all() else len(times)
        times, path = times[: max(last, 1)], path[: max(last, 1)]
    robot_t = reach_times(rp, rv, path, v_max, acc_max) + reaction_time
    ok = robot_t <= times[None, :]
    if flying:
        ok &= (path3[: len(times), 2] < params.max_interceptable_height)[None, :]
    first = np.where(ok.any(axis=1), np.argmax(ok, axis=1), len(times) - 1)
    return path[first], times[first]


def intercept_ball(
    world: WorldState,
    robot: int,
    params: BallParams | None = None,
    config: SkillConfig | None = None,
) -> RobotCommand:
    """Go for the ball with the dribbler on: a ball at rest (or slow) is approached directly
    (slowly for the last half metre); a rolling ball at the earliest reachable point of its
    path (:func:`intercept_points`), facing the ball so it meets the dribbler."""
    cfg = _cfg(config)
    r = _robot(world, robot)
    pos, ball = world.our_pos[r], world.ball_pos
    front = _front(world) + _DRIBBLER_REACH
    if world.ball_speed <= cfg.moving_ball_speed:
        direction = _unit(ball - pos)
        dist = float(np.hypot(*(ball - pos)))
        onto = ball - direction * (front - 0.02)
        near = dist < front + 0.5
        return move_to(
            world,
            r,
            onto,
            _angle(direction),
            dribble=True,
            max_speed=cfg.ball_approach_speed if near else None,
            config=cfg,
        )
    limits = world.our_limits
    point, _ = intercept_points(
        ball,
        world.ball_vel,
        pos[None],
        world.our_vel[r][None],
        limits.v_max,
        limits.acc_max,
        _BALL if params is None else params,
        cfg.intercept_horizon,
        cfg.intercept_dt,
        cfg.reaction_time,
        world.field,
        world.ball_z,
        world.ball_vel_z,
        world.ball_spin,
    )
    heading = _unit(world.ball_vel)
    centre = point[0] + heading * front
    return move_to(world, r, centre, _angle(-heading), dribble=True, config=cfg)


__all__ = [
    "KickCommand",
    "SkillConfig",
    "area_speed_cap",
    "ball_at_dribbler",
    "intercept_ball",
    "intercept_points",
    "keep_out_of_penalty_areas",
    "kick_to",
    "legal_target",
    "move_to",
    "reach_times",
    "receive_at",
    "redirect_at",
    "route_around_penalty_areas",
]
