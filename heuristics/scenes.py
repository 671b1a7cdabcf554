"""Reproducible random worlds for tests, benchmarks and pictures.

:func:`random_world` draws a plausible mid-game situation: the ball at rest (or slowly rolling)
somewhere kickable, our ball handler just behind it facing the ball (or, for a rolling ball,
waiting on its path), both keepers in their
penalty areas, every other robot anywhere in the field outside the penalty areas, no two robots
overlapping, moderate random velocities. Everything comes from the ``Generator`` passed in.
"""

from __future__ import annotations

import numpy as np

from heuristics._types import FloatArray
from heuristics.geometry import BALL_RADIUS, CENTER_TO_DRIBBLER, ROBOT_RADIUS, Field
from heuristics.world import GameState, WorldState

_ROLLING = 0.2
"""Ball speed [m/s] above which the ball counts as rolling (the handler waits on its path)."""
_MIN_SEPARATION = 2 * ROBOT_RADIUS + 0.02
"""Centre distance kept between robots (and between a robot and the ball) [m]."""


def _free_point(
    rng: np.random.Generator,
    field: Field,
    taken: list[FloatArray],
    margin: float,
    outside_penalty_areas: bool = True,
) -> FloatArray:
    half_l, half_w = field.half_length - margin, field.half_width - margin
    for _ in range(1000):
        p = rng.uniform((-half_l, -half_w), (half_l, half_w))
        if outside_penalty_areas and field.in_any_penalty_area(p, margin=ROBOT_RADIUS):
            continue
        if all(np.hypot(*(p - q)) >= _MIN_SEPARATION for q in taken):
            return p
    raise RuntimeError("could not place a robot without overlap; too many robots for the field")


def _keeper_point(rng: np.random.Generator, field: Field, sign: float) -> FloatArray:
    x = sign * (field.half_length - rng.uniform(0.15, 0.5))
    y = rng.uniform(-0.4, 0.4) * field.goal_width
    return np.array([x, y])


def random_world(
    rng: np.random.Generator,
    field: Field | None = None,
    n_ours: int = 6,
    n_theirs: int = 6,
    *,
    max_robot_speed: float = 1.5,
    max_ball_speed: float = 0.0,
    game_state: GameState = GameState.RUNNING,
    time: float | None = None,
) -> WorldState:
    """A random mid-game world (field frame of the team to move, SI units).

    Args:
        rng: the only source of randomness.
        field: field geometry (default Division B).
        n_ours: own robots (row 0 is the keeper, row 1 the ball handler); >= 0.
        n_theirs: opponents (row 0 is their keeper); >= 0.
        max_robot_speed: robot speeds are drawn uniformly from [0, this] [m/s] (the keepers
            and our ball handler stand still).
        max_ball_speed: ball speed drawn from [0, this] [m/s] (0: ball at rest).
        game_state: referee state of the world.
        time: world timestamp [s]; default a random value in [0, 600) (it seeds the
            pipeline's default generator, so distinct worlds get distinct draws).

    Returns:
        A validated :class:`WorldState` with ``ball_handler = 1`` when ``n_ours >= 2``
        (``0`` when there is a single robot, ``None`` with none).
    """
    field = Field.div_b() if field is None else field
    if n_ours < 0 or n_theirs < 0:
        raise ValueError(f"n_ours and n_theirs must be >= 0, got {n_ours}, {n_theirs}")
    if max_robot_speed < 0 or max_ball_speed < 0:
        raise ValueError("max_robot_speed and max_ball_speed must be >= 0")
    # The ball: kickable (outside both penalty areas with room for the handler behind it).
    ball = _free_point(rng, field, [], margin=0.3)
    taken: list[FloatArray] = []
    our_pos = np.zeros((n_ours, 2))
    our_ori = rng.uniform(-np.pi, np.pi, n_ours)
    # Ball velocity first: a rolling ball runs towards the ball handler.
    ball_speed = rng.uniform(0.0, max_ball_speed)
    ball_angle = rng.uniform(-np.pi, np.pi)
    ball_dir = np.array([np.cos(ball_angle), np.sin(ball_angle)])
    ball_vel = ball_speed * ball_dir
    # Row 0 is the keeper when there are at least two robots. The ball handler (row 1, or row 0
    # when it is our only robot) stands at the ball facing it; with a rolling ball it waits on
    # the ball's path 0.8-2 m ahead (the ball direction is turned until that spot is free).
    handler: int | None = None if n_ours == 0 else (1 if n_ours >= 2 else 0)
    if n_ours >= 2:
        our_pos[0] = _keeper_point(rng, field, -1.0)
        taken.append(our_pos[0])
    if handler is not None:
        if ball_speed > _ROLLING:
            ahead = rng.uniform(0.8, 2.0)
            for turn in np.linspace(0.0, 2 * np.pi, 24, endpoint=False):
                c, s_ = np.cos(turn), np.sin(turn)
                direction = np.array(
                    [c * ball_dir[0] - s_ * ball_dir[1], s_ * ball_dir[0] + c * ball_dir[1]]
                )
                spot = ball + ahead * direction
                inside = bool(field.is_inside(spot, margin=-0.3))
                if inside and not field.in_any_penalty_area(spot, margin=ROBOT_RADIUS):
                    break
            ball_vel = ball_speed * direction
            facing = float(np.arctan2(-direction[1], -direction[0]))
            our_pos[handler] = spot
        else:
            facing = rng.uniform(-np.pi, np.pi)
            offset = CENTER_TO_DRIBBLER + BALL_RADIUS
            our_pos[handler] = ball - offset * np.array([np.cos(facing), np.sin(facing)])
        our_ori[handler] = facing
        taken.append(our_pos[handler])
    for i in range(2, n_ours):
        our_pos[i] = _free_point(rng, field, [*taken, ball], margin=ROBOT_RADIUS)
        taken.append(our_pos[i])
    their_pos = np.zeros((n_theirs, 2))
    if n_theirs >= 1:
        their_pos[0] = _keeper_point(rng, field, +1.0)
        taken.append(their_pos[0])
    for i in range(1, n_theirs):
        their_pos[i] = _free_point(rng, field, [*taken, ball], margin=ROBOT_RADIUS)
        taken.append(their_pos[i])

    def velocities(k: int) -> FloatArray:
        speed = rng.uniform(0.0, max_robot_speed, k)
        angle = rng.uniform(-np.pi, np.pi, k)
        return np.stack([speed * np.cos(angle), speed * np.sin(angle)], axis=-1)

    our_vel = velocities(n_ours)
    their_vel = velocities(n_theirs)
    our_vel[: min(n_ours, 2)] = 0.0
    if n_theirs >= 1:
        their_vel[0] = 0.0
    return WorldState(
        field=field,
        ball_pos=ball,
        ball_vel=ball_vel,
        our_pos=our_pos,
        our_vel=our_vel,
        their_pos=their_pos,
        their_vel=their_vel,
        our_orientation=our_ori,
        their_orientation=rng.uniform(-np.pi, np.pi, n_theirs),
        our_keeper=0 if n_ours >= 2 else None,
        their_keeper=0 if n_theirs >= 1 else None,
        game_state=game_state,
        time=float(rng.uniform(0.0, 600.0)) if time is None else time,
        ball_handler=handler,
    )


__all__ = ["random_world"]
