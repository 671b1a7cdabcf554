"""Robot behaviours turned into per-frame :class:`~ssl_env.physics.RobotCommand` s (issue 4).

Every skill reads a :class:`heuristics.world.WorldState` in the acting team's attacking frame
(``world.our_*`` is the acting team) and returns commands **in that frame**; hand them to
``Simulation.set_commands(team, commands, team_frame=True)`` (or ``cmd.mirrored()`` for yellow).
Skills are stateless: call them every frame. Targets are kept out of the penalty areas a robot
may not enter (every robot out of the opponent's, everybody but the keeper out of its own) by
``area_margin`` plus the robot radius; a straight way through such an area is replaced by a
detour over its front corners, and the speed towards one is capped so the robot can brake
before it (:func:`area_speed_cap`).

Skills run several times per robot and frame on single 2-vectors, so they use plain float math
(and small numba kernels, :mod:`ssl_env._skills_kernels`, for the interception search) instead of
numpy on 2-vectors; the results are the same bits as the former numpy formulation (kept in
``tests/ssl_env/_skills_reference.py`` and compared in ``tests/ssl_env/test_skills_fast.py``).

Skills: :func:`move_to`, :func:`kick_to` (approach from behind on the target line, going around
the ball if needed; push onto it slowly with the kicker armed; turn with the ball and kick),
:func:`receive_at`, :func:`redirect_at`, :func:`intercept_ball`; vectorised helpers
:func:`intercept_points` / :func:`reach_times` (many robots at once) and
:func:`keep_out_of_penalty_areas` (many points at once; :func:`legal_target` for one).
"""

from __future__ import annotations

import dataclasses
import functools
import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics.ball import BallParams
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS, Field
from heuristics.passes import KickType
from heuristics.validation import check_numbers
from heuristics.world import WorldState
from ssl_env import _skills_kernels as _k
from ssl_env.physics import KickCommand, RobotCommand

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SkillConfig:
    """Skill parameters (SI units).

    Attributes:
        approach_distance: behind-the-ball waypoint distance from the ball centre before the
            final push onto it [m].
        align_tolerance: lateral / angular tolerance for the final approach [m] / [rad].
        area_margin: extra distance kept from forbidden penalty areas [m].
        intercept_horizon: latest ball time considered for an interception [s].
        intercept_dt: time step of the interception search [s].
        reaction_time: delay assumed before a robot reacts when estimating reach times [s].
        ball_approach_speed: speed cap for the final push onto the ball [m/s] (slow enough to
            capture it instead of bouncing it away).
        moving_ball_speed: a ball faster than this [m/s] is intercepted before it is kicked.
        receive_area_margin: the margin kept from the opponent's penalty area by a robot
            receiving or redirecting a pass at its target [m] (instead of ``area_margin``).
            The pipeline plans receptions up to the area (CanBeReceivedOutsidePenArea: the
            receiver's body behind the target outside their area grown by a robot radius) and
            the referee fouls only a robot reaching in by more than 2 cm, so 0 lets the receiver
            stand where the pass was planned; with ``area_margin`` (0.1) a target in that
            0.1 m band was unreachable, the receiver was held off the ball's line and the ball
            hit the side of its body (``bench/pass_failures.py``, pass_3v2 seed 5039).
        restart_turn_tolerance: during our kick-off / free kick, a robot with the ball at its
            dribbler turns with it towards the target only while it faces the target within
            this angle [rad]; beyond it, it leaves the ball and goes round behind it. Turning
            with the ball swings it on the dribbler (0.1 m from the centre: 0.1 m per rad), and
            once it moved the referee's ``release_distance`` (5 cm) it is in play and the kick
            is a double touch (``bench/game_diag.py``: every turning kick-off of game_6v6).
    """

    approach_distance: float = 0.2
    align_tolerance: float = 0.1
    area_margin: float = 0.1
    intercept_horizon: float = 4.0
    intercept_dt: float = 0.05
    reaction_time: float = 0.0
    ball_approach_speed: float = 1.0
    moving_ball_speed: float = 0.5
    receive_area_margin: float = 0.0
    restart_turn_tolerance: float = 0.3

    def __post_init__(self) -> None:
        check_numbers(self, ">= 0")
        if self.intercept_dt <= 0 or self.ball_approach_speed <= 0:
            raise ValueError("SkillConfig.intercept_dt and ball_approach_speed must be positive")


_DEFAULT = SkillConfig()
_BALL = BallParams()
_DRIBBLER_REACH = BALL_RADIUS
"""Centre of a ball touching the dribbler is this far in front of the flat face [m]."""


def _cfg(config: SkillConfig | None) -> SkillConfig:
    return _DEFAULT if config is None else config


@functools.lru_cache(maxsize=16)
def _receiving(config: SkillConfig) -> SkillConfig:
    """``config`` with ``area_margin = receive_area_margin`` (receive / redirect at a target)."""
    if config.area_margin == config.receive_area_margin:
        return config
    return dataclasses.replace(config, area_margin=config.receive_area_margin)


def _point(value: ArrayLike, name: str) -> FloatArray:
    arr = np.asarray(value, dtype=np.float64).reshape(-1)
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be a finite (x, y) point [m], got {value!r}")
    return arr


def _xy(value: ArrayLike, name: str) -> tuple[float, float]:
    """:func:`_point` as two Python floats (the same values); the common inputs (a float64
    (2,) array, a pair of Python numbers) skip the numpy round trip."""
    if (type(value) is np.ndarray and value.shape == (2,) and value.dtype == np.float64) or (
        isinstance(value, (tuple, list))
        and len(value) == 2
        and isinstance(value[0], (float, int))
        and isinstance(value[1], (float, int))
    ):
        x, y = float(value[0]), float(value[1])
    else:
        arr = _point(value, name)
        return float(arr[0]), float(arr[1])
    if not (math.isfinite(x) and math.isfinite(y)):
        raise ValueError(f"{name} must be a finite (x, y) point [m], got {value!r}")
    return x, y


_GUARD = 1e-9
"""Rounding band [m] of the quick rejects before the exact segment-box test."""


def _robot(world: WorldState, robot: int) -> int:
    if isinstance(robot, bool) or not isinstance(robot, (int, np.integer)):
        raise ValueError(f"robot must be an int index, got {robot!r}")
    if not 0 <= robot < world.n_ours:
        raise ValueError(f"robot {robot} out of range (team has {world.n_ours} robots)")
    return int(robot)


def _angle(vec: FloatArray) -> float:
    return math.atan2(float(vec[1]), float(vec[0]))


def _unit(vec: FloatArray) -> FloatArray:
    n = float(np.hypot(vec[0], vec[1]))
    return vec / n if n > 1e-9 else np.array([1.0, 0.0])


def _unit_xy(x: float, y: float) -> tuple[float, float, float]:
    """:func:`_unit` of (x, y) in floats, and the norm: ``(ux, uy, |(x, y)|)``."""
    n = math.hypot(x, y)
    if n > 1e-9:
        return x / n, y / n, n
    return 1.0, 0.0, n


def _moving(world: WorldState, limit: float) -> bool:
    """``world.ball_speed > limit``."""
    vel = world.ball_vel
    return math.hypot(float(vel[0]), float(vel[1])) > limit


def keep_out_of_penalty_areas(
    field: Field, points: ArrayLike, is_keeper: ArrayLike, margin: float
) -> FloatArray:
    """Move target points (k, 2) out of the penalty areas their robots may not enter and inside
    the field walls.

    ``is_keeper`` (k,) bool: keepers may be in their own (−x) area, never in the opponent's.
    A point inside a forbidden area grown by robot radius + ``margin`` is pushed to the nearest
    field-side edge of that grown area. Returns a new (k, 2) array.
    """
    pts = np.array(points, dtype=np.float64).reshape(-1, 2)
    keeper = np.broadcast_to(np.asarray(is_keeper, dtype=bool), (len(pts),))
    grow = ROBOT_RADIUS + margin
    for area, applies in (
        (field.their_penalty_area, np.ones(len(pts), dtype=bool)),
        (field.our_penalty_area, ~keeper),
    ):
        grown = area.with_margin(grow)
        inside = applies & grown.contains_or_behind(pts)
        if not inside.any():
            continue
        p = pts[inside]
        to_front = np.abs(p[:, 0] - grown.front_x)
        to_side = grown.width / 2 - np.abs(p[:, 1])
        front = to_front <= to_side
        p[front, 0] = grown.front_x
        side = ~front
        p[side, 1] = np.where(p[side, 1] >= 0, 1.0, -1.0) * grown.width / 2
        pts[inside] = p
    walls = field.rect_with_boundary.with_margin(-ROBOT_RADIUS)
    pts[:, 0] = np.clip(pts[:, 0], walls.x_min, walls.x_max)
    pts[:, 1] = np.clip(pts[:, 1], walls.y_min, walls.y_max)
    return pts


@functools.lru_cache(maxsize=32)
def _area_bounds_of(field: Field, margin: float) -> tuple[float, float, float, float]:
    grown = field.their_penalty_area.with_margin(ROBOT_RADIUS + margin)
    walls = field.rect_with_boundary.with_margin(-ROBOT_RADIUS)
    return grown.front_x, grown.width / 2, walls.x_max, walls.y_max


_BOUNDS: dict[tuple[int, float], tuple[Field, tuple[float, float, float, float]]] = {}


def _area_bounds(field: Field, margin: float) -> tuple[float, float, float, float]:
    """(x of the grown +x area's front edge, its half width, wall x / y limits for centres).

    Looked up by the field's identity first: hashing the frozen ``Field`` (eleven fields)
    for the ``lru_cache`` costs more than the rest of :func:`legal_target`."""
    key = (id(field), margin)
    hit = _BOUNDS.get(key)
    if hit is not None and hit[0] is field:
        return hit[1]
    bounds = _area_bounds_of(field, margin)
    if len(_BOUNDS) > 64:
        _BOUNDS.clear()
    _BOUNDS[key] = (field, bounds)
    return bounds


def legal_target(
    field: Field, x: float, y: float, is_keeper: bool, margin: float
) -> tuple[float, float]:
    """Scalar fast path of :func:`keep_out_of_penalty_areas` for one point (same result)."""
    return _legal_in(_area_bounds(field, margin), x, y, is_keeper)


def _legal_in(
    bounds: tuple[float, float, float, float], x: float, y: float, is_keeper: bool
) -> tuple[float, float]:
    """:func:`legal_target` with the field's :func:`_area_bounds` already looked up."""
    front, half_w, x_max, y_max = bounds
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
    # Both ends beyond one side by more than rounding: Liang–Barsky says no (t0 > 1 or t1 < 0
    # on that axis, or the parallel case's range test fails), so skip it.
    g = _GUARD
    if (
        (p[0] < box[0] - g and q[0] < box[0] - g)
        or (p[0] > box[1] + g and q[0] > box[1] + g)
        or (p[1] < box[2] - g and q[1] < box[2] - g)
        or (p[1] > box[3] + g and q[1] > box[3] + g)
    ):
        return False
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
    return _route_in(field, _area_bounds(field, margin), pos, target, is_keeper)


def _route_in(
    field: Field,
    bounds: tuple[float, float, float, float],
    pos: tuple[float, float],
    target: tuple[float, float],
    is_keeper: bool,
) -> tuple[float, float]:
    """:func:`route_around_penalty_areas` with the field's :func:`_area_bounds` looked up."""
    front, half_w, _, _ = bounds
    # Both ends clearly on the field side of the areas' cores (the x tests of the quick reject
    # in _segment_hits_box, same expressions): the straight way is free, no boxes to build.
    x_lo = min(pos[0], target[0])
    x_hi = max(pos[0], target[0])
    if x_hi < front + 0.01 - _GUARD and (is_keeper or x_lo > (-front) - 0.01 + _GUARD):
        return target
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


def _legal(
    world: WorldState, robot: int, x: float, y: float, config: SkillConfig
) -> tuple[float, float]:
    keeper = world.our_keeper is not None and robot == world.our_keeper
    field = world.field
    bounds = _area_bounds(field, config.area_margin)
    x, y = _legal_in(bounds, x, y, keeper)
    px, py = world.our_pos[robot].tolist()
    return _route_in(field, bounds, (px, py), (x, y), keeper)


def _front(world: WorldState) -> float:
    return world.our_limits.center_to_dribbler


def ball_at_dribbler(world: WorldState, robot: int, tolerance: float = 0.03) -> bool:
    """Whether robot ``robot`` holds the ball (``world.ball_handler``) or the ball centre lies
    within ``tolerance`` [m] of where a ball touching its dribbler would be."""
    r = _robot(world, robot)
    if world.ball_handler == r and world.ball_z == 0.0:
        limit = max(tolerance, 0.05)
    elif world.ball_z < 0.05:
        limit = tolerance
    else:
        return False
    # WorldState.kicker_pos for robot r alone, with math.cos / math.sin: np.cos / np.sin may
    # differ in the last bits, so within the guard band the numpy expression decides
    ori = world.our_orientation
    assert ori is not None
    pos, ball = world.our_pos[r], world.ball_pos
    angle = float(ori[r])
    offset = world.our_limits.center_to_dribbler + _DRIBBLER_REACH
    dx = float(ball[0]) - (float(pos[0]) + offset * math.cos(angle))
    dy = float(ball[1]) - (float(pos[1]) + offset * math.sin(angle))
    return math.hypot(dx, dy) < limit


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
    tx, ty = _xy(target, "target")
    return _move(world, _robot(world, robot), tx, ty, orientation, dribble, max_speed, _cfg(config))


def _move(
    world: WorldState,
    r: int,
    tx: float,
    ty: float,
    orientation: float | None,
    dribble: bool,
    max_speed: float | None,
    cfg: SkillConfig,
) -> RobotCommand:
    """:func:`move_to` for a checked robot row ``r`` and target floats (the skills' own path)."""
    gx, gy = _legal(world, r, tx, ty, cfg)
    if orientation is None:
        bx, by = world.ball_pos.tolist()
        px, py = world.our_pos[r].tolist()
        orientation = math.atan2(by - py, bx - px)
    cap = _area_speed_cap(world, r, gx, gy)
    if cap is not None:
        max_speed = cap if max_speed is None else min(max_speed, cap)
    return RobotCommand(
        (float(gx), float(gy)), float(orientation), dribble=dribble, max_speed=max_speed
    )


def area_speed_cap(world: WorldState, robot: int, goal: FloatArray) -> float | None:
    """Speed cap [m/s] so robot ``robot`` can still brake (``brk_max``) before touching a
    penalty area it may not enter, when it heads towards one (``None``: no cap needed).

    Targets are kept outside, but a fast robot whose target jumps along an area's edge would
    otherwise overshoot into it."""
    gx, gy = _xy(goal, "goal")
    return _area_speed_cap(world, robot, gx, gy)


def _area_speed_cap(world: WorldState, robot: int, gx: float, gy: float) -> float | None:
    px, py = world.our_pos[robot].tolist()
    f = world.field
    front = f.half_length - f.penalty_area_depth - ROBOT_RADIUS
    half_w = f.penalty_area_width / 2 + ROBOT_RADIUS
    if abs(px) < front - 1.0 - 1e-6:  # over 1 m (+ rounding) from both areas: no cap
        return None
    keeper = world.our_keeper is not None and robot == world.our_keeper
    cap: float | None = None
    for sign in (1.0, -1.0) if not keeper else (1.0,):
        x = sign * px
        if x < front - 1.0 - 1e-6:  # over 1 m from this area (dist >= |gap_x|): no cap
            continue
        gap_x = px - sign * max(x, front)
        gap_y = py - min(max(py, -half_w), half_w)
        dist = math.hypot(gap_x, gap_y)
        if dist > 1.0 or dist < 1e-9:
            continue
        to_x, to_y = -gap_x / dist, -gap_y / dist
        vx, vy = world.our_vel[robot].tolist()
        if (to_x * vx + to_y * vy) <= 0 and (to_x * (gx - px) + to_y * (gy - py)) <= 0:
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
    ``kick_orientation_tolerance``); during our restart only when nearly facing the target
    (``restart_turn_tolerance``), else it goes round behind the ball as without it.
    """
    cfg = _cfg(config)
    r = _robot(world, robot)
    gx, gy = _xy(target, "target")
    if not isinstance(kick, KickType):
        raise ValueError(f"kick must be a KickType, got {kick!r}")
    armed = KickCommand(kick, float(speed))
    ball, pos = world.ball_pos, world.our_pos[r]
    bx, by, px, py = float(ball[0]), float(ball[1]), float(pos[0]), float(pos[1])
    if ball_at_dribbler(world, r):
        # aim from the ball (it leaves the dribbler along the heading), unless it is too close
        ax, ay = (bx, by) if math.hypot(gx - bx, gy - by) > 0.3 else (px, py)
        facing = math.atan2(gy - ay, gx - ax)
        turn = abs(math.remainder(float(world.our_orientation[r]) - facing, 2 * math.pi))  # type: ignore[index]
        if not (world.game_state.is_our_restart and turn > cfg.restart_turn_tolerance):
            return RobotCommand((px, py), facing, dribble=True, kick=armed)
        # our restart, facing away: turning with the ball would put it in play (see
        # SkillConfig.restart_turn_tolerance); go round behind it below instead
    if _moving(world, cfg.moving_ball_speed):
        cmd = intercept_ball(world, r, config=cfg)
        return RobotCommand(cmd.target_pos, cmd.target_orientation, dribble=True)
    dx, dy, _ = _unit_xy(gx - bx, gy - by)
    facing = math.atan2(dy, dx)
    front = _front(world) + _DRIBBLER_REACH
    rel_x, rel_y = px - bx, py - by
    lateral = abs(rel_x * dy - rel_y * dx)
    back = front + cfg.approach_distance
    behind_x, behind_y = bx - dx * back, by - dy * back
    keeper = world.our_keeper is not None and r == world.our_keeper
    reachable = legal_target(world.field, behind_x, behind_y, keeper, 0.0)
    if math.hypot(reachable[0] - behind_x, reachable[1] - behind_y) > 0.02:
        # no room behind the ball (a wall or an area): take it front first, then turn with it
        cmd = intercept_ball(world, r, config=cfg)
        return RobotCommand(
            cmd.target_pos, cmd.target_orientation, dribble=True, max_speed=cmd.max_speed
        )
    angle_error = abs(
        math.remainder(float(world.our_orientation[r]) - facing, 2 * math.pi)  # type: ignore[index]
    )
    if (
        (rel_x * dx + rel_y * dy) < -front + 0.02
        and lateral < cfg.align_tolerance
        and angle_error < cfg.align_tolerance
    ):
        onto = front - 0.02
        return RobotCommand(
            (bx - dx * onto, by - dy * onto),
            facing,
            dribble=True,
            kick=armed,
            max_speed=cfg.ball_approach_speed,
        )
    if (rel_x * dx + rel_y * dy) > -front and lateral < ROBOT_RADIUS + BALL_RADIUS + 0.05:
        # on the wrong side of the ball: go around it, not through it
        side_x, side_y = -dy, dx
        if (rel_x * side_x + rel_y * side_y) < 0:
            side_x, side_y = -side_x, -side_y
        out = ROBOT_RADIUS + cfg.approach_distance
        return _move(world, r, bx + side_x * out, by + side_y * out, facing, False, None, cfg)
    return _move(world, r, behind_x, behind_y, facing, False, None, cfg)


def receive_at(
    world: WorldState, robot: int, target: ArrayLike, config: SkillConfig | None = None
) -> RobotCommand:
    """Wait at ``target`` (2,) facing the ball with the dribbler on, to capture it; when the
    ball rolls this way, stand on its path (the target projected onto the ball's line) so the
    dribbler meets it. The opponent's penalty area is kept at ``receive_area_margin``."""
    cfg = _cfg(config)
    r = _robot(world, robot)
    sx, sy = _xy(target, "target")
    ball = world.ball_pos
    bx, by = float(ball[0]), float(ball[1])
    facing = math.atan2(by - sy, bx - sx)
    if _moving(world, cfg.moving_ball_speed):
        vel = world.ball_vel
        hx, hy, _ = _unit_xy(float(vel[0]), float(vel[1]))
        along = (sx - bx) * hx + (sy - by) * hy
        if along > 0:
            on_x, on_y = bx + hx * along, by + hy * along
            if math.hypot(on_x - sx, on_y - sy) < 1.0:
                facing = math.atan2(-hy, -hx)
                ahead = _front(world) + _DRIBBLER_REACH
                sx, sy = on_x + hx * ahead, on_y + hy * ahead
    return _move(world, r, sx, sy, facing, True, None, _receiving(cfg))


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
    sx, sy = _xy(target, "target")
    nx, ny = _xy(next_target, "next_target")
    ox, oy, _ = _unit_xy(nx - sx, ny - sy)
    if _moving(world, cfg.moving_ball_speed):
        ball, vel = world.ball_pos, world.ball_vel
        bx, by = float(ball[0]), float(ball[1])
        hx, hy, _ = _unit_xy(float(vel[0]), float(vel[1]))
        along = (sx - bx) * hx + (sy - by) * hy
        if along > 0:
            on_x, on_y = bx + hx * along, by + hy * along
            if math.hypot(on_x - sx, on_y - sy) < 0.5:
                sx, sy = on_x, on_y
    back = _front(world) + _DRIBBLER_REACH
    goal = _legal(world, r, sx - ox * back, sy - oy * back, _receiving(cfg))
    return RobotCommand(
        (float(goal[0]), float(goal[1])),
        math.atan2(oy, ox),
        kick=KickCommand(kick, float(speed)),
        redirect=True,
    )


def _flat_coeffs(
    pos: tuple[float, float],
    vel: tuple[float, float],
    spin_r: tuple[float, float],
    params: BallParams,
) -> tuple[FloatArray, float]:
    """The flat two-phase model (spec §2.2) of a ball at ``pos`` with ``vel`` and spin ``spin_r``
    (ω·r, [m/s]) as the coefficients of :func:`ssl_env._skills_kernels.flat_path`, and its time
    at rest [s].

    Same equations as :class:`heuristics.ball.FlatBallTrajectory` without its batch machinery
    (skills call this every frame for one ball)."""
    (px, py), (vx, vy) = pos, vel
    slip_x, slip_y = vx - spin_r[0], vy - spin_r[1]
    slip_n = math.hypot(slip_x, slip_y)
    if slip_n > 1e-5:
        t_s = slip_n / (-params.acc_slide * (1.0 + 1.0 / params.inertia_distribution))
        ax, ay = slip_x / slip_n * params.acc_slide, slip_y / slip_n * params.acc_slide
    else:
        t_s, ax, ay = 0.0, 0.0, 0.0
    vsx, vsy = vx + ax * t_s, vy + ay * t_s
    psx = px + vx * t_s + 0.5 * ax * t_s * t_s
    psy = py + vy * t_s + 0.5 * ay * t_s * t_s
    speed = math.hypot(vsx, vsy)
    hx, hy = (vsx / speed, vsy / speed) if speed > 0 else (0.0, 0.0)
    t_rest = t_s + speed / -params.acc_roll
    coeffs = np.array(
        [px, py, vx, vy, ax, ay, t_s, psx, psy, hx, hy, speed, t_rest, params.acc_roll],
        dtype=np.float64,
    )
    return coeffs, t_rest


def _chip_tables(
    pos: tuple[float, float],
    vel: tuple[float, float],
    z: float,
    vel_z: float,
    spinning: bool,
    params: BallParams,
) -> tuple[FloatArray, FloatArray, float]:
    """The hop table and rolling phase of a ball at ``pos``, height ``z`` moving with ``vel``,
    ``vel_z`` for :func:`ssl_env._skills_kernels.chip_path`, and its time at rest [s].

    :meth:`heuristics.ball.ChipBallTrajectory.from_state` for one ball in floats (the current
    hop's launch reconstructed, then the touchdowns damped until the hops get too low;
    ``spinning``: the ball spins, so the first touchdown uses the later hops' xy damping)."""
    g = params.gravity
    z = max(z, 0.0)
    vz = math.sqrt(vel_z * vel_z + 2.0 * g * z)
    t_air = (vz - vel_z) / g
    (bx, by), (wx, wy) = pos, vel
    px, py = bx - wx * t_air, by - wy * t_air
    t_now = -t_air
    rows: list[tuple[float, float, float, float, float, float, float]] = []
    while vz * vz / (2.0 * g) > params.min_hop_height:
        t_fly = 2.0 * vz / g
        rows.append((t_now, t_fly, px, py, wx, wy, vz))
        px, py = px + wx * t_fly, py + wy * t_fly
        t_now = t_now + t_fly
        first = len(rows) == 1 and not spinning
        damp = params.chip_damping_xy_first_hop if first else params.chip_damping_xy_other_hops
        wx, wy = wx * damp, wy * damp
        vz = vz * params.chip_damping_z
    speed = math.sqrt(wx * wx + wy * wy)
    dx, dy = (wx / speed, wy / speed) if speed > 0 else (0.0, 0.0)
    duration = speed / -params.acc_roll
    roll = np.array(
        [t_now, duration, px, py, dx, dy, speed, params.acc_roll, g, bx, by, z], dtype=np.float64
    )
    hops = np.array(rows, dtype=np.float64).reshape(-1, 7)
    return hops, roll, t_now + duration


def reach_times(
    robot_pos: FloatArray,
    robot_vel: FloatArray,
    points: FloatArray,
    v_max: float,
    acc_max: float,
) -> FloatArray:
    """Optimistic time [s] for robots to *reach* points (no stop): full acceleration along the
    straight line from their current velocity component, capped at ``v_max``.

    ``robot_pos``, ``robot_vel`` (k, 2); ``points`` (k, m, 2) or (m, 2) -> (k, m).
    """
    delta = points - robot_pos[:, None, :]
    dist = np.hypot(delta[..., 0], delta[..., 1])
    safe = np.maximum(dist, 1e-9)
    v0 = (delta[..., 0] * robot_vel[:, None, 0] + delta[..., 1] * robot_vel[:, None, 1]) / safe
    v0 = np.minimum(v0, v_max)
    t_acc = (v_max - v0) / acc_max
    d_acc = (v0 + v_max) / 2 * t_acc
    short = (np.sqrt(np.maximum(v0 * v0 + 2 * acc_max * dist, 0.0)) - v0) / acc_max
    long = t_acc + (dist - d_acc) / v_max
    result: FloatArray = np.where(dist <= d_acc, short, long)
    return result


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
    bp, bv = _xy(ball_pos, "ball_pos"), _xy(ball_vel, "ball_vel")
    # copies: contiguous, writable float64 (one compiled signature of the kernels)
    rp = np.array(robot_pos, dtype=np.float64).reshape(-1, 2)
    rv = np.array(robot_vel, dtype=np.float64).reshape(-1, 2)
    if rv.shape != rp.shape:
        raise ValueError(f"robot_vel must have shape {rp.shape}, got {rv.shape}")
    flying = ball_z > 0.0 or ball_vel_z > 0.0
    if flying:
        spinning = ball_spin is not None and bool(np.any(np.asarray(ball_spin, dtype=np.float64)))
        hops, roll, t_rest = _chip_tables(bp, bv, ball_z, ball_vel_z, spinning, params)
        times = np.minimum(np.arange(0.0, min(horizon, t_rest) + dt, dt), min(horizon, t_rest))
        path3 = _k.chip_path(times, hops, roll)
        path = np.ascontiguousarray(path3[:, :2])
        low = np.ascontiguousarray(path3[:, 2] < params.max_interceptable_height)
    else:
        if ball_spin is None:
            spin_r = bv
        else:
            spin_xy = np.asarray(ball_spin, dtype=np.float64)
            spin_r = (float(spin_xy[0]) * params.radius, float(spin_xy[1]) * params.radius)
        coeffs, t_rest = _flat_coeffs(bp, bv, spin_r, params)
        times = np.minimum(np.arange(0.0, min(horizon, t_rest) + dt, dt), min(horizon, t_rest))
        path = _k.flat_path(times, coeffs)
        low = np.ones(len(times), dtype=bool)
    if field is not None:
        walls = field.rect_with_boundary
        x_lim, y_lim = walls.x_max - BALL_RADIUS, walls.y_max - BALL_RADIUS
    else:
        x_lim = y_lim = math.inf
    limits = np.array([v_max, acc_max, reaction_time, x_lim, y_lim], dtype=np.float64)
    return _k.first_reachable(path, times, low, rp, rv, limits)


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
    if not _moving(world, cfg.moving_ball_speed):
        bx, by = float(ball[0]), float(ball[1])
        dx, dy, dist = _unit_xy(bx - float(pos[0]), by - float(pos[1]))
        onto = front - 0.02
        near = dist < front + 0.5
        cap = cfg.ball_approach_speed if near else None
        return _move(world, r, bx - dx * onto, by - dy * onto, math.atan2(dy, dx), True, cap, cfg)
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
    vel = world.ball_vel
    hx, hy, _ = _unit_xy(float(vel[0]), float(vel[1]))
    centre = (float(point[0, 0]) + hx * front, float(point[0, 1]) + hy * front)
    return _move(world, r, centre[0], centre[1], math.atan2(-hy, -hx), True, None, cfg)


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
