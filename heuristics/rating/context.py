"""Per-frame rating context and the configuration tree of all raters (spec §9).

:meth:`RatingContext.build` is called once per frame. It selects the robots the raters look at
(spec §9 ``PassRatingCalc``):

* **considered bots** = every robot of both teams except our keeper (goal-kick obstacles);
* **interception bots** = considered bots minus their keeper.

and prepares everything that does not depend on the passes: the slow/fast moving-robot tables of
the interception rater (batched over robots), the dynamic-interception adjustments from the pass
statistics, the zone grid.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import lru_cache
from typing import Any

import numpy as np

from heuristics._core.bang_bang import PATH_COLS
from heuristics._types import BoolArray, FloatArray, IntArray
from heuristics.ball import BallParams
from heuristics.bang_bang import _sync_paths_trusted
from heuristics.rating.configs import (
    AngleRangeConfig,
    FinisherConfig,
    GoalKickConfig,
    InterceptionConfig,
    PassabilityConfig,
    PressureConfig,
    RedirectConfig,
)
from heuristics.rating.dynamic import DynamicInterceptionConfig, PassStatsView, stats_adjustments
from heuristics.rating.hysteresis import HysteresisConfig
from heuristics.rating.robots import InterceptionBots
from heuristics.world import WorldState
from heuristics.zones import ZoneGrid, ZoneGridConfig

BallModel = BallParams
"""The ball parameters the raters use (an alias, so ``rating`` needs no ball types of its own)."""


@dataclass(frozen=True)
class RatingConfig:
    """All rater parameters (spec §9 defaults); every part is a frozen dataclass."""

    passability: PassabilityConfig = field(default_factory=PassabilityConfig)
    pressure: PressureConfig = field(default_factory=PressureConfig)
    interception: InterceptionConfig = field(default_factory=InterceptionConfig)
    dynamic: DynamicInterceptionConfig = field(default_factory=DynamicInterceptionConfig)
    angle_range: AngleRangeConfig = field(default_factory=AngleRangeConfig)
    goal_kick: GoalKickConfig = field(default_factory=GoalKickConfig)
    redirect: RedirectConfig = field(default_factory=RedirectConfig)
    finisher: FinisherConfig = field(default_factory=FinisherConfig)
    hysteresis: HysteresisConfig = field(default_factory=HysteresisConfig)
    zones: ZoneGridConfig = field(default_factory=ZoneGridConfig)

    def __post_init__(self) -> None:
        for key, expected in _PART_TYPES.items():
            value = getattr(self, key)
            if not isinstance(value, expected):
                raise ValueError(
                    f"RatingConfig.{key} must be a {expected.__name__}, got {type(value).__name__}"
                )


_PART_TYPES: dict[str, type] = {
    "passability": PassabilityConfig,
    "pressure": PressureConfig,
    "interception": InterceptionConfig,
    "dynamic": DynamicInterceptionConfig,
    "angle_range": AngleRangeConfig,
    "goal_kick": GoalKickConfig,
    "redirect": RedirectConfig,
    "finisher": FinisherConfig,
    "hysteresis": HysteresisConfig,
    "zones": ZoneGridConfig,
}


@dataclass(frozen=True, eq=False)
class ConsideredBots:
    """Robots the raters consider (both teams, our keeper excluded), struct of arrays.

    Shapes ``(k,)`` / ``(k, 2)``: ``pos``, ``vel`` [m, m/s]; ``is_ours`` (team); ``index`` (row in
    ``our_pos`` or ``their_pos``); ``v_max``, ``acc_max`` [m/s, m/s²] movement limits;
    ``is_their_keeper``; ``is_marker`` (opponent man-to-man marker, spec §9.3); ``paths``
    (k, PATH_COLS) the bang-bang trajectory of each own robot with a known commanded target
    (``WorldState.our_targets``; flag column 0 = 1.0, layout of
    :func:`heuristics._core.bang_bang.axis_position`), all zeros (unknown) otherwise.
    """

    pos: FloatArray
    vel: FloatArray
    is_ours: BoolArray
    index: IntArray
    v_max: FloatArray
    acc_max: FloatArray
    is_their_keeper: BoolArray
    is_marker: BoolArray
    paths: FloatArray

    def __len__(self) -> int:
        return int(self.pos.shape[0])

    @classmethod
    def from_world(cls, world: WorldState) -> ConsideredBots:
        """Spec §9 ``consideredBots``: all robots except our keeper (order: ours, then theirs)."""
        ours = np.arange(world.n_ours)
        if world.our_keeper is not None:
            ours = ours[ours != world.our_keeper]
        theirs = np.arange(world.n_theirs)
        n_o, n_t = len(ours), len(theirs)
        assert world.their_markers is not None
        pos = np.concatenate([world.our_pos[ours], world.their_pos]).reshape(-1, 2)
        vel = np.concatenate([world.our_vel[ours], world.their_vel]).reshape(-1, 2)
        return cls(
            pos=pos,
            vel=vel,
            is_ours=np.concatenate([np.ones(n_o, bool), np.zeros(n_t, bool)]),
            index=np.concatenate([ours, theirs]).astype(np.int64),
            v_max=np.concatenate(
                [np.full(n_o, world.our_limits.v_max), np.full(n_t, world.their_limits.v_max)]
            ),
            acc_max=np.concatenate(
                [np.full(n_o, world.our_limits.acc_max), np.full(n_t, world.their_limits.acc_max)]
            ),
            is_their_keeper=np.concatenate(
                [
                    np.zeros(n_o, bool),
                    theirs == (-1 if world.their_keeper is None else world.their_keeper),
                ]
            ),
            is_marker=np.concatenate([np.zeros(n_o, bool), world.their_markers.astype(bool)]),
            paths=_own_paths(world, ours, pos[:n_o], vel[:n_o], n_o + n_t),
        )


def _own_paths(
    world: WorldState, ours: IntArray, pos: FloatArray, vel: FloatArray, k: int
) -> FloatArray:
    """(k, PATH_COLS) path rows of the considered bots (own robots ``ours`` first, at ``pos``,
    ``vel`` (n_o, 2)): the synchronous bang-bang trajectory (spec §4.2, our limits) towards
    each known commanded target, zeros elsewhere (unknown: constant velocity)."""
    paths = np.zeros((k, PATH_COLS))
    if world.our_targets is None or ours.size == 0:
        return paths
    target = world.our_targets[ours]
    known = np.flatnonzero(np.isfinite(target[:, 0]))
    if known.size == 0:
        return paths
    lim = world.our_limits
    sync = _sync_paths_trusted(pos[known], target[known], vel[known], lim.v_max, lim.acc_max)
    paths[known, 0] = 1.0
    paths[known, 1:] = sync.rows()
    return paths


@lru_cache(maxsize=16)
def _obstacle_config(interception: InterceptionConfig, reaction_time: float) -> InterceptionConfig:
    """The interception config with the goal-kick obstacles' reaction time (cached: replacing
    and validating a dataclass every frame costs more than building the robot tables)."""
    return replace(interception, fast_reaction_time=reaction_time)


@dataclass(frozen=True, eq=False)
class RatingContext:
    """Everything the raters need besides the passes, built once per frame.

    Attributes:
        world: the frame.
        config: the rater parameters.
        ball: ball-model parameters (must be the ones the passes were created with).
        bots: the considered bots (goal-kick obstacles).
        intercept: the interception rater's robot tables (considered bots minus their keeper).
        scoring_factor_offset: dynamic-interception offset of the scoring factor (§9.4).
        zone_bonus: (10, 10) dynamic zone bonus, or ``None`` (dynamic off or no statistics).
        zones: the zone grid of the field.
        obstacle_table: fast-robot table of the considered bots with the goal-kick obstacle
            reaction time (spec §9.5 MovingObstacleGen), one row per considered bot.
        cache: per-batch intermediate results shared between raters (e.g. the goal-kick
            angle ranges of sources and targets), keyed by name and checked by batch identity.
    """

    world: WorldState
    config: RatingConfig
    ball: BallParams
    bots: ConsideredBots
    intercept: InterceptionBots
    scoring_factor_offset: float
    zone_bonus: FloatArray | None
    zones: ZoneGrid
    obstacle_table: FloatArray
    cache: dict[str, Any] = field(default_factory=dict, repr=False)

    @classmethod
    def build(
        cls,
        world: WorldState,
        config: RatingConfig | None = None,
        stats: PassStatsView | None = None,
        ball: BallParams | None = None,
    ) -> RatingContext:
        """Prepare one frame. ``ball`` defaults to ``BallParams()`` (pass the pipeline's)."""
        if not isinstance(world, WorldState):
            raise ValueError(f"world must be a WorldState, got {type(world).__name__}")
        config = RatingConfig() if config is None else config
        if not isinstance(config, RatingConfig):
            raise ValueError(f"config must be a RatingConfig, got {type(config).__name__}")
        ball = BallParams() if ball is None else ball
        if not isinstance(ball, BallParams):
            raise ValueError(f"ball must be a BallParams, got {type(ball).__name__}")
        if stats is not None and not isinstance(stats, PassStatsView):
            raise ValueError(
                "stats must provide n_passes, n_successful, zone_successful and zone_failed"
            )
        bots = ConsideredBots.from_world(world)
        offset, bonus = stats_adjustments(stats, config.dynamic)
        keep = np.flatnonzero(~bots.is_their_keeper)
        obstacles = InterceptionBots.build(
            pos=bots.pos,
            vel=bots.vel,
            is_ours=np.zeros(len(bots), dtype=bool),
            index=bots.index,
            v_max=bots.v_max,
            acc_max=bots.acc_max,
            is_marker=np.zeros(len(bots), dtype=bool),
            config=_obstacle_config(config.interception, config.angle_range.obstacle_reaction_time),
        )
        # same robot constants, the interception rater's teams and reaction times
        intercept = obstacles.subset(
            keep, bots.is_ours[keep], bots.is_marker[keep], config.interception, bots.paths
        )
        return cls(
            world=world,
            config=config,
            ball=ball,
            bots=bots,
            intercept=intercept,
            scoring_factor_offset=offset,
            zone_bonus=bonus,
            zones=ZoneGrid(world.field, config.zones),
            obstacle_table=obstacles.table,
        )
