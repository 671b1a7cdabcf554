"""PASSABILITY (paper §2.3, spec §9.1): is the pass physically reasonable to play?

0 if the kick is slower than ``min_pass_speed`` (robots cannot kick that softly), otherwise the
receiving speed mapped linearly from ``worst_receiving_speed`` (0) to ``best_receiving_speed``
(1): slow passes are allowed but lose against faster alternatives.
"""

from __future__ import annotations

import numpy as np

from heuristics._types import FloatArray
from heuristics.geometry import relative
from heuristics.pass_types import PassBatch
from heuristics.rating.configs import (  # (re-exported: the rater's own parameters)
    PassabilityConfig as PassabilityConfig,
)
from heuristics.rating.context import RatingContext


class PassabilityRater:
    """Spec §9.1, vectorised over passes."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        c = ctx.config.passability
        score = relative(batch.receiving_speed, c.worst_receiving_speed, c.best_receiving_speed)
        result: FloatArray = np.where(batch.kick_speed < c.min_pass_speed, 0.0, score)
        return result
