"""Task assignment of our robots: actions → tasks, per-frame expiry, who fetches a loose ball,
where the others stand.

The functions return new task lists and keep every unchanged :class:`~ssl_env.behaviours.Task`
object as it is: the env re-commands a robot's skill when its task object changes
(``SslParallelEnv._frame``), so a task is only rebuilt where it really changes.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heuristics.geometry import ROBOT_RADIUS, Field
from heuristics.passes import KickType, Pass
from heuristics.world import GameState, WorldState
from ssl_env import behaviours as bh
from ssl_env.actions import Intent, IntentKind
from ssl_env.behaviours import FREE, KICKING, BehaviourConfig, Task, TaskKind, is_free

if TYPE_CHECKING:
    from ssl_env.decision import Decision

BALL_WORK = (
    TaskKind.PASS,
    TaskKind.SHOOT,
    TaskKind.RECEIVE,
    TaskKind.REDIRECT,
    TaskKind.INTERCEPT,
    TaskKind.HOLD,
)
"""Tasks whose skill is commanded every frame (the others at 20 Hz)."""
RECEIVING = (TaskKind.RECEIVE, TaskKind.REDIRECT)
GETTER_HYSTERESIS = 0.2
"""The ball getter is replaced only by a robot this much closer [m] to the ball."""
_NOT_OUR_BALL = (GameState.FREE_KICK_THEM, GameState.KICKOFF_THEM, GameState.STOP)


def default_task(robot: int, keeper: int | None, now: float) -> Task:
    """Keep goal (the keeper) or take the heuristic position, from ``now`` [s]."""
    if keeper is not None and robot == keeper:
        return Task(TaskKind.KEEP_GOAL, since=now)
    return Task(TaskKind.POSITION, since=now)


def assign(
    tasks: Sequence[Task],
    intents: Mapping[int, Intent],
    decision: Decision,
    keeper: int | None,
    behaviour: BehaviourConfig,
    now: float,
) -> tuple[list[Task], dict[int, Pass]]:
    """Turn the free robots' intents into tasks at ``now`` [s]; a pass also sends its receiver
    to the target (last, so it overrides the receiver's own choice). Returns the new tasks and
    the pipeline's pass of every robot told to pass."""
    new = list(tasks)
    plans: dict[int, Pass] = {}
    passes: list[tuple[int, Task, bool]] = []
    batch = decision.output.batch
    for robot, intent in sorted(intents.items()):
        if not decision.free[robot]:
            continue
        if intent.kind is IntentKind.PASS:
            p = intent.pass_index
            task = Task(
                TaskKind.PASS,
                target=(float(batch.target[p, 0]), float(batch.target[p, 1])),
                kick=KickType.CHIP if bool(batch.is_chip[p]) else KickType.STRAIGHT,
                speed=float(batch.kick_speed[p]),
                receiver=int(batch.receiver[p]),
                since=now,
            )
            passes.append((robot, task, bool(batch.redirect[p])))
            plans[robot] = batch.get(p)
        elif intent.kind is IntentKind.SHOOT:
            task = bh.shoot_task(decision.shoot_target, behaviour, now)
        elif intent.kind is IntentKind.MOVE:
            target = decision.slots[robot].target[intent.slot]
            task = Task(TaskKind.MOVE, target=(float(target[0]), float(target[1])), since=now)
        elif decision.carrier == robot:
            task = Task(TaskKind.HOLD, since=now)
        else:
            task = default_task(robot, keeper, now)
        new[robot] = task
    for _, task, redirect in passes:
        if 0 <= task.receiver < len(new):
            new[task.receiver] = receive_task(task, redirect, decision.world, behaviour, now)
    return new, plans


def receive_task(
    task: Task, redirect: bool, world: WorldState, behaviour: BehaviourConfig, now: float
) -> Task:
    """The receiver's task for the pass ``task``: stop the ball at the target, or, for a pass
    planned with receive mode REDIRECT, kick it on in one touch at the best free goal target
    seen from the pass target (:func:`~ssl_env.behaviours.direct_shot` on ``world``)."""
    if not redirect:
        return Task(TaskKind.RECEIVE, target=task.target, since=now)
    moved = world.replace(ball_pos=np.array(task.target))
    _, aim = bh.direct_shot(moved, task.receiver, behaviour.goal_samples)
    return Task(
        TaskKind.REDIRECT,
        target=task.target,
        aim=(float(aim[0]), float(aim[1])),
        receiver=task.receiver,
        since=now,
    )


def expire(
    tasks: Sequence[Task],
    holder: tuple[str, int] | None,
    keeper: int | None,
    kick_timeout: float,
    now: float,
    team: str = "blue",
) -> list[Task]:
    """Kicks not done within ``kick_timeout`` [s] and holds of a robot that lost the ball end
    (the robot holds if it still has the ball, else goes back to its default task); ``team``:
    whose robots ``tasks`` are (``holder`` names the team)."""
    new = list(tasks)
    for i, task in enumerate(tasks):
        if task.kind in KICKING and now - task.since > kick_timeout:
            new[i] = (
                Task(TaskKind.HOLD, since=now)
                if holder == (team, i)
                else default_task(i, keeper, now)
            )
        elif task.kind is TaskKind.HOLD and holder != (team, i):
            new[i] = default_task(i, keeper, now)
    return new


def free_receiver(tasks: list[Task], receiver: int | None, keeper: int | None, now: float) -> None:
    """The receiver of an ended pass stops receiving (``tasks`` is changed in place)."""
    if receiver is not None and 0 <= receiver < len(tasks) and tasks[receiver].kind in RECEIVING:
        tasks[receiver] = default_task(receiver, keeper, now)


def assign_ball_getter(
    tasks: Sequence[Task],
    world: WorldState,
    holder: tuple[str, int] | None,
    pass_in_flight: bool,
    keeper: int | None,
    now: float,
    team: str = "blue",
) -> list[Task]:
    """Pick the robot that fetches a loose ball (task ``INTERCEPT``): the closest to the ball
    (the keeper only inside our penalty area), kept unless another is clearly closer; nobody
    while we have the ball, pass, kick, or it is their restart or STOP. ``team``: whose robots
    ``tasks`` are (``holder`` names the team; ``world`` is in that team's frame)."""
    new = list(tasks)
    busy = any(t.kind in KICKING for t in tasks)
    need = (
        world.game_state not in _NOT_OUR_BALL
        and not pass_in_flight
        and not busy
        and (holder is None or holder[0] != team)
    )
    current = [i for i, t in enumerate(tasks) if t.kind is TaskKind.INTERCEPT]
    if not need:
        for i in current:
            new[i] = default_task(i, keeper, now)
        return new
    candidates = np.arange(world.n_ours)
    if keeper is not None and world.n_ours > 1:
        in_area = bool(world.field.in_our_penalty_area(world.ball_pos[None], margin=0.0)[0])
        candidates = np.array([keeper]) if in_area else candidates[candidates != keeper]
    dist = np.linalg.norm(world.our_pos[candidates] - world.ball_pos, axis=1)
    best = int(candidates[int(np.argmin(dist))])
    if current and current[0] in candidates:
        here = float(np.linalg.norm(world.our_pos[current[0]] - world.ball_pos))
        if here < float(dist.min()) + GETTER_HYSTERESIS:
            best = current[0]
    for i in current:
        if i != best:
            new[i] = default_task(i, keeper, now)
    if new[best].kind is not TaskKind.INTERCEPT:
        new[best] = Task(TaskKind.INTERCEPT, since=now)
    return new


def positions(
    world: WorldState,
    anchors: NDArray[np.float64],
    carrier: int | None,
    region: tuple[float, float, float, float] | None,
    follow_ball: bool,
    keeper: int | None,
    behaviour: BehaviourConfig,
) -> NDArray[np.float64]:
    """(n, 2) positioning targets [m] of our robots: around their ``anchors`` (n, 2) inside
    ``region`` (default the field), shifted along x with the ball when ``follow_ball`` (games);
    the keeper's on its goal arc."""
    field: Field = world.field
    box = region or (-field.half_length, field.half_length, -field.half_width, field.half_width)
    robots = np.arange(world.n_ours, dtype=np.int64)
    anchors = anchors.copy()
    if follow_ball:
        # with the ball the supporters move up ahead of it, so that forward passes exist
        shift = behaviour.attack_shift if carrier is not None else 0.0
        anchors[:, 0] = np.clip(anchors[:, 0] + world.ball_pos[0] + shift, box[0], box[1])
    targets = bh.positioning_targets(world, robots, anchors, carrier, box, behaviour)
    targets = defence_line(world, targets, keeper, behaviour, attacking=carrier is not None)
    if keeper is not None:
        targets[keeper] = bh.keeper_target(field, world.ball_pos, behaviour.keeper_distance)
    return targets


def defence_line(
    world: WorldState,
    targets: NDArray[np.float64],
    keeper: int | None,
    behaviour: BehaviourConfig,
    attacking: bool = False,
) -> NDArray[np.float64]:
    """The positioning ``targets`` (n, 2) [m] of the field players (all but ``keeper``) kept in
    front of the own penalty area's front line (``defence_line_margin`` plus the robot radius
    away; ``attacking``, we have the ball: ``support_line_depth`` away, where they can be
    passed to); during the opponents' restarts a target moved onto that line slides along it
    to keep ``restart_distance`` from the ball. Their penalty area likewise: no target beyond
    its front line (the same margin). Returns a new array."""
    field = world.field
    line = -(field.half_length - field.penalty_area_depth)
    if attacking:
        line += behaviour.support_line_depth
    else:
        line += ROBOT_RADIUS + behaviour.defence_line_margin
    out = targets.copy()
    players = np.ones(len(out), dtype=bool)
    if keeper is not None:
        players[keeper] = False
    # and never beyond their penalty area's front line (attackers pushed into it: a foul)
    front = field.half_length - field.penalty_area_depth - ROBOT_RADIUS
    front -= behaviour.defence_line_margin
    out[players, 0] = np.minimum(out[players, 0], front)
    moved = players & (out[:, 0] < line)
    if not moved.any():
        return out
    out[moved, 0] = line
    if world.game_state in (GameState.FREE_KICK_THEM, GameState.KICKOFF_THEM, GameState.STOP):
        radius = behaviour.restart_distance
        bx, by = float(world.ball_pos[0]), float(world.ball_pos[1])
        dx = line - bx
        if abs(dx) < radius:
            half = float(np.sqrt(radius * radius - dx * dx))
            dy = out[:, 1] - by
            close = moved & (np.abs(dy) < half)
            out[close, 1] = by + np.where(dy[close] >= 0.0, half, -half)
    return out


def carrier_must_choose(tasks: Sequence[Task], now: float, hold_time: float) -> bool:
    """A robot has held the ball for ``hold_time`` [s]: a decision is due."""
    return any(t.kind is TaskKind.HOLD and now - t.since >= hold_time for t in tasks)


__all__ = [
    "BALL_WORK",
    "FREE",
    "KICKING",
    "RECEIVING",
    "assign",
    "assign_ball_getter",
    "carrier_must_choose",
    "default_task",
    "defence_line",
    "expire",
    "free_receiver",
    "is_free",
    "positions",
    "receive_task",
]
