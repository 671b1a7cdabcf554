"""The names of the scores every pass gets, and their column order.

A small module of its own so that every rater, the pipeline and ``ssl_env`` can import
:class:`PassRating` without importing the rating package's ``__init__`` half way.
"""

from __future__ import annotations

import enum

__all__ = ["RATING_ORDER", "PassRating"]


class PassRating(enum.Enum):
    """The independent scores every pass gets (paper §2.3, spec §9)."""

    PASSABILITY = "passability"
    PRESSURE = "pressure"
    INTERCEPTION = "interception"
    GOAL_KICK = "goal_kick"
    REDIRECT_GOAL_KICK = "redirect_goal_kick"
    FINISHER = "finisher"


RATING_ORDER: tuple[PassRating, ...] = tuple(PassRating)
"""Column order of every (n, 6) score array (``PipelineOutput.score_array``, observations)."""
