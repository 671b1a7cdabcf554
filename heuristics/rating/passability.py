"""PASSABILITY (paper §2.3, spec §9.1): is the pass physically reasonable to play?

0 if the kick is slower than ``min_pass_speed`` (robots cannot kick that softly), otherwise the
receiving speed mapped linearly from ``worst_receiving_speed`` (0) to ``best_receiving_speed``
(1): slow passes are allowed but lose against faster alternatives.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heuristics.geometry import relative
from heuristics.pass_types import PassBatch

if TYPE_CHECKING:
    from heuristics.rating.context import RatingContext

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class PassabilityConfig:
    """Speeds [m/s] (spec §9.1)."""

    min_pass_speed: float = 1.0
    worst_receiving_speed: float = 0.0
    best_receiving_speed: float = 2.0

    def __post_init__(self) -> None:
        for key in self.__dataclass_fields__:
            if not np.isfinite(getattr(self, key)):
                raise ValueError(f"PassabilityConfig.{key} must be finite")
        if self.best_receiving_speed == self.worst_receiving_speed:
            raise ValueError("PassabilityConfig: best and worst receiving speed must differ")


class PassabilityRater:
    """Spec §9.1, vectorised over passes."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        c = ctx.config.passability
        score = relative(batch.receiving_speed, c.worst_receiving_speed, c.best_receiving_speed)
        result: FloatArray = np.where(batch.kick_speed < c.min_pass_speed, 0.0, score)
        return result
