"""The pass tracker's records: outcomes, configuration, kick events, tracked passes and the
pass statistics fed to the dynamic interception rating (spec §11, §12; paper §3.2, §3.3).

Split from :mod:`heuristics.tracking` (which re-exports every name here) so that the tracker
module stays one seam: detection, matching and judging.
"""

from __future__ import annotations

import enum
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from heuristics._types import IntArray
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS
from heuristics.pass_types import Pass
from heuristics.validation import check_numbers
from heuristics.zones import N_ZONES, NO_ZONE


class PassOutcome(enum.Enum):
    """Why a tracked pass ended (``SUCCESS`` or one failure reason)."""

    SUCCESS = "success"
    INTERCEPTED = "intercepted"
    WRONG_RECEIVER = "wrong_receiver"
    OUT = "out"
    TOO_LATE = "too_late"
    TOO_EARLY = "too_early"
    MISSED_TARGET = "missed_target"
    STOPPED = "stopped"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class TrackingConfig:
    """Parameters of the tracker (spec §11, §12.1); SI units, angles in rad."""

    pass_buffer_horizon: float = 0.5
    max_passes_to_remember: int = 10
    time_receiver_has_to_arrive_before: float = 0.1
    max_vel_to_receive: float = 0.3
    max_kick_angle_change: float = float(np.deg2rad(45.0))
    min_fit_score: float = 0.5
    min_kick_velocity: float = 0.7
    min_kick_fit_age: float = 0.2
    keep_current_pass_hyst: float = 0.2
    max_shooter_orientation_error: float = float(np.deg2rad(30.0))
    success_ball_distance: float = ROBOT_RADIUS
    success_target_distance: float = 0.5
    success_time_tolerance: float = 0.35
    filter_blocked_passes_min_dist: float = 0.5
    # kick detection from the observed ball state
    kick_speed_jump: float = 0.5
    kick_direction_jump: float = float(np.deg2rad(25.0))
    kick_robot_distance: float = 0.25
    # matching by predicted positions
    position_tolerance: float = 0.12
    position_tolerance_per_metre: float = 0.15
    # end of a pass
    contact_distance_ours: float = ROBOT_RADIUS
    contact_distance_theirs: float = ROBOT_RADIUS + BALL_RADIUS + 0.03
    max_contact_height: float = 0.15
    stopped_speed: float = 0.05
    timeout_after_duration: float = 1.5
    shooter_release_time: float = 0.25
    touch_speed_drop: float = 0.15
    touch_direction_change: float = float(np.deg2rad(8.0))
    touch_min_speed: float = 0.3

    def __post_init__(self) -> None:
        check_numbers(self, ">= 0", exclude=("max_passes_to_remember",))
        check_numbers(self, "int > 0", ("max_passes_to_remember",))


@dataclass(frozen=True)
class KickEvent:
    """A kick detected from the observed ball: time [s], kicking robot (our row index),
    ball position (2,) [m] and velocity (2,) [m/s] at detection."""

    time: float
    kicker: int
    pos: tuple[float, float]
    vel: tuple[float, float]


@dataclass(frozen=True)
class TrackedPass:
    """A pass that was played and has ended.

    Attributes:
        pass_: the matched planned pass.
        kick_time: detected kick time [s]; end_time: when the pass ended [s].
        kicker: robot that kicked (our row index).
        outcome: success or the failure reason.
        origin_zone / target_zone: zone indices of source and target (spec §12.3, -1 = none).
        line_reached_on_time: the receiver was on the pass line, slow, before the ball (§11 step 7).
        fit_score: the matching score of the accepted plan.
        end_robot: who touched the ball at the end (``("ours"|"theirs", index)``) or ``None``.
    """

    pass_: Pass
    kick_time: float
    end_time: float
    kicker: int
    outcome: PassOutcome
    origin_zone: int
    target_zone: int
    line_reached_on_time: bool
    fit_score: float
    end_robot: tuple[str, int] | None

    @property
    def success(self) -> bool:
        """True when the pass succeeded."""
        return self.outcome is PassOutcome.SUCCESS

    def to_dict(self) -> dict[str, Any]:
        """Plain data (JSON-friendly)."""
        p = self.pass_
        return {
            "source": list(p.source),
            "target": list(p.target),
            "kick": p.kick.name,
            "receiver": p.receiver,
            "shooter": p.shooter,
            "duration": p.duration,
            "kick_time": self.kick_time,
            "end_time": self.end_time,
            "outcome": self.outcome.value,
            "origin_zone": self.origin_zone,
            "target_zone": self.target_zone,
            "line_reached_on_time": self.line_reached_on_time,
            "fit_score": self.fit_score,
        }


# ----------------------------------------------------------------------------------------------
# statistics
# ----------------------------------------------------------------------------------------------
STATS_FORMAT_VERSION = 1


@dataclass
class PassStatistics:
    """Pass success statistics (spec §12): totals and the zone-pair matrices.

    ``zone_total[o, t]`` / ``zone_successful[o, t]`` count passes from origin zone ``o`` to target
    zone ``t`` (shape (10, 10)). The owner (an agent or the environment) decides how long they
    live; :meth:`reset` clears them. Satisfies the dynamic rater's statistics view
    (``n_passes``, ``n_successful``, zone success/failure counts).
    """

    n_passes: int = 0
    n_successful: int = 0
    n_line_reached_on_time: int = 0
    zone_total: IntArray = field(default_factory=lambda: np.zeros((N_ZONES, N_ZONES), np.int64))
    zone_successful: IntArray = field(
        default_factory=lambda: np.zeros((N_ZONES, N_ZONES), np.int64)
    )
    outcomes: dict[str, int] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.zone_total = np.asarray(self.zone_total, dtype=np.int64).copy()
        self.zone_successful = np.asarray(self.zone_successful, dtype=np.int64).copy()
        for key in ("zone_total", "zone_successful"):
            if getattr(self, key).shape != (N_ZONES, N_ZONES):
                raise ValueError(f"PassStatistics.{key} must have shape ({N_ZONES}, {N_ZONES})")
        if np.any(self.zone_successful > self.zone_total) or np.any(self.zone_successful < 0):
            raise ValueError("PassStatistics: zone_successful must lie in [0, zone_total]")
        if not 0 <= self.n_successful <= self.n_passes:
            raise ValueError("PassStatistics: n_successful must lie in [0, n_passes]")

    @property
    def success_ratio(self) -> float:
        """Successful / all passes (NaN before the first pass)."""
        return self.n_successful / self.n_passes if self.n_passes else float("nan")

    @property
    def zone_failed(self) -> IntArray:
        """(10, 10) failed passes per zone pair."""
        result: IntArray = self.zone_total - self.zone_successful
        return result

    def zone_counts(
        self, origin_zone: IntArray, target_zone: IntArray
    ) -> tuple[IntArray, IntArray]:
        """(successes, failures) per zone pair, vectorised; pairs with a ``-1`` zone give 0."""
        o = np.asarray(origin_zone, dtype=np.int64)
        t = np.asarray(target_zone, dtype=np.int64)
        valid = (o >= 0) & (t >= 0)
        oi, ti = np.where(valid, o, 0), np.where(valid, t, 0)
        succ = np.where(valid, self.zone_successful[oi, ti], 0)
        fail = np.where(valid, self.zone_total[oi, ti] - self.zone_successful[oi, ti], 0)
        return succ.astype(np.int64), fail.astype(np.int64)

    def record(self, tracked: TrackedPass) -> None:
        """Count one finished pass."""
        self.n_passes += 1
        self.n_line_reached_on_time += int(tracked.line_reached_on_time)
        self.n_successful += int(tracked.success)
        self.outcomes[tracked.outcome.value] = self.outcomes.get(tracked.outcome.value, 0) + 1
        if tracked.origin_zone != NO_ZONE and tracked.target_zone != NO_ZONE:
            self.zone_total[tracked.origin_zone, tracked.target_zone] += 1
            self.zone_successful[tracked.origin_zone, tracked.target_zone] += int(tracked.success)

    def reset(self) -> None:
        """Forget everything."""
        self.n_passes = self.n_successful = self.n_line_reached_on_time = 0
        self.zone_total[:] = 0
        self.zone_successful[:] = 0
        self.outcomes.clear()

    def copy(self) -> PassStatistics:
        """An independent copy."""
        return PassStatistics.from_dict(self.to_dict())

    def to_dict(self) -> dict[str, Any]:
        """Plain data with a format version."""
        return {
            "format_version": STATS_FORMAT_VERSION,
            "n_passes": self.n_passes,
            "n_successful": self.n_successful,
            "n_line_reached_on_time": self.n_line_reached_on_time,
            "zone_total": self.zone_total.tolist(),
            "zone_successful": self.zone_successful.tolist(),
            "outcomes": dict(self.outcomes),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> PassStatistics:
        """Inverse of :meth:`to_dict`; raises ``ValueError`` naming what is wrong."""
        if not isinstance(data, dict):
            raise ValueError(f"pass statistics must be a JSON object, got {type(data).__name__}")
        version = data.get("format_version")
        if version != STATS_FORMAT_VERSION:
            raise ValueError(
                f"pass statistics format_version {version!r} is not supported "
                f"(accepted: {STATS_FORMAT_VERSION})"
            )
        known = {
            "format_version",
            "n_passes",
            "n_successful",
            "n_line_reached_on_time",
            "zone_total",
            "zone_successful",
            "outcomes",
        }
        unknown = set(data) - known
        if unknown:
            raise ValueError(f"unknown pass statistics key(s): {sorted(unknown)}")
        try:
            return cls(
                n_passes=int(data["n_passes"]),
                n_successful=int(data["n_successful"]),
                n_line_reached_on_time=int(data.get("n_line_reached_on_time", 0)),
                zone_total=np.array(data["zone_total"], dtype=np.int64),
                zone_successful=np.array(data["zone_successful"], dtype=np.int64),
                outcomes={str(k): int(v) for k, v in data.get("outcomes", {}).items()},
            )
        except KeyError as err:
            raise ValueError(f"pass statistics lack the key {err.args[0]!r}") from err

    def to_json(self) -> str:
        """JSON text."""
        return json.dumps(self.to_dict())

    @classmethod
    def from_json(cls, text: str) -> PassStatistics:
        """Parse :meth:`to_json` output; malformed text raises ``ValueError``."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as err:
            raise ValueError(f"pass statistics are not valid JSON: {err}") from err
        return cls.from_dict(data)

    def save(self, path: str | Path) -> None:
        """Write JSON atomically (temp file + rename)."""
        path = Path(path)
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(self.to_json())
        tmp.replace(path)

    @classmethod
    def load(cls, path: str | Path) -> PassStatistics:
        """Read a file written by :meth:`save`."""
        return cls.from_json(Path(path).read_text())


__all__ = [
    "STATS_FORMAT_VERSION",
    "KickEvent",
    "PassOutcome",
    "PassStatistics",
    "TrackedPass",
    "TrackingConfig",
]
