"""The offensive zone grid used by the pass statistics (spec §12.3, paper §3.3).

Ten fixed rectangles built from their penalty-area corners (``x_pa = L/2 - PA depth``,
``y_pa = PA width / 2``). A point belongs to the *first* zone (in :class:`OffensiveZone` order)
whose closed rectangle contains it; points in none of them (inside their penalty area, outside
the field) have no zone, reported as ``-1``.

Division A (m): PEN_AREA_ATTACKER_SIDE x [4.2, 6] y [-2.6, -1.8] (mirror y [1.8, 2.6]);
PEN_AREA_ATTACKER_CENTER x [2.9, 4.2] |y| <= 2.6; OPPONENT_CORNER x [2.9, 6] y [2.6, 4.5]
(mirror y [-4.5, -2.6]); CLOSE_MIDFIELD_CENTER x [1.1, 2.9] |y| <= 1.65; CLOSE_MIDFIELD_SIDE
x [1.1, 2.9] y [1.65, 4.5] (mirror); MIDFIELD x [-1.9, 1.1]; BACKFIELD x [-6, -1.9].
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from heuristics._types import FloatArray, IntArray
from heuristics.geometry import Field, Rect, as_points
from heuristics.validation import check_numbers

NO_ZONE = -1
"""Value of :meth:`ZoneGrid.zone_of` for points in no zone."""


class OffensiveZone(enum.IntEnum):
    """The ten zones in the spec's enum order (the lookup order)."""

    OPPONENT_CORNER = 0
    OPPONENT_CORNER_MIRROR = 1
    PEN_AREA_ATTACKER_SIDE = 2
    PEN_AREA_ATTACKER_SIDE_MIRROR = 3
    PEN_AREA_ATTACKER_CENTER = 4
    CLOSE_MIDFIELD_SIDE = 5
    CLOSE_MIDFIELD_SIDE_MIRROR = 6
    CLOSE_MIDFIELD_CENTER = 7
    MIDFIELD = 8
    BACKFIELD = 9


N_ZONES = len(OffensiveZone)


@dataclass(frozen=True)
class ZoneGridConfig:
    """Zone sizes [m] (spec §12.3)."""

    pen_area_attacker_sides_margin: float = 0.8
    center_attacker_zone_width: float = 1.3
    close_midfield_center_width: float = 3.3
    close_midfield_center_length: float = 1.8
    midfield_length: float = 3.0

    def __post_init__(self) -> None:
        check_numbers(self, "> 0")


@dataclass(frozen=True)
class ZoneGrid:
    """The zone rectangles of one field."""

    field: Field
    config: ZoneGridConfig = ZoneGridConfig()

    @cached_property
    def rects(self) -> dict[OffensiveZone, Rect]:
        """Zone → closed rectangle [m]."""
        c, f = self.config, self.field
        half_l, half_w = f.half_length, f.half_width
        x_pa = half_l - f.penalty_area_depth
        y_pa = f.penalty_area_width / 2
        y_side = y_pa + c.pen_area_attacker_sides_margin
        x_center = x_pa - c.center_attacker_zone_width
        x_cm = x_center - c.close_midfield_center_length
        y_cm = c.close_midfield_center_width / 2
        x_mid = x_cm - c.midfield_length
        z = OffensiveZone
        return {
            z.OPPONENT_CORNER: Rect(x_center, half_l, y_side, half_w),
            z.OPPONENT_CORNER_MIRROR: Rect(x_center, half_l, -half_w, -y_side),
            z.PEN_AREA_ATTACKER_SIDE: Rect(x_pa, half_l, -y_side, -y_pa),
            z.PEN_AREA_ATTACKER_SIDE_MIRROR: Rect(x_pa, half_l, y_pa, y_side),
            z.PEN_AREA_ATTACKER_CENTER: Rect(x_center, x_pa, -y_side, y_side),
            z.CLOSE_MIDFIELD_SIDE: Rect(x_cm, x_center, y_cm, half_w),
            z.CLOSE_MIDFIELD_SIDE_MIRROR: Rect(x_cm, x_center, -half_w, -y_cm),
            z.CLOSE_MIDFIELD_CENTER: Rect(x_cm, x_center, -y_cm, y_cm),
            z.MIDFIELD: Rect(x_mid, x_cm, -half_w, half_w),
            z.BACKFIELD: Rect(-half_l, x_mid, -half_w, half_w),
        }

    @cached_property
    def bounds(self) -> FloatArray:
        """(10, 4) rows ``(x_min, x_max, y_min, y_max)`` in zone order."""
        return np.array(
            [[r.x_min, r.x_max, r.y_min, r.y_max] for r in (self.rects[z] for z in OffensiveZone)]
        )

    def zone_of(self, points: ArrayLike) -> IntArray:
        """Zone index (an :class:`OffensiveZone` value) of each point, ``-1`` for none.

        ``points`` (..., 2) [m] -> (...) int64.
        """
        p = as_points(points)
        b = self.bounds
        x, y = p[..., 0, None], p[..., 1, None]
        inside = (x >= b[:, 0]) & (x <= b[:, 1]) & (y >= b[:, 2]) & (y <= b[:, 3])
        first = np.argmax(inside, axis=-1)
        result: IntArray = np.where(inside.any(axis=-1), first, NO_ZONE).astype(np.int64)
        return result


def zone_of(points: ArrayLike, field: Field, config: ZoneGridConfig | None = None) -> IntArray:
    """Zone index of each point on ``field`` (``-1`` = no zone); see :meth:`ZoneGrid.zone_of`."""
    return ZoneGrid(field, config or ZoneGridConfig()).zone_of(points)


__all__ = ["NO_ZONE", "N_ZONES", "OffensiveZone", "ZoneGrid", "ZoneGridConfig", "zone_of"]
