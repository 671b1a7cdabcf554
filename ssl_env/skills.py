"""Robot behaviours turned into per-frame :class:`~ssl_env.physics.RobotCommand` s (issue 4).

Every skill reads a :class:`heuristics.world.WorldState` in the acting team's attacking frame
(``world.our_*`` is the acting team) and returns commands **in that frame**; hand them to
``Simulation.set_commands(team, commands, team_frame=True)`` (or ``cmd.mirrored()`` for yellow).
Skills are stateless: call them every frame. Targets are kept out of the penalty areas a robot
may not enter (every robot out of the opponent's, everybody but the keeper out of its own).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics.ball import BallParams
from heuristics.geometry import Field
from heuristics.passes import KickType
from heuristics.world import WorldState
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
    """

    approach_distance: float = 0.2
    align_tolerance: float = 0.1
    area_margin: float = 0.05
    intercept_horizon: float = 4.0
    intercept_dt: float = 0.05
    reaction_time: float = 0.0


def keep_out_of_penalty_areas(
    field: Field, points: ArrayLike, is_keeper: ArrayLike, margin: float
) -> FloatArray:
    """Move target points (k, 2) out of the penalty areas their robots may not enter.

    ``is_keeper`` (k,) bool: keepers may be in their own (−x) area, never in the opponent's.
    Points are pushed to the nearest edge of the area grown by robot radius + ``margin``.
    """
    raise NotImplementedError


def ball_at_dribbler(world: WorldState, robot: int, tolerance: float = 0.03) -> bool:
    """Whether the ball touches (within ``tolerance`` [m]) robot ``robot``'s dribbler."""
    raise NotImplementedError


def move_to(
    world: WorldState,
    robot: int,
    target: ArrayLike,
    orientation: float | None = None,
    *,
    dribble: bool = False,
    config: SkillConfig | None = None,
) -> RobotCommand:
    """Drive to ``target`` (2,) facing ``orientation`` (default: face the ball)."""
    raise NotImplementedError


def kick_to(
    world: WorldState,
    robot: int,
    target: ArrayLike,
    kick: KickType,
    speed: float,
    config: SkillConfig | None = None,
) -> RobotCommand:
    """Get the ball and kick it towards ``target`` (2,) at ``speed`` [m/s].

    Without the ball: approach it from behind (on the target line), then push onto it with the
    kicker armed. With the ball at the dribbler: turn towards the target while dribbling; the
    kicker fires once aligned.
    """
    raise NotImplementedError


def receive_at(
    world: WorldState, robot: int, target: ArrayLike, config: SkillConfig | None = None
) -> RobotCommand:
    """Wait at ``target`` (2,) (moved onto the rolling ball's path when it comes this way),
    facing the ball with the dribbler on, to capture it."""
    raise NotImplementedError


def redirect_at(
    world: WorldState,
    robot: int,
    target: ArrayLike,
    next_target: ArrayLike,
    speed: float,
    kick: KickType = KickType.STRAIGHT,
    config: SkillConfig | None = None,
) -> RobotCommand:
    """Stand at ``target`` facing ``next_target`` with a one-touch kick at ``speed`` armed."""
    raise NotImplementedError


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
) -> tuple[FloatArray, FloatArray]:
    """Earliest reachable points on the rolling ball's predicted path, vectorised over robots.

    The ball follows the flat model from ``ball_pos`` (2,), ``ball_vel`` (2,) (rolling);
    ``robot_pos``, ``robot_vel`` (k, 2). For each robot, the first sampled ball time ``t``
    (step ``dt`` up to ``horizon``) at which the robot can be there (bang-bang time with
    ``v_max``, ``acc_max`` plus ``reaction_time``) wins; if none is reachable, the ball's rest
    point (or its position at the horizon). Returns ``(points (k, 2), times (k,))``.
    """
    raise NotImplementedError


def intercept_ball(
    world: WorldState,
    robot: int,
    params: BallParams | None = None,
    config: SkillConfig | None = None,
) -> RobotCommand:
    """Go to the earliest reachable point on the ball's path, face the ball, dribble."""
    raise NotImplementedError


__all__ = [
    "KickCommand",
    "SkillConfig",
    "ball_at_dribbler",
    "intercept_ball",
    "intercept_points",
    "keep_out_of_penalty_areas",
    "kick_to",
    "move_to",
    "receive_at",
    "redirect_at",
]
