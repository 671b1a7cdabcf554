"""Pass raters (paper §2.3, spec §9). Every rater maps a batch of passes to scores in [0, 1].

Usage, once per frame::

    ctx = RatingContext.build(world, RatingConfig(), stats=None, ball=ball_params)
    scores = rate_all(batch, ctx)                  # {PassRating: (n,) float64 in [0, 1]}
    scores = apply_hysteresis(scores, batch, previous_selected, ctx.config.hysteresis)

Each rater is an object with ``rate(batch, ctx) -> (n,)``; :data:`RATERS` maps every
:class:`PassRating` to its rater. The scores are independent (never mixed, paper §2.3):

==================  ==========================================  =====================
rating              module                                      spec
==================  ==========================================  =====================
PASSABILITY         :mod:`heuristics.rating.passability`        §9.1
PRESSURE            :mod:`heuristics.rating.pressure`           §9.2
INTERCEPTION        :mod:`heuristics.rating.interception`       §9.3, dynamic §9.4
GOAL_KICK           :mod:`heuristics.rating.angle_range`        §9.5
REDIRECT_GOAL_KICK  :mod:`heuristics.rating.angle_range`        §9.6
FINISHER            :mod:`heuristics.rating.angle_range`        §9.7 (approximated)
==================  ==========================================  =====================

Hysteresis (§9.8) is applied afterwards by :func:`apply_hysteresis`; only then may scores
exceed 1. The dynamic interception adaptation reads the session's pass statistics through the
:class:`PassStatsView` protocol.
"""

from __future__ import annotations

from heuristics.rating.angle_range import (
    AngleRangeConfig,
    FinisherConfig,
    GoalKickConfig,
    RedirectConfig,
)
from heuristics.rating.context import (
    BallModel,
    RatingConfig,
    RatingContext,
)
from heuristics.rating.dynamic import DynamicInterceptionConfig, PassStatsView
from heuristics.rating.hysteresis import HysteresisConfig, apply_hysteresis
from heuristics.rating.interception import InterceptionConfig, RateCombination
from heuristics.rating.passability import PassabilityConfig
from heuristics.rating.pressure import PressureConfig
from heuristics.rating.ratings import RATING_ORDER, PassRating
from heuristics.rating.registry import RATERS, Rater, rate_all, validate_batch

__all__ = [
    "RATERS",
    "RATING_ORDER",
    "AngleRangeConfig",
    "BallModel",
    "DynamicInterceptionConfig",
    "FinisherConfig",
    "GoalKickConfig",
    "HysteresisConfig",
    "InterceptionConfig",
    "PassRating",
    "PassStatsView",
    "PassabilityConfig",
    "PressureConfig",
    "RateCombination",
    "Rater",
    "RatingConfig",
    "RatingContext",
    "RedirectConfig",
    "apply_hysteresis",
    "rate_all",
    "validate_batch",
]
