"""PRESSURE (paper §2.3, Fig. 3; spec §9.2): does the pass advance the ball towards their goal?

With source S, target T, half length ``len = L/2`` and width W::

    max_x = 0.75·len ; min_x = max_x·min(S.x/len − 0.35, 0.25)
    x_rating = relative(T.x, min_x, max_x)
    y_rating = 1 − relative(| |T.y| − W/6 |, 0, W/2.5)
    score = min(1, x_rating·max(0.1, y_rating) + max(0, 0.5·T.x)/len)

The lanes at ``|y| = W/6`` are preferred over the centre line and the touch lines, and the
x window moves forward with the source, so a pass backwards from far up the field scores 0.
"""

from __future__ import annotations

import numpy as np

from heuristics._types import FloatArray
from heuristics.pass_types import PassBatch
from heuristics.rating.configs import (  # (re-exported: the rater's own parameters)
    PressureConfig as PressureConfig,
)
from heuristics.rating.context import RatingContext


def pressure(
    source: FloatArray, target: FloatArray, length: float, width: float, config: PressureConfig
) -> FloatArray:
    """Pressure score for sources/targets (..., 2) [m] on a field ``length`` x ``width``."""
    c = config
    half = length / 2
    max_x = c.max_x_fraction * half
    min_x = max_x * np.minimum(source[..., 0] / half - c.source_shift, c.min_x_cap)
    tx, ty = target[..., 0], target[..., 1]
    # relative() with per-element bounds: min_x < max_x always (min_x <= 0.25·max_x).
    x_rating = (np.minimum(np.maximum(tx, min_x), max_x) - min_x) / (max_x - min_x)
    y_dist = np.abs(np.abs(ty) - width / c.lane_width_divisor)
    y_span = width / c.y_falloff_divisor
    y_rating = 1.0 - np.minimum(y_dist, y_span) / y_span
    score = (
        x_rating * np.maximum(c.y_rating_floor, y_rating)
        + np.maximum(0.0, c.forward_bonus * tx) / half
    )
    # (minimum/maximum: np.clip's dispatch costs more than the work at tens of passes)
    result: FloatArray = np.minimum(np.maximum(score, 0.0), 1.0)
    return result


class PressureRater:
    """Spec §9.2, vectorised over passes."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray:
        """(n,) scores in [0, 1]."""
        f = ctx.world.field
        return pressure(batch.source, batch.target, f.length, f.width, ctx.config.pressure)
