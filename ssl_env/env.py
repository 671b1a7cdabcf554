"""SSL pass selection: a PettingZoo environment of RoboCup SSL passing (``ssl_pass_v3``).

Our team (blue, attacking +x) plays against scripted opponents (yellow) in a pymunk simulation.
At every decision step each of our robots picks one of the candidates the TIGERs Mannheim pass
pipeline (:mod:`heuristics.pipeline`) generated and rated: the ball carrier a pass, a shot or
holding the ball, every other robot a reception spot or the heuristic positioning.

==================  ===========================================================================
Import              ``ssl_env.parallel_env(scenario="pass_3v2", render_mode=None, **overrides)``;
                    ``ssl_env.env(...)`` (AEC); Gymnasium ``ssl_env/PassSelect-v3``
Agents              ``blue_0 ... blue_{n-1}``: all our robots (``blue_0`` is the keeper when the
                    scenario has one); the same spaces for all (parameter sharing)
Action space        ``Discrete(K + 2)``, K = ``n_candidates`` (default 8)
Observation space   ``Dict(observation=Box(float32, (d,)), action_mask=Box(int8, (K + 2,)))``
Parallel API        yes
Manual control      no
==================  ===========================================================================

Agents
------
Every robot of ours is an agent for the whole episode. Opponents are scripted profiles
(:mod:`ssl_env.opponents`: interceptor, passive, man marker, zone defender, keeper), drawn per
episode from the scenario's pools. Robots that are busy (kicking a pass, receiving one, fetching
a loose ball, keeping goal) follow their task; their mask then allows only "hold".

Observation
-----------
``observation`` is the agent's view in the attacking frame (+x = towards their goal), every
value normalised and clipped into the Box bounds; ``action_mask`` marks the valid actions.
Blocks in order (:class:`~ssl_env.observations.ObservationLayout`; n our robots, m theirs):

=============  ===========  ============================================  =====================
block          width        content                                       units → scale
=============  ===========  ============================================  =====================
self           9            x, y; vx, vy; cos θ, sin θ; has ball; is      m / half extent to
                            keeper; receives the ongoing pass             the walls; m/s / 6.5
ball           6            x, y; vx, vy; z; vz                           m; m/s / 6.5; z / 2 m
teammates      6 (n - 1)    x, y, vx, vy, has ball, is keeper (by id)     as above
opponents      5 m          x, y, vx, vy, is keeper (by id)               as above
game           10           game state one-hot (6); possession ours /     flags; fraction
                            theirs / loose; fraction of time left
shoot          3            shoot available; direct goal score; aim y     [0, 1]; m / half width
slots          15 K         valid; 6 scores (PassRating order: PASSABI-   [0, 2] scores; s / 5;
                            LITY, PRESSURE, INTERCEPTION, GOAL_KICK,      m/s / 6.5; m / half
                            REDIRECT_GOAL_KICK, FINISHER); chip; dura-    extent; id / (n - 1)
                            tion; kick speed; receiving speed; target
                            x, y; receiver; chosen by the phase selector
=============  ===========  ============================================  =====================

Action
------
See :mod:`ssl_env.actions`: slot i < K is the carrier's i-th pass candidate (for the others:
move to their i-th reception spot), K shoots at the best goal target, K + 1 holds. Candidates
are in the canonical order documented there (INTERCEPTION score descending; the selector's
pass is always among the carrier's slots). Masked actions are executed as hold; malformed ones
(out of range, NaN, bool, float, unknown agent) raise ``ValueError`` and leave the env as it was.

Rewards
-------
One team reward for all agents: Σ weight · component over the named components ``goal``,
``conceded``, ``pass_completed``, ``possession_lost``, ``ball_out`` (counts), ``time_held`` and
``time_elapsed`` (seconds); weights per scenario (:class:`~ssl_env.scenarios.RewardWeights`,
override with ``reward={...}``). ``info[agent]["reward_components"]`` holds the weighted
components.

==================================  ====  ========  =========  ====  ========  =========  ========
scenario                            goal  conceded  pass_comp  lost  ball_out  time_held  time_ela
==================================  ====  ========  =========  ====  ========  =========  ========
pass_3v2, attack_4v3, freekick_4v4  1     -1        0.02       -1    -1        0          -0.05
keepaway_3v2                        0     0         0          0     0         1          0
game_6v6, game_11v11                1     -1        0.02       -0.1  -0.1      0          0
==================================  ====  ========  =========  ====  ========  =========  ========

(``pass_comp`` = ``pass_completed``, ``lost`` = ``possession_lost``, ``time_ela`` =
``time_elapsed``, per second.)

The ``time_elapsed`` weight of the attack scenarios (v0 change 3: the reward could be gamed) makes
running out the clock cost as much as losing the ball: always-hold used to score 0 on
pass_3v2 (every episode truncated) and beat the heuristic team (-0.48 on 20 seeds); now it
scores -1.0 and the heuristic -0.61. The ``pass_completed`` weight of the attack scenarios was
0.1 until a learned policy farmed it (passing safely around for 20 s earned +0.8, about a goal):
now 0.02 (see :data:`~ssl_env.scenarios.ATTACK_PASS_WEIGHT`).

Starting state
--------------
Randomised from the ``reset`` seed (:func:`~ssl_env.scenarios.sample_start`): pass_3v2 /
attack_4v3 with the ball at one of our robots in their half, keepaway_3v2 with our robots in three
corners of the box, freekick_4v4 in ``FREE_KICK_US``, game_6v6 / game_11v11 with our kick-off.

Episode end
-----------
*Terminated*: a goal (either side), the ball out of the field or the scenario's region, a foul,
or the opponents gaining the ball, in every scenario but the games (there goals restart with a
kick-off and out-balls with a free kick, and nothing terminates). *Truncated*: after
``max_episode_time`` simulated seconds or ``max_decision_steps`` decisions.

Timing
------
``decision="event"`` (default): a step lasts until one of our robots must choose again: it gains
the ball, the carrier's hold (``hold_time``) or a kick attempt expired, a pass was aborted, or the
episode ends (cap ``max_step_time``). ``decision="fixed"``: a step lasts ``control_period``
(default 0.1 s). The physics runs at 60 frames/s (with ``PhysicsConfig.substeps`` pymunk steps
each); the pipeline runs once per decision step (its output also gives the other robots' slots and
the heuristic action) and, while a pass is prepared, at ``replan_hz`` (default 20; 0: off), which
moves its target or aborts it (:mod:`ssl_env.replan`). Our robots' ball work (kick, receive,
intercept, hold) is commanded every frame, their positioning at 20 Hz. Every frame the simulator is
observed once (one ``WorldState`` after the frame's physics and rules, with the observation noise
and latency below); our skills, the opponents (mirrored), the pass tracker and the next decision's
pipeline run all read that snapshot.

Arguments
---------
``scenario``: a name in :data:`~ssl_env.scenarios.SCENARIOS` (``pass_3v2``, ``keepaway_3v2``,
``attack_4v3``, ``freekick_4v4``, ``game_6v6``, ``game_11v11``) or a
:class:`~ssl_env.scenarios.ScenarioConfig`; ``render_mode``: ``None``, ``"rgb_array"`` or
``"human"``; ``**overrides``: any :class:`~ssl_env.scenarios.ScenarioConfig` field (e.g.
``decision="fixed"``, ``max_episode_time=5.0``, ``n_candidates=6``,
``reward={"time_held": 0.1}``, ``pipeline="release"``, ``dynamic_scoring=False``,
``persist_statistics=True``, ``opponent_markers="none"``). Unknown names raise ``ValueError``
listing the accepted ones.

``infos``: ``"full"`` (default, the Info section below) or ``"numeric"``: fixed numeric keys only,
the same every step, no action mask copy (:mod:`ssl_env.infos`, for TorchRL, Tianshou and other
clients that stack infos); it never changes the episode. Unknown keywords raise
:class:`~ssl_env.scenarios.UnknownOverrideError` (a ``ValueError`` and a ``TypeError``).

``opponent_markers`` (``"reacting"`` default, ``"none"``, ``"all"``) says which opponents the
pipeline's interception rater treats as man-to-man markers, i.e. as moving during the preparation
time before our kick (spec §9.3). By default these are the opponents playing a profile that
re-plans every frame (interceptor, marker, zone; not passive, not the keeper), standing in for the
TIGERs opponent classifier that the spec leaves out; ``"none"`` is the spec's rater with an empty
classifier, which over-rates passes against reacting defenders.

Observation noise and latency: the overrides ``obs_noise_position`` [m], ``obs_noise_velocity``
[m/s], ``obs_noise_angle`` [rad] (Gaussian std) and ``obs_latency`` [s] (whole frames), default 0
(:class:`~ssl_env.scenarios.ScenarioConfig` gives the ranges). Per physics frame there is one
observed world (noise drawn from the env's generator): our robots' skills, the pass tracker, the
pipeline input, the agents' observations and, mirrored, the opponents all read it (one shared
vision system, as in the SSL). Possession (the dribbler's ball sensor), events, rewards, the
referee and the episode end use the true state.

Two teams: ``opponents="scripted"`` (default: the scripted profiles), ``"heuristic"`` (yellow
plays the TIGERs team mirrored into its attacking frame, with and without the ball) or
``"heuristic_attack"`` (the TIGERs team with the ball, the scripted profiles without it);
:mod:`ssl_env.teams`. ``kickoff_team`` (``"blue"``, ``"yellow"``, ``"alternate"``) says who
kicks off a game. ``"agents"``: yellow's robots are the agents ``yellow_0 ...`` too, with
blue's observation and action definitions in yellow's frame; a step ends when either team must
decide, and yellow's reward is ``yellow_reward_scale`` (-1) times blue's
(:mod:`ssl_env.team_agents`).

Info
----
Per agent: ``action_mask``, ``heuristic_action`` (what the TIGERs strategy would do,
:func:`~ssl_env.behaviours.heuristic_action`), ``is_carrier``, ``carrier`` (agent id or None),
``selected_phase``, ``shoot_score``, ``reward_components``, ``tally`` (raw components), ``events``
(kinds seen this step, :data:`~ssl_env.infos.EVENT_KINDS`; ``pass_aborted``: see Timing), ``stats``
(episode counters: passes attempted / completed, shots, interceptions, goals, conceded, ball_out,
possession_time [s]), ``time`` [s], ``decision_steps``, ``end_reason`` (``goal``, ``conceded``,
``ball_out``, ``left_region``, ``foul``, ``possession_lost``, ``time_limit`` or ``None``),
``pass_events`` (ground truth: our passes that ended in the step, each ``kick_time``, ``end_time``
[s], ``shooter``, planned ``receiver``, ``target`` [m], ``kick`` (``STRAIGHT``/``CHIP``), the
executed ``pass`` (:class:`~heuristics.passes.Pass` or None), ``outcome`` (a
:class:`~heuristics.tracking.PassOutcome` value; success = the intended receiver got the ball
within ``success_target_distance`` of the planned target and ``success_time_tolerance`` of the
planned arrival, paper §3.2 / spec §11) and ``end_robot``) and ``tracked_passes`` (the
:class:`~heuristics.tracking.PassTracker`'s finished ``TrackedPass.to_dict()`` records; the tracker
runs every physics frame on the observed world and our current plan, so ``bench/tracking.py`` can
score it against ``pass_events``). ``env.pass_statistics`` holds the pass success statistics fed to
the dynamic interception rating, from the tracker (``statistics_source="tracker"``, default) or
from ``pass_events`` (``statistics_source="ground_truth"``); ``env.profile`` the time per stage
(``physics``, ``opponents``, ``behaviour``, ``tracking``, ``pipeline``, ``observation``) of
``env.clock`` (default ``time.perf_counter``, wall time; ``time.process_time`` for CPU time).

The heuristic (TIGERs) team
---------------------------
``info[agent]["heuristic_action"]``: the carrier shoots when the direct goal-shot score reaches
``shoot_threshold``, else plays the phase selector's pass, else holds; at our restarts, as keeper,
or after 3 s with the ball it plays its best slot (or clears). The receiver of the selected pass
moves to its target; everybody else holds (heuristic positioning). Playing these actions for
all agents is the baseline team.

Version history
---------------
:mod:`ssl_env.version` (one constant, every id derived from it, the history of versions).
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Mapping
from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray
from pettingzoo import ParallelEnv  # type: ignore[import-untyped]
from pettingzoo.utils.env import AECEnv  # type: ignore[import-untyped]

from heuristics.passes import Pass
from heuristics.tracking import PassStatistics, PassTracker, TrackingConfig
from heuristics.world import WorldState
from heuristics.zones import ZoneGrid
from ssl_env import assignment as assign
from ssl_env import behaviours as bh
from ssl_env import team_agents as ta
from ssl_env.accounting import FRAME_DT, EpisodeLedger, Reaction, ball_left
from ssl_env.actions import Intent
from ssl_env.behaviours import BehaviourConfig, Task, TaskKind
from ssl_env.decision import (
    REGION_CANDIDATE_MARGIN,
    Decision,
    active_robot,
    agent_infos,
    agent_observations,
    decide,
    numeric_agent_infos,
)
from ssl_env.env_pickle import PicklableEnv
from ssl_env.episode import Episode, marker_flags
from ssl_env.infos import NumericInfos, check_infos_mode, state_space
from ssl_env.observations import ObservationLayout
from ssl_env.opponents import OpponentTeam
from ssl_env.physics import Simulation
from ssl_env.replan import ReplanSettings, replan_episode, start_preparation
from ssl_env.restarts import clear_restart_spot, kickoff_placement
from ssl_env.rewards import StepTally, reward_from_tally
from ssl_env.rules import Referee, RulesConfig, Stage
from ssl_env.scenarios import ScenarioConfig, make_config, sample_start
from ssl_env.teams import first_kickoff, make_team
from ssl_env.version import ENV_NAME
from ssl_env.vision import blue_world, mirrored_world, with_ball_handler, with_our_targets

RENDER_MODES = ("human", "rgb_array")
STAGES = ("decide", "behaviour", "opponents", "physics", "tracking", "pipeline", "observation")
"""Profiled stages (``env.profile`` accumulates seconds per stage of ``env.clock``)."""


class SslParallelEnv(PicklableEnv, ParallelEnv):  # type: ignore[misc]
    """The PettingZoo ``ParallelEnv`` (module docstring). Build with :func:`parallel_env`."""

    metadata: ClassVar[dict[str, Any]] = {
        "name": ENV_NAME,
        "render_modes": list(RENDER_MODES),
        "render_fps": 30,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        scenario: str | ScenarioConfig = "pass_3v2",
        render_mode: str | None = None,
        infos: str = "full",
        **overrides: Any,
    ) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(
                f"render_mode must be None or one of {RENDER_MODES}, got {render_mode!r}"
            )
        self.config = make_config(scenario, **overrides)
        self.infos_mode = check_infos_mode(infos)
        """``"full"`` or ``"numeric"`` (:mod:`ssl_env.infos`); no effect on the episodes."""
        self._numeric_infos = NumericInfos()
        self.render_mode = render_mode
        cfg = self.config
        self.field = cfg.field_geometry
        self.possible_agents: list[str] = list(cfg.agents)
        self.agents: list[str] = []
        self.layout = ObservationLayout(cfg.n_blue, cfg.n_yellow, cfg.n_candidates, self.field)
        self.observation_spaces = {a: self._make_observation_space(a) for a in self.possible_agents}
        self.state_space = state_space(self.layout.space())
        self.action_spaces = {a: spaces.Discrete(cfg.n_actions) for a in self.possible_agents}
        self._behaviour = BehaviourConfig(shoot_threshold=cfg.shoot_threshold)
        self._physics = cfg.physics_config
        self._blue_keeper = 0 if cfg.blue_keeper else None
        self._replanning = ReplanSettings.of(cfg, self._behaviour, self._blue_keeper)
        self._yellow_keeper = 0 if (cfg.yellow_keeper and cfg.n_yellow) else None
        # Imported here so that importing ssl_env (e.g. only for ssl_env.physics) does not need
        # the whole pass pipeline.
        from heuristics.pipeline import PassPipeline

        self._pipeline = PassPipeline(cfg.pipeline_config)
        self._rng = np.random.default_rng()
        self._sim: Simulation | None = None
        self._referee: Referee | None = None
        self._renderer: Any = None
        self._recording: list[NDArray[np.uint8]] | None = None
        self._record_every = 2
        self.frame_listeners: list[Callable[[Simulation, Referee], None]] = []
        """Called after every physics frame with the simulation and the referee (e.g. by
        :func:`ssl_env.render.record_log`); they must not change either."""
        self.profile = dict.fromkeys(STAGES, 0.0)
        self.clock: Callable[[], float] = _time.perf_counter
        """Clock of :attr:`profile` [s] (``time.process_time`` for CPU time)."""
        self._observed: WorldState | None = None
        self._ep: Episode | None = None
        # The last decision; it outlives its episode until the next reset's first decision
        # (the warm-up's positioning reads its carrier).
        self._decision: Decision | None = None
        self._frames_total = 0
        self.decision_count = 0
        self.pass_statistics = PassStatistics()
        """Pass success statistics (spec §12) fed to the dynamic interception rating; reset
        every episode unless ``persist_statistics``."""
        self._zones = ZoneGrid(self.field)
        self._tracking = TrackingConfig()
        self._tracker = PassTracker(self.field, self._tracking, self._physics.ball)
        keepers = (self._yellow_keeper, self._blue_keeper)
        self.yellow_team = make_team(cfg, self._behaviour, keepers, self._zones, self._tracking)
        """Yellow's TIGERs team (``opponents="heuristic"``, :mod:`ssl_env.teams`) or ``None``."""

    # ------------------------------------------------------------------ spaces
    def _make_observation_space(self, agent: str) -> spaces.Dict:
        cfg, k = self.config, self.config.n_actions
        layout = self.layout  # yellow's agents: their own view (n and m swapped)
        if agent.startswith("yellow"):
            layout = ObservationLayout(cfg.n_yellow, cfg.n_blue, cfg.n_candidates, self.field)
        return spaces.Dict(
            {
                "observation": layout.space(),
                "action_mask": spaces.Box(0, 1, shape=(k,), dtype=np.int8),
            }
        )

    def observation_space(self, agent: str) -> spaces.Space[Any]:
        """The (shared) observation space; ``ValueError`` for an unknown agent."""
        return self.observation_spaces[self._check_agent(agent)]

    def action_space(self, agent: str) -> spaces.Space[Any]:
        """``Discrete(K + 2)``; ``ValueError`` for an unknown agent."""
        return self.action_spaces[self._check_agent(agent)]

    def _check_agent(self, agent: Any) -> str:
        if agent not in self.action_spaces:
            raise ValueError(f"unknown agent {agent!r}; accepted: {self.possible_agents}")
        return str(agent)

    # ------------------------------------------------------------------ reset / step
    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, dict[str, NDArray[Any]]], dict[str, dict[str, Any]]]:
        """Start an episode (randomised from ``seed``); returns ``(observations, infos)``."""
        if seed is not None:
            if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
                raise ValueError(
                    f"reset(seed={seed!r}): seed must be a non-negative integer or None"
                )
            self._rng = np.random.default_rng(seed)
        cfg = self.config
        start = sample_start(cfg, self._rng, kickoff_team=first_kickoff(cfg, seed, self._rng))
        if self._sim is None:
            self._sim = Simulation(self.field, cfg.n_blue, cfg.n_yellow, self._physics)
        sim = self._sim
        self._referee = Referee(
            self.field,
            RulesConfig(),
            blue_keeper=self._blue_keeper,
            yellow_keeper=self._yellow_keeper,
        )
        opponents = OpponentTeam(start.roles, keeper=self._yellow_keeper)
        sim.reset(
            start.ball_pos,
            start.blue_pos,
            start.yellow_pos,
            blue_orientation=start.blue_orientation,
            yellow_orientation=start.yellow_orientation,
        )
        self._observed = None
        restart = {"kickoff": Stage.KICKOFF, "free_kick": Stage.FREE_KICK}.get(start.restart)
        if restart is None:
            self._referee.start(Stage.RUNNING)
        else:
            self._referee.start(restart, "blue" if start.carrier >= 0 else "yellow")
        self.agents = list(self.possible_agents)
        tasks = [assign.default_task(i, self._blue_keeper, 0.0) for i in range(cfg.n_blue)]
        if start.carrier >= 0:  # -1: yellow's kick-off (kickoff_team="yellow")
            tasks[start.carrier] = Task(TaskKind.INTERCEPT)
        if not cfg.persist_statistics:
            self.pass_statistics.reset()
        stats_source = cfg.statistics_source
        self._ep = Episode(
            opponents=opponents,
            their_markers=self._their_markers(opponents),
            ledger=EpisodeLedger(
                game=cfg.game,
                tracking=self._tracking,
                zones=self._zones,
                statistics=self.pass_statistics if stats_source == "ground_truth" else None,
            ),
            anchors=start.blue_pos.copy(),
            tasks=tasks,
            positions=start.blue_pos.copy(),
            commanded=[None] * cfg.n_blue,
            start_time=sim.time,
            held_since=sim.time,
            last_weighted=reward_from_tally(StepTally(), cfg.reward)[1],
        )
        # the last episode's decision must not steer this one's warm-up (its carrier shifts
        # the positioning targets): a reset starts as from a fresh env
        self._decision = None
        self._tracker.reset()
        self._tracker.statistics = self.pass_statistics if stats_source == "tracker" else None
        if self.yellow_team is not None:
            self.yellow_team.reset(-start.yellow_pos, sim.time, cfg.persist_statistics)
        self._warm_up(start.carrier)
        self._decision = self._decide()
        ta.decide_yellow(self)
        observations, infos = self._observations(), self._infos()
        if self.render_mode == "human":
            self.render()
        return observations, infos

    def step(
        self, actions: Mapping[str, Any]
    ) -> tuple[
        dict[str, dict[str, NDArray[Any]]],
        dict[str, float],
        dict[str, bool],
        dict[str, bool],
        dict[str, dict[str, Any]],
    ]:
        """Decode actions → tasks and skills → physics frames → events and rules → pipeline →
        observations → rewards (module docstring)."""
        intents, yellow_intents = self._decode(actions)
        ta.act_yellow(self, yellow_intents)
        ep, decision = self._episode(), self._current_decision()
        ep.tasks, plans = assign.assign(
            ep.tasks, intents, decision, self._blue_keeper, self._behaviour, self._sim_time
        )
        ep.ledger.plans.update(plans)
        if self._replanning.period:
            ep.preparing = start_preparation(decision, intents, plans, ep, self._pipeline)
        tally = StepTally()
        self._run_frames(tally)
        ep.steps += 1
        self._decision = self._decide()
        ta.decide_yellow(self)
        reward, ep.last_weighted = reward_from_tally(tally, self.config.reward)
        ep.last_tally = tally
        max_steps = self.config.max_decision_steps
        terminated, truncated = ep.ledger.episode_end(
            self._time_up(), max_steps is not None and ep.steps >= max_steps
        )
        observations, infos = self._observations(), self._infos()
        agents = list(self.agents)
        if terminated or truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return (
            observations,
            ta.team_rewards(self, agents, reward),
            dict.fromkeys(agents, terminated),
            dict.fromkeys(agents, truncated),
            infos,
        )

    def _decode(self, actions: Mapping[str, Any]) -> tuple[dict[int, Intent], dict[int, Intent]]:
        if not self.agents:
            raise ValueError("the episode is over (or reset() was not called); call reset() first")
        return ta.decode_both(self, actions, self._current_decision().slots)

    # ------------------------------------------------------------------ frames
    def _run_frames(self, tally: StepTally) -> None:
        """Advance physics frames until a decision is due (event mode) or one control period
        passed (fixed mode), or the episode ends."""
        cfg = self.config
        ep = self._episode()
        cap = cfg.frames_per_period if cfg.decision == "fixed" else round(cfg.max_step_time * 60)
        for frame in range(cap):
            gained = self._frame(tally)
            if ep.ledger.terminal or self._time_up():
                return
            if cfg.decision == "event" and (
                gained
                or assign.carrier_must_choose(ep.tasks, self._sim_time, cfg.hold_time)
                or ta.yellow_must_decide(self)
            ):
                return
            if cfg.decision == "fixed" and frame + 1 >= cap:
                return

    def _frame(self, tally: StepTally | None) -> bool:
        """One physics frame; whether a decision is due (we gained the ball, a pass aborted)."""
        sim, referee = self._require()
        ep = self._episode()
        clock = self.clock
        t0 = clock()
        blue, yellow = self._worlds()
        self._update_tasks(blue)
        aborted = self._replan(blue)
        planned = self._current_plan()
        # Ball work (kick, receive, intercept, hold) is commanded every frame; positioning and
        # moves at 20 Hz or when the task changes (commands persist in the simulator), which
        # saves two thirds of the skill calls without changing what a robot is doing.
        replan = ep.frames % 3 == 0
        for i, task in enumerate(ep.tasks):
            if replan or task.kind in assign.BALL_WORK or ep.commanded[i] is not task:
                command = bh.task_command(task, blue, i, ep.positions[i], self._behaviour)
                sim.set_command("blue", i, command)
                ep.commanded[i] = task
        t1 = clock()
        yellow_commands = ep.opponents.commands(yellow, self._rng)
        if self.yellow_team is not None:
            yellow_commands = self.yellow_team.commands(
                yellow, sim.possession, ep.ledger.control, yellow_commands, self._pipeline,
                self._rng, self._sim_time,
            )  # fmt: skip
        sim.set_commands("yellow", yellow_commands, team_frame=True)
        t2 = clock()
        self._observed = None
        events = sim.step(self._rng)
        events += referee.update(sim, events)
        t3 = clock()
        ep.frames += 1
        self._frames_total += 1
        if self._recording is not None and ep.frames % self._record_every == 0:
            self._recording.append(self._draw())
        for listener in self.frame_listeners:
            listener(sim, referee)
        prof = self.profile
        prof["behaviour"] += t1 - t0
        prof["opponents"] += t2 - t1
        prof["physics"] += t3 - t2
        gained = self._account(events, tally) or aborted
        t4 = clock()
        # The tracker sees what the pipeline sees (issue 6: kicks detected and matched on the
        # observed ball alone).
        for tracked in self._tracker.update(self._observed_world(), planned):
            ep.tracked.append(tracked.to_dict())
        prof["tracking"] += clock() - t4
        return gained

    def _replan(self, world: WorldState) -> bool:
        """Re-plan the pass being prepared (:func:`~ssl_env.replan.replan_episode`, timed as
        ``pipeline``); whether it was aborted."""
        ep, t0 = self._episode(), self.clock()
        stats = self.pass_statistics if self.config.dynamic_scoring else None
        holder, now = self._require()[0].possession, self._sim_time
        args = (self._pipeline, self._rng, stats, self._replanning, now)
        aborted = ep.preparing is not None and replan_episode(ep, world, holder, *args)
        self.profile["pipeline"] += self.clock() - t0
        return aborted

    def _current_plan(self) -> Pass | None:
        """The pass our team intends to play in this frame (taken before the frame's physics,
        so a kick in this frame still has its plan buffered): the plan of the robot executing
        a pass task (it may lose dribbler contact for a frame while it turns), else the
        selector's pass while its shooter holds the ball, else ``None``."""
        sim, _ = self._require()
        ep = self._episode()
        for i, task in enumerate(ep.tasks):
            if task.kind is TaskKind.PASS:
                return ep.ledger.plans.get(i)
        holder = sim.possession
        p = ep.selected_pass
        if holder is not None and holder[0] == "blue" and p is not None and p.shooter == holder[1]:
            return p
        return None

    def _warm_up(self, carrier: int) -> None:
        """Let the starting carrier take the ball (at most 1 s) before the first decision."""
        sim, _ = self._require()
        for _ in range(60 if carrier >= 0 else 0):
            if sim.possession == ("blue", carrier):
                break
            self._frame(None)
            if self._episode().ledger.terminal:
                break

    def _observed_world(self) -> WorldState:
        """Our observation of the current simulator state (attacking frame): one snapshot per
        physics frame, with observation noise drawn from the env's rng and latency applied,
        shared by the tracker, our skills, the opponents (mirrored) and the pipeline, so every
        consumer sees the same (noisy, delayed) vision frame. Taken after a frame's physics
        and rules, it stays valid until the next frame's physics (nothing between changes the
        simulator)."""
        if self._observed is None:
            sim, referee = self._require()
            self._observed = blue_world(
                sim,
                referee.game_state("blue"),
                self._blue_keeper,
                self._yellow_keeper,
                rng=self._rng,
                their_markers=self._episode().their_markers,
            )
        return self._observed

    def _their_markers(self, opponents: OpponentTeam) -> NDArray[np.bool_]:
        """(m,) the yellow robots our pipeline treats as man markers: the scripted markers,
        none when the TIGERs team defends for yellow (it does not man-mark)."""
        team = self.yellow_team
        if team is not None and team.defence == "tigers":
            return np.zeros(self.config.n_yellow, dtype=bool)
        return marker_flags(opponents.roles, self.config.opponent_markers)

    def _worlds(self) -> tuple[WorldState, WorldState]:
        """The frame's snapshots for blue and yellow (each in its attacking frame)."""
        sim, referee = self._require()
        blue = self._observed_world()
        holder = sim.possession
        yellow = mirrored_world(
            blue,
            referee.game_state("yellow"),
            ball_handler=holder[1] if holder is not None and holder[0] == "yellow" else None,
        )
        return blue, yellow

    def _update_tasks(self, world: WorldState) -> None:
        """Per-frame bookkeeping: expire kicks and missed passes, pick the robot that fetches a
        loose ball, refresh the positioning targets every 0.1 s."""
        sim, _ = self._require()
        ep = self._episode()
        now, holder, keeper = self._sim_time, sim.possession, self._blue_keeper
        ep.tasks = assign.expire(ep.tasks, holder, keeper, self._behaviour.kick_timeout, now)
        ongoing = ep.ledger.ongoing
        if ongoing is not None and ongoing.is_over(now, world.ball_speed):
            assign.free_receiver(ep.tasks, ep.ledger.end_pass(now), keeper, now)
        ep.tasks = assign.assign_ball_getter(
            ep.tasks, world, holder, ep.ledger.ongoing is not None, keeper, now
        )
        if ep.frames % 6 == 0:
            ep.positions = assign.positions(
                world,
                ep.anchors,
                None if self._decision is None else self._decision.carrier,
                self.config.region,
                self.config.game,
                keeper,
                self._behaviour,
            )

    # ------------------------------------------------------------------ events
    def _account(self, events: list[Any], tally: StepTally | None) -> bool:
        """Account one frame's events (:class:`~ssl_env.accounting.EpisodeLedger`) and carry
        out the task changes and restarts they cause; returns whether we gained the ball."""
        sim, _ = self._require()
        ep = self._episode()
        ledger = ep.ledger
        now = self._sim_time
        counting = tally is not None
        t = tally if tally is not None else StepTally()
        gained = False
        for ev in events:
            last = sim.last_touch
            reaction = ledger.on_event(
                ev,
                t,
                counting,
                now,
                ep.tasks,
                last is not None and last[0] == "blue",
                lambda i: sim.robot_pos("blue")[i],
            )
            gained |= reaction.gained
            if self.yellow_team is not None:
                self.yellow_team.on_event(ev, now, -sim.robot_pos("yellow"))
            self._react(reaction, now)
        region = self.config.region
        left = not ledger.terminal and region is not None and ball_left(sim.ball_xy(), region)
        last = sim.last_touch
        ledger.end_frame(t, counting, left, last is not None and last[0] == "blue", sim.possession)
        return gained

    def _react(self, reaction: Reaction, now: float) -> None:
        """Carry out a :class:`~ssl_env.accounting.Reaction` (in its documented order)."""
        ep = self._episode()
        keeper = self._blue_keeper
        assign.free_receiver(ep.tasks, reaction.free_receiver, keeper, now)
        if reaction.hold is not None:
            ep.tasks[reaction.hold] = Task(TaskKind.HOLD, since=now)
            ep.held_since = now
        if reaction.release is not None:
            ep.tasks[reaction.release] = assign.default_task(reaction.release, keeper, now)
        if reaction.restart is not None and self.config.game:
            self._tracker.reset()  # the ball is placed anew: not a kick the tracker should see
            ep.tasks = [assign.default_task(i, keeper, now) for i in range(self.config.n_blue)]
            if reaction.kickoff_for is not None:
                self._kickoff("yellow" if reaction.kickoff_for == "blue" else "blue")
            else:
                clear_restart_spot(self._require()[0])

    def _kickoff(self, team: str) -> None:
        """Re-place everybody for a kick-off of ``team`` (games only)."""
        sim, referee = self._require()
        kickoff_placement(sim, sample_start(self.config, self._rng, kickoff_team=team))
        referee.start(Stage.KICKOFF, team)

    def _time_up(self) -> bool:
        elapsed = self._sim_time - self._episode().start_time
        return elapsed >= self.config.max_episode_time - 1e-9

    # ------------------------------------------------------------------ decision
    def _decide(self) -> Decision:
        """Run the pipeline once on the observed world (with our ball handler) and build every
        agent's slots, observation, mask and heuristic action (:func:`~ssl_env.decision.decide`)."""
        sim, _ = self._require()
        ep = self._episode()
        cfg = self.config
        clock = self.clock
        t0 = clock()
        holder = sim.possession
        carrier = holder[1] if holder is not None and holder[0] == "blue" else None
        getter = next((i for i, t in enumerate(ep.tasks) if t.kind is TaskKind.INTERCEPT), None)
        handler = carrier if carrier is not None else getter
        world = self._observed_world()
        if handler is not None and handler != world.ball_handler:
            world = with_ball_handler(world, handler)
        # our robots' commanded targets: the raters follow their bang-bang paths (issue 13 §1)
        world = with_our_targets(
            world, [sim.command("blue", i).target_pos for i in range(cfg.n_blue)]
        )
        stats = self.pass_statistics if cfg.dynamic_scoring else None
        output = self._pipeline.run(world, previous=ep.previous, rng=self._rng, stats=stats)
        ep.previous = output
        t1 = clock()
        now = self._sim_time
        ongoing = ep.ledger.ongoing
        decision = decide(
            output,
            world,
            carrier,
            ep.tasks,
            config=cfg,
            layout=self.layout,
            behaviour=self._behaviour,
            selection=self._pipeline.config.selection,
            previous_selected=ep.selected_pass,
            our_keeper=self._blue_keeper,
            their_keeper=self._yellow_keeper,
            holder=holder,
            control=ep.ledger.control,
            receiver=-1 if ongoing is None else int(ongoing.receiver),
            elapsed=now - ep.start_time,
            held_for=now - ep.held_since,
        )
        ep.selected_pass = decision.selected_pass
        t2 = clock()
        self.profile["pipeline"] += t1 - t0
        self.profile["observation"] += t2 - t1
        self.decision_count += 1
        return decision

    # ------------------------------------------------------------------ outputs
    def _observations(self) -> dict[str, dict[str, NDArray[Any]]]:
        blue = self.possible_agents[: self.config.n_blue]
        obs = agent_observations(self._current_decision(), blue, self.agents)
        return obs | ta.yellow_observations(self)

    def _infos(self) -> dict[str, dict[str, Any]]:
        ep, d = self._episode(), self._current_decision()
        events, pass_events = ep.ledger.take_reports()
        tracked, ep.tracked = ep.tracked, []
        common = {
            "reward_components": dict(ep.last_weighted),
            "tally": ep.last_tally.as_dict(),
            "events": events,
            "stats": dict(ep.ledger.stats),
            "time": self._sim_time - ep.start_time,
            "decision_steps": ep.steps,
            "end_reason": ep.ledger.end_reason,
            "pass_events": pass_events,
            "tracked_passes": tracked,
        }
        blue = self.possible_agents[: self.config.n_blue]
        if self.infos_mode == "numeric":
            infos = numeric_agent_infos(d, self._numeric_infos, blue, self.agents, common)
        else:
            infos = agent_infos(d, blue, self.agents, common)
        return infos | ta.yellow_infos(self, common)

    # ------------------------------------------------------------------ render / misc
    def render(self) -> NDArray[np.uint8] | None:
        """``rgb_array``: an (H, W, 3) uint8 frame; ``human``: draw to a pygame window."""
        if self.render_mode is None:
            return None
        frame = self._draw()
        return frame if self.render_mode == "rgb_array" else None

    def _draw(self) -> NDArray[np.uint8]:
        if self._renderer is None:
            from ssl_env.render import Renderer

            self._renderer = Renderer(self.field, human=self.render_mode == "human")
        frame: NDArray[np.uint8] = self._renderer.draw(self.snapshot())
        return frame

    def start_recording(self, every: int = 2) -> None:
        """Collect a rendered frame every ``every`` physics frames (2: 30 fps) from now on."""
        if self.render_mode != "rgb_array":
            raise ValueError("recording needs render_mode='rgb_array'")
        if not isinstance(every, int) or every < 1:
            raise ValueError(f"every must be a positive int (physics frames), got {every!r}")
        self._recording, self._record_every = [], every

    def stop_recording(self) -> list[NDArray[np.uint8]]:
        """Stop recording; returns the frames collected since :meth:`start_recording`."""
        frames, self._recording = self._recording or [], None
        return frames

    def snapshot(self) -> dict[str, Any]:
        """What the renderer draws (:func:`ssl_env.render.snapshot_of`)."""
        from ssl_env.render import snapshot_of

        sim, _ = self._require()
        d, ep = self._decision, self._episode()
        elapsed = self._sim_time - ep.start_time if d is not None else 0.0
        return snapshot_of(sim, d, ep.ledger.ongoing, elapsed, self.config.name)

    def close(self) -> None:
        """Close the render window, if any."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    @property
    def physics_frames(self) -> int:
        """Physics frames (1/60 s) simulated by this env since it was made."""
        return self._frames_total

    def active_agent(self) -> str | None:
        """The agent that has to decide in single-agent use (:func:`~ssl_env.decision.
        active_robot`); ``None`` after the episode ended."""
        if not self.agents:
            return None
        robot = active_robot(self._current_decision(), self._episode().tasks, self._blue_keeper)
        return self.possible_agents[robot]

    def state(self) -> NDArray[np.float64]:
        """Global state: the blue robot 0 observation vector without masks (float64), in
        :attr:`state_space`; ``ValueError`` before the first ``reset()``."""
        if self._sim is None:
            raise ValueError("reset() was not called; call reset() first")
        return np.asarray(self._current_decision().observations[0], dtype=np.float64)

    @property
    def _sim_time(self) -> float:
        sim, _ = self._require()
        return float(sim.time)

    def _require(self) -> tuple[Simulation, Referee]:
        if self._sim is None or self._referee is None:
            raise ValueError("call reset() before using the environment")
        return self._sim, self._referee

    def _episode(self) -> Episode:
        if self._ep is None:
            raise ValueError("call reset() before using the environment")
        return self._ep

    def _current_decision(self) -> Decision:
        if self._decision is None:
            raise ValueError("call reset() before using the environment")
        return self._decision


def parallel_env(
    scenario: str | ScenarioConfig = "pass_3v2", render_mode: str | None = None, **overrides: Any
) -> SslParallelEnv:
    """The PettingZoo ``ParallelEnv`` of ``scenario`` (module docstring, contract)."""
    return SslParallelEnv(scenario, render_mode=render_mode, **overrides)


def env(
    scenario: str | ScenarioConfig = "pass_3v2", render_mode: str | None = None, **overrides: Any
) -> AECEnv:
    """The AEC version of :func:`parallel_env` (:class:`ssl_env.aec.SslAecEnv`: PettingZoo's
    ``parallel_to_aec`` that validates each action at the step that receives it)."""
    from ssl_env.aec import SslAecEnv  # imports this module

    aec: AECEnv = SslAecEnv(parallel_env(scenario, render_mode=render_mode, **overrides))
    return aec


__all__ = [
    "FRAME_DT",
    "REGION_CANDIDATE_MARGIN",
    "RENDER_MODES",
    "STAGES",
    "Episode",
    "SslParallelEnv",
    "blue_world",
    "env",
    "mirrored_world",
    "parallel_env",
]
