"""Our team's heuristic behaviour (TIGERs-like), shared by the env and ``agents.HeuristicAgent``.

Two layers:

* **Decisions** (:func:`heuristic_action`): what the TIGERs strategy would choose in the env's
  action space. The ball carrier shoots when the direct goal-shot score at the ball
  (:func:`direct_shot`) reaches ``shoot_threshold``; otherwise it plays the pass the phase
  selector chose (the slot holding ``PipelineOutput.selected``); with no selected pass it holds,
  unless it must play (our kick-off / free kick, our keeper, or ``max_hold_time`` with the
  ball): then it plays its best candidate (slot 0), or shoots (clears) when it has none.
  Every other robot holds, i.e. takes the heuristic positioning, except the receiver of the
  selected pass, which moves to that pass's target (the slot whose spot carries the pass). The
  env puts this action in ``info[agent]["heuristic_action"]`` so the heuristic agent simply
  returns it.
* **Tasks** (:class:`Task`, :func:`task_command`): what a robot is doing between decisions (kick
  a pass, receive it, intercept a loose ball, position itself, keep the goal), turned into a
  :class:`~ssl_env.physics.RobotCommand` each frame through :mod:`ssl_env.skills`.

Everything is in our attacking frame (our team attacks +x), SI units.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS, Field
from heuristics.passes import KickType
from heuristics.world import GameState, WorldState
from ssl_env import skills
from ssl_env.actions import SlotTable
from ssl_env.physics import RobotCommand

FloatArray = NDArray[np.float64]

PROBABLY_A_GOAL_ANGLE = 0.3
"""Open goal angle [rad] that scores 1 (the angle-range rater's ``probablyAGoalAngle``)."""


@dataclass(frozen=True)
class BehaviourConfig:
    """Parameters of our heuristic behaviour (SI units).

    Attributes:
        shoot_threshold: direct-shot score at which the carrier shoots.
        shoot_speed: kick speed of a shot [m/s].
        goal_samples: points sampled on the goal line for the direct-shot score.
        kick_timeout: a pass or shot not kicked after this long is abandoned [s].
        support_radius: teammates keep at least this far from the ball carrier [m].
        repulsion_radius: robots closer than this repel a positioning target [m].
        keeper_distance: our keeper's distance in front of our goal line [m].
        restart_distance: distance kept from the ball during the opponents' restarts [m].
        positioning_step: how far a positioning target is moved from the anchor at most [m].
        max_hold_time: after holding the ball this long the carrier plays its best option even
            without a selected pass [s] (the rules limit dribbling and restarts in time, too).
        restart_wait: at our kick-off or free kick the taker holds the ball up to this long
            [s] before it must play (with no selected pass and no shot): the first decision
            comes at the capture, with the ball still rolling, when the orientation check
            (spec §8.2) rejects every pass and the forced play was a clearance at the goal
            (docs/decisions.md "Two teams"); well within ``RulesConfig.restart_timeout``.
        forced_pass_safety: a forced play (``must_play``) passes to the most forward of the
            carrier's candidates with at least this INTERCEPTION score (else to the safest).
        defence_line_margin: the field players' positioning targets stay this far [m] (plus
            the robot radius) in front of their own penalty area's front line, never beside
            or behind the area (robots parked at the area's side were pushed into it, a foul
            and a free kick next to the goal; docs/decisions.md "Two teams").
        support_line_depth: while we have the ball the field players' positioning targets
            stay this far [m] in front of their own penalty area: outside the pipeline's
            no-pass zone (``FilterConfig.safety_distance_to_penalty_area``, 1.5 m), so a
            carrier deep in its half has someone to pass to (the targets follow the ball).
        attack_shift: in games (positions following the ball) the anchors move this far [m]
            further towards their goal while we have the ball (supporters ahead of the ball).
    """

    shoot_threshold: float = 0.5
    shoot_speed: float = 6.0
    goal_samples: int = 41
    kick_timeout: float = 1.5
    support_radius: float = 1.2
    repulsion_radius: float = 1.0
    keeper_distance: float = 0.25
    restart_distance: float = 0.7
    positioning_step: float = 1.0
    max_hold_time: float = 3.0
    restart_wait: float = 1.0
    forced_pass_safety: float = 0.7
    defence_line_margin: float = 0.15
    support_line_depth: float = 1.8
    attack_shift: float = 2.5


class TaskKind(enum.Enum):
    """What a robot is doing between decisions."""

    PASS = "pass"
    SHOOT = "shoot"
    HOLD = "hold"
    MOVE = "move"
    POSITION = "position"
    RECEIVE = "receive"
    REDIRECT = "redirect"
    INTERCEPT = "intercept"
    KEEP_GOAL = "keep_goal"


@dataclass(frozen=True)
class Task:
    """A robot's current task.

    Attributes:
        kind: the task.
        target: (x, y) [m]: the pass / shot / move / reception target.
        kick: kick device of a pass or shot.
        speed: kick speed [m/s].
        receiver: receiver of a pass (robot index) or -1.
        since: simulation time the task was assigned [s].
        aim: (x, y) [m]: where a ``REDIRECT`` receiver kicks the ball on (one touch).
    """

    kind: TaskKind
    target: tuple[float, float] = (0.0, 0.0)
    kick: KickType = KickType.STRAIGHT
    speed: float = 0.0
    receiver: int = -1
    since: float = 0.0
    aim: tuple[float, float] = (0.0, 0.0)


KICKING = (TaskKind.PASS, TaskKind.SHOOT)
"""Tasks of the carrier whose kick is under way: its action is not used."""
FREE = (TaskKind.POSITION, TaskKind.MOVE, TaskKind.HOLD)
"""Tasks of a robot (not the carrier) whose action is used: it is not busy."""


def is_free(task: Task, robot: int, carrier: int | None) -> bool:
    """Whether the robot's action is used this step (otherwise it follows its task)."""
    if robot == carrier:
        return task.kind not in KICKING
    return task.kind in FREE


# ---------------------------------------------------------------------------------- decisions
def direct_shot(
    world: WorldState, shooter: int | None, samples: int = 41
) -> tuple[float, FloatArray]:
    """Score in [0, 1] and target (2,) of the best direct shot at their goal from the ball.

    The goal line between the posts (inset by the ball radius) is sampled at ``samples`` points;
    a point is free when no robot other than ``shooter`` is closer than robot + ball radius to
    the segment ball → point. The score is the angle the widest run of free points covers seen
    from the ball, divided by :data:`PROBABLY_A_GOAL_ANGLE` and clipped to 1; the target is that
    run's middle point. Score 0 (target: goal centre) when nothing is free.
    """
    fld = world.field
    half_goal = fld.goal_width / 2 - BALL_RADIUS
    ys = np.linspace(-half_goal, half_goal, samples)
    points = np.column_stack([np.full(samples, fld.half_length), ys])  # (s, 2)
    ball = world.ball_pos
    robots = np.concatenate([world.our_pos, world.their_pos])
    if shooter is not None:
        robots = np.delete(robots, shooter, axis=0)
    free = np.ones(samples, dtype=bool)
    if robots.shape[0]:
        seg = points - ball  # (s, 2)
        seg_len2 = np.maximum(np.sum(seg**2, axis=1), 1e-12)
        rel = robots - ball  # (r, 2)
        t = np.clip((rel @ seg.T) / seg_len2, 0.0, 1.0)  # (r, s)
        closest = ball + t[..., None] * seg[None]  # (r, s, 2)
        dist = np.linalg.norm(closest - robots[:, None, :], axis=2)
        free = ~np.any(dist < ROBOT_RADIUS + BALL_RADIUS, axis=0)
    if ball[0] >= fld.half_length or not free.any():
        return 0.0, fld.their_goal_center.copy()
    # Widest run of consecutive free samples.
    padded = np.concatenate([[False], free, [False]])
    edges = np.flatnonzero(np.diff(padded.astype(np.int8)))
    starts, stops = edges[::2], edges[1::2] - 1
    a = np.arctan2(points[starts, 1] - ball[1], points[starts, 0] - ball[0])
    b = np.arctan2(points[stops, 1] - ball[1], points[stops, 0] - ball[0])
    widths = np.abs(b - a)
    best = int(np.argmax(widths))
    width = float(widths[best])
    if stops[best] == starts[best]:
        width = 0.5 * float(np.abs(np.arctan2(ys[1] - ys[0], fld.half_length - ball[0])))
    target = 0.5 * (points[starts[best]] + points[stops[best]])
    return float(min(width / PROBABLY_A_GOAL_ANGLE, 1.0)), target


def forced_slot(slots: SlotTable, interception: FloatArray, safety: float) -> int:
    """The carrier's slot of a forced play: of its valid slots whose pass has an INTERCEPTION
    score (``interception``, (p,) per batch pass) of at least ``safety``, the one whose target
    lies furthest towards their goal (+x); slot 0 (the safest pass) when none is that safe.

    Why: the slots are ordered by INTERCEPTION, and the safest pass in a game is mostly
    backwards (30 of 31 forced passes against the scripted team, docs/results.md §6.1)."""
    if not slots.is_carrier:
        return 0
    valid = np.flatnonzero(slots.valid)
    if valid.size == 0:
        return 0
    safe = valid[interception[slots.pass_index[valid]] >= safety]
    if safe.size == 0:
        return 0
    return int(safe[np.argmax(slots.target[safe, 0])])


def heuristic_action(
    slots: SlotTable,
    selected: int | None,
    shoot_score: float,
    threshold: float,
    must_play: bool = False,
    forced_slot: int = 0,
) -> int:
    """The action the TIGERs strategy takes (module docstring), in ``Discrete(K + 2)``.

    Args:
        slots: the agent's slot table.
        selected: index of the phase selector's pass in the pipeline batch, or ``None``.
        shoot_score: :func:`direct_shot` score at the ball.
        threshold: shoot at or above this score.
        must_play: the carrier may not keep the ball (our kick-off or free kick has to be
            taken, it is our keeper, or it has held the ball for
            ``BehaviourConfig.max_hold_time``): with no shot and no selected pass it plays its
            best candidate (``forced_slot``, default slot 0: the safest), else shoots
            (towards their goal: a clearance).
        forced_slot: the carrier's slot of a forced play (:func:`forced_slot`).
    """
    k = int(slots.valid.shape[0])
    if not slots.is_carrier:
        if selected is not None:
            hits = np.flatnonzero(slots.valid & (slots.pass_index == selected))
            if hits.size:
                return int(hits[0])
        return k + 1
    if slots.shoot_valid and shoot_score >= threshold:
        return k
    if selected is not None:
        hits = np.flatnonzero(slots.valid & (slots.pass_index == selected))
        if hits.size:
            return int(hits[0])
    if must_play:
        if 0 <= forced_slot < k and slots.valid[forced_slot]:
            return forced_slot
        if slots.valid[0]:
            return 0
        if slots.shoot_valid:
            return k
    return k + 1


# ---------------------------------------------------------------------------------- positioning
def positioning_targets(
    world: WorldState,
    robots: NDArray[np.int64],
    anchors: FloatArray,
    carrier: int | None,
    region: tuple[float, float, float, float],
    config: BehaviourConfig,
) -> FloatArray:
    """Heuristic support positions (k, 2) for our ``robots`` (k,), from their ``anchors`` (k, 2).

    A repulsive-attacker style field: each target starts at the robot's anchor and is pushed
    away from opponents and teammates closer than ``repulsion_radius`` and out of a
    ``support_radius`` ring around the ball (so it stays a pass option), by at most
    ``positioning_step``; then clipped into ``region``. During the opponents' restarts targets
    keep ``restart_distance`` from the ball. Vectorised over robots.
    """
    if robots.shape[0] == 0:
        return np.zeros((0, 2))
    target: FloatArray = anchors.copy()
    others = np.concatenate([world.their_pos, world.our_pos])  # (r, 2)
    own_rows = world.n_theirs + robots
    diff = target[:, None, :] - others[None, :, :]  # (k, r, 2)
    dist = np.linalg.norm(diff, axis=2)
    dist[np.arange(robots.shape[0]), own_rows] = np.inf  # a robot does not repel itself
    weight = np.clip(1.0 - dist / config.repulsion_radius, 0.0, 1.0)
    push = np.sum(weight[..., None] * diff / np.maximum(dist, 1e-6)[..., None], axis=1)
    target = target + config.positioning_step * np.clip(push, -1.0, 1.0)
    away = target - world.ball_pos
    d_ball = np.linalg.norm(away, axis=1)
    radius = config.support_radius
    if world.game_state in (GameState.FREE_KICK_THEM, GameState.KICKOFF_THEM, GameState.STOP):
        radius = max(radius, config.restart_distance)
    too_close = d_ball < radius
    if np.any(too_close):
        direction = np.where(
            d_ball[:, None] > 1e-6, away / np.maximum(d_ball, 1e-6)[:, None], np.array([-1.0, 0.0])
        )
        target = np.where(too_close[:, None], world.ball_pos + radius * direction, target)
    margin = ROBOT_RADIUS
    target[:, 0] = np.clip(target[:, 0], region[0] + margin, region[1] - margin)
    target[:, 1] = np.clip(target[:, 1], region[2] + margin, region[3] - margin)
    return target


def keeper_target(field: Field, ball_pos: FloatArray, distance: float) -> FloatArray:
    """Our keeper's spot (2,): on the line goal centre → ball, ``distance`` in front of the line."""
    goal = field.our_goal_center
    direction = ball_pos - goal
    norm = float(np.hypot(direction[0], direction[1]))
    if norm < 1e-6:
        out: FloatArray = goal + np.array([distance, 0.0])
        return out
    spot: FloatArray = goal + direction / norm * distance / max(direction[0] / norm, 0.3)
    spot[1] = np.clip(spot[1], -field.goal_width / 2, field.goal_width / 2)
    spot[0] = max(spot[0], goal[0] + ROBOT_RADIUS)
    return spot


# ---------------------------------------------------------------------------------- commands
def task_command(
    task: Task,
    world: WorldState,
    robot: int,
    position_target: FloatArray,
    config: BehaviourConfig,
    skill_config: skills.SkillConfig | None = None,
) -> RobotCommand:
    """The frame's command for ``robot`` executing ``task`` (our attacking frame).

    ``position_target`` (2,) is the robot's current heuristic positioning (or keeper) spot, used
    by ``POSITION`` and ``KEEP_GOAL``.
    """
    kind = task.kind
    if kind is TaskKind.PASS or kind is TaskKind.SHOOT:
        return skills.kick_to(world, robot, task.target, task.kick, task.speed, skill_config)
    if kind is TaskKind.RECEIVE:
        return skills.receive_at(world, robot, task.target, skill_config)
    if kind is TaskKind.REDIRECT:
        return skills.redirect_at(
            world, robot, task.target, task.aim, config.shoot_speed, config=skill_config
        )
    if kind is TaskKind.INTERCEPT:
        return skills.intercept_ball(world, robot, config=skill_config)
    if kind is TaskKind.HOLD:
        pos = world.our_pos[robot]
        if world.game_state.is_our_restart and world.our_orientation is not None:
            # holding our restart ball: turning swings it past the referee's release distance
            # and the kick becomes a double touch, so keep facing where the robot faces
            facing = float(world.our_orientation[robot])
        else:
            goal = world.field.their_goal_center
            facing = float(np.arctan2(goal[1] - pos[1], goal[0] - pos[0]))
        return skills.move_to(world, robot, pos, facing, dribble=True, config=skill_config)
    if kind is TaskKind.MOVE:
        return skills.move_to(world, robot, task.target, config=skill_config)
    return skills.move_to(world, robot, position_target, config=skill_config)


def shoot_task(target: FloatArray, config: BehaviourConfig, since: float) -> Task:
    """A straight shot at ``target`` (2,)."""
    return Task(
        TaskKind.SHOOT,
        target=(float(target[0]), float(target[1])),
        kick=KickType.STRAIGHT,
        speed=config.shoot_speed,
        since=since,
    )


__all__ = [
    "FREE",
    "KICKING",
    "PROBABLY_A_GOAL_ANGLE",
    "BehaviourConfig",
    "Task",
    "TaskKind",
    "direct_shot",
    "forced_slot",
    "heuristic_action",
    "is_free",
    "keeper_target",
    "positioning_targets",
    "shoot_task",
    "task_command",
]
