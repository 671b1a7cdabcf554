"""Named scenario presets (DESIGN.md contract: ``SCENARIOS``, a mapping name → config).

A scenario is a frozen :class:`ScenarioConfig`. ``ssl_env.parallel_env(scenario=NAME, **overrides)``
starts from ``SCENARIOS[NAME]`` and replaces the fields named in ``overrides``
(:func:`make_config`); an unknown scenario name or override key raises ``ValueError`` naming it and
listing what is accepted. Every start is randomised from the generator seeded in ``reset``
(:mod:`ssl_env.env` draws the positions; the config only holds the ranges).

Units are SI (m, s); regions are ``(x_min, x_max, y_min, y_max)`` in the field frame of the blue
team (our team, attacking +x).
"""

from __future__ import annotations

import dataclasses
import math
import types
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from heuristics.geometry import BALL_RADIUS, CENTER_TO_DRIBBLER, Field
from heuristics.validation import check_numbers
from ssl_env.starts import StartState, _clip_box, sample_start

if TYPE_CHECKING:
    from ssl_env.physics import PhysicsConfig

Region = tuple[float, float, float, float]
"""(x_min, x_max, y_min, y_max) [m] in the blue team's field frame."""

DecisionMode = Literal["event", "fixed"]
StartKind = Literal["attack", "keepaway", "free_kick", "kickoff"]


class UnknownOverrideError(ValueError, TypeError):
    """An unknown override key (keyword argument) for a scenario.

    Both a ``ValueError`` (as documented) and a ``TypeError`` (what Python raises for an unexpected
    keyword argument, and what clients such as TorchRL's ``GymEnv`` catch to retry without the
    keywords the env does not take).
    """


OPPONENT_PROFILES = ("interceptor", "passive", "marker", "zone", "keeper", "anticipating")
"""Scripted opponent profiles an opponent slot may draw from (see :mod:`ssl_env.opponents`)."""

DECISION_MODES = ("event", "fixed")
ATTACK_TIME_WEIGHT = -0.05
"""Reward per simulated second in the attack scenarios (pass_3v2, attack_4v3, freekick_4v4):
without it a team that always holds the ball scores 0 (the clock runs out) and beats attacking
play, whose possession losses cost -1 (measured: hold 0.0, heuristic -0.48 on 20 seeds of
pass_3v2); with it holding for a whole episode costs -1 as well."""

ATTACK_PASS_WEIGHT = 0.02
"""Reward per completed pass in the attack scenarios: a small shaping term. At 0.1 it could be
farmed: a learned pass_3v2 policy passed safely around for the whole episode (18 of 19 passes,
+1.8 from passes, -1.0 from time = +0.8, about a goal's worth), scoring fewer goals than the
heuristic (0.19 vs 0.28 per episode on seeds 5000-5099) but a higher return. At 0.02 passing out
the clock earns about -0.6, between losing the ball (-1) and scoring (+1 minus the time)."""

STATISTICS_SOURCES = ("tracker", "ground_truth")

OPPONENT_MODES = ("scripted", "heuristic", "heuristic_attack", "agents")
"""Accepted values of :attr:`ScenarioConfig.opponent_mode` (override ``opponents=NAME``)."""
KICKOFF_TEAMS = ("blue", "yellow", "alternate")
"""Accepted values of :attr:`ScenarioConfig.kickoff_team`."""
OPPONENT_MARKER_MODES = ("reacting", "none", "all")
"""Accepted values of :attr:`ScenarioConfig.opponent_markers`."""

REACTING_PROFILES = frozenset({"interceptor", "marker", "zone"})
"""Scripted profiles that re-plan every frame from the ball and our robots, so they also move
during the preparation time before our kick (a passive opponent and the keeper on its arc do
not chase our receivers). ``anticipating`` (issue 14) re-plans too but is left out on purpose:
it is a lane cutter, not a man marker, so the rater's marker model does not describe it, and
an opponent the pipeline under-rates is the case dynamic scoring exists for (``opponent_markers
="all"`` models it as a marker; measured in docs/results.md §3)."""

# --- opponent presets (issue 14 §2) ----------------------------------------------------------
OPPONENT_PRESETS: Mapping[str, Mapping[str, Any]] = types.MappingProxyType(
    {
        # every field player cuts the carrier's likely pass lanes, same robot limits as ours
        "strong": types.MappingProxyType(
            {"opponent_profile": "anticipating", "opponent_speed": 1.0}
        ),
    }
)
"""``opponent_preset=NAME`` → the overrides it stands for (explicit overrides win). ``strong``:
the static phase selector completes fewer than 70 % of its passes on ``attack_4v3`` against it
(docs/results.md §3)."""


def _apply_opponent_preset(overrides: dict[str, Any]) -> None:
    """Replace ``overrides["opponent_preset"]`` by the overrides it stands for (in place)."""
    name = overrides.pop("opponent_preset", None)
    if name is None:
        return
    if not isinstance(name, str) or name not in OPPONENT_PRESETS:
        raise ValueError(f"opponent_preset must be one of {sorted(OPPONENT_PRESETS)}, got {name!r}")
    explicit_pools = "opponents" in overrides or "opponent_profile" in overrides
    for key, value in OPPONENT_PRESETS[name].items():
        if key == "opponent_profile" and explicit_pools:
            continue
        overrides.setdefault(key, value)


# ----------------------------------------------------------------------------------------------

MAX_OBS_NOISE_POSITION = 0.5
"""Largest accepted ``obs_noise_position`` [m] (SSL vision errs by millimetres to centimetres)."""
MAX_OBS_NOISE_VELOCITY = 5.0
"""Largest accepted ``obs_noise_velocity`` [m/s]."""
MAX_OBS_NOISE_ANGLE = float(np.pi)
"""Largest accepted ``obs_noise_angle`` [rad]."""
MAX_OBS_LATENCY = 1.0
"""Largest accepted ``obs_latency`` [s] (60 frames; real vision + network is ~20-100 ms)."""
MIN_OPPONENT_SPEED = 0.05
"""Smallest accepted ``opponent_speed`` (keeps the scaled limits above
``heuristics.world.MIN_ROBOT_LIMIT``)."""
MAX_OPPONENT_SPEED = 1.5
"""Largest accepted ``opponent_speed`` (scale of the opponents' speed and accelerations): the
physics' contact look-ahead assumes no robot is faster than 5 m/s (``_ROBOT_SPEED_BOUND``), and
1.5 x 3 m/s = 4.5 m/s leaves a margin for being pushed. Soaked with ``bench/soak.py`` (6,000
frames each of attack_4v3 and game_6v6, docs/results.md §4): clean at 1.5; at 2.0 balls reached
14 m/s in game_6v6; at 1,000 the fuzzing found 161 m/s balls and 11 cm overlaps."""
START_KINDS = ("attack", "keepaway", "free_kick", "kickoff")


@dataclass(frozen=True)
class RewardWeights:
    """Weights of the named reward components; reward = Σ weight · component.

    Components (raw values, all ≥ 0, reported per step in ``info[agent]["reward_components"]``
    already multiplied by their weight):
        goal: goals we scored in the step (count).
        conceded: goals they scored (count).
        pass_completed: passes of ours received by the intended or another teammate (count).
        possession_lost: times the opponents gained control of the ball (count).
        ball_out: times the ball left the field, or the scenario's region, last touched by us.
        time_held: time our team had the ball at a dribbler or in a pass between us [s].
        time_elapsed: simulated time that passed [s]; a negative weight in the attack scenarios
            (``pass_3v2``, ``attack_4v3``, ``freekick_4v4``) makes running out the clock with
            the ball cost as much as losing it, so always-hold no longer beats attacking.
    """

    goal: float = 1.0
    conceded: float = -1.0
    pass_completed: float = 0.0
    possession_lost: float = -1.0
    ball_out: float = -1.0
    time_held: float = 0.0
    time_elapsed: float = 0.0

    def __post_init__(self) -> None:
        check_numbers(self)

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """Component names in declaration order."""
        return tuple(cls.__dataclass_fields__)

    @classmethod
    def coerce(cls, value: RewardWeights | Mapping[str, float]) -> RewardWeights:
        """Accept an instance or a mapping of component → weight (missing keys keep defaults)."""
        if isinstance(value, RewardWeights):
            return value
        if not isinstance(value, Mapping):
            raise ValueError(
                f"reward must be a RewardWeights or a mapping of component → weight, got {value!r}"
            )
        unknown = sorted(set(value) - set(cls.names()))
        if unknown:
            raise ValueError(
                f"unknown reward component(s) {unknown}; accepted: {list(cls.names())}"
            )
        for key, weight in value.items():
            if isinstance(weight, bool) or not isinstance(weight, (int, float)):
                raise ValueError(
                    f"reward[{key!r}] must be a real number (int or float, not str or bool), "
                    f"got {weight!r}"
                )
        return cls(**{k: float(v) for k, v in value.items()})


@dataclass(frozen=True)
class ScenarioConfig:
    """Everything that defines an episode. Override any field through ``parallel_env(**overrides)``.

    Attributes:
        name: preset name (informational).
        field: ``"div_a"`` (12 × 9 m) or ``"div_b"`` (9 × 6 m).
        n_blue: our robots (the agents ``blue_0 ...``); ``blue_0`` is the keeper if ``blue_keeper``.
        n_yellow: opponents; ``yellow_0`` is the keeper if ``yellow_keeper``.
        blue_keeper, yellow_keeper: whether robot 0 of that team is a goal keeper.
        opponents: one tuple of profile names per opponent robot; each episode draws one profile
            per robot from its tuple (names in :data:`OPPONENT_PROFILES`).
        start: how robots and ball are placed in ``reset`` (``attack``, ``keepaway``,
            ``free_kick``, ``kickoff``).
        start_region: region for the random start positions of our robots and the ball.
        region: play region; the ball leaving it ends the episode (``None``: the field).
        game: full game: goals restart with a kick-off, the ball going out with a free kick for the
            other team, possession loss does not end the episode.
        decision: ``"event"`` (a step lasts until one of our robots must choose again) or
            ``"fixed"`` (every ``control_period``).
        control_period: length of a fixed-mode step [s], a multiple of the physics frame (1/60 s).
        hold_time: in event mode, how long a "hold" of the ball carrier lasts before it must
            choose again [s].
        max_step_time: cap on the length of one event-mode step [s].
        max_episode_time: episode length after which it is truncated [s].
        max_decision_steps: decision steps after which it is truncated (``None``: no cap).
        n_candidates: K, the number of candidate slots in observation and action.
        shoot_threshold: direct-shot score at which the heuristic behaviour shoots.
        allow_shoot: whether the carrier's shoot action exists (False in keepaway, where there
            is no goal to play for and a shot only leaves the region).
        candidates_in_region: only passes with targets inside ``region`` (0.3 m margin) are
            candidates, and the phase selector chooses among those (keepaway).
        reward: reward weights (a :class:`RewardWeights` or a mapping of overrides).
        kick_noise: relative standard deviation of the kick speed and absolute one of the kick
            direction [rad], passed to the physics.
        opponent_speed: scale of the opponents' speed and acceleration limits (1 = defaults),
            in [:data:`MIN_OPPONENT_SPEED`, :data:`MAX_OPPONENT_SPEED`].
        dynamic_scoring: feed our pass statistics to the pipeline's dynamic interception
            rating (spec §9.4); off: the plain interception rating.
        persist_statistics: keep the pass statistics across episodes (TIGERs keep them for a
            whole game); off: they start empty every episode.
        statistics_source: what feeds the pass statistics: ``"tracker"`` (default: the passes
            :class:`heuristics.tracking.PassTracker` detects and judges from the observed ball,
            as on a real robot) or ``"ground_truth"`` (the simulator's pass outcomes).
        pipeline: the pass pipeline's config: ``"paper"`` (default: the paper's four selection
            phases), ``"release"`` (the release's phase table), a
            ``heuristics.pipeline.PipelineConfig`` or a mapping of overrides for
            ``PipelineConfig.from_dict``.
        opponent_markers: which opponents the pipeline's interception rater treats as
            man-to-man markers (spec §9.3: a marker reacts during our preparation time, other
            opponents are assumed to keep their velocity until the kick). ``"reacting"``
            (default): the opponents whose profile is in :data:`REACTING_PROFILES`, a stand-in
            for the TIGERs opponent classifier (which the spec leaves unspecified) that knows
            the scripted profiles; ``"none"``: nobody (the spec's rater with an empty
            classifier); ``"all"``: every opponent. Measured on pass_3v2 (300 seeds,
            ``bench/pass_failures.py``): with ``"none"`` the rating of the passes the
            defender intercepts fell from 0.79 at the decision to 0.29 at the kick.
        opponent_mode: who plays yellow (override ``opponents=NAME``): ``"scripted"`` (the
            profiles of ``opponents``), ``"heuristic"`` (the TIGERs team mirrored, attack and
            defence), ``"heuristic_attack"`` (the TIGERs team while yellow has the ball, the
            scripted profiles otherwise), ``"agents"`` (yellow's robots are PettingZoo agents
            ``yellow_0 ...`` choosing like blue's in yellow's frame); :mod:`ssl_env.teams`.
        yellow_reward_scale: with ``opponents="agents"``, yellow's reward is this factor times
            blue's team reward (default -1: zero-sum; a scenario may say otherwise).
        kickoff_team: who kicks off at the start of a ``start="kickoff"`` episode: ``"blue"``,
            ``"yellow"`` or ``"alternate"`` (blue after an even ``reset`` seed, yellow after an
            odd one, drawn from the generator without a seed): fair two-team games.
        obs_noise_position: standard deviation [m] of the Gaussian noise on every observed
            robot and ball position (x and y independently; 0 = exact), at most
            :data:`MAX_OBS_NOISE_POSITION`.
        obs_noise_velocity: standard deviation [m/s] of the noise on observed robot and ball
            velocities, at most :data:`MAX_OBS_NOISE_VELOCITY`.
        obs_noise_angle: standard deviation [rad] of the noise on observed robot
            orientations, at most :data:`MAX_OBS_NOISE_ANGLE`.
        obs_latency: vision latency [s]: what is observed is the simulator's state this long
            ago; a multiple of the 1/60 s physics frame in [0, :data:`MAX_OBS_LATENCY`]
            (``obs_latency_frames`` frames). Noise and latency apply to the one observed
            world per frame that our robots' skills, the pass tracker, the pipeline, the agents'
            observations and (mirrored) the opponents all read; possession (the dribbler's
            ball sensor), events, rewards and the referee use the true state.
        replan_hz: how often [1/s] the pass being prepared is re-planned (:mod:`ssl_env.replan`:
            same receiver, target moved, ``pass_aborted``); 0: planned once per decision.
    """

    name: str = "custom"
    field: str = "div_b"
    n_blue: int = 3
    n_yellow: int = 2
    blue_keeper: bool = False
    yellow_keeper: bool = True
    opponents: tuple[tuple[str, ...], ...] = (("keeper",), ("interceptor", "marker", "zone"))
    start: StartKind = "attack"
    start_region: Region = (0.3, 3.5, -2.6, 2.6)
    region: Region | None = None
    game: bool = False
    decision: DecisionMode = "event"
    control_period: float = 0.1
    hold_time: float = 0.3
    max_step_time: float = 8.0
    max_episode_time: float = 20.0
    max_decision_steps: int | None = None
    n_candidates: int = 8
    shoot_threshold: float = 0.5
    allow_shoot: bool = True
    candidates_in_region: bool = False
    reward: RewardWeights = dataclasses.field(default_factory=RewardWeights)
    kick_noise: float = 0.02
    opponent_speed: float = 1.0
    dynamic_scoring: bool = True
    persist_statistics: bool = False
    statistics_source: str = "tracker"
    opponent_markers: str = "reacting"
    pipeline: Any = "paper"
    opponent_mode: str = "scripted"
    kickoff_team: str = "blue"
    yellow_reward_scale: float = -1.0
    obs_noise_position: float = 0.0
    obs_noise_velocity: float = 0.0
    obs_noise_angle: float = 0.0
    obs_latency: float = 0.0
    replan_hz: float = 20.0

    def __post_init__(self) -> None:
        from ssl_env.replan import check_replan_hz  # imports ssl_env.decision, which imports us

        set_ = object.__setattr__
        set_(self, "replan_hz", check_replan_hz(self.replan_hz))
        set_(self, "reward", RewardWeights.coerce(self.reward))
        if self.field not in ("div_a", "div_b"):
            raise ValueError(f"field must be 'div_a' or 'div_b', got {self.field!r}")
        for key, low in (("n_blue", 1), ("n_yellow", 0), ("n_candidates", 1)):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise ValueError(f"{key} must be an integer >= {low}, got {value!r}")
        if self.n_blue > 11 or self.n_yellow > 11:
            raise ValueError(f"at most 11 robots per team, got {self.n_blue} / {self.n_yellow}")
        if self.decision not in DECISION_MODES:
            raise ValueError(f"decision must be one of {DECISION_MODES}, got {self.decision!r}")
        if self.start not in START_KINDS:
            raise ValueError(f"start must be one of {START_KINDS}, got {self.start!r}")
        for key in (
            "control_period",
            "hold_time",
            "max_step_time",
            "max_episode_time",
            "opponent_speed",
        ):
            value = getattr(self, key)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
                unit = "" if key == "opponent_speed" else " [s]"
                raise ValueError(f"{key} must be a positive number{unit}, got {value!r}")
            if value == float("inf"):
                raise ValueError(f"{key} must be finite, got {value!r}")
        frames = self.control_period * 60.0
        if abs(frames - round(frames)) > 1e-6:
            raise ValueError(
                f"control_period must be a multiple of the 1/60 s physics frame, "
                f"got {self.control_period!r} (e.g. 0.05, 0.1, 0.2 are accepted)"
            )
        if self.max_decision_steps is not None and (
            isinstance(self.max_decision_steps, bool)
            or not isinstance(self.max_decision_steps, int)
            or self.max_decision_steps < 1
        ):
            raise ValueError(
                f"max_decision_steps must be a positive integer or None, "
                f"got {self.max_decision_steps!r}"
            )
        for key in (
            "blue_keeper",
            "yellow_keeper",
            "game",
            "dynamic_scoring",
            "persist_statistics",
        ):
            if not isinstance(getattr(self, key), bool):
                raise ValueError(f"{key} must be True or False, got {getattr(self, key)!r}")
        if self.statistics_source not in STATISTICS_SOURCES:
            raise ValueError(
                f"statistics_source must be one of {STATISTICS_SOURCES}, "
                f"got {self.statistics_source!r}"
            )
        if self.opponent_mode not in OPPONENT_MODES:
            raise ValueError(
                f"opponents (opponent_mode) must be one of {OPPONENT_MODES} or a tuple of "
                f"profile pools, got {self.opponent_mode!r}"
            )
        scale = self.yellow_reward_scale
        if (
            isinstance(scale, bool)
            or not isinstance(scale, (int, float))
            or not math.isfinite(scale)
        ):
            raise ValueError(f"yellow_reward_scale must be a finite number, got {scale!r}")
        if self.kickoff_team not in KICKOFF_TEAMS:
            raise ValueError(
                f"kickoff_team must be one of {KICKOFF_TEAMS}, got {self.kickoff_team!r}"
            )
        if self.opponent_markers not in OPPONENT_MARKER_MODES:
            raise ValueError(
                f"opponent_markers must be one of {OPPONENT_MARKER_MODES}, "
                f"got {self.opponent_markers!r}"
            )
        for key, high, unit in (
            ("obs_noise_position", MAX_OBS_NOISE_POSITION, "m"),
            ("obs_noise_velocity", MAX_OBS_NOISE_VELOCITY, "m/s"),
            ("obs_noise_angle", MAX_OBS_NOISE_ANGLE, "rad"),
            ("obs_latency", MAX_OBS_LATENCY, "s"),
        ):
            value = getattr(self, key)
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or not 0.0 <= value <= high
            ):
                raise ValueError(f"{key} must be a number in [0, {high:g}] [{unit}], got {value!r}")
            set_(self, key, float(value))
        latency_frames = self.obs_latency * 60.0
        if abs(latency_frames - round(latency_frames)) > 1e-6:
            raise ValueError(
                f"obs_latency must be a multiple of the 1/60 s physics frame, got "
                f"{self.obs_latency!r} (e.g. 0.05 = 3 frames, or 2 / 60)"
            )
        for key, high in (("kick_noise", 0.5), ("shoot_threshold", 1.0)):
            value = getattr(self, key)
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or not 0.0 <= value <= high
            ):
                raise ValueError(f"{key} must be a number in [0, {high:g}], got {value!r}")
        if not MIN_OPPONENT_SPEED <= self.opponent_speed <= MAX_OPPONENT_SPEED:
            raise ValueError(
                f"opponent_speed must be in [{MIN_OPPONENT_SPEED:g}, {MAX_OPPONENT_SPEED:g}] "
                f"(faster opponents break the physics' 1 cm contact budget; slower ones fall "
                f"below the smallest accepted robot limits), got {self.opponent_speed!r}"
            )
        if isinstance(self.pipeline, str):
            if self.pipeline not in ("paper", "release"):
                _pipeline_config(self.pipeline)  # raises, naming what is accepted
        else:  # validated now, so a bad mapping fails at make time, not at reset
            set_(self, "pipeline", _pipeline_config(self.pipeline))
        opponents = tuple(tuple(pool) for pool in self.opponents)
        set_(self, "opponents", opponents)
        if len(opponents) != self.n_yellow:
            raise ValueError(
                f"opponents needs one profile tuple per opponent robot: n_yellow={self.n_yellow}, "
                f"got {len(opponents)}"
            )
        for index, pool in enumerate(opponents):
            bad = [p for p in pool if p not in OPPONENT_PROFILES]
            if not pool or bad:
                raise ValueError(
                    f"unknown opponent profile(s) {bad or 'none given'}; "
                    f"accepted: {list(OPPONENT_PROFILES)}"
                )
            if index > 0 and "keeper" in pool:
                raise ValueError(
                    f"opponents[{index}] may not play 'keeper': only opponent 0 can be the "
                    f"keeper (at most one keeper per team), got {pool!r}"
                )
        if self.yellow_keeper and self.n_yellow == 0:
            raise ValueError(
                "yellow_keeper=True needs an opponent to be the keeper, got n_yellow=0 "
                "(pass yellow_keeper=False)"
            )
        for key in ("start_region", "region"):
            value = getattr(self, key)
            if value is None and key == "region":
                continue
            if (
                isinstance(value, (str, bytes))
                or not isinstance(value, (tuple, list))
                or len(value) != 4
                or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
                    for v in value
                )
            ):
                raise ValueError(
                    f"{key} must be (x_min, x_max, y_min, y_max), four finite numbers [m], "
                    f"got {value!r}"
                )
            region = tuple(float(v) for v in value)
            if not (region[0] < region[1] and region[2] < region[3]):
                raise ValueError(
                    f"{key} must be (x_min, x_max, y_min, y_max) with min < max, got {value!r}"
                )
            fld = self.field_geometry
            if (
                abs(region[0]) > fld.half_length
                or abs(region[1]) > fld.half_length
                or abs(region[2]) > fld.half_width
                or abs(region[3]) > fld.half_width
            ):
                raise ValueError(
                    f"{key} {region} must lie inside the field "
                    f"(|x| <= {fld.half_length}, |y| <= {fld.half_width})"
                )
            set_(self, key, region)
        self._check_start_room()

    def _check_start_room(self) -> None:
        """``start_region`` (clipped 0.25 m inside the field, as :func:`sample_start` does) must
        hold our robots: in the attack / free-kick starts the ball and its kicker (the ball at
        least ``CENTER_TO_DRIBBLER + BALL_RADIUS`` in from the left edge), in the keepaway start
        a corner inset of 0.35 m on each side."""
        if self.start == "kickoff":
            return  # placed in the halves, start_region unused
        box = _clip_box(self.start_region, self.field_geometry)
        width, height = box[1] - box[0], box[3] - box[2]
        need = (
            2 * 0.35 + 0.3 if self.start == "keepaway" else CENTER_TO_DRIBBLER + BALL_RADIUS + 0.01
        )
        if width <= need or height <= 0.0:
            raise ValueError(
                f"start_region {self.start_region} leaves {width:.2f} x {height:.2f} m inside "
                f"the field's 0.25 m margin, too small to place the robots of a {self.start!r} "
                f"start (needs more than {need:.2f} m in x and some room in y)"
            )

    # ------------------------------------------------------------------ derived
    @property
    def field_geometry(self) -> Field:
        """The :class:`~heuristics.geometry.Field` named by ``field``."""
        return Field.from_name(self.field)

    @property
    def pipeline_config(self) -> Any:
        """``pipeline`` as a ``heuristics.pipeline.PipelineConfig`` (imports the pipeline)."""
        return _pipeline_config(self.pipeline)

    @property
    def n_actions(self) -> int:
        """K + 2: K candidate slots, shoot, hold."""
        return self.n_candidates + 2

    @property
    def physics_config(self) -> PhysicsConfig:
        """The simulator's parameters for this scenario: kick noise, observation noise and
        latency, and the opponents' limits scaled by ``opponent_speed`` (the scripted
        opponents': ``RobotLimits.theirs()``; the TIGERs yellow's: blue's)."""
        from ssl_env.physics import PhysicsConfig

        # the TIGERs yellow (opponents="heuristic" / "heuristic_attack" / "agents") drives
        # blue's robots: the same limits, so the two sides are even (docs/decisions.md)
        base = PhysicsConfig()
        tigers = self.opponent_mode != "scripted"
        limits = base.blue_limits if tigers else base.yellow_limits
        factor = self.opponent_speed
        return PhysicsConfig(
            kick_speed_noise=self.kick_noise,
            kick_direction_noise=self.kick_noise,
            obs_pos_noise=self.obs_noise_position,
            obs_vel_noise=self.obs_noise_velocity,
            obs_orientation_noise=self.obs_noise_angle,
            obs_latency_frames=self.obs_latency_frames,
        ).replace(
            yellow_limits=dataclasses.replace(
                limits,
                v_max=limits.v_max * factor,
                acc_max=limits.acc_max * factor,
                brk_max=limits.brk_max * factor,
            )
        )

    @property
    def obs_latency_frames(self) -> int:
        """``obs_latency`` in physics frames (1/60 s)."""
        return round(self.obs_latency * 60.0)

    @property
    def frames_per_period(self) -> int:
        """Physics frames (1/60 s) per fixed-mode step."""
        return round(self.control_period * 60.0)

    @property
    def agents(self) -> tuple[str, ...]:
        """Agent ids ``blue_0 ... blue_{n-1}``, then ``yellow_0 ... yellow_{m-1}`` with
        ``opponents="agents"``."""
        blue = tuple(f"blue_{i}" for i in range(self.n_blue))
        if self.opponent_mode != "agents":
            return blue
        return blue + tuple(f"yellow_{i}" for i in range(self.n_yellow))

    def replace(self, **overrides: Any) -> ScenarioConfig:
        """A copy with ``overrides`` applied; unknown keys raise :class:`UnknownOverrideError`
        (a ``ValueError`` and a ``TypeError``)."""
        accepted = [f.name for f in dataclasses.fields(self)]
        unknown = sorted(set(overrides) - set(accepted))
        if unknown:
            # Python's own wording first: clients match it to drop keywords an env does not take
            names = ", ".join(repr(k) for k in unknown)
            raise UnknownOverrideError(
                f"got an unexpected keyword argument {names}: unknown override key(s) {unknown} "
                f"for scenario {self.name!r}; accepted: {accepted}"
            )
        return dataclasses.replace(self, **overrides)


def _pipeline_config(value: Any) -> Any:
    """``ScenarioConfig.pipeline`` as a ``PipelineConfig`` (imported only here, when needed)."""
    from heuristics.pipeline import PipelineConfig

    if isinstance(value, PipelineConfig):
        return value
    if value == "paper":
        return PipelineConfig.paper()
    if value == "release":
        return PipelineConfig.release()
    if isinstance(value, Mapping):
        return PipelineConfig.from_dict(value)
    raise ValueError(
        f"pipeline must be 'paper', 'release', a PipelineConfig or a mapping for "
        f"PipelineConfig.from_dict, got {value!r}"
    )


def _keepaway_region() -> Region:
    # The classic keepaway benchmark plays in a 20 m square with 3 keepers and 2 takers; scaled to
    # SSL robots (0.18 m vs ~0.6 m for a simulated soccer player) a 3.6 m square keeps the ratio of
    # region size to robot size and to pass length roughly the same.
    return (-1.8, 1.8, -1.8, 1.8)


_ATTACK_REWARD = RewardWeights(pass_completed=ATTACK_PASS_WEIGHT, time_elapsed=ATTACK_TIME_WEIGHT)
_GAME_REWARD = RewardWeights(possession_lost=-0.1, ball_out=-0.1, pass_completed=0.02)

# Every preset is the base (pass_3v2: the default attack on a Division B half) with the fields
# it changes; the class defaults hold the rest.
_PASS_3V2 = ScenarioConfig(
    name="pass_3v2",
    start_region=(0.3, 3.2, -2.6, 2.6),
    region=(0.0, 4.5, -3.0, 3.0),
    reward=_ATTACK_REWARD,
)
_ATTACK_4V3 = dataclasses.replace(
    _PASS_3V2,
    name="attack_4v3",
    field="div_a",
    n_blue=4,
    n_yellow=3,
    opponents=(("keeper",), ("interceptor", "marker"), ("zone", "marker", "passive")),
    start_region=(0.3, 4.0, -4.0, 4.0),
    region=(0.0, 6.0, -4.5, 4.5),
    max_episode_time=25.0,
)
_GAME_6V6 = dataclasses.replace(
    _PASS_3V2,
    name="game_6v6",
    n_blue=6,
    n_yellow=6,
    blue_keeper=True,
    opponents=(
        ("keeper",),
        ("interceptor",),
        ("marker", "zone"),
        ("marker", "zone"),
        ("zone", "passive", "interceptor"),
        ("marker", "interceptor"),
    ),
    start="kickoff",
    start_region=(-4.5, 4.5, -3.0, 3.0),
    region=None,
    game=True,
    max_episode_time=120.0,
    reward=_GAME_REWARD,
)
_PRESETS: dict[str, ScenarioConfig] = {
    "pass_3v2": _PASS_3V2,
    "keepaway_3v2": dataclasses.replace(
        _PASS_3V2,
        name="keepaway_3v2",
        yellow_keeper=False,
        opponents=(("interceptor",), ("interceptor", "marker", "zone")),
        start="keepaway",
        start_region=_keepaway_region(),
        region=_keepaway_region(),
        max_episode_time=60.0,
        allow_shoot=False,
        candidates_in_region=True,
        reward=RewardWeights(
            goal=0.0, conceded=0.0, possession_lost=0.0, ball_out=0.0, time_held=1.0
        ),
    ),
    "attack_4v3": _ATTACK_4V3,
    "freekick_4v4": dataclasses.replace(
        _ATTACK_4V3,
        name="freekick_4v4",
        n_yellow=4,
        opponents=(("keeper",), ("marker",), ("zone", "marker"), ("interceptor", "zone")),
        start="free_kick",
        start_region=(0.5, 4.0, -4.0, 4.0),
        max_episode_time=20.0,
    ),
    "game_6v6": _GAME_6V6,
    "game_11v11": dataclasses.replace(
        _GAME_6V6,
        name="game_11v11",
        field="div_a",
        n_blue=11,
        n_yellow=11,
        opponents=(
            ("keeper",),
            ("interceptor",),
            ("interceptor", "marker"),
            ("marker",),
            ("marker", "zone"),
            ("marker", "zone"),
            ("zone",),
            ("zone",),
            ("zone", "passive"),
            ("passive", "marker"),
            ("interceptor", "zone"),
        ),
        start_region=(-6.0, 6.0, -4.5, 4.5),
    ),
}

SCENARIOS: Mapping[str, ScenarioConfig] = types.MappingProxyType(_PRESETS)
"""Scenario presets by name (contract). ``pass_3v2`` is the default."""

DEFAULT_SCENARIO = "pass_3v2"


def make_config(
    scenario: str | ScenarioConfig = DEFAULT_SCENARIO, **overrides: Any
) -> ScenarioConfig:
    """The preset ``scenario`` (a name in :data:`SCENARIOS` or a config) with ``overrides``.

    Besides the :class:`ScenarioConfig` fields, ``opponent_profile=NAME`` makes every opponent
    but the keeper play profile ``NAME`` (``interceptor``, ``passive``, ``marker``, ``zone``,
    ``anticipating``), and ``opponent_preset=NAME`` applies the overrides of
    :data:`OPPONENT_PRESETS` (overrides given explicitly win over the preset's).
    ``opponents=NAME`` (a string, :data:`OPPONENT_MODES`) sets ``opponent_mode``; a tuple of
    profile pools still sets the ``opponents`` field.

    Raises:
        UnknownOverrideError: an unknown override key (a ``ValueError`` and a ``TypeError``;
            the message lists the accepted keys).
        ValueError: unknown scenario name (the message lists the accepted ones), or an override
            value the config rejects.
    """
    if isinstance(scenario, ScenarioConfig):
        base = scenario
    elif isinstance(scenario, str) and scenario in SCENARIOS:
        base = SCENARIOS[scenario]
    else:
        raise ValueError(f"unknown scenario {scenario!r}; accepted: {sorted(SCENARIOS)}")
    if not overrides:
        return base
    _apply_opponent_preset(overrides)
    if isinstance(overrides.get("opponents"), str):  # opponents="heuristic": who plays yellow
        overrides["opponent_mode"] = overrides.pop("opponents")
    profile = overrides.pop("opponent_profile", None)
    if profile is not None:
        # every opponent except the keeper plays this profile (the scenario's role mix otherwise)
        if profile not in OPPONENT_PROFILES or profile == "keeper":
            field_players = [p for p in OPPONENT_PROFILES if p != "keeper"]
            raise ValueError(f"opponent_profile must be one of {field_players}, got {profile!r}")
        n_yellow = int(overrides.get("n_yellow", base.n_yellow))
        keeper = bool(overrides.get("yellow_keeper", base.yellow_keeper))
        overrides["opponents"] = tuple(
            ("keeper",) if (i == 0 and keeper) else (profile,) for i in range(n_yellow)
        )
    try:
        return base.replace(**overrides)
    except UnknownOverrideError:
        raise
    except TypeError as exc:  # e.g. a wrongly typed nested value caught by dataclasses
        raise ValueError(f"invalid override for scenario {base.name!r}: {exc}") from exc


__all__ = [
    "DEFAULT_SCENARIO",
    "KICKOFF_TEAMS",
    "MAX_OBS_LATENCY",
    "MAX_OBS_NOISE_ANGLE",
    "MAX_OBS_NOISE_POSITION",
    "MAX_OBS_NOISE_VELOCITY",
    "MAX_OPPONENT_SPEED",
    "MIN_OPPONENT_SPEED",
    "OPPONENT_MARKER_MODES",
    "OPPONENT_MODES",
    "OPPONENT_PRESETS",
    "OPPONENT_PROFILES",
    "REACTING_PROFILES",
    "SCENARIOS",
    "RewardWeights",
    "ScenarioConfig",
    "StartState",
    "UnknownOverrideError",
    "make_config",
    "sample_start",
]
