"""Pass raters (spec §9). Every rater maps a batch of passes to scores in [0, 1]."""

from __future__ import annotations

import enum


class PassRating(enum.Enum):
    """The independent scores every pass gets (paper §2.3, spec §9)."""

    PASSABILITY = "passability"
    PRESSURE = "pressure"
    INTERCEPTION = "interception"
    GOAL_KICK = "goal_kick"
    REDIRECT_GOAL_KICK = "redirect_goal_kick"
    FINISHER = "finisher"


__all__ = ["PassRating"]
