"""The raters' parameter sets (spec §9 defaults, SI units): plain frozen dataclasses.

In a module of their own so that :mod:`heuristics.rating.context` (which bundles them into
``RatingConfig``) and the raters (which read them from the context) import each other in one
direction only. Each rater module re-exports its own configs.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS
from heuristics.validation import check_numbers

__all__ = [
    "AngleRangeConfig",
    "FinisherConfig",
    "GoalKickConfig",
    "InterceptionConfig",
    "PassabilityConfig",
    "PressureConfig",
    "RateCombination",
    "RedirectConfig",
]


@dataclass(frozen=True)
class PassabilityConfig:
    """Speeds [m/s] (spec §9.1)."""

    min_pass_speed: float = 1.0
    worst_receiving_speed: float = 0.0
    best_receiving_speed: float = 2.0

    def __post_init__(self) -> None:
        check_numbers(self)
        if self.best_receiving_speed == self.worst_receiving_speed:
            raise ValueError("PassabilityConfig: best and worst receiving speed must differ")


@dataclass(frozen=True)
class PressureConfig:
    """Shape of the pressure map (spec §9.2); fractions of the half length / width."""

    max_x_fraction: float = 0.75
    source_shift: float = 0.35
    min_x_cap: float = 0.25
    lane_width_divisor: float = 6.0
    y_falloff_divisor: float = 2.5
    y_rating_floor: float = 0.1
    forward_bonus: float = 0.5

    def __post_init__(self) -> None:
        check_numbers(self)
        if self.max_x_fraction <= 0 or self.lane_width_divisor <= 0 or self.y_falloff_divisor <= 0:
            raise ValueError(
                "PressureConfig: max_x_fraction, lane_width_divisor and y_falloff_divisor "
                "must be positive"
            )


class RateCombination(enum.Enum):
    """How the per-(robot, range) minima of one pass are combined (spec §9.3)."""

    SMALLEST = "smallest"
    RECIPROCAL_SUM = "reciprocal_sum"
    COUNTER_PROBABILITY = "counter_probability"


@dataclass(frozen=True)
class InterceptionConfig:
    """Spec §9.3 defaults (SI units) plus the minimiser's resolution.

    Attributes:
        slow_reaction_time / fast_reaction_time: reaction of the slow / fast robot [s].
        scoring_factor: multiplies the score (the dynamic offset is added to it).
        min_dist_to_robot: extra clearance [m]; radius = robot + ball + this = 0.1415 m.
        chip_kick_penalty: subtracted from chip passes (paper §3.1).
        max_dist_own_bots: own robots farther than this from the source are ignored [m].
        slow_vel / slow_acc / slow_brk: limits of the slow robot [m/s, m/s², m/s²].
        consider_preparation_time: use the pass's preparation time (else 0).
        rate_combination: see :class:`RateCombination`.
        robot_radius / ball_radius: [m].
        receiver_margin: ranges must start this much ball travel before the target [m].
        min_range_duration: shorter time ranges are dropped [s].
        time_tolerance / relative_time_tolerance: time resolution of the minimum [s, -]; the
            score minimum is taken over each range shrunk by ``tol(t) = time_tolerance +
            relative_time_tolerance·t`` at both ends, as the release's Brent search (absolute
            0.01 s, relative 1e-3) never evaluates that close to a range end. This reproduces
            the release's values where the minimum lies at a range end (spec §9.3 table: e.g.
            the minimum at t 0.981 of the range ending at 0.9999). Interception (the ball
            entering the slow circle) is still detected over the whole range. 0 gives the
            exact minimum.
        grid_points: grid times per piece of a range (>= 3).
        skip_by_bound: skip jobs whose bound shows they cannot lower the score (SMALLEST).
        refine_steps / refine_points: refinement steps of the minimiser and the times each
            step evaluates per bracket (a zoom grid; the first penetration step starts from the
            closest approach of the linearised motion).
        refine_margin: with SMALLEST, a job is refined only if its grid minimum is within this
            of its pass's best grid minimum (or its penetration bound reaches 0).
    """

    slow_reaction_time: float = 0.08
    fast_reaction_time: float = 0.0
    scoring_factor: float = 1.0
    min_dist_to_robot: float = 0.03
    chip_kick_penalty: float = 0.1
    max_dist_own_bots: float = 3.0
    slow_vel: float = 1.0
    slow_acc: float = 1.0
    slow_brk: float = 2.5
    consider_preparation_time: bool = True
    rate_combination: RateCombination = RateCombination.SMALLEST
    robot_radius: float = ROBOT_RADIUS
    ball_radius: float = BALL_RADIUS
    receiver_margin: float = ROBOT_RADIUS
    min_range_duration: float = 0.01
    time_tolerance: float = 0.01
    relative_time_tolerance: float = 1e-3
    grid_points: int = 7
    skip_by_bound: bool = True
    refine_steps: int = 2
    refine_points: int = 8
    refine_margin: float = 0.25

    def __post_init__(self) -> None:
        check_numbers(
            self,
            ">= 0",
            (
                "slow_reaction_time",
                "fast_reaction_time",
                "scoring_factor",
                "min_dist_to_robot",
                "chip_kick_penalty",
                "max_dist_own_bots",
                "robot_radius",
                "ball_radius",
                "receiver_margin",
                "min_range_duration",
                "time_tolerance",
                "relative_time_tolerance",
            ),
        )
        check_numbers(self, "> 0", ("slow_vel", "slow_acc", "slow_brk"))
        if not isinstance(self.rate_combination, RateCombination):
            raise ValueError(
                "InterceptionConfig.rate_combination must be a RateCombination "
                f"({', '.join(c.name for c in RateCombination)}), got {self.rate_combination!r}"
            )
        if (
            self.grid_points < 3
            or self.refine_steps < 0
            or self.refine_points < 2
            or not self.refine_margin >= 0
        ):
            raise ValueError(
                "InterceptionConfig needs grid_points >= 3, refine_steps >= 0, "
                "refine_points >= 2, refine_margin >= 0"
            )

    @property
    def dist_to_robot(self) -> float:
        """Radius of both moving robots: robot + ball + min distance (0.1415 m)."""
        return self.robot_radius + self.ball_radius + self.min_dist_to_robot


def _check(obj: object, positive: tuple[str, ...], non_negative: tuple[str, ...]) -> None:
    check_numbers(obj, "> 0", positive)
    check_numbers(obj, ">= 0", non_negative)


@dataclass(frozen=True)
class AngleRangeConfig:
    """AngleRangeRater and MovingObstacleGen parameters (spec §9.5), SI units."""

    max_horizon: float = 2.0
    time_for_bot_to_react: float = 0.12
    probably_a_goal_angle: float = 0.3
    max_opponent_reaction_vel: float = 1.5
    time_before_reaction_usage_factor: float = 0.1
    none_optimal_drive_factor: float = 1.0
    kick_speed: float = 6.5
    obstacle_reaction_time: float = 0.1
    obstacle_radius: float = ROBOT_RADIUS + BALL_RADIUS
    reaction_field_margin: float = 4 * ROBOT_RADIUS

    def __post_init__(self) -> None:
        _check(
            self,
            ("probably_a_goal_angle", "max_opponent_reaction_vel", "kick_speed"),
            (
                "max_horizon",
                "time_for_bot_to_react",
                "time_before_reaction_usage_factor",
                "none_optimal_drive_factor",
                "obstacle_reaction_time",
                "obstacle_radius",
                "reaction_field_margin",
            ),
        )


@dataclass(frozen=True)
class GoalKickConfig:
    """GoalRater parameters (spec §9.5); see the module docstring for the quirk fix.

    Attributes:
        best_improvement: improvement for full marks (only with ``improvement_over_source``).
        time_to_kick_factor: share of the pass duration the obstacles may react in.
        exclude_shooter_and_receiver: the pass's own shooter and receiver are no obstacles
            (Decision 2; ``False`` reproduces the release's quirk).
        improvement_over_source: the release's formula ``min(relative(s_tgt − s_src, 0,
            best_improvement), s_tgt)``; ``False`` (paper, Decision 5) rates ``s_tgt``.
    """

    best_improvement: float = 0.5
    time_to_kick_factor: float = 0.5
    exclude_shooter_and_receiver: bool = True
    improvement_over_source: bool = False

    def __post_init__(self) -> None:
        _check(self, ("best_improvement",), ("time_to_kick_factor",))


@dataclass(frozen=True)
class RedirectConfig:
    """ReflectorRater parameters (spec §9.6): angles [rad], improvement for full marks.

    The redirect-angle factor is 1 below ``min_critical_angle`` and 0 above
    ``max_critical_angle``. The defaults are the paper's 50° / 70° (Decision 6);
    :meth:`release` gives the release's code values 0.9 rad (51.6°) / 1.2 rad (68.8°).
    """

    min_critical_angle: float = math.radians(50.0)
    max_critical_angle: float = math.radians(70.0)
    best_improvement: float = 0.5

    def __post_init__(self) -> None:
        _check(self, ("best_improvement", "max_critical_angle"), ("min_critical_angle",))
        if self.min_critical_angle >= self.max_critical_angle:
            raise ValueError(
                "RedirectConfig.min_critical_angle must be below max_critical_angle, got "
                f"{self.min_critical_angle} >= {self.max_critical_angle}"
            )

    @classmethod
    def release(cls) -> RedirectConfig:
        """The release's critical angles 0.9 / 1.2 rad."""
        return cls(min_critical_angle=0.9, max_critical_angle=1.2)


@dataclass(frozen=True)
class FinisherConfig:
    """FinisherRater parameters (spec §9.7) and the shape approximation [m]."""

    best_improvement: float = 0.5
    penalty_factor: float = 0.8
    sampling_step: float = 0.2
    max_dribbling_length: float = 0.87
    corner_radius: float = 0.6
    side_margin: float = 2 * ROBOT_RADIUS
    side_band: float = 1.0
    front_margin: float = 3 * ROBOT_RADIUS - BALL_RADIUS
    front_band: float = 1.9
    on_shape_tolerance: float = ROBOT_RADIUS

    def __post_init__(self) -> None:
        _check(
            self,
            ("best_improvement", "sampling_step", "corner_radius"),
            (
                "penalty_factor",
                "max_dribbling_length",
                "side_margin",
                "side_band",
                "front_margin",
                "front_band",
                "on_shape_tolerance",
            ),
        )
