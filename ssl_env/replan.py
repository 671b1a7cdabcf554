"""Selection in time: re-plan the pass being prepared at ``replan_hz`` (issue 13 §2).

The TIGERs run their pass pipeline every frame; the env's decision step runs it once, and the
chosen pass is then prepared (the shooter turns, approaches, dribbles into position) for up to
``BehaviourConfig.kick_timeout``. While it is prepared, the world moves on. With ``replan_hz``
> 0 the pipeline runs again every ``60 / replan_hz`` physics frames during the preparation, on
the team's observed world with the shooter as ball handler and the previous run as its memory
(``previous=``: target reuse, rating and selection hysteresis), and:

* **the ball is the shooter's**: it is dribbled, so the pipeline sees it at rest where it is
  (:func:`replan`);
* **the receiver is kept**: only passes of the same shooter to the same receiver count (and,
  with ``candidates_in_region``, only targets inside the play region, as at the decision);
* **the target follows the best of them**: the phase table restricted to the phases up to and
  including the one the pass was chosen in (:func:`phase_of`) selects among them, with the
  pass being prepared as the previous selection (relaxed thresholds when it is continued); the
  shooter's kick (target, device, speed), the receiver's task and the plan the kick is judged
  against move to that pass;
* **it is aborted** when none of them passes those phases: the shooter holds the ball, the
  receiver is released and a decision is due at once (event mode; in fixed mode at the end of
  the control period). ``info["events"]`` then contains :data:`PASS_ABORTED`.

A pass no phase admitted at the decision (a learned agent's or a forced play's choice) is never
aborted: it follows the best pass to its receiver that some phase admits, if any, else it is
kicked as planned. The rule is the same for every agent (the heuristic and learned agents
choose the receiver; execution re-plans the same way). ``replan_hz=0`` runs none of this: the
episodes are bit-identical to the env before re-planning.

Per team: the functions take one team's world view (its attacking frame) and its tasks, so the
opponents' heuristic team can use them as well. Units SI; robots are row indices of
``world.our_pos``.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from heuristics.passes import KickType, Pass, ReceiveMode
from heuristics.rating import PassStatsView
from heuristics.world import WorldState
from ssl_env.actions import Intent, IntentKind
from ssl_env.assignment import RECEIVING, default_task, receive_task
from ssl_env.behaviours import BehaviourConfig, Task, TaskKind
from ssl_env.vision import trusted_world

if TYPE_CHECKING:
    from heuristics.pipeline import PassPipeline, PipelineOutput
    from heuristics.selection import SelectionConfig
    from ssl_env.decision import Decision
    from ssl_env.episode import Episode
    from ssl_env.scenarios import ScenarioConfig

PASS_ABORTED = "pass_aborted"
"""``info["events"]`` kind: a pass being prepared was aborted (no pass to its receiver passes
the selection phase it was chosen in any more)."""
FRAME_RATE = 60
"""Physics frames per second (the largest accepted ``replan_hz``)."""
DEFAULT_REPLAN_HZ = 20.0
"""Default ``replan_hz`` [1/s]: every 3 physics frames."""

Region = tuple[float, float, float, float]
_AT_REST = np.zeros(2)
_AT_REST.setflags(write=False)


def check_replan_hz(value: Any) -> float:
    """``value`` as a float if it is an accepted ``replan_hz`` [1/s], else ``ValueError``.

    Accepted: 0 (no re-planning) or ``60 / k`` for a whole number of frames ``k >= 1`` (60, 30,
    20, 15, 12, 10, ... Hz), so the re-planning keeps a fixed frame rhythm."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"replan_hz must be a finite number [1/s], got {value!r}")
    hz = float(value)
    if hz < 0.0 or hz > FRAME_RATE:
        raise ValueError(
            f"replan_hz must be in [0, {FRAME_RATE}] [1/s] (0: plan once per decision; at most "
            f"once per physics frame), got {value!r}"
        )
    if hz > 0.0:
        frames = FRAME_RATE / hz
        if abs(frames - round(frames)) > 1e-9:
            raise ValueError(
                f"replan_hz must be 0 or 60 / k for a whole number of physics frames k "
                f"(e.g. 60, 30, 20, 15, 10), got {value!r}"
            )
    return hz


def replan_period(replan_hz: float) -> int:
    """Physics frames between two re-plannings (0: never)."""
    return 0 if replan_hz == 0.0 else round(FRAME_RATE / replan_hz)


@dataclasses.dataclass(frozen=True, eq=False)
class Preparation:
    """A pass being prepared and what its re-planning carries from run to run.

    Attributes:
        shooter: the kicking robot (row index).
        receiver: the receiver chosen at the decision (kept).
        plan: the pass currently prepared (moves with every re-planning).
        phase: the selection phase it was chosen in, or ``None`` (no phase admitted it).
        memory: the last pipeline output with ``selected`` pointing at ``plan`` (the next
            run's ``previous=``).
        start_frame: the physics frame of the decision (counted per episode).
    """

    shooter: int
    receiver: int
    plan: Pass
    phase: str | None
    memory: PipelineOutput
    start_frame: int


@dataclasses.dataclass(frozen=True, eq=False)
class Replanned:
    """The result of one :func:`replan`.

    Attributes:
        preparation: the updated preparation, or ``None`` when the pass was aborted.
        output: the pipeline memory to keep for the team's next run (``previous=``).
        changed: the prepared pass changed (target, kick device or speed).
    """

    preparation: Preparation | None
    output: PipelineOutput
    changed: bool


def phase_of(output: PipelineOutput, index: int, selection: SelectionConfig) -> str | None:
    """The selection phase pass ``index`` of ``output`` was chosen in: the selector's phase for
    the selected pass; for any other pass the first phase (active in the world's game state)
    whose thresholds it passes strictly, or ``None``."""
    if index == output.selected:
        return output.selected_phase
    one = {r: v[index : index + 1] for r, v in output.scores.items()}
    no = np.zeros(1, dtype=bool)
    chip = np.asarray(output.batch.is_chip[index : index + 1], dtype=bool)
    for phase in selection.phases:
        if phase.runs_in(output.world.game_state) and bool(phase.admissible(one, no, chip)[0]):
            return phase.name
    return None


def start_preparation(
    decision: Decision,
    intents: Mapping[int, Intent],
    plans: Mapping[int, Pass],
    ep: Episode,
    pipeline: PassPipeline,
) -> Preparation | None:
    """The preparation of the pass a decision step assigned (``plans``: robot → pass, from
    :func:`~ssl_env.assignment.assign`; ``intents`` hold their pass indices into
    ``decision.output``), from the episode's current frame; ``ep.preparing`` when the step
    assigned no pass."""
    return preparation_of(decision, intents, plans, ep.frames, ep.preparing, pipeline)


def preparation_of(
    decision: Decision,
    intents: Mapping[int, Intent],
    plans: Mapping[int, Pass],
    frame: int,
    current: Preparation | None,
    pipeline: PassPipeline,
) -> Preparation | None:
    """:func:`start_preparation` for any team: ``frame`` the team's physics frame count of
    the decision, ``current`` its preparation so far (returned when no pass was assigned)."""
    for robot, plan in plans.items():
        intent = intents.get(robot)
        if intent is None or intent.kind is not IntentKind.PASS:
            continue
        output = decision.output
        index = intent.pass_index
        return Preparation(
            shooter=robot,
            receiver=plan.receiver,
            plan=plan,
            phase=phase_of(output, index, pipeline.config.selection),
            memory=dataclasses.replace(output, selected=index, selected_phase=None),
            start_frame=frame,
        )
    return current


@functools.lru_cache(maxsize=32)
def _phases_until(selection: SelectionConfig, phase: str | None) -> SelectionConfig:
    """``selection`` with its table cut after ``phase`` (``None``: the whole table)."""
    names = [p.name for p in selection.phases]
    if phase is None or phase not in names:
        return selection
    return dataclasses.replace(selection, phases=selection.phases[: names.index(phase) + 1])


def replan(
    world: WorldState,
    preparation: Preparation,
    pipeline: PassPipeline,
    rng: np.random.Generator,
    *,
    stats: PassStatsView | None,
    region: Region | None,
) -> Replanned:
    """Run the pipeline on ``world`` (the team's view) and move the prepared pass to the best
    pass to the same receiver (module docstring).

    The caller checks that the shooter has the ball on its dribbler. The pipeline sees the
    shooter as ball handler and the ball at rest where it is: a dribbled ball moves with the
    turning robot, and as a rolling ball the kick origin would be an interception point and
    the orientation check (spec §8.2) would ask the shooter to face its own dribbler.

    ``stats``: the pass statistics of the dynamic interception rating, or ``None``; ``region``:
    only targets inside it (``REGION_CANDIDATE_MARGIN`` inside) count, or ``None``.
    """
    shooter, receiver = preparation.shooter, preparation.receiver
    world = trusted_world({**world.__dict__, "ball_handler": shooter, "ball_vel": _AT_REST})
    run = pipeline.run(world, previous=preparation.memory, rng=rng, stats=stats)
    batch = run.batch
    mine = (batch.receiver == receiver) & (batch.shooter == shooter)
    if region is not None and len(batch):
        # imported here: ssl_env.scenarios imports this module to validate replan_hz, and
        # ssl_env.decision imports ssl_env.scenarios
        from ssl_env.decision import REGION_CANDIDATE_MARGIN, inside_region

        mine &= inside_region(batch.target, region, REGION_CANDIDATE_MARGIN)
    keep = np.flatnonzero(mine)
    index: int | None = None
    if keep.size:
        from heuristics.selection import select  # the pipeline is imported lazily

        selection = _phases_until(pipeline.config.selection, preparation.phase)
        sub, phase = select(
            batch.take(keep),
            {r: v[keep] for r, v in run.scores.items()},
            world.game_state,
            preparation.plan,
            selection,
        )
        index = None if sub is None else int(keep[sub])
    if index is None:
        if preparation.phase is None:  # never held to a phase: kicked as planned
            return Replanned(preparation, preparation.memory, False)
        return Replanned(None, run, False)
    plan = batch.get(index)
    memory = dataclasses.replace(run, selected=index, selected_phase=phase)
    old = preparation.plan
    changed = (
        plan.target != old.target or plan.kick is not old.kick or plan.kick_speed != old.kick_speed
    )
    return Replanned(dataclasses.replace(preparation, plan=plan, memory=memory), memory, changed)


def retask(
    tasks: Sequence[Task],
    plan: Pass,
    world: WorldState,
    behaviour: BehaviourConfig,
) -> list[Task]:
    """The team's tasks with the shooter's kick and the receiver's task moved to ``plan`` (the
    times the tasks were given are kept, so the kick timeout still counts from the decision)."""
    new = list(tasks)
    shooter, receiver = plan.shooter, plan.receiver
    kick = new[shooter]
    target = (float(plan.target[0]), float(plan.target[1]))
    new[shooter] = dataclasses.replace(
        kick,
        target=target,
        kick=KickType(plan.kick),
        speed=float(plan.kick_speed),
    )
    if 0 <= receiver < len(new) and new[receiver].kind in RECEIVING:
        redirect = plan.receive_mode is ReceiveMode.REDIRECT
        new[receiver] = receive_task(new[shooter], redirect, world, behaviour, new[receiver].since)
    return new


def abort(
    tasks: Sequence[Task],
    preparation: Preparation,
    holds_ball: bool,
    keeper: int | None,
    now: float,
) -> list[Task]:
    """The team's tasks after aborting ``preparation`` at ``now`` [s]: the shooter holds the
    ball (if ``holds_ball``, else takes its default task), the receiver is released."""
    new = list(tasks)
    shooter, receiver = preparation.shooter, preparation.receiver
    new[shooter] = (
        Task(TaskKind.HOLD, since=now) if holds_ball else default_task(shooter, keeper, now)
    )
    if 0 <= receiver < len(new) and new[receiver].kind in RECEIVING:
        new[receiver] = default_task(receiver, keeper, now)
    return new


@dataclasses.dataclass(frozen=True)
class ReplanSettings:
    """How a team re-plans (fixed per env).

    Attributes:
        period: physics frames between re-plannings (0: never).
        region: targets must lie inside it (``candidates_in_region``), or ``None``.
        behaviour: the team's behaviour parameters (the receiver's redirect aim).
        keeper: the team's keeper (its default task), or ``None``.
        team: the team's name in the simulator's possession (``"blue"``).
    """

    period: int
    region: Region | None
    behaviour: BehaviourConfig
    keeper: int | None
    team: str = "blue"

    @classmethod
    def of(
        cls, config: ScenarioConfig, behaviour: BehaviourConfig, keeper: int | None
    ) -> ReplanSettings:
        """The settings of a scenario config (its ``replan_hz``, region rule)."""
        region = config.region if config.candidates_in_region else None
        return cls(replan_period(config.replan_hz), region, behaviour, keeper)


@dataclasses.dataclass(frozen=True, eq=False)
class ReplanStep:
    """What one frame's re-planning changes in a team (:func:`replan_frame`).

    Attributes:
        preparation: the preparation to keep (``None``: aborted or over).
        tasks: the team's tasks after it.
        memory: the team's next ``previous=`` pipeline memory, or ``None`` (unchanged).
        plan: the shooter's new plan (kicks are judged against it), or ``None`` (unchanged;
            when ``aborted``: drop the shooter's plan).
        aborted: the pass was aborted (a decision is due).
    """

    preparation: Preparation | None
    tasks: list[Task]
    memory: PipelineOutput | None
    plan: Pass | None
    aborted: bool


def replan_frame(
    prep: Preparation,
    tasks: Sequence[Task],
    frames: int,
    world: WorldState,
    holder: tuple[str, int] | None,
    pipeline: PassPipeline,
    rng: np.random.Generator,
    stats: PassStatsView | None,
    settings: ReplanSettings,
    now: float,
) -> ReplanStep | None:
    """One frame of a team's pass preparation at ``now`` [s] (any team: ``world`` its view,
    ``tasks`` its tasks, ``frames`` its physics frame count, ``settings.team`` its name in
    ``holder``): ``None`` when nothing is due (not a re-planning frame, or the shooter does not
    have the ball), else what changes."""
    if tasks[prep.shooter].kind is not TaskKind.PASS:  # kicked, timed out or replaced
        return ReplanStep(None, list(tasks), None, None, False)
    elapsed = frames - prep.start_frame
    if elapsed <= 0 or elapsed % settings.period or holder != (settings.team, prep.shooter):
        return None
    result = replan(world, prep, pipeline, rng, stats=stats, region=settings.region)
    if result.preparation is None:
        new = abort(tasks, prep, True, settings.keeper, now)
        return ReplanStep(None, new, result.output, None, True)
    if result.changed:
        plan = result.preparation.plan
        new = retask(tasks, plan, world, settings.behaviour)
        return ReplanStep(result.preparation, new, result.output, plan, False)
    return ReplanStep(result.preparation, list(tasks), result.output, None, False)


def replan_episode(
    ep: Episode,
    world: WorldState,
    holder: tuple[str, int] | None,
    pipeline: PassPipeline,
    rng: np.random.Generator,
    stats: PassStatsView | None,
    settings: ReplanSettings,
    now: float,
) -> bool:
    """One frame of the episode's pass preparation at ``now`` [s]: when a re-planning is due
    and the shooter has the ball, :func:`replan` on ``world`` and carry the result into the
    episode (tasks, plan, pipeline memory, ``pass_aborted`` event). Returns whether the pass
    was aborted (a decision is due)."""
    prep = ep.preparing
    if prep is None:
        return False
    args = (pipeline, rng, stats, settings, now)
    step = replan_frame(prep, ep.tasks, ep.frames, world, holder, *args)
    if step is None:
        return False
    ep.preparing = step.preparation
    ep.tasks = step.tasks
    if step.memory is not None:
        ep.previous = step.memory
    if step.aborted:
        ep.ledger.plans.pop(prep.shooter, None)
        ep.ledger.events.append(PASS_ABORTED)
    elif step.plan is not None:
        ep.ledger.plans[prep.shooter] = step.plan
    return step.aborted


__all__ = [
    "DEFAULT_REPLAN_HZ",
    "FRAME_RATE",
    "PASS_ABORTED",
    "Preparation",
    "ReplanSettings",
    "ReplanStep",
    "Replanned",
    "abort",
    "check_replan_hz",
    "phase_of",
    "preparation_of",
    "replan",
    "replan_episode",
    "replan_frame",
    "replan_period",
    "retask",
    "start_preparation",
]
