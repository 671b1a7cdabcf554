"""Rating hysteresis (spec §9.8): keep last frame's choice attractive.

Every score of a pass is multiplied by ``1 + bot_bonus·[same receiver] + target_bonus·[target
within target_distance of the previous target]`` relative to the pass selected in the previous
frame. As in the spec, the scores are **not** clipped again, so they may exceed 1 afterwards.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from heuristics._types import FloatArray
from heuristics.pass_types import Pass, PassBatch
from heuristics.rating.ratings import PassRating
from heuristics.validation import check_numbers


@dataclass(frozen=True)
class HysteresisConfig:
    """Spec §9.8 defaults."""

    bot_bonus: float = 0.1
    target_bonus: float = 0.15
    target_distance: float = 0.005

    def __post_init__(self) -> None:
        check_numbers(self, ">= 0")


def hysteresis_factor(
    batch: PassBatch, previous_selected: Pass | None, config: HysteresisConfig
) -> FloatArray:
    """(n,) multiplier per pass (1 without a previous selection)."""
    n = len(batch)
    if previous_selected is None:
        return np.ones(n)
    same_bot = batch.receiver == previous_selected.receiver
    d = np.hypot(
        batch.target[:, 0] - previous_selected.target[0],
        batch.target[:, 1] - previous_selected.target[1],
    )
    result: FloatArray = (
        1.0 + config.bot_bonus * same_bot + config.target_bonus * (d < config.target_distance)
    )
    return result


def apply_hysteresis(
    scores: Mapping[PassRating, FloatArray],
    batch: PassBatch,
    previous_selected: Pass | None,
    config: HysteresisConfig | None = None,
) -> dict[PassRating, FloatArray]:
    """All scores times :func:`hysteresis_factor` (new arrays; the input is not modified).

    ``config`` may also be a whole ``RatingConfig`` (its ``hysteresis`` part is used).
    """
    cfg = getattr(config, "hysteresis", config) or HysteresisConfig()
    if not isinstance(cfg, HysteresisConfig):
        raise ValueError(f"config must be a HysteresisConfig or RatingConfig, got {config!r}")
    if previous_selected is not None and not isinstance(previous_selected, Pass):
        raise ValueError(f"previous_selected must be a Pass or None, got {previous_selected!r}")
    factor = hysteresis_factor(batch, previous_selected, cfg)
    out: dict[PassRating, FloatArray] = {}
    for rating, values in scores.items():
        arr = np.asarray(values, dtype=np.float64)
        if arr.shape != factor.shape:
            raise ValueError(f"scores[{rating}] has shape {arr.shape}, expected {factor.shape}")
        out[rating] = arr * factor
    return out
