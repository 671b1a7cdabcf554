"""Goal-kick raters (spec §9.5–9.7): angle ranges of their goal not covered by moving obstacles.

(implementation in progress)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heuristics.passes import PassBatch

if TYPE_CHECKING:
    from heuristics.rating.context import RatingContext

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class AngleRangeConfig:
    """AngleRangeRater parameters (spec §9.5)."""

    max_horizon: float = 2.0
    time_for_bot_to_react: float = 0.12
    probably_a_goal_angle: float = 0.3
    max_opponent_reaction_vel: float = 1.5
    time_before_reaction_usage_factor: float = 0.1
    none_optimal_drive_factor: float = 1.0
    kick_speed: float = 6.5
    obstacle_reaction_time: float = 0.1
    reaction_field_margin: float = 0.36


@dataclass(frozen=True)
class GoalKickConfig:
    """GoalRater parameters (spec §9.5)."""

    best_improvement: float = 0.5
    time_to_kick_factor: float = 0.5
    exclude_shooter_and_receiver: bool = True


@dataclass(frozen=True)
class RedirectConfig:
    """ReflectorRater parameters (spec §9.6)."""

    min_critical_angle: float = 0.9
    max_critical_angle: float = 1.2
    best_improvement: float = 0.5


@dataclass(frozen=True)
class FinisherConfig:
    """FinisherRater parameters (spec §9.7)."""

    best_improvement: float = 0.5
    penalty_factor: float = 0.8
    sampling_step: float = 0.2
    max_dribbling_length: float = 0.87


class GoalKickRater:
    """GOAL_KICK (spec §9.5)."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        raise NotImplementedError


class RedirectGoalKickRater:
    """REDIRECT_GOAL_KICK (spec §9.6)."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        raise NotImplementedError


class FinisherRater:
    """FINISHER (spec §9.7)."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        raise NotImplementedError
