"""The rater registry: one rater object per :class:`PassRating`."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import TYPE_CHECKING, Protocol

import numpy as np

from heuristics.pass_types import PassBatch
from heuristics.rating.angle_range import FinisherRater, GoalKickRater, RedirectGoalKickRater
from heuristics.rating.interception import InterceptionRater
from heuristics.rating.passability import PassabilityRater
from heuristics.rating.pressure import PressureRater
from heuristics.rating.ratings import PassRating

if TYPE_CHECKING:
    from heuristics.rating.context import RatingContext

from heuristics._types import FloatArray


class Rater(Protocol):
    """A pass rater: ``rate(batch, ctx)`` returns ``(n,)`` float64 scores in [0, 1]."""

    def rate(self, batch: PassBatch, ctx: RatingContext) -> FloatArray: ...


RATERS: Mapping[PassRating, Rater] = MappingProxyType(
    {
        PassRating.PASSABILITY: PassabilityRater(),
        PassRating.PRESSURE: PressureRater(),
        PassRating.INTERCEPTION: InterceptionRater(),
        PassRating.GOAL_KICK: GoalKickRater(),
        PassRating.REDIRECT_GOAL_KICK: RedirectGoalKickRater(),
        PassRating.FINISHER: FinisherRater(),
    }
)
"""Every rating → its rater (spec §9: all six are always computed)."""


def validate_batch(batch: PassBatch, ctx: RatingContext) -> None:
    """Raise ``ValueError`` naming the field if ``batch`` cannot be rated in ``ctx``'s world."""
    if not isinstance(batch, PassBatch):
        raise ValueError(f"batch must be a PassBatch, got {type(batch).__name__}")
    if _valid_fast(batch, ctx.world.n_ours):
        return
    # something is wrong (or a sum overflowed): find and name it
    for key in ("source", "target", "kick_vel", "kick_speed", "duration", "receiving_speed"):
        if not np.all(np.isfinite(getattr(batch, key))):
            raise ValueError(f"batch.{key} must be finite")
    for key in ("duration", "receiving_speed", "preparation_time", "kick_speed"):
        values = getattr(batch, key)
        if np.any(~(values >= 0)):
            raise ValueError(f"batch.{key} must be >= 0 and not NaN")
    n_ours = ctx.world.n_ours
    for key in ("shooter", "receiver"):
        idx = getattr(batch, key)
        if np.any((idx < 0) | (idx >= n_ours)):
            raise ValueError(f"batch.{key} must be rows of our_pos (0 <= index < {n_ours})")


def _valid_fast(batch: PassBatch, n_ours: int) -> bool:
    """All checks of :func:`validate_batch` at once, in few numpy calls (called every frame).

    A sum is finite iff every summand is (or it overflowed: then the caller checks each field
    again); a minimum ``>= 0`` is false for negative values and NaN.
    """
    if len(batch) == 0:
        return False
    total = (
        batch.source.sum()
        + batch.target.sum()
        + batch.kick_vel.sum()
        + batch.kick_speed.sum()
        + batch.duration.sum()
        + batch.receiving_speed.sum()
    )
    # (each minimum compared on its own: Python's min() would drop a NaN in second place)
    non_negative = (
        batch.duration.min() >= 0
        and batch.receiving_speed.min() >= 0
        and batch.preparation_time.min() >= 0
        and batch.kick_speed.min() >= 0
    )
    indices = (
        min(batch.shooter.min(), batch.receiver.min()) >= 0
        and max(batch.shooter.max(), batch.receiver.max()) < n_ours
    )
    return bool(np.isfinite(total) and non_negative and indices)


def rate_all(batch: PassBatch, ctx: RatingContext) -> dict[PassRating, FloatArray]:
    """All six scores of every pass, ``{rating: (n,) float64 in [0, 1]}`` in PassRating order.

    Raises ``ValueError`` for batches that do not fit the context (see :func:`validate_batch`).
    """
    validate_batch(batch, ctx)
    return {rating: RATERS[rating].rate(batch, ctx) for rating in PassRating}
