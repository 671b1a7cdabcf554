"""Reward components and their weighted sum.

The env counts what happened during a step in a :class:`StepTally` (frame by frame, from the
physics events and the rules); :func:`reward_from_tally` turns it into the team reward with the
scenario's :class:`~ssl_env.scenarios.RewardWeights`. All our agents get the same (team) reward.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ssl_env.scenarios import RewardWeights


@dataclass
class StepTally:
    """Raw reward components accumulated over one decision step (see :class:`RewardWeights`).

    Counts are events in the step; ``time_held`` and ``time_elapsed`` are in seconds.
    """

    goal: float = 0.0
    conceded: float = 0.0
    pass_completed: float = 0.0
    possession_lost: float = 0.0
    ball_out: float = 0.0
    time_held: float = 0.0
    time_elapsed: float = 0.0

    def as_dict(self) -> dict[str, float]:
        """Component name → raw value."""
        return {f.name: float(getattr(self, f.name)) for f in dataclasses.fields(self)}


def reward_from_tally(tally: StepTally, weights: RewardWeights) -> tuple[float, dict[str, float]]:
    """The reward Σ weight·component and the weighted components (which sum to it)."""
    raw = tally.as_dict()
    weighted = {name: float(getattr(weights, name)) * value for name, value in raw.items()}
    return float(sum(weighted.values())), weighted


if tuple(f.name for f in dataclasses.fields(StepTally)) != RewardWeights.names():
    raise ImportError(
        "StepTally and RewardWeights must name the same components"
    )  # pragma: no cover

__all__ = ["StepTally", "reward_from_tally"]
