"""Decision making: the pipeline's output → every agent's slots, observation, action mask and
heuristic action (:class:`Decision`), and the per-agent infos.

Functions of their inputs: the env runs the pipeline (it owns the generator and the previous
output) and passes the facts of the moment in.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from heuristics.passes import Pass
from heuristics.world import GameState, WorldState
from ssl_env import behaviours as bh
from ssl_env.actions import INTERCEPTION_COLUMN, SlotTable, carrier_slots, receiver_slots
from ssl_env.behaviours import BehaviourConfig, Task, TaskKind, is_free
from ssl_env.infos import NumericInfos
from ssl_env.observations import (
    N_RATINGS,
    ObservationLayout,
    PassFeatures,
    TeamView,
    build_observations,
)
from ssl_env.scenarios import ScenarioConfig

if TYPE_CHECKING:
    from heuristics.pipeline import PipelineOutput
    from heuristics.selection import SelectionConfig

REGION_CANDIDATE_MARGIN = 0.3
"""Candidate pass targets stay this far [m] inside the play region (``candidates_in_region``)."""


@dataclasses.dataclass(frozen=True)
class Decision:
    """One decision step's choices for all our robots (n of them, K candidate slots).

    Attributes:
        output: the pipeline's output on ``world``.
        carrier: our robot with the ball, or ``None``.
        free: (n,) whether each robot's action is used (else it follows its task).
        slots: each robot's :class:`~ssl_env.actions.SlotTable`.
        shoot_score: the carrier's direct goal-shot score in [0, 1] (0 without a carrier).
        shoot_target: (2,) aim of that shot [m].
        observations: (n, d) float32 observation vectors.
        masks: (n, K + 2) int8 action masks.
        heuristic: (n,) the TIGERs team's action of each robot.
        world: the pipeline's input (the observed world with the ball handler).
        selected_pass: the selector's pass (among the candidates the agents see), or ``None``.
    """

    output: PipelineOutput
    carrier: int | None
    free: list[bool]
    slots: list[SlotTable]
    shoot_score: float
    shoot_target: NDArray[np.float64]
    observations: NDArray[np.float32]
    masks: NDArray[np.int8]
    heuristic: list[int]
    world: WorldState
    selected_pass: Pass | None


def carrier_must_play(
    state: GameState, is_keeper: bool, held_for: float, behaviour: BehaviourConfig
) -> bool:
    """Whether our carrier may not keep the ball (``heuristic_action``'s ``must_play``): it is
    our keeper, it held the ball ``max_hold_time``, or it takes our kick-off / free kick and
    held the ball ``restart_wait`` (``held_for`` [s] since it got the ball)."""
    return (
        (state.is_our_restart and held_for >= behaviour.restart_wait)
        or is_keeper
        or held_for >= behaviour.max_hold_time
    )


def inside_region(
    points: NDArray[np.float64], region: tuple[float, float, float, float], margin: float
) -> NDArray[np.bool_]:
    """(n,) whether points (n, 2) [m] lie inside ``region`` (x0, x1, y0, y1) shrunk by
    ``margin`` [m]."""
    x0, x1, y0, y1 = region
    x, y = points[:, 0], points[:, 1]
    inside: NDArray[np.bool_] = (
        (x >= x0 + margin) & (x <= x1 - margin) & (y >= y0 + margin) & (y <= y1 - margin)
    )
    return inside


def region_candidates(
    output: PipelineOutput,
    world: WorldState,
    region: tuple[float, float, float, float],
    previous_selected: Pass | None,
    selection: SelectionConfig,
) -> tuple[NDArray[np.int64], int | None]:
    """Passes out of the play region end the episode, so they are no candidates: (p,) shooters
    with -1 for passes leaving ``region``, and the phase selector's choice among the others
    (same rule for every agent)."""
    batch = output.batch
    inside = inside_region(batch.target, region, REGION_CANDIDATE_MARGIN)
    shooters: NDArray[np.int64] = np.where(inside, batch.shooter, -1)
    selected = output.selected
    if selected is not None and not inside[selected]:
        from heuristics.selection import select  # the pipeline is imported lazily

        keep = np.flatnonzero(inside)
        sub, _ = select(
            batch.take(keep),
            {r: v[keep] for r, v in output.scores.items()},
            world.game_state,
            previous_selected,
            selection,
        )
        selected = None if sub is None else int(keep[sub])
    return shooters, selected


def decide(
    output: PipelineOutput,
    world: WorldState,
    carrier: int | None,
    tasks: Sequence[Task],
    *,
    config: ScenarioConfig,
    layout: ObservationLayout,
    behaviour: BehaviourConfig,
    selection: SelectionConfig,
    previous_selected: Pass | None,
    our_keeper: int | None,
    their_keeper: int | None,
    holder: tuple[str, int] | None,
    control: str | None,
    receiver: int,
    elapsed: float,
    held_for: float,
    team: str = "blue",
) -> Decision:
    """Every agent's slots, observation, mask and heuristic action from the pipeline's
    ``output`` on ``world``.

    ``carrier``: ours with the ball; ``tasks``: our robots' tasks; ``previous_selected``: the
    last decision's selected pass (selector hysteresis); ``holder``: who has the ball (team,
    robot) or ``None``; ``control``: the team in control; ``receiver``: of the ongoing pass or
    -1; ``elapsed`` [s] of the episode; ``held_for`` [s]: since the carrier got the ball;
    ``team``: the deciding team (``"yellow"``: ``world`` is yellow's attacking frame, so the
    play region is point-mirrored, and ``holder``/``control`` name yellow as "ours").
    """
    batch = output.batch
    scores = np.asarray(output.score_array, dtype=np.float64).reshape(len(batch), N_RATINGS)
    selected = output.selected
    shooters = batch.shooter
    if config.candidates_in_region and config.region is not None and len(batch):
        x0, x1, y0, y1 = config.region
        region = config.region if team == "blue" else (-x1, -x0, -y1, -y0)
        shooters, selected = region_candidates(output, world, region, previous_selected, selection)
    shoot_score, shoot_target = 0.0, world.field.their_goal_center
    if carrier is not None:
        shoot_score, shoot_target = bh.direct_shot(world, carrier, behaviour.goal_samples)
    n, k = len(tasks), config.n_candidates
    free = [is_free(tasks[i], i, carrier) for i in range(n)]
    slots: list[SlotTable] = []
    for i in range(n):
        if not free[i]:
            slots.append(SlotTable.empty(k))
        elif i == carrier:
            slots.append(
                carrier_slots(
                    scores, batch.target, shooters, i, selected, k, shoot_valid=config.allow_shoot
                )
            )
        else:
            spots = output.receiver_targets.get(i, np.zeros((0, 2)))
            slots.append(
                receiver_slots(
                    np.asarray(spots, dtype=np.float64).reshape(-1, 2),
                    scores,
                    batch.target,
                    batch.receiver,
                    i,
                    k,
                )
            )
    features = PassFeatures(
        scores=scores,
        is_chip=np.asarray(batch.is_chip),
        duration=batch.duration,
        kick_speed=batch.kick_speed,
        receiving_speed=batch.receiving_speed,
        target=batch.target,
        receiver=batch.receiver,
        selected=-1 if selected is None else int(selected),
    )
    has_ball = np.zeros(world.n_ours, dtype=bool)
    if carrier is not None:
        has_ball[carrier] = True
    if holder is not None:
        possession = 0 if holder[0] == team else 1
    elif control is None:
        possession = 2
    else:
        possession = 0 if control == team else 1
    assert world.our_orientation is not None
    view = TeamView(
        our_pos=world.our_pos,
        our_vel=world.our_vel,
        our_orientation=world.our_orientation,
        our_has_ball=has_ball,
        their_pos=world.their_pos,
        their_vel=world.their_vel,
        ball_pos=world.ball_pos,
        ball_vel=world.ball_vel,
        ball_z=world.ball_z,
        ball_vel_z=world.ball_vel_z,
        our_keeper=-1 if our_keeper is None else our_keeper,
        their_keeper=-1 if their_keeper is None else their_keeper,
        receiver=receiver,
        game_state=world.game_state,
        possession=possession,
        time_left=float(np.clip(1.0 - elapsed / config.max_episode_time, 0.0, 1.0)),
        shoot_score=shoot_score,
        shoot_target_y=float(shoot_target[1]),
    )
    observations = build_observations(layout, view, slots, features)
    must_play = carrier is not None and carrier_must_play(
        world.game_state, carrier == our_keeper, held_for, behaviour
    )
    forced = 0
    if must_play and carrier is not None:
        interception = scores[:, INTERCEPTION_COLUMN]
        forced = bh.forced_slot(slots[carrier], interception, behaviour.forced_pass_safety)
    heuristic = [
        bh.heuristic_action(s, selected, shoot_score, config.shoot_threshold, must_play, forced)
        for s in slots
    ]
    return Decision(
        output=output,
        carrier=carrier,
        free=free,
        slots=slots,
        shoot_score=shoot_score,
        shoot_target=shoot_target,
        observations=observations,
        masks=np.stack([s.mask() for s in slots]),
        heuristic=heuristic,
        world=world,
        selected_pass=None if selected is None else batch.get(int(selected)),
    )


def agent_observations(
    decision: Decision, possible_agents: Sequence[str], agents: Sequence[str]
) -> dict[str, dict[str, NDArray[Any]]]:
    """The observations of the live ``agents`` (copies: the caller may keep them)."""
    return {
        a: {
            "observation": decision.observations[i].copy(),
            "action_mask": decision.masks[i].copy(),
        }
        for i, a in enumerate(possible_agents)
        if a in agents
    }


def agent_infos(
    decision: Decision,
    possible_agents: Sequence[str],
    agents: Sequence[str],
    common: dict[str, Any],
) -> dict[str, dict[str, Any]]:
    """The infos of the live ``agents``: the team's ``common`` entries, the decision's
    ``carrier`` and ``selected_phase`` and each agent's mask, heuristic action and carrier
    flag (module docstring of :mod:`ssl_env.env`)."""
    carrier = decision.carrier
    team = {
        "carrier": None if carrier is None else possible_agents[carrier],
        "selected_phase": decision.output.selected_phase,
        "shoot_score": float(decision.shoot_score),
        **common,
    }
    return {
        a: {
            **team,
            "action_mask": decision.masks[i].copy(),
            "heuristic_action": int(decision.heuristic[i]),
            "is_carrier": carrier == i,
        }
        for i, a in enumerate(possible_agents)
        if a in agents
    }


def active_robot(decision: Decision, tasks: Sequence[Task], keeper: int | None) -> int:
    """The robot that decides in single-agent use: the ball carrier, else the robot fetching
    the ball or receiving a pass, else the first field player."""
    if decision.carrier is not None:
        return decision.carrier
    for kind in (TaskKind.INTERCEPT, TaskKind.RECEIVE, TaskKind.REDIRECT):
        for i, task in enumerate(tasks):
            if task.kind is kind:
                return i
    return 1 if (keeper is not None and len(tasks) > 1) else 0


def numeric_agent_infos(
    decision: Decision,
    builder: NumericInfos,
    possible_agents: Sequence[str],
    agents: Sequence[str],
    common: dict[str, Any],
) -> dict[str, dict[str, Any]]:
    """The ``infos="numeric"`` infos (:mod:`ssl_env.infos`) of the live ``agents`` from the
    same ``common`` entries as :func:`agent_infos`."""
    return builder.build(
        possible_agents,
        agents,
        carrier=decision.carrier,
        heuristic=decision.heuristic,
        shoot_score=decision.shoot_score,
        time=common["time"],
        decision_steps=common["decision_steps"],
        end_reason=common["end_reason"],
        weighted=common["reward_components"],
        tally=common["tally"],
        stats=common["stats"],
        events=common["events"],
        passes_ended=len(common["pass_events"]),
        passes_tracked=len(common["tracked_passes"]),
    )


__all__ = [
    "REGION_CANDIDATE_MARGIN",
    "Decision",
    "active_robot",
    "agent_infos",
    "agent_observations",
    "carrier_must_play",
    "decide",
    "inside_region",
    "numeric_agent_infos",
    "region_candidates",
]
