"""SSL pass selection: a PettingZoo environment of RoboCup SSL passing (``ssl_pass_v0``).

Our team (blue, attacking +x) plays against scripted opponents (yellow) in a pymunk simulation.
At every decision step each of our robots picks one of the candidates the TIGERs Mannheim pass
pipeline (:mod:`heuristics.pipeline`) generated and rated: the ball carrier a pass, a shot or
holding the ball, every other robot a reception spot or the heuristic positioning.

==================  ===========================================================================
Import              ``ssl_env.parallel_env(scenario="pass_3v2", render_mode=None, **overrides)``;
                    ``ssl_env.env(...)`` (AEC); Gymnasium ``ssl_env/PassSelect-v0``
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

The ``time_elapsed`` weight of the attack scenarios (v0, issue: the reward could be gamed) makes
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
the ball, the carrier's hold (``hold_time``) or a kick attempt expired, or the episode ends
(cap ``max_step_time``). ``decision="fixed"``: a step lasts ``control_period`` (default 0.1 s).
The physics runs at 60 frames/s (with ``PhysicsConfig.substeps`` pymunk steps each); the
pipeline runs once per decision step (its output also gives the other robots' slots and the
heuristic action). Our robots' ball work (kick, receive, intercept, hold) is commanded every
frame, their positioning at 20 Hz. Every frame the simulator is observed once (one
``WorldState`` after the frame's physics and rules, with the observation noise and latency
below); our skills, the opponents (mirrored), the pass tracker and the next decision's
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

``opponent_markers`` (``"reacting"`` default, ``"none"``, ``"all"``) says which opponents the
pipeline's interception rater treats as man-to-man markers, i.e. as moving during the preparation
time before our kick (spec §9.3). By default these are the opponents playing a profile that
re-plans every frame (interceptor, marker, zone; not passive, not the keeper), standing in for the
TIGERs opponent classifier that the spec leaves out; ``"none"`` is the spec's rater with an empty
classifier, which over-rates passes against reacting defenders.

Observation noise and latency (overrides; default 0 = the exact, current state):

======================  ======  ====================================================  ==========
key                     unit    meaning                                               accepted
======================  ======  ====================================================  ==========
``obs_noise_position``  m       std of Gaussian noise on observed robot and ball      [0, 0.5]
                                positions (x, y independently, clipped to the walls)
``obs_noise_velocity``  m/s     std of the noise on observed robot / ball velocities  [0, 5]
``obs_noise_angle``     rad     std of the noise on observed robot orientations       [0, π]
``obs_latency``         s       the observation shows the state this long ago         [0, 1],
                                (whole frames: ``obs_latency * 60`` frames)           k / 60
======================  ======  ====================================================  ==========

Per physics frame there is one observed world (noise drawn from the env's generator, so the
same seed gives the same episode): our robots' skills, the pass tracker, the pipeline input,
the agents' observations and, mirrored, the scripted opponents all read it (one shared vision
system, as in the SSL). Possession (the dribbler's ball sensor), events, rewards, the referee
and the episode end use the true state. A value outside its range, NaN, a bool or a
non-number, or a latency that is not a whole number of frames raises ``ValueError``.

Info
----
Per agent: ``action_mask``, ``heuristic_action`` (what the TIGERs strategy would do,
:func:`~ssl_env.behaviours.heuristic_action`), ``is_carrier``, ``carrier`` (agent id or None),
``selected_phase``, ``shoot_score``, ``reward_components``, ``tally`` (raw components),
``events`` (kinds seen this step), ``stats`` (episode counters: passes attempted / completed,
shots, interceptions, goals, conceded, ball_out, possession_time [s]), ``time`` [s],
``decision_steps``, ``end_reason`` (``goal``, ``conceded``, ``ball_out``, ``left_region``,
``foul``, ``possession_lost``, ``time_limit`` or ``None``), ``pass_events`` (ground truth: our
passes that ended in the step, each ``kick_time``, ``end_time`` [s], ``shooter``, planned
``receiver``, ``target`` [m], ``kick`` (``STRAIGHT``/``CHIP``), the executed ``pass``
(:class:`~heuristics.passes.Pass` or None), ``outcome`` (a
:class:`~heuristics.tracking.PassOutcome` value; success = the intended receiver got the ball
within ``success_target_distance`` of the planned target and ``success_time_tolerance`` of the
planned arrival, paper §3.2 / spec §11) and ``end_robot``) and ``tracked_passes`` (the
:class:`~heuristics.tracking.PassTracker`'s finished ``TrackedPass.to_dict()`` records; the
tracker runs every physics frame on the observed world and our current plan, so
``bench/tracking.py`` can score it against ``pass_events``). ``env.pass_statistics`` holds the
pass success statistics fed to the dynamic interception rating, from the tracker
(``statistics_source="tracker"``, default) or from ``pass_events``
(``statistics_source="ground_truth"``); ``env.profile`` the time per stage (``physics``,
``opponents``, ``behaviour``, ``tracking``, ``pipeline``, ``observation``) of ``env.clock``
(default ``time.perf_counter``, wall time; ``time.process_time`` for CPU time).

The heuristic (TIGERs) team
---------------------------
``info[agent]["heuristic_action"]``: the carrier shoots when the direct goal-shot score reaches
``shoot_threshold``, else plays the phase selector's pass, else holds; at our restarts, as keeper,
or after 3 s with the ball it plays its best slot (or clears). The receiver of the selected pass
moves to its target; everybody else holds (heuristic positioning). Playing these actions for
all agents is the baseline team.

Version history
---------------
* v0: initial release.
* v0 (issue 6): pass statistics from the pass tracker on the observed ball (option
  ``statistics_source``); ``info["pass_events"]`` / ``info["tracked_passes"]``; ground-truth pass
  success by the spec §11 rule (was: any reception by the intended receiver).
* v0 (redirects): a pass planned with receive mode REDIRECT is redirected one-touch at their goal
  by its receiver (was: always stopped).
* v0 (reward): reward component ``time_elapsed`` [s], weight -0.05 in pass_3v2, attack_4v3 and
  freekick_4v4 (always-hold no longer beats attacking; table above).
* v0 (keepaway): keepaway_3v2 has no shoot action (``allow_shoot=False``) and only passes to
  targets inside the play region are candidates (``candidates_in_region=True``); before, the
  heuristic carrier shot at once and most episodes ended by the ball leaving the region.
* v0 (opponents): ``opponent_profile=NAME`` override (every opponent but the keeper plays NAME).
* v0 (vision): observation noise and latency overrides ``obs_noise_position``,
  ``obs_noise_velocity``, ``obs_noise_angle``, ``obs_latency`` (default 0: unchanged); the
  stage ``tracking`` in ``env.profile``; ``env.clock`` selects the profile's clock.
* v0 (reward): ``pass_completed`` weight 0.1 -> 0.02 in pass_3v2, attack_4v3, freekick_4v4 (the
  pass bonus could be farmed).
* v0 (markers): ``opponent_markers`` override, default ``"reacting"``: interceptor, marker and
  zone opponents are man-to-man markers for the interception rating (before: nobody). On
  pass_3v2 the heuristic's passes lost 0.13 of their interception score between decision and
  kick; with the markers they do not (``bench/pass_failures.py``).
"""

from __future__ import annotations

import copy
import dataclasses
import time as _time
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray
from pettingzoo import ParallelEnv  # type: ignore[import-untyped]
from pettingzoo.utils import parallel_to_aec  # type: ignore[import-untyped]
from pettingzoo.utils.env import AECEnv  # type: ignore[import-untyped]

from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS
from heuristics.passes import KickType, Pass
from heuristics.tracking import (
    PassOutcome,
    PassStatistics,
    PassTracker,
    TrackedPass,
    TrackingConfig,
)
from heuristics.world import GameState, WorldState
from heuristics.zones import ZoneGrid
from ssl_env import behaviours as bh
from ssl_env.actions import (
    INTERCEPTION_COLUMN,
    Intent,
    IntentKind,
    SlotTable,
    carrier_slots,
    decode_action,
    receiver_slots,
    validate_action,
)
from ssl_env.behaviours import BehaviourConfig, Task, TaskKind
from ssl_env.observations import (
    N_RATINGS,
    ObservationLayout,
    PassFeatures,
    TeamView,
    build_observations,
)
from ssl_env.opponents import OpponentTeam
from ssl_env.physics import Event, PhysicsConfig, Simulation
from ssl_env.rewards import StepTally, reward_from_tally
from ssl_env.rules import Referee, RulesConfig, Stage
from ssl_env.scenarios import REACTING_PROFILES, ScenarioConfig, make_config, sample_start

if TYPE_CHECKING:
    from heuristics.pipeline import PipelineOutput

RENDER_MODES = ("human", "rgb_array")
FRAME_DT = 1.0 / 60.0
STAGES = ("decide", "behaviour", "opponents", "physics", "tracking", "pipeline", "observation")
"""Profiled stages (``env.profile`` accumulates seconds per stage of ``env.clock``)."""

_BALL_WORK = (
    TaskKind.PASS,
    TaskKind.SHOOT,
    TaskKind.RECEIVE,
    TaskKind.REDIRECT,
    TaskKind.INTERCEPT,
    TaskKind.HOLD,
)
_RECEIVING = (TaskKind.RECEIVE, TaskKind.REDIRECT)
_KICKING = (TaskKind.PASS, TaskKind.SHOOT)
_STATS = (
    "passes_attempted",
    "passes_completed",
    "shots",
    "interceptions",
    "goals",
    "conceded",
    "ball_out",
    "possession_time",
)


REGION_CANDIDATE_MARGIN = 0.3
"""Candidate pass targets stay this far [m] inside the play region (``candidates_in_region``)."""


def _inside_region(
    points: NDArray[np.float64], region: tuple[float, float, float, float], margin: float
) -> NDArray[np.bool_]:
    """(n,) whether points (n, 2) lie inside ``region`` shrunk by ``margin``."""
    x0, x1, y0, y1 = region
    x, y = points[:, 0], points[:, 1]
    inside: NDArray[np.bool_] = (
        (x >= x0 + margin) & (x <= x1 - margin) & (y >= y0 + margin) & (y <= y1 - margin)
    )
    return inside


class SslParallelEnv(ParallelEnv):  # type: ignore[misc]
    """The PettingZoo ``ParallelEnv`` (module docstring). Build with :func:`parallel_env`."""

    metadata: ClassVar[dict[str, Any]] = {
        "name": "ssl_pass_v0",
        "render_modes": list(RENDER_MODES),
        "render_fps": 30,
        "is_parallelizable": True,
    }

    def __init__(
        self,
        scenario: str | ScenarioConfig = "pass_3v2",
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        if render_mode is not None and render_mode not in RENDER_MODES:
            raise ValueError(
                f"render_mode must be None or one of {RENDER_MODES}, got {render_mode!r}"
            )
        self.config = make_config(scenario, **overrides)
        self.render_mode = render_mode
        cfg = self.config
        self.field = cfg.field_geometry
        self.possible_agents: list[str] = list(cfg.agents)
        self.agents: list[str] = []
        self.layout = ObservationLayout(cfg.n_blue, cfg.n_yellow, cfg.n_candidates, self.field)
        self.observation_spaces = {a: self._make_observation_space() for a in self.possible_agents}
        self.action_spaces = {a: spaces.Discrete(cfg.n_actions) for a in self.possible_agents}
        self._behaviour = BehaviourConfig(shoot_threshold=cfg.shoot_threshold)
        self._physics = PhysicsConfig(
            kick_speed_noise=cfg.kick_noise,
            kick_direction_noise=cfg.kick_noise,
            obs_pos_noise=cfg.obs_noise_position,
            obs_vel_noise=cfg.obs_noise_velocity,
            obs_orientation_noise=cfg.obs_noise_angle,
            obs_latency_frames=cfg.obs_latency_frames,
        ).replace(yellow_limits=_scaled_limits(PhysicsConfig().yellow_limits, cfg.opponent_speed))
        self._blue_keeper = 0 if cfg.blue_keeper else None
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
        self.profile = dict.fromkeys(STAGES, 0.0)
        self.clock: Callable[[], float] = _time.perf_counter
        """Clock of :attr:`profile` [s] (``time.process_time`` for CPU time)."""
        self._observed: WorldState | None = None
        self.decision_count = 0
        self.pass_statistics = PassStatistics()
        """Pass success statistics (spec §12) fed to the dynamic interception rating; reset
        every episode unless ``persist_statistics``."""
        self._zones = ZoneGrid(self.field)
        self._tracking = TrackingConfig()
        self._tracker = PassTracker(self.field, self._tracking, self._physics.ball)

    # ------------------------------------------------------------------ spaces
    def _make_observation_space(self) -> spaces.Dict:
        k = self.config.n_actions
        return spaces.Dict(
            {
                "observation": self.layout.space(),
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
        start = sample_start(cfg, self._rng)
        if self._sim is None:
            self._sim = Simulation(self.field, cfg.n_blue, cfg.n_yellow, self._physics)
        self._referee = Referee(
            self.field,
            RulesConfig(),
            blue_keeper=self._blue_keeper,
            yellow_keeper=self._yellow_keeper,
        )
        self._opponents = OpponentTeam(start.roles, keeper=self._yellow_keeper)
        mode = cfg.opponent_markers
        markers = np.array(
            [
                mode == "all" or (mode == "reacting" and r in REACTING_PROFILES)
                for r in self._opponents.roles
            ],
            dtype=bool,
        )
        markers.setflags(write=False)
        self._their_markers = markers
        self._sim.reset(
            start.ball_pos,
            start.blue_pos,
            start.yellow_pos,
            blue_orientation=start.blue_orientation,
            yellow_orientation=start.yellow_orientation,
        )
        self._observed = None
        if start.restart == "kickoff":
            self._referee.start(Stage.KICKOFF, "blue")
        elif start.restart == "free_kick":
            self._referee.start(Stage.FREE_KICK, "blue")
        else:
            self._referee.start(Stage.RUNNING)
        self.agents = list(self.possible_agents)
        self._anchors = start.blue_pos.copy()
        self._tasks = [self._default_task(i, 0.0) for i in range(cfg.n_blue)]
        self._tasks[start.carrier] = Task(TaskKind.INTERCEPT)
        self._positions = self._anchors.copy()
        self._commanded: list[Task | None] = [None] * cfg.n_blue
        self._control: str | None = None
        self._pass: dict[str, Any] | None = None
        self._planned: dict[int, Pass] = {}
        self._held_since = self._sim.time
        if not cfg.persist_statistics:
            self.pass_statistics.reset()
        self._tracker.reset()
        self._tracker.statistics = (
            self.pass_statistics if cfg.statistics_source == "tracker" else None
        )
        self._pass_events: list[dict[str, Any]] = []
        self._tracked: list[dict[str, Any]] = []
        self._selected_pass: Pass | None = None
        self._previous: PipelineOutput | None = None
        self._start_time = self._sim.time
        self._frames = 0
        self._steps = 0
        self._end_reason: str | None = None
        self._terminal = False
        self._stats = dict.fromkeys(_STATS, 0.0)
        self._last_events: list[str] = []
        self._last_tally = StepTally()
        self._last_weighted = reward_from_tally(self._last_tally, cfg.reward)[1]
        self._warm_up(start.carrier)
        self._decision = self._decide()
        observations = self._observations()
        infos = self._infos()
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
        intents = self._decode(actions)
        self._assign(intents)
        tally = StepTally()
        self._run_frames(tally)
        self._steps += 1
        self._decision = self._decide()
        reward, weighted = reward_from_tally(tally, self.config.reward)
        self._last_tally, self._last_weighted = tally, weighted
        terminated, truncated = self._episode_end()
        observations, infos = self._observations(), self._infos()
        agents = list(self.agents)
        if terminated or truncated:
            self.agents = []
        if self.render_mode == "human":
            self.render()
        return (
            observations,
            dict.fromkeys(agents, reward),
            dict.fromkeys(agents, terminated),
            dict.fromkeys(agents, truncated),
            infos,
        )

    # ------------------------------------------------------------------ actions
    def _decode(self, actions: Mapping[str, Any]) -> dict[int, Intent]:
        """Validate every action (before any state change) and decode it; missing agents hold."""
        if not self.agents:
            raise ValueError("the episode is over (or reset() was not called); call reset() first")
        if not isinstance(actions, Mapping):
            raise ValueError(
                f"actions must be a mapping agent id → action, got {type(actions).__name__}"
            )
        n_actions = self.config.n_actions
        chosen: dict[int, int] = {}
        for agent, action in actions.items():
            if agent not in self.action_spaces:
                raise ValueError(f"unknown agent {agent!r}; accepted: {self.possible_agents}")
            chosen[self.possible_agents.index(agent)] = validate_action(action, n_actions, agent)
        slots = self._decision["slots"]
        return {i: decode_action(a, slots[i]) for i, a in chosen.items()}

    def _assign(self, intents: Mapping[int, Intent]) -> None:
        """Turn intents into tasks; a pass also sends its receiver to the target (last, so it
        overrides the receiver's own choice)."""
        now = self._sim_time
        output = self._decision["output"]
        passes: list[Task] = []
        kicking: list[int] = []
        redirects: dict[int, bool] = {}
        for robot, intent in sorted(intents.items()):
            task = self._tasks[robot]
            if not self._decision["free"][robot]:
                continue
            carrier = self._decision["carrier"] == robot
            if intent.kind is IntentKind.PASS and output is not None:
                batch, p = output.batch, intent.pass_index
                task = Task(
                    TaskKind.PASS,
                    target=(float(batch.target[p, 0]), float(batch.target[p, 1])),
                    kick=KickType.CHIP if bool(batch.is_chip[p]) else KickType.STRAIGHT,
                    speed=float(batch.kick_speed[p]),
                    receiver=int(batch.receiver[p]),
                    since=now,
                )
                passes.append(task)
                kicking.append(robot)
                self._planned[robot] = batch.get(p)
                if bool(batch.redirect[p]):
                    redirects[robot] = True
            elif intent.kind is IntentKind.SHOOT:
                task = bh.shoot_task(self._decision["shoot_target"], self._behaviour, now)
            elif intent.kind is IntentKind.MOVE:
                target = self._decision["slots"][robot].target[intent.slot]
                task = Task(TaskKind.MOVE, target=(float(target[0]), float(target[1])), since=now)
            else:
                task = Task(TaskKind.HOLD, since=now) if carrier else self._default_task(robot, now)
            self._tasks[robot] = task
        for kicker, task in zip(kicking, passes, strict=True):
            if 0 <= task.receiver < len(self._tasks):
                self._tasks[task.receiver] = self._receive_task(task, redirects.get(kicker), now)

    def _receive_task(self, task: Task, redirect: bool | None, now: float) -> Task:
        """The receiver's task for the pass ``task``: stop the ball at the target, or, for a
        pass planned with receive mode REDIRECT, kick it on in one touch at the best free goal
        target seen from the pass target (:func:`~ssl_env.behaviours.direct_shot`)."""
        if not redirect:
            return Task(TaskKind.RECEIVE, target=task.target, since=now)
        world = self._decision["world"].replace(ball_pos=np.array(task.target))
        _, aim = bh.direct_shot(world, task.receiver, self._behaviour.goal_samples)
        return Task(
            TaskKind.REDIRECT,
            target=task.target,
            aim=(float(aim[0]), float(aim[1])),
            receiver=task.receiver,
            since=now,
        )

    def _default_task(self, robot: int, now: float) -> Task:
        if self._blue_keeper is not None and robot == self._blue_keeper:
            return Task(TaskKind.KEEP_GOAL, since=now)
        return Task(TaskKind.POSITION, since=now)

    # ------------------------------------------------------------------ frames
    def _run_frames(self, tally: StepTally) -> None:
        """Advance physics frames until a decision is due (event mode) or one control period
        passed (fixed mode), or the episode ends."""
        cfg = self.config
        cap = cfg.frames_per_period if cfg.decision == "fixed" else round(cfg.max_step_time * 60)
        for frame in range(cap):
            gained = self._frame(tally)
            if self._terminal or self._time_up():
                return
            if cfg.decision == "event" and (gained or self._carrier_must_choose()):
                return
            if cfg.decision == "fixed" and frame + 1 >= cap:
                return

    def _frame(self, tally: StepTally | None) -> bool:
        """One physics frame; returns whether one of our robots gained the ball."""
        sim, referee = self._require()
        clock = self.clock
        t0 = clock()
        blue_world, yellow_world = self._worlds()
        self._update_tasks(blue_world)
        planned = self._current_plan()
        # Ball work (kick, receive, intercept, hold) is commanded every frame; positioning and
        # moves at 20 Hz or when the task changes (commands persist in the simulator), which
        # saves two thirds of the skill calls without changing what a robot is doing.
        replan = self._frames % 3 == 0
        for i, task in enumerate(self._tasks):
            if replan or task.kind in _BALL_WORK or self._commanded[i] is not task:
                command = bh.task_command(task, blue_world, i, self._positions[i], self._behaviour)
                sim.set_command("blue", i, command)
                self._commanded[i] = task
        t1 = clock()
        sim.set_commands(
            "yellow", self._opponents.commands(yellow_world, self._rng), team_frame=True
        )
        t2 = clock()
        self._observed = None
        events = sim.step(self._rng)
        events += referee.update(sim, events)
        t3 = clock()
        self._frames += 1
        self._frames_total = self.physics_frames + 1
        if self._recording is not None and self._frames % self._record_every == 0:
            self._recording.append(self._draw())
        prof = self.profile
        prof["behaviour"] += t1 - t0
        prof["opponents"] += t2 - t1
        prof["physics"] += t3 - t2
        gained = self._account(events, tally)
        t4 = clock()
        self._track(planned)
        prof["tracking"] += clock() - t4
        return gained

    def _current_plan(self) -> Pass | None:
        """The pass our team intends to play in this frame (taken before the frame's physics,
        so a kick in this frame still has its plan buffered): the plan of the robot executing
        a pass task (it may lose dribbler contact for a frame while it turns), else the
        selector's pass while its shooter holds the ball, else ``None``."""
        sim, _ = self._require()
        for i, task in enumerate(self._tasks):
            if task.kind is TaskKind.PASS:
                return self._planned.get(i)
        holder = sim.possession
        p = self._selected_pass
        if holder is not None and holder[0] == "blue" and p is not None and p.shooter == holder[1]:
            return p
        return None

    def _track(self, planned: Pass | None) -> None:
        """Feed the frame's observed world (the one the pipeline sees) and our plan to the pass
        tracker (issue 6: kick detection and matching from the observed ball alone); finished
        passes go to ``info["tracked_passes"]`` and, with ``statistics_source="tracker"``,
        into ``pass_statistics``."""
        world = self._observed_world()
        for tracked in self._tracker.update(world, planned):
            self._tracked.append(tracked.to_dict())

    def _warm_up(self, carrier: int) -> None:
        """Let the starting carrier take the ball (at most 1 s) before the first decision."""
        sim, _ = self._require()
        for _ in range(60):
            if sim.possession == ("blue", carrier):
                break
            self._frame(None)
            if self._terminal:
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
                their_markers=self._their_markers,
            )
        return self._observed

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
        now = self._sim_time
        holder = sim.possession
        for i, task in enumerate(self._tasks):
            if task.kind in _KICKING and now - task.since > self._behaviour.kick_timeout:
                self._tasks[i] = (
                    Task(TaskKind.HOLD, since=now)
                    if holder == ("blue", i)
                    else (self._default_task(i, now))
                )
            elif task.kind is TaskKind.HOLD and holder != ("blue", i):
                self._tasks[i] = self._default_task(i, now)
        if self._pass is not None and (
            now > self._pass["deadline"] or (world.ball_speed < 0.2 and now > self._pass["eta"])
        ):
            self._end_pass()
        self._assign_ball_getter(world, holder)
        if self._frames % 6 == 0:
            self._refresh_positions(world)

    def _assign_ball_getter(self, world: WorldState, holder: tuple[str, int] | None) -> None:
        now = self._sim_time
        stage_ok = world.game_state not in (
            GameState.FREE_KICK_THEM,
            GameState.KICKOFF_THEM,
            GameState.STOP,
        )
        busy = any(t.kind in _KICKING for t in self._tasks)
        need = (
            stage_ok and self._pass is None and not busy and (holder is None or holder[0] != "blue")
        )
        current = [i for i, t in enumerate(self._tasks) if t.kind is TaskKind.INTERCEPT]
        if not need:
            for i in current:
                self._tasks[i] = self._default_task(i, now)
            return
        candidates = np.arange(world.n_ours)
        if self._blue_keeper is not None and world.n_ours > 1:
            in_area = bool(self.field.in_our_penalty_area(world.ball_pos[None], margin=0.0)[0])
            if in_area:
                candidates = np.array([self._blue_keeper])
            else:
                candidates = candidates[candidates != self._blue_keeper]
        dist = np.linalg.norm(world.our_pos[candidates] - world.ball_pos, axis=1)
        best = int(candidates[int(np.argmin(dist))])
        if current and current[0] in candidates:
            here = float(np.linalg.norm(world.our_pos[current[0]] - world.ball_pos))
            if here < float(dist.min()) + 0.2:  # hysteresis: switch only for a clearly closer one
                best = current[0]
        for i in current:
            if i != best:
                self._tasks[i] = self._default_task(i, now)
        if self._tasks[best].kind is not TaskKind.INTERCEPT:
            self._tasks[best] = Task(TaskKind.INTERCEPT, since=now)

    def _refresh_positions(self, world: WorldState) -> None:
        region = self.config.region or (
            -self.field.half_length,
            self.field.half_length,
            -self.field.half_width,
            self.field.half_width,
        )
        carrier = self._decision["carrier"] if hasattr(self, "_decision") else None
        robots = np.arange(world.n_ours, dtype=np.int64)
        anchors = self._anchors.copy()
        if self.config.game:
            anchors[:, 0] = np.clip(anchors[:, 0] + world.ball_pos[0], region[0], region[1])
        self._positions = bh.positioning_targets(
            world, robots, anchors, carrier, region, self._behaviour
        )
        if self._blue_keeper is not None:
            self._positions[self._blue_keeper] = bh.keeper_target(
                self.field, world.ball_pos, self._behaviour.keeper_distance
            )

    # ------------------------------------------------------------------ events
    def _account(self, events: list[Event], tally: StepTally | None) -> bool:
        """Update tasks, possession, counters and the episode end from one frame's events."""
        sim, _ = self._require()
        now = self._sim_time
        gained = False
        counting = tally is not None
        t = tally if tally is not None else StepTally()
        for ev in events:
            if counting:
                self._last_events.append(ev.kind)
            if ev.kind == "kick" and ev.team == "blue" and ev.robot is not None:
                task = self._tasks[ev.robot]
                if task.kind is TaskKind.PASS:
                    self._stats["passes_attempted"] += counting
                    self._start_pass(ev.robot, task, now)
                elif task.kind is TaskKind.SHOOT:
                    self._stats["shots"] += counting
                self._tasks[ev.robot] = self._default_task(ev.robot, now)
            elif ev.kind in ("capture", "pass_received", "interception") and ev.robot is not None:
                if ev.team == "blue":
                    gained = True
                    outcome = PassOutcome.WRONG_RECEIVER
                    if self._pass is not None and ev.robot != self._pass["kicker"]:
                        t.pass_completed += 1
                        self._stats["passes_completed"] += counting
                        if ev.robot == self._pass["receiver"]:
                            outcome = self._judge_reception(ev.robot, now)
                    self._end_pass(outcome, ("ours", ev.robot))
                    self._control = "blue"
                    if ev.details.get("redirect"):
                        # one-touch redirect: the ball is kicked on at once (a shot), nobody
                        # holds it, so this is not a decision point
                        self._stats["shots"] += counting
                        self._tasks[ev.robot] = self._default_task(ev.robot, now)
                        gained = False
                        continue
                    self._tasks[ev.robot] = Task(TaskKind.HOLD, since=now)
                    self._held_since = now
                elif ev.team == "yellow" and self._control != "yellow":
                    if self._control == "blue" or self._pass is not None:
                        t.possession_lost += 1
                        self._stats["interceptions"] += counting
                        if not self.config.game:
                            self._end("possession_lost")
                    self._end_pass(PassOutcome.INTERCEPTED, ("theirs", ev.robot))
                    self._control = "yellow"
            elif ev.kind == "goal":
                scorer = "blue" if ev.team == "blue" else "yellow"
                if scorer == "blue":
                    t.goal += 1
                    self._stats["goals"] += counting
                else:
                    t.conceded += 1
                    self._stats["conceded"] += counting
                self._after_restart("goal" if scorer == "blue" else "conceded", kickoff_for=scorer)
            elif ev.kind == "out":
                if sim.last_touch is not None and sim.last_touch[0] == "blue":
                    t.ball_out += 1
                    self._stats["ball_out"] += counting
                self._after_restart("ball_out")
            elif ev.kind == "foul":
                self._after_restart("foul")
        if not self._terminal and self.config.region is not None and self._ball_left_region():
            if sim.last_touch is not None and sim.last_touch[0] == "blue":
                t.ball_out += 1
                self._stats["ball_out"] += counting
            self._end("left_region")
        t.time_elapsed += FRAME_DT
        if self._control == "blue" and (sim.possession is None or sim.possession[0] == "blue"):
            t.time_held += FRAME_DT
            self._stats["possession_time"] += FRAME_DT * counting
        return gained

    def _start_pass(self, kicker: int, task: Task, now: float) -> None:
        planned = self._planned.pop(kicker, None)
        duration = 2.0 if planned is None else planned.duration
        self._pass = {
            "kicker": kicker,
            "receiver": task.receiver,
            "target": task.target,
            "kick": task.kick,
            "plan": planned,
            "kick_time": now,
            "eta": now + duration,
            "deadline": now + duration + 1.5,
        }

    def _judge_reception(self, receiver: int, now: float) -> PassOutcome:
        """Ground-truth success of a pass that reached its intended receiver, by the rule of
        paper §3.2 / spec §11 (the tracker's :meth:`~heuristics.tracking.PassTracker` test):
        the receiver is within ``success_target_distance`` of the planned target and the ball
        arrived within ``success_time_tolerance`` of kick time + planned duration."""
        assert self._pass is not None
        plan = self._pass["plan"]
        if plan is None:
            return PassOutcome.SUCCESS
        c = self._tracking
        sim, _ = self._require()
        pos = sim.robot_pos("blue")[receiver]
        if float(np.hypot(*(pos - np.asarray(plan.target)))) >= c.success_target_distance:
            return PassOutcome.MISSED_TARGET
        late = now - (self._pass["kick_time"] + plan.duration)
        if late >= c.success_time_tolerance:
            return PassOutcome.TOO_LATE
        if late <= -c.success_time_tolerance:
            return PassOutcome.TOO_EARLY
        return PassOutcome.SUCCESS

    def _end_pass(
        self, outcome: PassOutcome = PassOutcome.TIMEOUT, end_robot: tuple[str, int] | None = None
    ) -> None:
        """Close the ongoing pass, report it in ``info["pass_events"]``, count it in the pass
        statistics (spec §12) when they come from the ground truth, and free the receiver."""
        if self._pass is None:
            return
        ongoing, self._pass = self._pass, None
        plan = ongoing["plan"]
        target = ongoing["target"]
        self._pass_events.append(
            {
                "kick_time": ongoing["kick_time"],
                "end_time": self._sim_time,
                "shooter": ongoing["kicker"],
                "receiver": ongoing["receiver"],
                "target": [float(target[0]), float(target[1])],
                "kick": ongoing["kick"].name,
                "pass": plan,
                "outcome": outcome.value,
                "end_robot": end_robot,
            }
        )
        if plan is not None and self.config.statistics_source == "ground_truth":
            zones = self._zones.zone_of(np.array([plan.source, plan.target]))
            self.pass_statistics.record(
                TrackedPass(
                    pass_=plan,
                    kick_time=ongoing["kick_time"],
                    end_time=self._sim_time,
                    kicker=ongoing["kicker"],
                    outcome=outcome,
                    origin_zone=int(zones[0]),
                    target_zone=int(zones[1]),
                    line_reached_on_time=outcome is PassOutcome.SUCCESS,
                    fit_score=1.0,
                    end_robot=end_robot,
                )
            )
        receiver = ongoing["receiver"]
        if 0 <= receiver < len(self._tasks) and self._tasks[receiver].kind in _RECEIVING:
            self._tasks[receiver] = self._default_task(receiver, self._sim_time)

    def _after_restart(self, reason: str, kickoff_for: str | None = None) -> None:
        """Non-game scenarios end here; games restart (kick-off after a goal)."""
        self._end_pass(PassOutcome.OUT)
        if self.config.game:  # the ball is placed anew: not a kick the tracker should see
            self._tracker.reset()
        self._control = None
        if not self.config.game:
            self._end(reason)
            return
        now = self._sim_time
        self._tasks = [self._default_task(i, now) for i in range(self.config.n_blue)]
        if kickoff_for is not None:
            self._kickoff("yellow" if kickoff_for == "blue" else "blue")
        else:
            self._clear_restart_spot()

    def _clear_restart_spot(self, distance: float = 0.5) -> None:
        """Move robots off the spot where the referee just placed the ball (games only).

        The referee puts the ball on the restart position regardless of robots standing there;
        a real team would make room, so a robot within reach of the ball is moved to the first
        free place (clear of every other robot) on rings of ``distance`` [m] and more around the
        ball, starting straight away from it, before play goes on.
        """
        sim, _ = self._require()
        state = sim.get_state()
        ball = state.ball_pos3[:2]
        n_blue = state.blue_pos.shape[0]
        pos = np.concatenate([state.blue_pos, state.yellow_pos])
        near = np.linalg.norm(pos - ball, axis=1) < ROBOT_RADIUS + BALL_RADIUS + 0.05
        if not near.any():
            return
        inside = self.field.rect_with_boundary.with_margin(-2 * ROBOT_RADIUS)
        for g in np.flatnonzero(near):
            away = pos[g] - ball
            base = float(np.arctan2(away[1], away[0])) if np.hypot(*away) > 1e-6 else np.pi
            angles = base + np.deg2rad(np.array([0, 30, -30, 60, -60, 90, -90, 135, -135, 180]))
            others = np.delete(pos, g, axis=0)
            for radius in (distance, distance + 0.25, distance + 0.5):
                spots = ball + radius * np.column_stack([np.cos(angles), np.sin(angles)])
                ok = inside.contains(spots)
                gaps = np.linalg.norm(spots[:, None] - others[None], axis=2).min(axis=1)
                ok &= gaps > 2 * ROBOT_RADIUS + 0.05
                if ok.any():
                    pos[g] = spots[int(np.argmax(ok))]
                    break
        sim.set_state(
            dataclasses.replace(state, blue_pos=pos[:n_blue], yellow_pos=pos[n_blue:]),
            keep_commands=True,
        )

    def _kickoff(self, team: str) -> None:
        """Re-place everybody for a kick-off of ``team`` (games only)."""
        sim, referee = self._require()
        start = sample_start(self.config, self._rng, kickoff_team=team)
        blue, yellow = start.blue_pos, start.yellow_pos
        sim.reset(
            np.zeros(2),
            blue,
            yellow,
            blue_orientation=np.zeros(self.config.n_blue),
            yellow_orientation=np.full(self.config.n_yellow, np.pi),
            time=sim.time,
        )
        referee.start(Stage.KICKOFF, team)

    def _end(self, reason: str) -> None:
        if not self._terminal:
            self._terminal = True
            self._end_reason = reason

    def _ball_left_region(self) -> bool:
        sim, _ = self._require()
        region = self.config.region
        assert region is not None
        x, y = sim.ball_xy()
        m = BALL_RADIUS
        return bool(
            x < region[0] - m or x > region[1] + m or y < region[2] - m or y > region[3] + m
        )

    def _carrier_must_choose(self) -> bool:
        now = self._sim_time
        for task in self._tasks:
            if task.kind is TaskKind.HOLD and now - task.since >= self.config.hold_time:
                return True
        return False

    def _time_up(self) -> bool:
        return self._sim_time - self._start_time >= self.config.max_episode_time - 1e-9

    def _episode_end(self) -> tuple[bool, bool]:
        cfg = self.config
        if self._terminal:
            return True, False
        if self._time_up() or (
            cfg.max_decision_steps is not None and self._steps >= cfg.max_decision_steps
        ):
            self._end_reason = "time_limit"
            return False, True
        return False, False

    # ------------------------------------------------------------------ decision
    def _decide(self) -> dict[str, Any]:
        """Run the pipeline once and build every agent's slots, observation, mask and the
        heuristic action."""
        sim, _ = self._require()
        cfg = self.config
        clock = self.clock
        t0 = clock()
        holder = sim.possession
        carrier = holder[1] if holder is not None and holder[0] == "blue" else None
        getter = next((i for i, t in enumerate(self._tasks) if t.kind is TaskKind.INTERCEPT), None)
        handler = carrier if carrier is not None else getter
        world = self._observed_world()
        if handler is not None and handler != world.ball_handler:
            # a valid index of ours into a valid snapshot: no re-validation (WorldState.replace)
            world = _trusted_world({**world.__dict__, "ball_handler": int(handler)})
        stats = self.pass_statistics if cfg.dynamic_scoring else None
        output = self._pipeline.run(world, previous=self._previous, rng=self._rng, stats=stats)
        self._previous = output
        t1 = clock()
        batch = output.batch
        scores = np.asarray(output.score_array, dtype=np.float64).reshape(len(batch), N_RATINGS)
        selected = output.selected
        shooters = batch.shooter
        if cfg.candidates_in_region and cfg.region is not None and len(batch):
            # Passes out of the play region end the episode, so they are no candidates; the phase
            # selector then chooses among the passes that stay inside (same rule for every agent).
            inside = _inside_region(batch.target, cfg.region, REGION_CANDIDATE_MARGIN)
            shooters = np.where(inside, batch.shooter, -1)
            if selected is not None and not inside[selected]:
                from heuristics.selection import select  # the pipeline is imported lazily

                keep = np.flatnonzero(inside)
                sub, _ = select(
                    batch.take(keep),
                    {r: v[keep] for r, v in output.scores.items()},
                    world.game_state,
                    self._selected_pass,
                    self._pipeline.config.selection,
                )
                selected = None if sub is None else int(keep[sub])
        self._selected_pass = None if selected is None else batch.get(int(selected))
        shoot_score, shoot_target = 0.0, self.field.their_goal_center
        if carrier is not None:
            shoot_score, shoot_target = bh.direct_shot(world, carrier, self._behaviour.goal_samples)
        free = [self._is_free(i, carrier) for i in range(cfg.n_blue)]
        slots: list[SlotTable] = []
        for i in range(cfg.n_blue):
            if not free[i]:
                slots.append(SlotTable.empty(cfg.n_candidates))
            elif i == carrier:
                slots.append(
                    carrier_slots(
                        scores,
                        batch.target,
                        shooters,
                        i,
                        selected,
                        cfg.n_candidates,
                        shoot_valid=cfg.allow_shoot,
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
                        cfg.n_candidates,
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
        view = self._team_view(world, carrier, shoot_score, shoot_target)
        observations = build_observations(self.layout, view, slots, features)
        masks = np.stack([s.mask() for s in slots])
        must_play = carrier is not None and (
            world.game_state.is_our_restart
            or carrier == self._blue_keeper
            or self._sim_time - self._held_since >= self._behaviour.max_hold_time
        )
        heuristic = [
            bh.heuristic_action(s, selected, shoot_score, cfg.shoot_threshold, must_play)
            for s in slots
        ]
        t2 = clock()
        self.profile["pipeline"] += t1 - t0
        self.profile["observation"] += t2 - t1
        self.decision_count += 1
        return {
            "output": output,
            "carrier": carrier,
            "free": free,
            "slots": slots,
            "shoot_score": shoot_score,
            "shoot_target": shoot_target,
            "observations": observations,
            "masks": masks,
            "heuristic": heuristic,
            "world": world,
        }

    def _is_free(self, robot: int, carrier: int | None) -> bool:
        """Whether the robot's action is used this step (otherwise it follows its task)."""
        task = self._tasks[robot]
        if robot == carrier:
            return task.kind not in _KICKING
        return task.kind in (TaskKind.POSITION, TaskKind.MOVE, TaskKind.HOLD)

    def _team_view(
        self, world: WorldState, carrier: int | None, shoot_score: float, shoot_target: NDArray[Any]
    ) -> TeamView:
        sim, _ = self._require()
        holder = sim.possession
        has_ball = np.zeros(world.n_ours, dtype=bool)
        if carrier is not None:
            has_ball[carrier] = True
        if holder is not None:
            possession = 0 if holder[0] == "blue" else 1
        else:
            possession = {"blue": 0, "yellow": 1}.get(self._control or "", 2)
        elapsed = self._sim_time - self._start_time
        assert world.our_orientation is not None
        return TeamView(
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
            our_keeper=-1 if self._blue_keeper is None else self._blue_keeper,
            their_keeper=-1 if self._yellow_keeper is None else self._yellow_keeper,
            receiver=-1 if self._pass is None else int(self._pass["receiver"]),
            game_state=world.game_state,
            possession=possession,
            time_left=float(np.clip(1.0 - elapsed / self.config.max_episode_time, 0.0, 1.0)),
            shoot_score=shoot_score,
            shoot_target_y=float(shoot_target[1]),
        )

    # ------------------------------------------------------------------ outputs
    def _observations(self) -> dict[str, dict[str, NDArray[Any]]]:
        obs = self._decision["observations"]
        masks = self._decision["masks"]
        return {
            a: {"observation": obs[i].copy(), "action_mask": masks[i].copy()}
            for i, a in enumerate(self.possible_agents)
            if a in self.agents
        }

    def _infos(self) -> dict[str, dict[str, Any]]:
        d = self._decision
        carrier = d["carrier"]
        common = {
            "carrier": None if carrier is None else self.possible_agents[carrier],
            "selected_phase": d["output"].selected_phase if d["output"] is not None else None,
            "shoot_score": float(d["shoot_score"]),
            "reward_components": dict(self._last_weighted),
            "tally": self._last_tally.as_dict(),
            "events": list(self._last_events),
            "stats": dict(self._stats),
            "time": self._sim_time - self._start_time,
            "decision_steps": self._steps,
            "end_reason": self._end_reason,
            "pass_events": list(self._pass_events),
            "tracked_passes": list(self._tracked),
        }
        self._last_events = []
        self._pass_events = []
        self._tracked = []
        return {
            a: {
                **common,
                "action_mask": d["masks"][i].copy(),
                "heuristic_action": int(d["heuristic"][i]),
                "is_carrier": carrier == i,
            }
            for i, a in enumerate(self.possible_agents)
            if a in self.agents
        }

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
        """What the renderer draws: positions, orientations, ball height, candidates, the pass."""
        sim, _ = self._require()
        d = getattr(self, "_decision", None)
        carrier = d["carrier"] if d else None
        candidates = np.zeros((0, 2))
        cand_scores = np.zeros(0)
        selected_target = None
        if d and d["output"] is not None and len(d["output"].batch):
            out = d["output"]
            candidates = out.batch.target
            cand_scores = np.asarray(out.score_array)[:, INTERCEPTION_COLUMN]
            if out.selected is not None:
                selected_target = out.batch.target[out.selected]
        return {
            "ball": sim.ball_pos3.copy(),
            "blue_pos": sim.robot_pos("blue"),
            "blue_orientation": sim.robot_orientation("blue"),
            "yellow_pos": sim.robot_pos("yellow"),
            "yellow_orientation": sim.robot_orientation("yellow"),
            "carrier": carrier,
            "candidates": candidates,
            "candidate_scores": cand_scores,
            "selected_target": selected_target,
            "ongoing_pass": None if self._pass is None else self._pass["target"],
            "time": self._sim_time - self._start_time if d else 0.0,
            "scenario": self.config.name,
        }

    def close(self) -> None:
        """Close the render window, if any."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    @property
    def physics_frames(self) -> int:
        """Physics frames (1/60 s) simulated by this env since it was made."""
        return int(getattr(self, "_frames_total", 0))

    def active_agent(self) -> str | None:
        """The agent that has to decide in single-agent use: the ball carrier, else the robot
        fetching the ball or receiving a pass, else the first field player; ``None`` after the
        episode ended."""
        if not self.agents:
            return None
        carrier = self._decision["carrier"]
        if carrier is not None:
            return str(self.possible_agents[carrier])
        for kind in (TaskKind.INTERCEPT, TaskKind.RECEIVE, TaskKind.REDIRECT):
            for i, task in enumerate(self._tasks):
                if task.kind is kind:
                    return self.possible_agents[i]
        first = 1 if (self._blue_keeper is not None and self.config.n_blue > 1) else 0
        return self.possible_agents[first]

    def state(self) -> NDArray[np.float64]:
        """Global state: the blue robot 0 observation vector without masks (float64)."""
        return np.asarray(self._decision["observations"][0], dtype=np.float64)

    @property
    def _sim_time(self) -> float:
        sim, _ = self._require()
        return float(sim.time)

    def _require(self) -> tuple[Simulation, Referee]:
        if self._sim is None or self._referee is None:
            raise ValueError("call reset() before using the environment")
        return self._sim, self._referee

    # Pickling (subprocess vector envs, branching episodes): a pickled or deep-copied env
    # continues bit-identically to the original for the same actions. Everything else is
    # copied as is (rng, tasks, pass bookkeeping, tracker, previous pipeline output); the
    # simulator carries its pymunk solver state along (Simulation.__getstate__). The renderer
    # is dropped, and the pass pipeline travels as its config's plain data because the
    # selection phase table holds mapping proxies, which do not pickle; the pipeline keeps no
    # state of its own, so rebuilding it loses nothing.
    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_renderer"] = None
        state["_pipeline"] = self._pipeline.config.to_dict()
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        from heuristics.pipeline import PassPipeline, PipelineConfig

        state = dict(state)
        state["_pipeline"] = PassPipeline(PipelineConfig.from_dict(state["_pipeline"]))
        self.__dict__.update(state)

    def __deepcopy__(self, memo: dict[int, Any]) -> SslParallelEnv:
        clone = copy.copy(self)
        memo[id(self)] = clone
        for key, value in self.__dict__.items():
            if key == "_renderer":
                value = None
            elif key != "_pipeline":  # stateless and immutable: shared
                value = copy.deepcopy(value, memo)
            setattr(clone, key, value)
        return clone


_WORLD_FIELDS = frozenset(WorldState.__dataclass_fields__)
_WORLD_ARRAYS = (
    "ball_pos",
    "ball_vel",
    "our_pos",
    "our_vel",
    "their_pos",
    "their_vel",
    "our_orientation",
    "their_orientation",
    "our_angular_vel",
    "their_angular_vel",
    "their_markers",
    "ball_spin",
)
"""The ``WorldState`` fields that hold arrays (or ``None``); frozen read-only."""


def _trusted_world(values: dict[str, Any]) -> WorldState:
    """A ``WorldState`` from values that are already valid (skips ``__post_init__``).

    Building and validating a ``WorldState`` costs about 0.07 ms; the env needs both teams'
    snapshots every physics frame, straight from the simulator, so it skips the checks there.
    ``tests/ssl_env/test_env_parts.py`` checks both fast paths equal ``Simulation.world_state``.
    """
    assert values.keys() == _WORLD_FIELDS
    world = object.__new__(WorldState)
    for key in _WORLD_ARRAYS:
        value = values[key]
        if value is not None:
            value.setflags(write=False)
    # a frozen dataclass without slots keeps its fields in __dict__
    world.__dict__.update(values)
    return world


def blue_world(
    sim: Simulation,
    game_state: GameState,
    our_keeper: int | None,
    their_keeper: int | None,
    rng: np.random.Generator | None = None,
    their_markers: NDArray[np.bool_] | None = None,
) -> WorldState:
    """``sim.world_state("blue", ..., rng=rng)``; without observation noise and latency
    (``PhysicsConfig.obs_*``) the same snapshot built without re-validation. ``rng`` draws the
    noise (required with noise); ``their_markers`` (m,) flags the opponents the pipeline treats
    as man-to-man markers (default none)."""
    cfg = sim.config
    if (
        cfg.obs_pos_noise
        or cfg.obs_vel_noise
        or cfg.obs_orientation_noise
        or (cfg.obs_latency_frames)
    ):
        return sim.world_state(
            "blue",
            game_state,
            our_keeper=our_keeper,
            their_keeper=their_keeper,
            rng=rng,
            their_markers=their_markers,
        )
    ball_pos, ball_vel, ball_z, ball_vel_z, spin = sim.ball_arrays()
    holder = sim.possession
    (our_pos, our_vel, our_ori, our_w), (their_pos, their_vel, their_ori, their_w) = (
        sim.team_arrays()
    )
    n_blue, n_yellow = our_pos.shape[0], their_pos.shape[0]
    return _trusted_world(
        {
            "field": sim.field,
            "ball_pos": ball_pos,
            "ball_vel": ball_vel,
            "our_pos": our_pos,
            "our_vel": our_vel,
            "their_pos": their_pos,
            "their_vel": their_vel,
            "our_orientation": our_ori,
            "their_orientation": their_ori,
            "our_keeper": our_keeper if n_blue else None,
            "their_keeper": their_keeper if n_yellow else None,
            "game_state": game_state,
            "ball_z": ball_z,
            "ball_vel_z": ball_vel_z,
            "time": float(sim.time),
            "our_angular_vel": our_w,
            "their_angular_vel": their_w,
            "our_limits": cfg.blue_limits,
            "their_limits": cfg.yellow_limits,
            "ball_handler": holder[1] if holder is not None and holder[0] == "blue" else None,
            "their_markers": (
                np.zeros(n_yellow, dtype=bool) if their_markers is None else their_markers
            ),
            "ball_spin": spin / cfg.ball.radius,
        }
    )


def mirrored_world(
    world: WorldState, game_state: GameState, ball_handler: int | None
) -> WorldState:
    """``world`` seen by the other team (``WorldState.mirrored``) without re-validation: point
    reflection, orientation + π."""

    assert world.our_orientation is not None and world.their_orientation is not None
    # both teams' orientations + π in one pass (elementwise, the same values)
    both = np.concatenate([world.their_orientation, world.our_orientation])
    turned: NDArray[np.float64] = np.mod(both + 2 * np.pi, 2 * np.pi) - np.pi
    m = world.n_theirs
    return _trusted_world(
        {
            "field": world.field,
            "ball_pos": -world.ball_pos,
            "ball_vel": -world.ball_vel,
            "our_pos": -world.their_pos,
            "our_vel": -world.their_vel,
            "their_pos": -world.our_pos,
            "their_vel": -world.our_vel,
            "our_orientation": turned[:m],
            "their_orientation": turned[m:],
            "our_keeper": world.their_keeper,
            "their_keeper": world.our_keeper,
            "game_state": game_state,
            "ball_z": world.ball_z,
            "ball_vel_z": world.ball_vel_z,
            "time": world.time,
            "our_angular_vel": world.their_angular_vel,
            "their_angular_vel": world.our_angular_vel,
            "our_limits": world.their_limits,
            "their_limits": world.our_limits,
            "ball_handler": ball_handler,
            "their_markers": np.zeros(world.n_ours, dtype=bool),
            "ball_spin": None if world.ball_spin is None else -world.ball_spin,
        }
    )


def _scaled_limits(limits: Any, factor: float) -> Any:
    return dataclasses.replace(
        limits,
        v_max=limits.v_max * factor,
        acc_max=limits.acc_max * factor,
        brk_max=limits.brk_max * factor,
    )


def parallel_env(
    scenario: str | ScenarioConfig = "pass_3v2", render_mode: str | None = None, **overrides: Any
) -> SslParallelEnv:
    """The PettingZoo ``ParallelEnv`` of ``scenario`` (module docstring, contract)."""
    return SslParallelEnv(scenario, render_mode=render_mode, **overrides)


def env(
    scenario: str | ScenarioConfig = "pass_3v2", render_mode: str | None = None, **overrides: Any
) -> AECEnv:
    """The AEC version of :func:`parallel_env` (PettingZoo's ``parallel_to_aec``)."""
    return parallel_to_aec(parallel_env(scenario, render_mode=render_mode, **overrides))


__all__ = ["RENDER_MODES", "STAGES", "SslParallelEnv", "env", "parallel_env"]
