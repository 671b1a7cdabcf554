"""Field geometry of the RoboCup Small Size League (spec §1.1), in SI units.

Frame: origin at the field centre, x along the length, **our goal at -x, their goal at +x**.
Every membership test is vectorised: it takes points of shape ``(..., 2)`` and returns a boolean
array of shape ``(...)``. Rectangles are closed (points on the edge are inside).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from heuristics._types import BoolArray, FloatArray
from heuristics.validation import check_numbers

ROBOT_RADIUS = 0.09
"""Maximum SSL robot radius [m]."""
BALL_RADIUS = 0.0215
"""Ball radius [m]."""
ROBOT_HEIGHT = 0.15
"""Maximum robot height [m]."""
CENTER_TO_DRIBBLER = 0.0715
"""Distance from robot centre to the flat front (dribbler) [m] (TIGERs v2020)."""


def as_points(points: ArrayLike, name: str = "points") -> FloatArray:
    """Return ``points`` as float64 of shape ``(..., 2)``; raise ``ValueError`` otherwise."""
    arr = np.asarray(points, dtype=np.float64)
    if arr.ndim == 0 or arr.shape[-1] != 2:
        raise ValueError(f"{name} must have shape (..., 2), got {arr.shape}")
    return arr


@dataclass(frozen=True)
class Rect:
    """Closed axis-aligned rectangle ``[x_min, x_max] x [y_min, y_max]`` in metres."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    @property
    def center(self) -> FloatArray:
        """Centre point, shape (2,)."""
        return np.array([(self.x_min + self.x_max) / 2, (self.y_min + self.y_max) / 2])

    @property
    def size(self) -> tuple[float, float]:
        """(extent in x, extent in y) [m]."""
        return (self.x_max - self.x_min, self.y_max - self.y_min)

    def with_margin(self, margin: float) -> Rect:
        """Grow every side by ``margin`` (negative shrinks; the extent is clamped at 0)."""
        cx, cy = (self.x_min + self.x_max) / 2, (self.y_min + self.y_max) / 2
        hx = max(0.0, (self.x_max - self.x_min) / 2 + margin)
        hy = max(0.0, (self.y_max - self.y_min) / 2 + margin)
        return Rect(cx - hx, cx + hx, cy - hy, cy + hy)

    def contains(self, points: ArrayLike) -> BoolArray:
        """Whether each point lies inside (inclusive). ``points`` (..., 2) -> (...)."""
        p = as_points(points)
        x, y = p[..., 0], p[..., 1]
        result: BoolArray = (
            (x >= self.x_min) & (x <= self.x_max) & (y >= self.y_min) & (y <= self.y_max)
        )
        return result

    def nearest_point(self, points: ArrayLike) -> FloatArray:
        """The closest point of the (filled) rectangle to each point, shape (..., 2)."""
        p = as_points(points)
        return np.stack(
            [
                np.clip(p[..., 0], self.x_min, self.x_max),
                np.clip(p[..., 1], self.y_min, self.y_max),
            ],
            axis=-1,
        )

    @property
    def corners(self) -> FloatArray:
        """The four corners counter-clockwise from (x_min, y_min), shape (4, 2)."""
        return np.array(
            [
                [self.x_min, self.y_min],
                [self.x_max, self.y_min],
                [self.x_max, self.y_max],
                [self.x_min, self.y_max],
            ]
        )


@dataclass(frozen=True)
class PenaltyArea:
    """A rectangular penalty area attached to a goal line (spec §1.1).

    ``goal_x`` is the x of the goal line (``+L/2`` for their area, ``-L/2`` for ours), ``depth``
    extends from the goal line into the field and ``width`` is the extent along y.
    """

    goal_x: float
    depth: float
    width: float

    @property
    def sign(self) -> float:
        """+1 for their penalty area (at +x), -1 for ours."""
        return 1.0 if self.goal_x > 0 else -1.0

    def with_margin(self, margin: float) -> PenaltyArea:
        """Depth + margin and width + 2 margin, still attached to the goal line (clamped >= 0)."""
        return PenaltyArea(
            self.goal_x, max(0.0, self.depth + margin), max(0.0, self.width + 2 * margin)
        )

    @property
    def rect(self) -> Rect:
        """The area as a rectangle."""
        inner = self.goal_x - self.sign * self.depth
        return Rect(
            min(inner, self.goal_x), max(inner, self.goal_x), -self.width / 2, self.width / 2
        )

    @property
    def front_x(self) -> float:
        """x of the field-side edge parallel to the goal line."""
        return self.goal_x - self.sign * self.depth

    def contains(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """Points inside the area grown by ``margin`` (inclusive), (..., 2) -> (...)."""
        return (
            self.with_margin(margin).rect.contains(points) if margin else self.rect.contains(points)
        )

    def contains_or_behind(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """Inside the (grown) area, or behind its goal line with ``|y| < width/2``."""
        area = self.with_margin(margin) if margin else self
        p = as_points(points)
        behind = (p[..., 0] - area.goal_x) * area.sign >= 0
        result: BoolArray = area.rect.contains(p) | (behind & (np.abs(p[..., 1]) < area.width / 2))
        return result

    @property
    def perimeter_segments(self) -> FloatArray:
        """The three field-side edges (not the goal line), shape (3, 2, 2): [segment, end, xy]."""
        fx, g, hw = self.front_x, self.goal_x, self.width / 2
        return np.array(
            [
                [[g, -hw], [fx, -hw]],
                [[fx, -hw], [fx, hw]],
                [[fx, hw], [g, hw]],
            ]
        )


@dataclass(frozen=True)
class Field:
    """SSL field dimensions [m]. Build with :meth:`div_a` or :meth:`div_b`.

    All lengths in metres; ``length`` along x, ``width`` along y.
    """

    length: float = 12.0
    width: float = 9.0
    goal_width: float = 1.8
    goal_depth: float = 0.18
    penalty_area_depth: float = 1.8
    penalty_area_width: float = 3.6
    boundary_width: float = 0.3
    center_circle_radius: float = 0.5
    goal_height: float = 0.155
    line_thickness: float = 0.01
    name: str = "custom"

    def __post_init__(self) -> None:
        check_numbers(self, "> 0", exclude=("boundary_width", "line_thickness", "name"))
        check_numbers(self, ">= 0", ("boundary_width",))
        if self.penalty_area_depth >= self.length / 2 or self.penalty_area_width >= self.width:
            raise ValueError("the penalty area must fit inside a half field")
        if self.goal_width >= self.width:
            raise ValueError("Field.goal_width must be smaller than Field.width")

    @classmethod
    def div_a(cls) -> Field:
        """Division A: 12 x 9 m, goal 1.8 m, penalty area 1.8 x 3.6 m."""
        return cls(name="div_a")

    @classmethod
    def div_b(cls) -> Field:
        """Division B: 9 x 6 m, goal 1.0 m, penalty area 1.0 x 2.0 m."""
        return cls(
            length=9.0,
            width=6.0,
            goal_width=1.0,
            goal_depth=0.18,
            penalty_area_depth=1.0,
            penalty_area_width=2.0,
            boundary_width=0.3,
            center_circle_radius=0.5,
            name="div_b",
        )

    @classmethod
    def from_name(cls, name: str) -> Field:
        """``"div_a"`` or ``"div_b"``; anything else raises ``ValueError``."""
        if name == "div_a":
            return cls.div_a()
        if name == "div_b":
            return cls.div_b()
        raise ValueError(f"unknown field {name!r}; accepted: 'div_a', 'div_b'")

    # ----------------------------------------------------------------- derived shapes
    # (the immutable ones are computed once per field: the pipeline reads them many times per
    # frame; the array-valued ones stay fresh copies, their callers may write to them)
    @cached_property
    def half_length(self) -> float:
        """L/2 [m]."""
        return self.length / 2

    @cached_property
    def half_width(self) -> float:
        """W/2 [m]."""
        return self.width / 2

    @cached_property
    def rect(self) -> Rect:
        """The field (inside the field lines)."""
        return Rect(-self.half_length, self.half_length, -self.half_width, self.half_width)

    @cached_property
    def rect_with_boundary(self) -> Rect:
        """The field grown by the boundary width (up to the walls)."""
        return self.rect.with_margin(self.boundary_width)

    @property
    def their_goal_center(self) -> FloatArray:
        """(+L/2, 0)."""
        return np.array([self.half_length, 0.0])

    @property
    def our_goal_center(self) -> FloatArray:
        """(-L/2, 0)."""
        return np.array([-self.half_length, 0.0])

    @property
    def their_goal_posts(self) -> FloatArray:
        """Posts of their goal, shape (2, 2): [(L/2, -gw/2), (L/2, +gw/2)]."""
        hw = self.goal_width / 2
        return np.array([[self.half_length, -hw], [self.half_length, hw]])

    @property
    def our_goal_posts(self) -> FloatArray:
        """Posts of our goal, shape (2, 2): [(-L/2, -gw/2), (-L/2, +gw/2)]."""
        hw = self.goal_width / 2
        return np.array([[-self.half_length, -hw], [-self.half_length, hw]])

    @cached_property
    def their_penalty_area(self) -> PenaltyArea:
        """Their penalty area (at +x)."""
        return PenaltyArea(self.half_length, self.penalty_area_depth, self.penalty_area_width)

    @cached_property
    def our_penalty_area(self) -> PenaltyArea:
        """Our penalty area (at -x)."""
        return PenaltyArea(-self.half_length, self.penalty_area_depth, self.penalty_area_width)

    @cached_property
    def our_half(self) -> Rect:
        """x in [-L/2, 0]."""
        return Rect(-self.half_length, 0.0, -self.half_width, self.half_width)

    @cached_property
    def their_half(self) -> Rect:
        """x in [0, L/2]."""
        return Rect(0.0, self.half_length, -self.half_width, self.half_width)

    # ----------------------------------------------------------------- predicates
    def is_inside(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """Inside the field grown by ``margin`` (negative: that far inside every line)."""
        return self.rect.with_margin(margin).contains(points)

    def is_inside_walls(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """Inside the field plus boundary, grown by ``margin``."""
        return self.rect_with_boundary.with_margin(margin).contains(points)

    def in_our_penalty_area(
        self, points: ArrayLike, margin: float = 0.0, or_behind: bool = False
    ) -> BoolArray:
        """In our penalty area grown by ``margin`` (optionally also behind our goal line)."""
        pa = self.our_penalty_area
        return pa.contains_or_behind(points, margin) if or_behind else pa.contains(points, margin)

    def in_their_penalty_area(
        self, points: ArrayLike, margin: float = 0.0, or_behind: bool = False
    ) -> BoolArray:
        """In their penalty area grown by ``margin`` (optionally also behind their goal line)."""
        pa = self.their_penalty_area
        return pa.contains_or_behind(points, margin) if or_behind else pa.contains(points, margin)

    def in_any_penalty_area(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """In either penalty area grown by ``margin``."""
        return self.in_our_penalty_area(points, margin) | self.in_their_penalty_area(points, margin)

    def in_our_half(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """In our half grown by ``margin``."""
        return self.our_half.with_margin(margin).contains(points)

    def in_their_half(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """In their half grown by ``margin``."""
        return self.their_half.with_margin(margin).contains(points)

    def in_center_circle(self, points: ArrayLike, margin: float = 0.0) -> BoolArray:
        """Within ``center_circle_radius + margin`` of the centre."""
        p = as_points(points)
        result: BoolArray = np.hypot(p[..., 0], p[..., 1]) <= self.center_circle_radius + margin
        return result

    def to_dict(self) -> dict[str, Any]:
        """Plain-data view (for configs and checkpoints)."""
        return {k: getattr(self, k) for k in self.__dataclass_fields__}


def segment_intersections(
    p0: ArrayLike, p1: ArrayLike, q0: ArrayLike, q1: ArrayLike
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Intersect segments ``p0->p1`` with ``q0->q1`` (all (..., 2), broadcast).

    Returns ``(s, u, hit)``: the parameters along p and q (point = p0 + s (p1 - p0)) and whether
    the segments intersect (0 <= s, u <= 1, not parallel). Shapes are the broadcast batch shape.
    """
    a0, a1 = as_points(p0), as_points(p1)
    b0, b1 = as_points(q0), as_points(q1)
    d = a1 - a0
    e = b1 - b0
    w = b0 - a0
    den = d[..., 0] * e[..., 1] - d[..., 1] * e[..., 0]
    parallel = np.abs(den) < 1e-12
    safe = np.where(parallel, 1.0, den)
    s = (w[..., 0] * e[..., 1] - w[..., 1] * e[..., 0]) / safe
    u = (w[..., 0] * d[..., 1] - w[..., 1] * d[..., 0]) / safe
    hit = (~parallel) & (s >= 0) & (s <= 1) & (u >= 0) & (u <= 1)
    return s, u, hit


def point_segment_distance(points: ArrayLike, a: ArrayLike, b: ArrayLike) -> FloatArray:
    """Distance from points to segments a->b (all (..., 2), broadcast) [m]."""
    p, a_, b_ = as_points(points), as_points(a), as_points(b)
    ab = b_ - a_
    denom = np.sum(ab * ab, axis=-1)
    t = np.where(denom > 0, np.sum((p - a_) * ab, axis=-1) / np.where(denom > 0, denom, 1.0), 0.0)
    t = np.clip(t, 0.0, 1.0)
    closest = a_ + t[..., None] * ab
    result: FloatArray = np.linalg.norm(p - closest, axis=-1)
    return result


def normalize_angle(angle: ArrayLike) -> FloatArray:
    """Map angles [rad] to (-pi, pi]."""
    a = np.asarray(angle, dtype=np.float64)
    result: FloatArray = a - np.round(a / (2 * np.pi) - 1e-6) * 2 * np.pi
    return result


def relative(value: ArrayLike, start: float, end: float) -> FloatArray:
    """Spec §1.4: ``(clip(v, lo, hi) - start) / (end - start)`` in [0, 1]; start > end works."""
    v = np.asarray(value, dtype=np.float64)
    lo, hi = min(start, end), max(start, end)
    result: FloatArray = (np.clip(v, lo, hi) - start) / (end - start)
    return result
