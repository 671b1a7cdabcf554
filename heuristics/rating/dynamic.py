"""Dynamic interception scoring (paper §3.3, spec §9.4).

Two adaptations to the observed pass success of this session (default on):

1. **Global ratio.** Once more than ``min_passes`` passes were tracked, the interception scoring
   factor is shifted by ``clip(ratio − target_ratio, −0.5, 0.5)·2·adjustment_factor`` (with the
   defaults an offset in [−0.3, +0.3]; ratio 0.2 → −0.30, 0.5 → −0.12, 0.7 → 0, 0.8 → +0.06,
   1.0 → +0.18). Above the 70 % target the opponents are modelled as less dangerous (riskier
   passes are allowed), below it as more dangerous.
2. **Zones.** Per (origin zone, target zone) of the grid in :mod:`heuristics.zones` an additive
   bonus ``clip(step·(n_success − n_fail), −max_adjustment, +max_adjustment)`` is added to the
   (already clipped) interception score, and the sum is clipped to [0, 1] again. Passes whose
   source or target has no zone get no bonus.

The statistics come in through the small :class:`PassStatsView` protocol, satisfied by the
tracking module's pass statistics (or any object with these read-only attributes).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics._types import FloatArray
from heuristics.validation import check_numbers
from heuristics.zones import N_ZONES


@runtime_checkable
class PassStatsView(Protocol):
    """Read-only view of the session's pass statistics (spec §12).

    Attributes:
        n_passes: number of tracked passes.
        n_successful: how many of them were successful.
        zone_successful: (10, 10) successful passes per (origin zone, target zone), indices as
            in :class:`heuristics.zones.OffensiveZone`.
        zone_failed: (10, 10) failed passes per (origin zone, target zone).
    """

    @property
    def n_passes(self) -> int: ...

    @property
    def n_successful(self) -> int: ...

    @property
    def zone_successful(self) -> ArrayLike: ...

    @property
    def zone_failed(self) -> ArrayLike: ...


@dataclass(frozen=True)
class DynamicInterceptionConfig:
    """Spec §9.4 defaults. ``enabled=False`` gives the plain interception rater."""

    enabled: bool = True
    max_adjustment: float = 0.15
    adjustment_step: float = 0.03
    adjustment_factor: float = 0.3
    target_ratio: float = 0.7
    min_passes: int = 10
    max_ratio_deviation: float = 0.5

    def __post_init__(self) -> None:
        check_numbers(
            self,
            ">= 0",
            ("max_adjustment", "adjustment_step", "adjustment_factor", "max_ratio_deviation"),
        )
        if not 0.0 <= self.target_ratio <= 1.0:
            raise ValueError(
                f"DynamicInterceptionConfig.target_ratio must be in [0, 1], got {self.target_ratio}"
            )
        if self.min_passes < 0:
            raise ValueError(
                f"DynamicInterceptionConfig.min_passes must be >= 0, got {self.min_passes}"
            )


def scoring_factor_offset(
    n_passes: int, n_successful: int, config: DynamicInterceptionConfig
) -> float:
    """Offset added to the interception scoring factor (0 until more than ``min_passes``)."""
    if n_passes < 0 or n_successful < 0 or n_successful > n_passes:
        raise ValueError(
            f"pass statistics need 0 <= n_successful <= n_passes, got {n_successful}/{n_passes}"
        )
    if not config.enabled or n_passes <= config.min_passes:
        return 0.0
    ratio = n_successful / n_passes
    dev = float(
        np.clip(
            ratio - config.target_ratio, -config.max_ratio_deviation, config.max_ratio_deviation
        )
    )
    return dev * 2.0 * config.adjustment_factor


def zone_bonus_table(
    successful: ArrayLike, failed: ArrayLike, config: DynamicInterceptionConfig
) -> FloatArray:
    """(10, 10) additive bonus per (origin zone, target zone)."""
    s = np.asarray(successful, dtype=np.float64)
    f = np.asarray(failed, dtype=np.float64)
    if s.shape != (N_ZONES, N_ZONES) or f.shape != (N_ZONES, N_ZONES):
        raise ValueError(
            f"zone statistics must have shape ({N_ZONES}, {N_ZONES}), got {s.shape} and {f.shape}"
        )
    if not config.enabled:
        return np.zeros((N_ZONES, N_ZONES))
    m = config.max_adjustment
    result: FloatArray = np.clip(config.adjustment_step * (s - f), -m, m)
    return result


def stats_adjustments(
    stats: PassStatsView | None, config: DynamicInterceptionConfig
) -> tuple[float, FloatArray | None]:
    """(scoring-factor offset, zone bonus table or ``None``) for one frame."""
    if stats is None or not config.enabled:
        return 0.0, None
    offset = scoring_factor_offset(int(stats.n_passes), int(stats.n_successful), config)
    return offset, zone_bonus_table(stats.zone_successful, stats.zone_failed, config)


def apply_zone_bonus(
    raw: FloatArray,
    origin_zone: NDArray[np.int64],
    target_zone: NDArray[np.int64],
    table: FloatArray | None,
) -> FloatArray:
    """``clip(raw + table[zO, zT], 0, 1)``; no bonus where a zone is missing (-1)."""
    if table is None:
        return raw
    valid = (origin_zone >= 0) & (target_zone >= 0)
    bonus = np.where(valid, table[np.maximum(origin_zone, 0), np.maximum(target_zone, 0)], 0.0)
    result: FloatArray = np.clip(raw + bonus, 0.0, 1.0)
    return result
