"""Pass filters (paper §2.2, spec §8): every rejection has a name.

Three kinds of checks, each over all targets or passes at once:

* **Point checks** on candidate targets before any pass is built (spec §8.1, in this order; the
  first failing check is recorded): ``inField``, ``NotInPenArea``, ``outsideTheirPenArea``,
  ``KickOffRules``, ``InFieldWithMargin``, ``KeepDirectionDuringFreekick``,
  ``KeepMinDistToBall``, ``CanBeReceivedOutsidePenArea``, ``IsTargetApproachAngleAccessible``,
  ``IsNotNearGoalLine``, ``IsReachable`` (only for targets that passed all others).
  :func:`check_targets` returns int8 codes (``PASSED`` or an index into :data:`FILTER_NAMES`);
  :func:`check_target` the name of the failed check or ``None`` for one target.
* **Pass checks** on created passes: ``NotReachingOurPenAreaSoon`` (spec §8.3) and
  ``CanTargetOrientationBeReachedInTime`` (spec §8.2, on rated passes), each returning a (n,)
  bool array (True = keep).
* The pass-creation rejections of :mod:`heuristics.passes` (spec §6.3) share the name table so
  the pipeline can count every rejection by name.

Quirk fixes (spec [QUIRK] markers), each covered by a test:

* ``IsTargetApproachAngleAccessible`` compares angles *wrapped* into the inaccessible range
  (``(a - right) mod 2π <= left - right``) instead of the raw ``right <= a <= left``, which
  misses ranges that cross ±π (option ``FilterConfig.wrap_accessibility_angles``).
* ``NotReachingOurPenAreaSoon`` uses the chip model for chip passes (the reference times every
  pass with the straight model; option ``FilterConfig.chip_model_for_pen_area_timing``).

Speed: the cheap point checks, ``IsReachable`` and ``NotReachingOurPenAreaSoon`` run as
compiled per-target loops (:mod:`heuristics._filter_kernels`; numba); the check functions of
:data:`POINT_CHECKS` stay the plain numpy definitions the kernels are tested against.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics._filter_kernels import cheap_codes_kernel, pen_area_soon_kernel, reachable_kernel
from heuristics._types import BoolArray, FloatArray
from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.bang_bang import _rotation_time_trusted, _sync_paths_trusted
from heuristics.geometry import (
    BALL_RADIUS,
    ROBOT_RADIUS,
    PenaltyArea,
    Rect,
    normalize_angle,
    relative,
)
from heuristics.kick_speeds import _ball_params, _chip_tables_of
from heuristics.pass_types import CREATION_REJECTION_NAMES, KickOrigin, Pass, PassBatch
from heuristics.validation import check_numbers
from heuristics.world import GameState, WorldState

BallTrajectory = FlatBallTrajectory | ChipBallTrajectory
CodeArray = NDArray[np.int8]

POINT_CHECK_NAMES: tuple[str, ...] = (
    "inField",
    "NotInPenArea",
    "outsideTheirPenArea",
    "KickOffRules",
    "InFieldWithMargin",
    "KeepDirectionDuringFreekick",
    "KeepMinDistToBall",
    "CanBeReceivedOutsidePenArea",
    "IsTargetApproachAngleAccessible",
    "IsNotNearGoalLine",
    "IsReachable",
)
"""Point checks in evaluation order (spec §8.1)."""

PASS_CHECK_NAMES: tuple[str, ...] = (
    "NotReachingOurPenAreaSoon",
    "CanTargetOrientationBeReachedInTime",
)
"""Checks on created passes (spec §8.3, §8.2)."""

FILTER_NAMES: tuple[str, ...] = POINT_CHECK_NAMES + PASS_CHECK_NAMES + CREATION_REJECTION_NAMES
"""Every rejection name, ordered: point checks, pass checks, pass-creation rejections."""

PASSED = -1
"""Code of a target that passed every point check."""


@dataclass(frozen=True)
class FilterConfig:
    """Filter parameters (spec §8.1–8.3), SI units (m, s, rad)."""

    safety_distance_to_penalty_area: float = 1.5
    """NotInPenArea: targets inside our penalty area grown by this are rejected."""
    their_penalty_area_margin: float = 0.0215
    """outsideTheirPenArea margin in normal play (ball radius)."""
    their_penalty_area_margin_standard: float = 0.3215
    """outsideTheirPenArea margin in standard situations (0.21 + robot + ball radius)."""
    kickoff_margin: float = 0.09
    """KickOffRules: our half shrunk by this (robot radius); centre circle grown by it."""
    field_margin: float = -0.15
    """InFieldWithMargin: field grown by this (negative: inside every line)."""
    free_kick_origin_match_distance: float = 0.1
    """KeepDirectionDuringFreekick: previous pass matched when its origin is this close."""
    free_kick_tolerance_near: float = 0.08
    """Shooter-to-ball distance [m] below which only ``min_angle_tolerance`` is allowed."""
    free_kick_tolerance_far: float = 0.10
    """Shooter-to-ball distance [m] above which any direction is allowed."""
    min_angle_tolerance: float = 0.08
    """KeepDirectionDuringFreekick: smallest allowed direction change [rad]."""
    min_distance_to_ball: float = 1.5
    """KeepMinDistToBall: targets must be farther than this from the kick origin."""
    receive_margin: float = 0.09
    """CanBeReceivedOutsidePenArea: step behind the target and their-area margin (robot)."""
    safety_distance_to_goal_line: float = 0.2
    """IsNotNearGoalLine: targets must have x < L/2 - this."""
    ball_rolling_threshold: float = 0.7
    """Accessibility ranges are only computed when the ball is slower than this [m/s]."""
    accessibility_robot_distance: float = 0.18
    """Robots closer than this to the ball block approach angles (2 robot radii)."""
    accessibility_circle_radius: float = 0.14
    """Radius of a blocking robot's circle (robot radius + 0.05), capped by its distance."""
    accessibility_circle_gap: float = 0.005
    """The blocking circle stays this far from the ball."""
    accessibility_area_distance: float = 0.09
    """Penalty areas block approach angles when the ball is this close to them."""
    wrap_accessibility_angles: bool = True
    """Quirk fix: compare approach angles with wrapping (False: the reference's raw test)."""
    reachable_time_step: float = 0.05
    """IsReachable: sampling step of the receiver's path [s]."""
    reachable_start_time: float = 0.1
    """IsReachable: first sampled time [s]."""
    reachable_robot_clearance: float = 0.18
    """IsReachable: minimum centre distance to other robots (2 robot radii)."""
    reachable_opponent_horizon: float = 1.0
    """IsReachable: opponents are considered up to this time [s]."""
    reachable_ball_clearance: float = 0.1615
    """IsReachable: minimum centre distance to the ball (ball + robot radius + 0.05)."""
    reachable_stop_clearance: float = 0.59
    """IsReachable: minimum centre distance to the ball during stop and the opponents' kick-off
    or free kick (the 0.5 m stop radius + robot radius; spec §8.1.1 game-state obstacles)."""
    reachable_their_area_margin: float = 0.045
    """IsReachable: their penalty area grown by this (half a robot radius) in normal play."""
    reachable_their_area_margin_standard: float = 0.33
    """IsReachable: same in standard situations and stop (0.21 + 0.09 + 0.03)."""
    reachable_our_area_margin: float = 0.09
    """IsReachable: our penalty area grown by this (robot radius)."""
    reachable_border_margin: float = -0.09
    """IsReachable: field plus boundary grown by this (negative: shrunk by a robot radius)."""
    min_pass_duration_until_reaching_penalty_area: float = 1.5
    """NotReachingOurPenAreaSoon: the ball must need longer than this to our area [s]."""
    chip_model_for_pen_area_timing: bool = True
    """Quirk fix: time chip passes with the chip model (False: straight model for all)."""
    always_allow_small_rotation_time: float = 0.08
    """CanTargetOrientationBeReachedInTime: rotations faster than this always pass [s]."""
    rotation_time_safety_margin: float = 0.15
    """CanTargetOrientationBeReachedInTime: rotation + this must fit before impact [s]."""

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if f.type == "bool":
                if not isinstance(value, bool):
                    raise ValueError(f"FilterConfig.{f.name} must be a bool, got {value!r}")
                continue
            signed = f.name in ("field_margin", "reachable_border_margin")
            check_numbers(self, "finite" if signed else ">= 0", (f.name,))
        check_numbers(self, "> 0", ("reachable_time_step",))
        if self.free_kick_tolerance_far <= self.free_kick_tolerance_near:
            raise ValueError(
                "FilterConfig.free_kick_tolerance_far must exceed free_kick_tolerance_near"
            )


_DEFAULT_FILTERS = FilterConfig()


def _as_passes(previous: Pass | Sequence[Pass] | None) -> list[Pass]:
    if previous is None:
        return []
    if isinstance(previous, Pass):
        return [previous]
    result = list(previous)
    for p in result:
        if not isinstance(p, Pass):
            raise ValueError(f"previous_selected must hold Pass objects, got {type(p).__name__}")
    return result


def ball_trajectory(
    world: WorldState, ball: BallParams | None = None
) -> FlatBallTrajectory | ChipBallTrajectory:
    """The ball's predicted trajectory from the world state (spec §3.5 ``fromState``).

    A ball above the ground or with vertical speed is a chip; on the ground a flat ball with
    ``world.ball_spin`` (``None``: kicked without spin).
    """
    if world.ball_z > 1e-3 or abs(world.ball_vel_z) > 1e-3:
        pos3 = np.array([world.ball_pos[0], world.ball_pos[1], world.ball_z])
        vel3 = np.array([world.ball_vel[0], world.ball_vel[1], world.ball_vel_z])
        return ChipBallTrajectory.from_state(pos3, vel3, ball)
    return FlatBallTrajectory(world.ball_pos, world.ball_vel, world.ball_spin, ball)


_BALL_CACHE: list[tuple[weakref.ref[WorldState], BallParams | None, BallTrajectory]] = []


def _shared_ball_trajectory(world: WorldState, ball: BallParams | None) -> BallTrajectory:
    """:func:`ball_trajectory` built once per world snapshot for the pipeline's own read-only
    use (the kick-origin interception and ``IsReachable`` ask for the same one each frame).

    The snapshot is frozen with read-only arrays, so the trajectory cannot go stale; the entry
    holds the world weakly (a new world at a recycled address is a new key)."""
    if _BALL_CACHE:
        ref, params, traj = _BALL_CACHE[0]
        if ref() is world and params is ball:
            return traj
    traj = ball_trajectory(world, ball)
    _BALL_CACHE[:] = [(weakref.ref(world), ball, traj)]
    return traj


@dataclass(frozen=True, eq=False)
class FilterContext:
    """Per-frame, per-kick-origin data the point checks share (built once by :meth:`build`).

    Attributes:
        world: the snapshot.
        origin: the kick origin.
        config: filter parameters.
        previous_direction: direction [rad] of the previous frame's selected pass from this
            origin (matched within ``free_kick_origin_match_distance``), or ``None``.
        inaccessible: (r, 2) inaccessible approach-angle ranges ``[right, left]`` [rad] of the
            shooter (spec §8.1 ball accessibility).
        ball: ball model parameters (ball obstacle of ``IsReachable``).
    """

    world: WorldState
    origin: KickOrigin
    config: FilterConfig
    previous_direction: float | None
    inaccessible: FloatArray
    ball: BallParams | None = None

    @classmethod
    def build(
        cls,
        world: WorldState,
        origin: KickOrigin,
        config: FilterConfig | None = None,
        previous_selected: Pass | Sequence[Pass] | None = None,
        *,
        ball: BallParams | None = None,
    ) -> FilterContext:
        """Prepare the checks for one kick origin (``previous_selected``: last frame's pass(es))."""
        if not isinstance(world, WorldState):
            raise ValueError(f"world must be a WorldState, got {type(world).__name__}")
        if not isinstance(origin, KickOrigin):
            raise ValueError(f"origin must be a KickOrigin, got {type(origin).__name__}")
        if not 0 <= origin.shooter < world.n_ours:
            raise ValueError(f"origin.shooter={origin.shooter} is not a row of our_pos")
        cfg = config or _DEFAULT_FILTERS
        o = origin.pos_array
        direction: float | None = None
        best = cfg.free_kick_origin_match_distance
        for p in _as_passes(previous_selected):
            dist = float(np.hypot(p.source[0] - o[0], p.source[1] - o[1]))
            if dist < best:
                best = dist
                direction = float(np.arctan2(p.kick_vel[1], p.kick_vel[0]))
        ranges = inaccessible_ball_angles(world, origin.shooter, cfg)
        return cls(world, origin, cfg, direction, ranges, ball)

    @cached_property
    def _point_rects(self) -> tuple[Rect, Rect, Rect, Rect, Rect]:
        """The rectangles the cheap point checks test: the field, our area grown by
        ``safety_distance_to_penalty_area``, their area grown by the game-state margin, the
        field grown by ``field_margin`` and their area grown by ``receive_margin``."""
        fld, cfg = self.world.field, self.config
        standard = self.world.game_state.is_standard_situation
        margin = (
            cfg.their_penalty_area_margin_standard if standard else cfg.their_penalty_area_margin
        )
        return (
            fld.rect.with_margin(0.0),
            _area_rect(fld.our_penalty_area, cfg.safety_distance_to_penalty_area),
            _area_rect(fld.their_penalty_area, margin),
            fld.rect.with_margin(cfg.field_margin),
            _area_rect(fld.their_penalty_area, cfg.receive_margin),
        )

    @cached_property
    def _point_bounds(self) -> FloatArray:
        """:attr:`_point_rects` as (5, 4) x_min, x_max, y_min, y_max rows."""
        bounds = [[r.x_min, r.x_max, r.y_min, r.y_max] for r in self._point_rects]
        result: FloatArray = np.array(bounds, dtype=np.float64)
        return result

    @cached_property
    def _point_params(self) -> FloatArray:
        """The cheap checks' scalars: min distance to the ball, receive margin, x limit."""
        cfg = self.config
        limit = self.world.field.half_length - cfg.safety_distance_to_goal_line
        return np.array([cfg.min_distance_to_ball, cfg.receive_margin, limit])

    @cached_property
    def _robot_table(self) -> tuple[FloatArray, FloatArray, BoolArray, NDArray[np.int64]]:
        """IsReachable's obstacles: every robot's position (n, 2) [m], velocity (n, 2) [m/s],
        whether it is an opponent (n,) and its row (n,) (ours first)."""
        w = self.world
        rows = np.arange(w.n_ours + w.n_theirs, dtype=np.int64)
        return (
            np.concatenate([w.our_pos, w.their_pos]).astype(np.float64).reshape(-1, 2),
            np.concatenate([w.our_vel, w.their_vel]).astype(np.float64).reshape(-1, 2),
            rows >= w.n_ours,
            rows,
        )

    @cached_property
    def _reachable_bounds(self) -> FloatArray:
        """:attr:`_reachable_rects` as (12,) x_min, x_max, y_min, y_max of each rectangle."""
        bounds = [[r.x_min, r.x_max, r.y_min, r.y_max] for r in self._reachable_rects]
        result: FloatArray = np.array(bounds, dtype=np.float64).reshape(-1)
        return result

    @cached_property
    def _reachable_rects(self) -> tuple[Rect, Rect, Rect]:
        """IsReachable's areas: the allowed field rectangle, our and their grown penalty areas."""
        w, cfg = self.world, self.config
        fld = w.field
        standard = w.game_state.is_standard_situation or w.game_state is GameState.STOP
        their_margin = (
            cfg.reachable_their_area_margin_standard
            if standard
            else cfg.reachable_their_area_margin
        )
        return (
            fld.rect_with_boundary.with_margin(cfg.reachable_border_margin),
            _area_rect(fld.our_penalty_area, cfg.reachable_our_area_margin),
            _area_rect(fld.their_penalty_area, their_margin),
        )


def _area_rect(area: PenaltyArea, margin: float) -> Rect:
    """The rectangle ``PenaltyArea.contains(points, margin)`` tests."""
    return area.with_margin(margin).rect if margin else area.rect


def _tangent_ranges(center: FloatArray, radius: FloatArray, viewer: FloatArray) -> FloatArray:
    """[right, left] angles of the tangents from ``viewer`` to circles (k, 2), (k,) -> (k, 2)."""
    rel = center - viewer
    dist = np.hypot(rel[:, 0], rel[:, 1])
    theta = np.arctan2(rel[:, 1], rel[:, 0])
    half = np.arcsin(np.clip(radius / np.maximum(dist, 1e-12), 0.0, 1.0))
    return np.stack([theta - half, theta + half], axis=-1)


def _segment_ranges(a: FloatArray, b: FloatArray, viewer: FloatArray) -> FloatArray:
    """[right, left] angle ranges under which segments a->b (k, 2) are seen from ``viewer``."""
    ang_a = np.arctan2(a[:, 1] - viewer[1], a[:, 0] - viewer[0])
    ang_b = np.arctan2(b[:, 1] - viewer[1], b[:, 0] - viewer[0])
    width = normalize_angle(ang_b - ang_a)
    right = np.where(width >= 0, ang_a, ang_b)
    return np.stack([right, right + np.abs(width)], axis=-1)


def _rect_edges(x_min: float, x_max: float, y_min: float, y_max: float) -> FloatArray:
    c = np.array([[x_min, y_min], [x_max, y_min], [x_max, y_max], [x_min, y_max]])
    return np.stack([c, np.roll(c, -1, axis=0)], axis=1)  # (4, 2 ends, 2)


def inaccessible_ball_angles(
    world: WorldState, shooter: int, config: FilterConfig | None = None
) -> FloatArray:
    """Approach-angle ranges from the ball that the shooter cannot use (spec §8.1).

    Blocking: other own robots and opponents closer than ``accessibility_robot_distance`` to the
    ball (one shared obstacle list, Decision 6: the release ignores opponents once our shooter's
    kicker is within a robot radius of the ball, so a pressing opponent never removed a
    direction of a shooter already at the ball); both penalty areas (ours grown by a robot
    radius) when the ball is within a robot radius of them, one range per rectangle edge.
    Returns (r, 2) ``[right, left]`` with ``right <= left`` [rad] (angles of the direction from
    the ball; ``left`` may exceed π). Empty when the ball is faster than
    ``ball_rolling_threshold``.
    """
    cfg = config or _DEFAULT_FILTERS
    if world.ball_speed > cfg.ball_rolling_threshold:
        return np.zeros((0, 2))
    b = world.ball_pos
    parts: list[FloatArray] = []

    def robots(pos: FloatArray) -> None:
        dist = np.hypot(pos[:, 0] - b[0], pos[:, 1] - b[1])
        near = dist < cfg.accessibility_robot_distance
        if near.any():
            r = np.minimum(
                cfg.accessibility_circle_radius, dist[near] - cfg.accessibility_circle_gap
            )
            keep = r > 0
            parts.append(_tangent_ranges(pos[near][keep], r[keep], b))

    others = np.ones(world.n_ours, dtype=bool)
    if 0 <= shooter < world.n_ours:
        others[shooter] = False
    robots(world.our_pos[others])
    robots(world.their_pos)
    fld = world.field
    for area in (fld.their_penalty_area, fld.our_penalty_area.with_margin(ROBOT_RADIUS)):
        rect = area.rect
        near_pt = rect.nearest_point(b)
        if np.hypot(near_pt[0] - b[0], near_pt[1] - b[1]) <= cfg.accessibility_area_distance:
            edges = _rect_edges(rect.x_min, rect.x_max, rect.y_min, rect.y_max)
            parts.append(_segment_ranges(edges[:, 0], edges[:, 1], b))
    if not parts:
        return np.zeros((0, 2))
    return np.concatenate(parts, axis=0)


def angles_accessible(angles: ArrayLike, ranges: ArrayLike, wrap: bool = True) -> BoolArray:
    """Whether each angle [rad] lies outside every ``[right, left]`` range, (k,) -> (k,).

    ``wrap=True`` (quirk fix) tests ``(a - right) mod 2π <= left - right``, so ranges that cross
    ±π work; ``wrap=False`` is the reference's raw ``min(right, left) <= a <= max(...)``.
    """
    a = np.asarray(angles, dtype=np.float64)
    r = np.asarray(ranges, dtype=np.float64).reshape(-1, 2)
    if r.shape[0] == 0:
        return np.ones(a.shape, dtype=bool)
    right, left = r[:, 0], r[:, 1]
    if wrap:
        inside = np.mod(a[..., None] - right, 2 * np.pi) <= np.abs(left - right)
    else:
        lo, hi = np.minimum(right, left), np.maximum(right, left)
        inside = (a[..., None] >= lo) & (a[..., None] <= hi)
    result: BoolArray = ~np.any(inside, axis=-1)
    return result


# ------------------------------------------------------------------------------ point checks
# Each check maps (ctx, targets (k, 2), receivers (k,)) to (k,) bool: True = the target passes.
PointCheck = Callable[[FilterContext, FloatArray, NDArray[np.int64]], BoolArray]


def in_field(ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]) -> BoolArray:
    """inField: inside the field lines (inclusive)."""
    return ctx.world.field.is_inside(targets)


def not_in_our_penalty_area(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """NotInPenArea: outside our penalty area grown by ``safety_distance_to_penalty_area``."""
    result: BoolArray = ~ctx.world.field.in_our_penalty_area(
        targets, ctx.config.safety_distance_to_penalty_area
    )
    return result


def outside_their_penalty_area(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """outsideTheirPenArea: outside their area grown by the ball radius (larger margin in
    standard situations)."""
    cfg = ctx.config
    standard = ctx.world.game_state.is_standard_situation
    margin = cfg.their_penalty_area_margin_standard if standard else cfg.their_penalty_area_margin
    result: BoolArray = ~ctx.world.field.in_their_penalty_area(targets, margin)
    return result


def kick_off_rules(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """KickOffRules: during a kick-off only our half (shrunk by a robot radius) outside the
    centre circle (grown by it)."""
    fld = ctx.world.field
    if not ctx.world.game_state.is_kickoff:
        return np.ones(targets.shape[0], dtype=bool)
    m = ctx.config.kickoff_margin
    half = fld.our_half.with_margin(-m).contains(targets)
    result: BoolArray = half & ~fld.in_center_circle(targets, m)
    return result


def in_field_with_margin(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """InFieldWithMargin: inside the field grown by ``field_margin`` (-0.15: 15 cm inside)."""
    return ctx.world.field.is_inside(targets, ctx.config.field_margin)


def keep_direction_during_free_kick(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """KeepDirectionDuringFreekick: during our free kick / kick-off, the pass direction may
    differ from the previously selected one by less than a tolerance that shrinks from π to
    ``min_angle_tolerance`` as the shooter's kicker approaches the ball (spec §8.1 row 6)."""
    w, cfg = ctx.world, ctx.config
    if not w.game_state.is_our_restart or ctx.previous_direction is None:
        return np.ones(targets.shape[0], dtype=bool)
    o = ctx.origin.pos_array
    kicker = w.kicker_pos(ours=True)[ctx.origin.shooter]
    dist = float(np.hypot(kicker[0] - o[0], kicker[1] - o[1])) - BALL_RADIUS
    weight = float(relative(dist, cfg.free_kick_tolerance_near, cfg.free_kick_tolerance_far))
    tolerance = cfg.min_angle_tolerance + weight * (np.pi - cfg.min_angle_tolerance)
    direction = np.arctan2(targets[:, 1] - o[1], targets[:, 0] - o[0])
    result: BoolArray = np.abs(normalize_angle(direction - ctx.previous_direction)) < tolerance
    return result


def keep_min_distance_to_ball(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """KeepMinDistToBall: farther than ``min_distance_to_ball`` from the kick origin."""
    o = ctx.origin.pos_array
    result: BoolArray = (
        np.hypot(targets[:, 0] - o[0], targets[:, 1] - o[1]) > ctx.config.min_distance_to_ball
    )
    return result


def can_be_received_outside_penalty_area(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """CanBeReceivedOutsidePenArea: the receiver's body behind the target (``receive_margin``
    further from the origin) stays outside their penalty area grown by ``receive_margin``."""
    o = ctx.origin.pos_array
    m = ctx.config.receive_margin
    away = targets - o
    norm = np.hypot(away[:, 0], away[:, 1])
    q = targets + away / np.where(norm > 1e-9, norm, 1.0)[:, None] * m
    result: BoolArray = ~ctx.world.field.in_their_penalty_area(q, m)
    return result


def is_target_approach_angle_accessible(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """IsTargetApproachAngleAccessible: the shooter must approach the ball from the side
    opposite the target; that direction (target -> origin) must not be blocked (paper Fig. 2).
    Quirk fix: angles are compared with wrapping (``wrap_accessibility_angles``)."""
    o = ctx.origin.pos_array
    approach = np.arctan2(o[1] - targets[:, 1], o[0] - targets[:, 0])
    return angles_accessible(approach, ctx.inaccessible, ctx.config.wrap_accessibility_angles)


def is_not_near_goal_line(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> BoolArray:
    """IsNotNearGoalLine: ``x < L/2 - safety_distance_to_goal_line``."""
    limit = ctx.world.field.half_length - ctx.config.safety_distance_to_goal_line
    result: BoolArray = targets[:, 0] < limit
    return result


def reception_spots(world: WorldState, origin: ArrayLike, targets: ArrayLike) -> FloatArray:
    """Where the receiver's centre must be so its dribbler meets the ball at each target:
    ``center_to_dribbler + BALL_RADIUS`` behind the target seen from ``origin``, (k, 2)."""
    o = np.asarray(origin, dtype=np.float64)
    tgt = np.asarray(targets, dtype=np.float64).reshape(-1, 2)
    away = tgt - o
    norm = np.hypot(away[:, 0], away[:, 1])
    unit = away / np.where(norm > 1e-9, norm, 1.0)[:, None]
    result: FloatArray = tgt + unit * (world.our_limits.center_to_dribbler + BALL_RADIUS)
    return result


def is_reachable(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> tuple[BoolArray, FloatArray]:
    """IsReachable (spec §8.1.1, approximated as the spec allows): the receiver's direct
    bang-bang path to its reception spot, sampled every ``reachable_time_step`` from
    ``reachable_start_time``, must stay inside the field (plus boundary, minus a robot radius),
    outside both penalty areas (with margins) and clear of the other robots (constant velocity;
    opponents up to ``reachable_opponent_horizon``) and of the predicted ball (by the stop
    radius during stop and the opponents' restarts).

    Deviation: the path is planned to the reception spot behind the target (the one the
    receiver really drives, and the one the pass creator times) rather than to the target.

    Returns ``(reachable (k,), time to the spot (k,) [s])``.
    """
    w, cfg = ctx.world, ctx.config
    k = targets.shape[0]
    if k == 0:
        return np.zeros(0, dtype=bool), np.zeros(0)
    spots = reception_spots(w, ctx.origin.pos_array, targets)
    lim = w.our_limits
    paths = _sync_paths_trusted(
        w.our_pos[receivers], spots, w.our_vel[receivers], lim.v_max, lim.acc_max
    )
    total = paths.total_time
    total_max = float(total.max())
    n_samples = max(
        1, int(np.ceil((total_max - cfg.reachable_start_time) / cfg.reachable_time_step)) + 1
    )
    times: FloatArray = cfg.reachable_start_time + cfg.reachable_time_step * np.arange(
        n_samples, dtype=np.float64
    )
    t = np.minimum(times[None, :], total[:, None])  # (k, m): the end is sampled at rest
    px, py = paths.positions(t)  # (k, m) each
    # Area rules, other robots (constant velocity; opponents only for the first
    # ``reachable_opponent_horizon`` seconds; only robots whose swept box, grown by the
    # clearance, overlaps the path's box are sampled) and the predicted ball, per target in
    # one compiled loop (heuristics._filter_kernels; the tests compare it with the numpy
    # formulation).
    robots, vels, opponent, rows = ctx._robot_table
    if w.ball_speed > 1e-6 or w.ball_z > 1e-3 or abs(w.ball_vel_z) > 1e-3:
        # t[i, j] is times[j] or total[i]: evaluate the ball at those m + k times only (the
        # model is elementwise in t), in one call
        at = _shared_ball_trajectory(w, ctx.ball).pos_at(np.concatenate([times, total]))
        ball_x, ball_y, moving = at[:, 0].copy(), at[:, 1].copy(), True
    else:
        ball_x, ball_y, moving = w.ball_pos[:1].copy(), w.ball_pos[1:2].copy(), False
    keep_away = w.game_state in (GameState.STOP, GameState.FREE_KICK_THEM, GameState.KICKOFF_THEM)
    clearance = cfg.reachable_stop_clearance if keep_away else cfg.reachable_ball_clearance
    result = np.empty(k, dtype=np.bool_)
    reachable_kernel(
        np.ascontiguousarray(px),
        np.ascontiguousarray(py),
        np.ascontiguousarray(t),
        times,
        np.ascontiguousarray(total, dtype=np.float64),
        receivers.astype(np.int64),
        robots,
        vels,
        opponent,
        rows,
        ctx._reachable_bounds,
        ball_x,
        ball_y,
        moving,
        np.array([cfg.reachable_robot_clearance, cfg.reachable_opponent_horizon, clearance**2]),
        result,
    )
    return result, total


POINT_CHECKS: tuple[tuple[str, PointCheck], ...] = (
    ("inField", in_field),
    ("NotInPenArea", not_in_our_penalty_area),
    ("outsideTheirPenArea", outside_their_penalty_area),
    ("KickOffRules", kick_off_rules),
    ("InFieldWithMargin", in_field_with_margin),
    ("KeepDirectionDuringFreekick", keep_direction_during_free_kick),
    ("KeepMinDistToBall", keep_min_distance_to_ball),
    ("CanBeReceivedOutsidePenArea", can_be_received_outside_penalty_area),
    ("IsTargetApproachAngleAccessible", is_target_approach_angle_accessible),
    ("IsNotNearGoalLine", is_not_near_goal_line),
)
"""The cheap point checks in order (``IsReachable`` runs last, only on survivors)."""

_REACHABLE_CODE = POINT_CHECK_NAMES.index("IsReachable")


def _cheap_codes(ctx: FilterContext, targets: FloatArray) -> CodeArray:
    """(k,) the first failed cheap point check of each target (``IsReachable`` left out):
    ``PASSED`` or the index into :data:`POINT_CHECK_NAMES`.

    The same comparisons as the functions of :data:`POINT_CHECKS` (tested against them), in
    one compiled pass (:func:`heuristics._filter_kernels.cheap_codes_kernel`); the checks that
    cannot fail in this frame (no kick-off, no restart direction, no blocked approach angles)
    are not evaluated, the others without a closed form there run here.
    """
    k = targets.shape[0]
    extra = np.ones((3, k), dtype=np.bool_)
    use = np.zeros(3, dtype=np.bool_)
    state = ctx.world.game_state
    if state.is_kickoff:
        extra[0], use[0] = kick_off_rules(ctx, targets, _NO_RECEIVERS), True
    if state.is_our_restart and ctx.previous_direction is not None:
        extra[1], use[1] = keep_direction_during_free_kick(ctx, targets, _NO_RECEIVERS), True
    if ctx.inaccessible.shape[0]:
        extra[2] = is_target_approach_angle_accessible(ctx, targets, _NO_RECEIVERS)
        use[2] = True
    codes = np.empty(k, dtype=np.int8)
    cheap_codes_kernel(
        np.ascontiguousarray(targets, dtype=np.float64),
        np.ascontiguousarray(ctx.origin.pos_array, dtype=np.float64),
        ctx._point_bounds,
        ctx._point_params,
        extra,
        use,
        codes,
    )
    return codes


_NO_RECEIVERS = np.zeros(0, dtype=np.int64)  # (the cheap checks do not read the receivers)


def passes_cheap_checks(ctx: FilterContext, targets: ArrayLike, receivers: ArrayLike) -> BoolArray:
    """(k,) True where a target passes every point check except ``IsReachable`` (the cheap
    ones; used to refill rejected random targets, paper §2)."""
    tgt, _ = _targets_and_receivers(ctx.world, targets, receivers)
    result: BoolArray = _cheap_codes(ctx, tgt) == PASSED
    return result


@dataclass(frozen=True, eq=False)
class PointCheckResult:
    """``codes`` (k,) int8 (``PASSED`` or an index into :data:`FILTER_NAMES`) and
    ``receiver_times`` (k,) [s]: the receiver's bang-bang time to its reception spot, NaN
    where ``IsReachable`` did not run."""

    codes: CodeArray
    receiver_times: FloatArray


def _targets_and_receivers(
    world: WorldState, targets: ArrayLike, receivers: ArrayLike
) -> tuple[FloatArray, NDArray[np.int64]]:
    tgt = np.asarray(targets, dtype=np.float64)
    if tgt.ndim != 2 or tgt.shape[1] != 2 or not np.all(np.isfinite(tgt)):
        raise ValueError(f"targets must be finite points of shape (k, 2), got {tgt.shape}")
    k = tgt.shape[0]
    recv = np.asarray(receivers)
    if recv.ndim == 0:
        recv = np.full(k, recv)
    if recv.shape != (k,) or (k and not np.issubdtype(recv.dtype, np.integer)):
        raise ValueError(f"receivers must be ({k},) robot rows of our_pos, got {recv.shape}")
    if k and (recv.min() < 0 or recv.max() >= world.n_ours):
        raise ValueError(f"receivers must be rows of our_pos (0..{world.n_ours - 1}), got {recv}")
    return tgt, recv.astype(np.int64)


def run_point_checks(
    ctx: FilterContext, targets: ArrayLike, receivers: ArrayLike
) -> PointCheckResult:
    """All point checks (spec §8.1) with the receivers' times to their reception spots."""
    tgt, recv = _targets_and_receivers(ctx.world, targets, receivers)
    k = tgt.shape[0]
    codes = _cheap_codes(ctx, tgt)
    alive = codes == PASSED
    times = np.full(k, np.nan)
    idx = np.flatnonzero(alive)
    if idx.size:
        reachable, t = is_reachable(ctx, tgt[idx], recv[idx])
        codes[idx[~reachable]] = _REACHABLE_CODE
        times[idx] = t
    return PointCheckResult(codes, times)


def check_targets(ctx: FilterContext, targets: ArrayLike, receivers: ArrayLike) -> CodeArray:
    """Run the point checks (spec §8.1) on (k, 2) targets for (k,) receivers.

    Returns (k,) int8: ``PASSED`` (-1) or the index into :data:`FILTER_NAMES` of the first
    failed check. ``IsReachable`` only runs for targets that passed all other checks.
    """
    return run_point_checks(ctx, targets, receivers).codes


def check_target(ctx: FilterContext, target: ArrayLike, receiver: int) -> str | None:
    """Name of the first failed point check for one target, or ``None``."""
    code = int(
        check_targets(ctx, np.asarray(target, dtype=np.float64).reshape(1, 2), [receiver])[0]
    )
    return None if code == PASSED else FILTER_NAMES[code]


def code_names(codes: ArrayLike) -> list[str | None]:
    """Names for codes returned by :func:`check_targets` (``None`` for ``PASSED``)."""
    return [None if int(c) == PASSED else FILTER_NAMES[int(c)] for c in np.asarray(codes).ravel()]


def count_rejections(codes: ArrayLike) -> dict[str, int]:
    """Counts of each failed check name among ``codes`` (only names that occur)."""
    c = np.asarray(codes).ravel()
    values, counts = np.unique(c[c != PASSED], return_counts=True)
    return {FILTER_NAMES[int(v)]: int(n) for v, n in zip(values, counts, strict=True)}


# ------------------------------------------------------------------------------ pass checks
def not_reaching_our_penalty_area_soon(
    world: WorldState,
    batch: PassBatch,
    config: FilterConfig | None = None,
    *,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> BoolArray:
    """Spec §8.3: keep a pass unless the ball reaches our penalty area in under
    ``min_pass_duration_until_reaching_penalty_area``, (n,) bool.

    The half-line from the current ball position through the target is intersected with the
    three field-side edges of our penalty area; the kick's travel time to each crossing decides.
    Quirk fix: chip passes are timed with the chip model (``chip_model_for_pen_area_timing``).
    """
    cfg = config or _DEFAULT_FILTERS
    n = len(batch)
    if n == 0:
        return np.zeros(0, dtype=bool)
    fld = world.field
    p = _ball_params(ball)
    reach = 2.0 * float(np.hypot(fld.length, fld.width)) + 1.0
    chip = batch.is_chip if cfg.chip_model_for_pen_area_timing else np.zeros(n, dtype=np.bool_)
    v_thr, cum_t, cum_d, hop_v = _chip_tables_of(p, float(chip_angle))
    result = np.empty(n, dtype=np.bool_)
    # per pass: the crossings of the half-line with the area's edges, timed (compiled loop)
    pen_area_soon_kernel(
        np.ascontiguousarray(world.ball_pos, dtype=np.float64),
        np.ascontiguousarray(batch.source, dtype=np.float64),
        np.ascontiguousarray(batch.target, dtype=np.float64),
        np.ascontiguousarray(batch.kick_speed, dtype=np.float64),
        np.ascontiguousarray(chip, dtype=np.bool_),
        fld.our_penalty_area.perimeter_segments,
        reach,
        float(cfg.min_pass_duration_until_reaching_penalty_area),
        np.array([p.acc_slide, p.acc_roll, p.inertia_distribution]),
        v_thr,
        cum_t,
        cum_d,
        hop_v,
        result,
    )
    return result


def can_target_orientation_be_reached_in_time(
    world: WorldState,
    batch: PassBatch,
    origin: KickOrigin,
    config: FilterConfig | None = None,
) -> BoolArray:
    """Spec §8.2 (paper §2.2): with the ball still rolling to the shooter, keep a pass only if
    the shooter can turn to the needed orientation in time, (n,) bool.

    Needed orientation: facing the incoming ball (RECEIVE) or the pass direction (REDIRECT,
    the simulator's simple redirect model). Keep if the rotation takes less than
    ``always_allow_small_rotation_time`` or ``rotation + rotation_time_safety_margin <=
    impact_time``. A ball at rest keeps everything.
    """
    cfg = config or _DEFAULT_FILTERS
    n = len(batch)
    if origin.at_rest or n == 0:
        return np.ones(n, dtype=bool)
    b = world.ball_pos
    to_ball = np.arctan2(b[1] - batch.source[:, 1], b[0] - batch.source[:, 0])
    delta = batch.target - batch.source
    to_target = np.arctan2(delta[:, 1], delta[:, 0])
    angle = np.where(batch.redirect, to_target, to_ball)
    assert world.our_orientation is not None and world.our_angular_vel is not None
    lim = world.our_limits
    t_rot = _rotation_time_trusted(  # (the world's finite arrays, positive limits)
        world.our_angular_vel[batch.shooter],
        world.our_orientation[batch.shooter],
        angle,
        lim.vel_max_w,
        lim.acc_max_w,
    )
    result: BoolArray = (t_rot < cfg.always_allow_small_rotation_time) | (
        t_rot + cfg.rotation_time_safety_margin <= origin.impact_time
    )
    return result
