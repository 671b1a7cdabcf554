"""The TIGERs team on the yellow side (``opponents="heuristic"``, issue 14 §1).

:class:`TigersTeam` plays yellow with the same team as blue's heuristic baseline, mirrored into
yellow's attacking frame (:func:`~ssl_env.vision.mirrored_world`): the pass pipeline runs for
its carrier and receivers, the TIGERs actions (:func:`~ssl_env.behaviours.heuristic_action`)
are turned into tasks by the same :mod:`ssl_env.assignment` code as ours, and the same skills
(:func:`~ssl_env.behaviours.task_command`) execute them.

Two modes (``ScenarioConfig.opponent_mode``):

* ``"heuristic"``: the TIGERs team all the time, also without the ball (positioning, one ball
  getter, the keeper on its arc: what blue's robots do then). Both sides run the same code, so
  the TIGERs team against itself is even by construction, up to the kick-off (measure over
  ``kickoff_team="alternate"``).
* ``"heuristic_attack"``: the TIGERs team while yellow has the ball (it is in control, takes
  its restart or has a pass in flight), the scripted defensive profiles of the episode
  (:class:`~ssl_env.opponents.OpponentTeam`) otherwise. Not even: the scripted defenders
  defend better than the TIGERs positioning (docs/results.md).

* ``"agents"``: the TIGERs team's tasks, assignment and skills as in ``"heuristic"``, but the
  choices of yellow's free robots are the actions of the PettingZoo agents ``yellow_0 ...``
  (:meth:`TigersTeam.decide_for_agents`, :meth:`TigersTeam.act`); the TIGERs action is only
  reported (``heuristic_action``). Decision steps: see below.

In the heuristic modes yellow decides at its own events, inside the env's physics frames: when
one of its robots gains the ball and when its carrier's hold (``hold_time``) expired; the
agents' decision steps are unchanged (blue's events). With ``"agents"`` a step ends when either
team must decide (blue's events or yellow's, :meth:`TigersTeam.must_decide`); at every step
end the pipeline runs for both teams and all agents of both teams get observations; an agent
that is not free (busy, or not the carrier's team's decider) has its action ignored, exactly
as blue's busy robots. Yellow's reward is ``yellow_reward_scale`` (default -1) times blue's
team reward (:func:`yellow_reward`). Yellow's pass statistics (dynamic scoring) are counted from the
ground truth of its own passes (:func:`~ssl_env.accounting.record_statistics`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heuristics.passes import Pass
from heuristics.tracking import PassOutcome, PassStatistics, TrackingConfig
from heuristics.world import WorldState
from heuristics.zones import ZoneGrid
from ssl_env import assignment as assign
from ssl_env import behaviours as bh
from ssl_env.accounting import OngoingPass, judge_reception, record_statistics
from ssl_env.actions import Intent, decode_action
from ssl_env.behaviours import BehaviourConfig, Task, TaskKind
from ssl_env.decision import Decision, decide
from ssl_env.observations import ObservationLayout
from ssl_env.physics import Event
from ssl_env.replan import Preparation, ReplanSettings, preparation_of, replan_frame, replan_period
from ssl_env.scenarios import ScenarioConfig
from ssl_env.sim_types import RobotCommand
from ssl_env.vision import with_ball_handler, with_our_targets

if TYPE_CHECKING:
    from heuristics.pipeline import PassPipeline, PipelineOutput

_CAPTURES = ("capture", "pass_received", "interception")


class TigersTeam:
    """Yellow played by the TIGERs team (module docstring); m = yellow robots.

    Args:
        config: the scenario (``n_candidates``, ``hold_time``, ``dynamic_scoring``, ...).
        behaviour: the team behaviour parameters (the same as blue's).
        keeper: yellow's keeper row or ``None``.
        their_keeper: blue's keeper row or ``None``.
        zones: zone grid of the pass statistics.
        tracking: the pass success rule (:func:`~ssl_env.accounting.judge_reception`).
    """

    def __init__(
        self,
        config: ScenarioConfig,
        behaviour: BehaviourConfig,
        keeper: int | None,
        their_keeper: int | None,
        zones: ZoneGrid,
        tracking: TrackingConfig,
    ) -> None:
        self.config = config
        self.behaviour = behaviour
        self.keeper = keeper
        self.their_keeper = their_keeper
        self.zones = zones
        self.tracking = tracking
        self.external = config.opponent_mode == "agents"
        """Whether agents choose yellow's actions (``opponents="agents"``)."""
        self.defence = "scripted" if config.opponent_mode == "heuristic_attack" else "tigers"
        """``"tigers"`` (``opponents="heuristic"`` / ``"agents"``): the TIGERs team also
        defends, as blue's robots do; ``"scripted"`` (``"heuristic_attack"``): the scripted
        profiles defend."""
        self.names = tuple(f"yellow_{i}" for i in range(config.n_yellow))
        """Yellow's agent ids (``opponents="agents"``)."""
        self.layout = ObservationLayout(
            config.n_yellow, config.n_blue, config.n_candidates, config.field_geometry
        )
        self.statistics = PassStatistics()
        """Yellow's pass statistics (ground truth of its own passes)."""
        m = config.n_yellow
        self.tasks: list[Task] = [assign.default_task(i, keeper, 0.0) for i in range(m)]
        self.anchors: NDArray[np.float64] = np.zeros((m, 2))
        self.positions: NDArray[np.float64] = np.zeros((m, 2))
        self._commands: list[RobotCommand | None] = [None] * m
        self._commanded: list[Task | None] = [None] * m
        self._sent: list[RobotCommand] | None = None
        """Yellow's commands of the last frame (yellow's frame): its robots' targets."""
        region = _mirror(config.region) if config.candidates_in_region else None
        self.replanning = ReplanSettings(
            replan_period(config.replan_hz), region, behaviour, keeper, team="yellow"
        )
        """Yellow re-plans its passes as blue does (``replan_hz``, :mod:`ssl_env.replan`)."""
        self.preparing: Preparation | None = None
        """Yellow's pass being prepared and re-planned, or ``None``."""
        self.replans = 0
        """Yellow's re-plannings (pipeline runs) in the episode."""
        self.aborted = 0
        """Yellow's passes aborted by re-planning in the episode."""
        self.ongoing: OngoingPass | None = None
        self.plans: dict[int, Pass] = {}
        self.previous: PipelineOutput | None = None
        self.selected_pass: Pass | None = None
        self.decision: Decision | None = None
        self.decisions = 0
        """Yellow decisions (pipeline runs) since the env was made."""
        self.passes: list[dict[str, object]] = []
        """Yellow's ended passes of the episode (``OngoingPass.record`` entries)."""
        self.stats = dict.fromkeys(("passes_attempted", "passes_completed", "shots"), 0)
        """Yellow's counters of the episode (TIGERs-controlled kicks only)."""
        self._due = False
        self._active = False
        self._held_since = 0.0
        self._start = 0.0
        self._frames = 0

    # ------------------------------------------------------------------ episode
    def reset(self, anchors: NDArray[np.float64], now: float, persist: bool) -> None:
        """A new episode at ``now`` [s]; ``anchors`` (m, 2) [m] yellow's start formation in
        yellow's frame; ``persist``: keep the pass statistics."""
        self.anchors = np.asarray(anchors, dtype=np.float64).copy()
        self.positions = self.anchors.copy()
        self._release(now)
        self.previous = None
        self._sent = None
        self.replans = self.aborted = 0
        self.passes = []
        self.stats = dict.fromkeys(self.stats, 0)
        self._start = now
        self._frames = 0
        if not persist:
            self.statistics.reset()

    def _release(self, now: float) -> None:
        """Back to defence: default tasks, no pass, no plan."""
        self.tasks = [assign.default_task(i, self.keeper, now) for i in range(len(self.tasks))]
        self._commanded = [None] * len(self.tasks)
        self.ongoing = None
        self.plans = {}
        self.selected_pass = None
        self.decision = None
        self.preparing = None
        self._due = False
        self._active = False

    @property
    def active(self) -> bool:
        """Whether the TIGERs team (not the scripted profiles) commands yellow right now."""
        return self._active

    # ------------------------------------------------------------------ frames
    def commands(
        self,
        world: WorldState,
        holder: tuple[str, int] | None,
        control: str | None,
        scripted: list[RobotCommand],
        pipeline: PassPipeline,
        rng: np.random.Generator,
        now: float,
    ) -> list[RobotCommand]:
        """Yellow's commands for this frame (yellow's frame, like ``scripted``): the TIGERs
        team's while yellow has the ball, else ``scripted``. ``world``: yellow's observed
        world; ``holder``: who has the ball (team, robot); ``control``: the team in control;
        ``pipeline``: the pass pipeline (stateless: the env's own, not kept here so that the
        team pickles); ``rng``: the env's generator (the pipeline's sampling)."""
        attack = (
            self.defence == "tigers"
            or control == "yellow"
            or self.ongoing is not None
            or (holder is not None and holder[0] == "yellow")
            or world.game_state.is_our_restart
        )
        if not attack:
            if self._active:
                self._release(now)
            self._sent = scripted
            return scripted
        self._active = True
        self._update_tasks(world, holder, now)
        if not self.external and self.must_decide(now):
            self._decide_and_assign(world, holder, control, pipeline, rng, now)
        self._replan(world, holder, pipeline, rng, now)
        replan = self._frames % 3 == 0
        out = list(scripted)
        for i, task in enumerate(self.tasks):
            cmd = self._commands[i]
            # ball work every frame, positioning at 20 Hz (as blue's robots)
            fresh = replan or task.kind in assign.BALL_WORK or self._commanded[i] is not task
            if cmd is None or fresh:
                cmd = bh.task_command(task, world, i, self.positions[i], self.behaviour)
                self._commands[i] = cmd
                self._commanded[i] = task
            out[i] = cmd
        self._frames += 1
        self._sent = out
        return out

    def _replan(
        self,
        world: WorldState,
        holder: tuple[str, int] | None,
        pipeline: PassPipeline,
        rng: np.random.Generator,
        now: float,
    ) -> None:
        """Re-plan yellow's pass being prepared, as blue's (:func:`~ssl_env.replan.
        replan_frame`); an aborted pass makes a decision due (the next frame's, or the agents'
        next step)."""
        prep = self.preparing
        if prep is None:
            return
        stats = self.statistics if self.config.dynamic_scoring else None
        step = replan_frame(
            prep, self.tasks, self._frames, world, holder, pipeline, rng, stats,
            self.replanning, now,
        )  # fmt: skip
        if step is None:
            return
        self.replans += step.memory is not None
        self.preparing = step.preparation
        self.tasks = step.tasks
        if step.memory is not None:
            self.previous = step.memory
        if step.aborted:
            self.plans.pop(prep.shooter, None)
            self.aborted += 1
            self._due = True
        elif step.plan is not None:
            self.plans[prep.shooter] = step.plan

    def our_targets(self) -> NDArray[np.float64]:
        """(m, 2) [m] the targets yellow's robots were last commanded to (yellow's frame; at
        the episode's start their start positions, as the simulator's stop commands)."""
        if self._sent is None:
            return self.anchors.copy()
        return np.array([c.target_pos for c in self._sent], dtype=np.float64)

    def _update_tasks(self, world: WorldState, holder: tuple[str, int] | None, now: float) -> None:
        """Blue's per-frame bookkeeping (``SslParallelEnv._update_tasks``) for yellow."""
        keeper = self.keeper
        self.tasks = assign.expire(
            self.tasks, holder, keeper, self.behaviour.kick_timeout, now, team="yellow"
        )
        ongoing = self.ongoing
        if ongoing is not None and ongoing.is_over(now, world.ball_speed):
            assign.free_receiver(self.tasks, self._end_pass(now, PassOutcome.TIMEOUT), keeper, now)
        self.tasks = assign.assign_ball_getter(
            self.tasks, world, holder, self.ongoing is not None, keeper, now, team="yellow"
        )
        if self._frames % 6 == 0:
            self.positions = assign.positions(
                world,
                self.anchors,
                None if self.decision is None else self.decision.carrier,
                _mirror(self.config.region),
                self.config.game,
                keeper,
                self.behaviour,
            )

    def must_decide(self, now: float) -> bool:
        """Whether yellow must choose at ``now`` [s]: one of its robots gained the ball, or
        its carrier's hold or kick attempt expired (blue's rule for its own decisions)."""
        return self._due or assign.carrier_must_choose(self.tasks, now, self.config.hold_time)

    def decide_for_agents(
        self,
        world: WorldState,
        holder: tuple[str, int] | None,
        control: str | None,
        pipeline: PassPipeline,
        rng: np.random.Generator,
        now: float,
    ) -> Decision:
        """``opponents="agents"``: yellow's :class:`~ssl_env.decision.Decision` at a decision
        step (observations, masks, slots, TIGERs actions of ``yellow_0 ...``); arguments as
        :meth:`commands`. Its actions come back through :meth:`act`."""
        self._active = True
        return self._decide(world, holder, control, pipeline, rng, now)

    def act(self, intents: dict[int, Intent], now: float, pipeline: PassPipeline) -> None:
        """Turn the decoded actions of yellow's robots (robot index → intent; robots that are
        not free in the last decision are ignored) into tasks, and start re-planning the pass
        assigned, if any (``pipeline``: the env's, whose selection table the phase is
        looked up in)."""
        decision = self.decision
        if decision is None:
            raise ValueError("yellow has no decision yet: call decide_for_agents first")
        self.tasks, plans = assign.assign(
            self.tasks, intents, decision, self.keeper, self.behaviour, now
        )
        self.plans.update(plans)
        if self.replanning.period:
            self.preparing = preparation_of(
                decision, intents, plans, self._frames, self.preparing, pipeline
            )

    def _decide_and_assign(
        self,
        world: WorldState,
        holder: tuple[str, int] | None,
        control: str | None,
        pipeline: PassPipeline,
        rng: np.random.Generator,
        now: float,
    ) -> None:
        """Run the pipeline for yellow's carrier (or ball getter), take the TIGERs action of
        every free robot and turn it into tasks (the same code as blue's agents)."""
        decision = self._decide(world, holder, control, pipeline, rng, now)
        intents = {
            i: decode_action(a, decision.slots[i])
            for i, a in enumerate(decision.heuristic)
            if decision.free[i]
        }
        self.act(intents, now, pipeline)

    def _decide(
        self,
        world: WorldState,
        holder: tuple[str, int] | None,
        control: str | None,
        pipeline: PassPipeline,
        rng: np.random.Generator,
        now: float,
    ) -> Decision:
        """Run the pipeline for yellow's carrier (or ball getter) and build yellow's
        decision (the same code as blue's)."""
        self._due = False
        carrier = holder[1] if holder is not None and holder[0] == "yellow" else None
        getter = next((i for i, t in enumerate(self.tasks) if t.kind is TaskKind.INTERCEPT), None)
        handler = carrier if carrier is not None else getter
        if handler is not None and handler != world.ball_handler:
            world = with_ball_handler(world, handler)
        # its robots' commanded targets, as blue's (issue 13 §1)
        world = with_our_targets(world, self.our_targets())
        stats = self.statistics if self.config.dynamic_scoring else None
        output = pipeline.run(world, previous=self.previous, rng=rng, stats=stats)
        self.previous = output
        ongoing = self.ongoing
        decision = decide(
            output,
            world,
            carrier,
            self.tasks,
            config=self.config,
            layout=self.layout,
            behaviour=self.behaviour,
            selection=pipeline.config.selection,
            previous_selected=self.selected_pass,
            our_keeper=self.keeper,
            their_keeper=self.their_keeper,
            holder=holder,
            control=control,
            receiver=-1 if ongoing is None else int(ongoing.receiver),
            elapsed=now - self._start,
            held_for=now - self._held_since,
            team="yellow",
        )
        self.decision = decision
        self.selected_pass = decision.selected_pass
        self.decisions += 1
        return decision

    # ------------------------------------------------------------------ events
    def on_event(self, ev: Event, now: float, yellow_pos: NDArray[np.float64]) -> None:
        """Yellow's part of one frame's event at ``now`` [s] (kicks, receptions, losses);
        ``yellow_pos`` (m, 2) [m] yellow's true positions in yellow's frame."""
        if ev.kind == "kick" and ev.team == "yellow" and ev.robot is not None and self._active:
            task = self.tasks[ev.robot]
            if task.kind is TaskKind.SHOOT:
                self.stats["shots"] += 1
            if task.kind is TaskKind.PASS:
                self.stats["passes_attempted"] += 1
                plan = self.plans.pop(ev.robot, None)
                self.ongoing = OngoingPass.kicked(ev.robot, task, plan, now)
            if task.kind in assign.KICKING:
                self.tasks[ev.robot] = assign.default_task(ev.robot, self.keeper, now)
            return
        if ev.kind in _CAPTURES and ev.robot is not None:
            r = ev.robot
            if ev.team != "yellow":
                if not self._active:
                    return
                receiver = self._end_pass(now, PassOutcome.INTERCEPTED, ("theirs", r))
                assign.free_receiver(self.tasks, receiver, self.keeper, now)
                return
            outcome = PassOutcome.WRONG_RECEIVER
            ongoing = self.ongoing
            if ongoing is not None and r != ongoing.kicker:
                self.stats["passes_completed"] += 1
            if ongoing is not None and r == ongoing.receiver:
                outcome = judge_reception(ongoing, yellow_pos[r], now, self.tracking)
            receiver = self._end_pass(now, outcome, ("ours", r))
            assign.free_receiver(self.tasks, receiver, self.keeper, now)
            if ev.details.get("redirect"):
                self.tasks[r] = assign.default_task(r, self.keeper, now)
                return
            self.tasks[r] = Task(TaskKind.HOLD, since=now)
            self._held_since = now
            self._due = True
            return
        if ev.kind in ("goal", "out", "foul") and self._active:
            self._end_pass(now, PassOutcome.OUT)
            self._release(now)

    def _end_pass(
        self, now: float, outcome: PassOutcome, end_robot: tuple[str, int] | None = None
    ) -> int | None:
        """Close yellow's pass in flight (counted in its statistics); returns its receiver."""
        ongoing, self.ongoing = self.ongoing, None
        if ongoing is None:
            return None
        self.passes.append(ongoing.record(now, outcome, end_robot))
        record_statistics(self.statistics, self.zones, ongoing, now, outcome, end_robot)
        return ongoing.receiver


def make_team(
    config: ScenarioConfig,
    behaviour: BehaviourConfig,
    keepers: tuple[int | None, int | None],
    zones: ZoneGrid,
    tracking: TrackingConfig,
) -> TigersTeam | None:
    """Yellow's TIGERs team for ``opponents="heuristic"``, ``"heuristic_attack"`` or
    ``"agents"`` (``keepers``: yellow's, blue's keeper row), else ``None`` (scripted)."""
    if config.opponent_mode not in ("heuristic", "heuristic_attack", "agents"):
        return None
    return TigersTeam(config, behaviour, keepers[0], keepers[1], zones, tracking)


def first_kickoff(config: ScenarioConfig, seed: int | None, rng: np.random.Generator) -> str:
    """The team that kicks off an episode started by ``reset(seed)`` (``kickoff_team``;
    ``"alternate"``: by the seed's parity, or one draw from ``rng`` without a seed)."""
    team = config.kickoff_team
    if team != "alternate":
        return team
    odd = int(rng.integers(2)) if seed is None else int(seed) % 2
    return "yellow" if odd else "blue"


def _mirror(
    region: tuple[float, float, float, float] | None,
) -> tuple[float, float, float, float] | None:
    """``region`` (x0, x1, y0, y1) [m] seen from the other team (point reflection)."""
    if region is None:
        return None
    x0, x1, y0, y1 = region
    return (-x1, -x0, -y1, -y0)


__all__ = ["TigersTeam", "first_kickoff", "make_team"]
