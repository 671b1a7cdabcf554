"""Pass filters (paper §2.2, spec §8): every rejection has a name.

Three kinds of checks, all vectorised:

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
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics.ball import BallParams
from heuristics.passes import CREATION_REJECTION_NAMES, KickOrigin, Pass, PassBatch
from heuristics.world import WorldState

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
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
    """

    world: WorldState
    origin: KickOrigin
    config: FilterConfig
    previous_direction: float | None
    inaccessible: FloatArray

    @classmethod
    def build(
        cls,
        world: WorldState,
        origin: KickOrigin,
        config: FilterConfig | None = None,
        previous_selected: Pass | list[Pass] | tuple[Pass, ...] | None = None,
    ) -> FilterContext:
        """Prepare the checks for one kick origin (``previous_selected``: last frame's pass(es))."""
        raise NotImplementedError


def inaccessible_ball_angles(
    world: WorldState, shooter: int, config: FilterConfig | None = None
) -> FloatArray:
    """Approach-angle ranges from the ball that the shooter cannot use (spec §8.1).

    Returns (r, 2) ``[right, left]`` with ``right <= left`` [rad] (``right`` may be below -π).
    Empty when the ball is faster than ``ball_rolling_threshold``.
    """
    raise NotImplementedError


def angles_accessible(angles: ArrayLike, ranges: ArrayLike, wrap: bool = True) -> BoolArray:
    """Whether each angle [rad] lies outside every ``[right, left]`` range, (k,) -> (k,).

    ``wrap=True`` (quirk fix) tests ``(a - right) mod 2π <= left - right``; ``wrap=False`` the
    reference's raw ``min <= a <= max``.
    """
    raise NotImplementedError


def check_targets(ctx: FilterContext, targets: ArrayLike, receivers: ArrayLike) -> CodeArray:
    """Run the point checks (spec §8.1) on (k, 2) targets for (k,) receivers.

    Returns (k,) int8: ``PASSED`` (-1) or the index into :data:`FILTER_NAMES` of the first
    failed check. ``IsReachable`` only runs for targets that passed all other checks.
    """
    raise NotImplementedError


def check_target(ctx: FilterContext, target: ArrayLike, receiver: int) -> str | None:
    """Name of the first failed point check for one target, or ``None``."""
    raise NotImplementedError


def code_names(codes: ArrayLike) -> list[str | None]:
    """Names for codes returned by :func:`check_targets` (``None`` for ``PASSED``)."""
    raise NotImplementedError


def count_rejections(codes: ArrayLike) -> dict[str, int]:
    """Counts of each failed check name among ``codes`` (only names that occur)."""
    raise NotImplementedError


def not_reaching_our_penalty_area_soon(
    world: WorldState,
    batch: PassBatch,
    config: FilterConfig | None = None,
    *,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> BoolArray:
    """Spec §8.3: keep a pass unless the ball reaches our penalty area in under 1.5 s (n,)."""
    raise NotImplementedError


def can_target_orientation_be_reached_in_time(
    world: WorldState,
    batch: PassBatch,
    origin: KickOrigin,
    config: FilterConfig | None = None,
) -> BoolArray:
    """Spec §8.2 (rolling ball only): keep a pass if the shooter can turn in time, (n,)."""
    raise NotImplementedError
