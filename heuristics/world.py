"""The frozen world snapshot the pass pipeline reads (DESIGN.md contract).

All arrays are float64 in the field frame of the team to move (that team attacks +x), SI units.
Robot ids are row indices of ``our_pos`` / ``their_pos``.
"""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics._types import FloatArray
from heuristics.geometry import CENTER_TO_DRIBBLER, Field
from heuristics.validation import check_numbers


class GameState(enum.Enum):
    """Referee state as seen by the team to move (``_US`` = that team executes)."""

    RUNNING = "running"
    STOP = "stop"
    KICKOFF_US = "kickoff_us"
    KICKOFF_THEM = "kickoff_them"
    FREE_KICK_US = "free_kick_us"
    FREE_KICK_THEM = "free_kick_them"

    @property
    def is_standard_situation(self) -> bool:
        """Kick-off or free kick of either team (spec §8.1 row 3 uses the larger margin then)."""
        return self in (
            GameState.KICKOFF_US,
            GameState.KICKOFF_THEM,
            GameState.FREE_KICK_US,
            GameState.FREE_KICK_THEM,
        )

    @property
    def is_kickoff(self) -> bool:
        """Kick-off of either team."""
        return self in (GameState.KICKOFF_US, GameState.KICKOFF_THEM)

    @property
    def is_our_restart(self) -> bool:
        """Our kick-off or our free kick."""
        return self in (GameState.KICKOFF_US, GameState.FREE_KICK_US)

    def mirrored(self) -> GameState:
        """The same state seen by the other team."""
        swap = {
            GameState.KICKOFF_US: GameState.KICKOFF_THEM,
            GameState.KICKOFF_THEM: GameState.KICKOFF_US,
            GameState.FREE_KICK_US: GameState.FREE_KICK_THEM,
            GameState.FREE_KICK_THEM: GameState.FREE_KICK_US,
        }
        return swap.get(self, self)


MIN_ROBOT_LIMIT = 0.1
"""Smallest accepted speed / acceleration / kick limit of :class:`RobotLimits` (m/s, m/s²,
rad/s, rad/s²): a limit of 1e-6 made one pipeline run take seconds; at 0.1 it takes as long
as at the defaults."""


@dataclass(frozen=True)
class RobotLimits:
    """Movement and kicker limits of one team's robots (spec §1.3).

    ``v_max`` [m/s], ``acc_max`` / ``brk_max`` [m/s²], ``vel_max_w`` [rad/s], ``acc_max_w``
    [rad/s²], ``center_to_dribbler`` [m], kick speed caps [m/s].
    """

    v_max: float = 3.0
    acc_max: float = 3.0
    brk_max: float = 6.0
    vel_max_w: float = 20.0
    acc_max_w: float = 50.0
    center_to_dribbler: float = CENTER_TO_DRIBBLER
    max_straight_kick: float = 6.2
    max_chip_kick: float = 5.5

    def __post_init__(self) -> None:
        check_numbers(self, "> 0")
        for key in self.__dataclass_fields__:
            value = getattr(self, key)
            if key != "center_to_dribbler" and value < MIN_ROBOT_LIMIT:
                # near-zero limits make the trajectory searches take seconds per pass
                raise ValueError(
                    f"RobotLimits.{key} must be at least {MIN_ROBOT_LIMIT} (SI units), "
                    f"got {value!r}"
                )

    @classmethod
    def ours(cls) -> RobotLimits:
        """Defaults for our robots: v 3.0, a 3.0, brake 6.0 (TIGERs v2020)."""
        return cls()

    @classmethod
    def theirs(cls) -> RobotLimits:
        """Defaults for the opponents: v 3.0, a 3.5, brake 6.0."""
        return cls(acc_max=3.5, center_to_dribbler=0.074)


def _vectors(value: ArrayLike | None, n: int, name: str, default: float | None) -> FloatArray:
    if value is None:
        if default is None:
            raise ValueError(f"{name} is required")
        return np.full((n, 2), default)
    arr = np.array(value, dtype=np.float64)
    if arr.ndim == 1 and arr.shape[0] == 0:
        arr = arr.reshape(0, 2)
    if arr.ndim != 2 or arr.shape[1] != 2 or arr.shape[0] != n:
        raise ValueError(f"{name} must have shape ({n}, 2), got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite values")
    arr.setflags(write=False)
    return arr


def _scalars(value: ArrayLike | None, n: int, name: str) -> FloatArray:
    if value is None:
        arr = np.zeros(n)
    else:
        arr = np.array(value, dtype=np.float64).reshape(-1)
        if arr.shape != (n,):
            raise ValueError(f"{name} must have shape ({n},), got {np.shape(value)}")
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"{name} contains NaN or infinite values")
    arr.setflags(write=False)
    return arr


def _targets(value: ArrayLike, n: int) -> FloatArray:
    """Checked commanded targets (n, 2): finite rows or all-NaN rows (unknown)."""
    arr = np.array(value, dtype=np.float64)
    if arr.ndim == 1 and arr.shape[0] == 0:
        arr = arr.reshape(0, 2)
    if arr.shape != (n, 2):
        raise ValueError(f"our_targets must have shape ({n}, 2), got {arr.shape}")
    known = np.isfinite(arr)
    if not np.all(known[:, 0] == known[:, 1]) or np.any(np.isinf(arr)):
        raise ValueError(
            "our_targets rows must be finite (x, y) targets [m] or both NaN (unknown), "
            f"got {arr[known[:, 0] != known[:, 1]] if arr.size else arr}"
        )
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class WorldState:
    """One frozen snapshot of the game, in the frame of the team to move (attacking +x).

    Attributes (shapes for ``n`` own and ``m`` opponent robots):
        field: the field geometry.
        ball_pos: (2,) ball position [m]; ``ball_vel``: (2,) [m/s].
        our_pos, our_vel: (n, 2) [m], [m/s]; their_pos, their_vel: (m, 2).
        our_orientation: (n,) [rad] (default 0); their_orientation: (m,).
        our_keeper / their_keeper: row index of the keeper or ``None`` for no keeper.
        game_state: the referee state.
        ball_z: ball height [m]; ball_vel_z: vertical speed [m/s].
        time: timestamp [s].
        our_angular_vel / their_angular_vel: (n,) / (m,) [rad/s] (default 0).
        our_limits / their_limits: movement and kicker limits per team.
        ball_handler: our robot that has or will get the ball (the shooter); ``None`` = the one
            closest to the ball (see :attr:`shooter`).
        their_markers: (m,) bool, opponents known to man-mark (spec §9.3); default all False.
        ball_spin: (2,) ball spin [rad/s] or ``None`` (kicked without spin).
        our_targets: (n, 2) the position [m] each own robot is currently commanded to drive
            to, where known (the env knows its skill commands); a NaN row or ``None`` (all
            unknown) keeps the constant-velocity model for that robot. Known targets make
            the interception and goal-kick raters follow the robot's bang-bang trajectory
            (issue 13 §1, docs/decisions.md).
    """

    field: Field
    ball_pos: FloatArray
    ball_vel: FloatArray
    our_pos: FloatArray
    our_vel: FloatArray
    their_pos: FloatArray
    their_vel: FloatArray
    our_orientation: FloatArray | None = None
    their_orientation: FloatArray | None = None
    our_keeper: int | None = 0
    their_keeper: int | None = 0
    game_state: GameState = GameState.RUNNING
    ball_z: float = 0.0
    ball_vel_z: float = 0.0
    time: float = 0.0
    our_angular_vel: FloatArray | None = None
    their_angular_vel: FloatArray | None = None
    our_limits: RobotLimits = dataclasses.field(default_factory=RobotLimits.ours)
    their_limits: RobotLimits = dataclasses.field(default_factory=RobotLimits.theirs)
    ball_handler: int | None = None
    their_markers: NDArray[np.bool_] | None = None
    ball_spin: FloatArray | None = None
    our_targets: FloatArray | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.field, Field):
            raise ValueError(f"field must be a Field, got {type(self.field).__name__}")
        if not isinstance(self.game_state, GameState):
            raise ValueError(f"game_state must be a GameState, got {self.game_state!r}")
        for key in ("our_limits", "their_limits"):
            if not isinstance(getattr(self, key), RobotLimits):
                raise ValueError(
                    f"{key} must be a RobotLimits, got {type(getattr(self, key)).__name__} "
                    f"{getattr(self, key)!r}"
                )
        set_ = object.__setattr__
        for key in ("ball_pos", "ball_vel"):
            arr = np.array(getattr(self, key), dtype=np.float64)
            if arr.shape != (2,):
                raise ValueError(f"{key} must have shape (2,), got {arr.shape}")
            if not np.all(np.isfinite(arr)):
                raise ValueError(f"{key} contains NaN or infinite values: {arr}")
            arr.setflags(write=False)
            set_(self, key, arr)
        our = np.array(self.our_pos, dtype=np.float64)
        their = np.array(self.their_pos, dtype=np.float64)
        n = our.shape[0] if our.ndim == 2 else (0 if our.size == 0 else -1)
        m = their.shape[0] if their.ndim == 2 else (0 if their.size == 0 else -1)
        if n < 0:
            raise ValueError(f"our_pos must have shape (n, 2), got {our.shape}")
        if m < 0:
            raise ValueError(f"their_pos must have shape (m, 2), got {their.shape}")
        set_(self, "our_pos", _vectors(our, n, "our_pos", None))
        set_(self, "their_pos", _vectors(their, m, "their_pos", None))
        set_(self, "our_vel", _vectors(self.our_vel, n, "our_vel", 0.0))
        set_(self, "their_vel", _vectors(self.their_vel, m, "their_vel", 0.0))
        set_(self, "our_orientation", _scalars(self.our_orientation, n, "our_orientation"))
        set_(self, "their_orientation", _scalars(self.their_orientation, m, "their_orientation"))
        set_(self, "our_angular_vel", _scalars(self.our_angular_vel, n, "our_angular_vel"))
        set_(self, "their_angular_vel", _scalars(self.their_angular_vel, m, "their_angular_vel"))
        for key in ("ball_z", "ball_vel_z", "time"):
            value = float(getattr(self, key))
            if not np.isfinite(value):
                raise ValueError(f"{key} must be finite, got {value!r}")
            set_(self, key, value)
        if self.ball_z < 0:
            raise ValueError(f"ball_z must be >= 0, got {self.ball_z}")
        for key, count in (("our_keeper", n), ("their_keeper", m), ("ball_handler", n)):
            value = getattr(self, key)
            if value is None:
                continue
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
                raise ValueError(f"{key} must be a robot index or None, got {value!r}")
            if count == 0 and key != "ball_handler":
                set_(self, key, None)  # a keeper index into an empty team means "no keeper"
                continue
            if not 0 <= int(value) < count:
                raise ValueError(f"{key}={value} is not a valid robot index (team has {count})")
            set_(self, key, int(value))
        if self.their_markers is None:
            markers = np.zeros(m, dtype=bool)
        else:
            markers = np.array(self.their_markers, dtype=bool).reshape(-1)
            if markers.shape != (m,):
                raise ValueError(f"their_markers must have shape ({m},), got {markers.shape}")
        markers.setflags(write=False)
        set_(self, "their_markers", markers)
        if self.ball_spin is not None:
            spin = np.array(self.ball_spin, dtype=np.float64)
            if spin.shape != (2,) or not np.all(np.isfinite(spin)):
                raise ValueError(f"ball_spin must be a finite (2,) vector, got {spin}")
            set_(self, "ball_spin", spin)
        if self.our_targets is not None:
            set_(self, "our_targets", _targets(self.our_targets, n))
        for key, pos in (("ball_pos", self.ball_pos[None]), ("our_pos", our), ("their_pos", their)):
            if pos.size and not np.all(self.field.is_inside_walls(pos.reshape(-1, 2), margin=0.05)):
                raise ValueError(
                    f"{key} has a position outside the field walls "
                    f"(|x| <= {self.field.rect_with_boundary.x_max:.3f}, "
                    f"|y| <= {self.field.rect_with_boundary.y_max:.3f} m accepted)"
                )

    # ----------------------------------------------------------------- derived
    @property
    def n_ours(self) -> int:
        """Number of own robots."""
        return int(self.our_pos.shape[0])

    @property
    def n_theirs(self) -> int:
        """Number of opponent robots."""
        return int(self.their_pos.shape[0])

    @property
    def ball_speed(self) -> float:
        """|ball_vel| [m/s]."""
        return float(np.hypot(self.ball_vel[0], self.ball_vel[1]))

    @property
    def shooter(self) -> int | None:
        """The ball handler: ``ball_handler`` if set, else our field player closest to the ball.

        The keeper is chosen only when it is the sole robot. ``None`` with no own robots.
        """
        if self.ball_handler is not None:
            return self.ball_handler
        if self.n_ours == 0:
            return None
        d = np.linalg.norm(self.our_pos - self.ball_pos, axis=1)
        if self.our_keeper is not None and self.n_ours > 1:
            d = d.copy()
            d[self.our_keeper] = np.inf
        return int(np.argmin(d))

    def kicker_pos(self, ours: bool = True, margin: float = 0.0) -> FloatArray:
        """Kicker positions: centre + unit(orientation)·(center2dribbler + margin), (k, 2)."""
        pos = self.our_pos if ours else self.their_pos
        ori = self.our_orientation if ours else self.their_orientation
        limits = self.our_limits if ours else self.their_limits
        assert ori is not None
        offset = limits.center_to_dribbler + margin
        return pos + offset * np.stack([np.cos(ori), np.sin(ori)], axis=-1)

    def mirrored(self) -> WorldState:
        """The world seen by the opponents (point reflection through the origin, teams swapped)."""

        def rot(a: FloatArray | None) -> FloatArray | None:
            return None if a is None else -a

        def rot_angle(a: FloatArray | None) -> FloatArray | None:
            return None if a is None else np.mod(a + 2 * np.pi, 2 * np.pi) - np.pi

        return WorldState(
            field=self.field,
            ball_pos=-self.ball_pos,
            ball_vel=-self.ball_vel,
            our_pos=-self.their_pos,
            our_vel=-self.their_vel,
            their_pos=-self.our_pos,
            their_vel=-self.our_vel,
            our_orientation=rot_angle(self.their_orientation),
            their_orientation=rot_angle(self.our_orientation),
            our_keeper=self.their_keeper,
            their_keeper=self.our_keeper,
            game_state=self.game_state.mirrored(),
            ball_z=self.ball_z,
            ball_vel_z=self.ball_vel_z,
            time=self.time,
            our_angular_vel=self.their_angular_vel,
            their_angular_vel=self.our_angular_vel,
            our_limits=self.their_limits,
            their_limits=self.our_limits,
            ball_handler=None,
            their_markers=None,
            ball_spin=rot(self.ball_spin),
            our_targets=None,
        )

    def replace(self, **changes: Any) -> WorldState:
        """A copy with some fields replaced (validated again)."""
        values = {k: getattr(self, k) for k in self.__dataclass_fields__}
        unknown = set(changes) - set(values)
        if unknown:
            raise TypeError(f"unknown WorldState field(s): {sorted(unknown)}")
        values.update(changes)
        return WorldState(**values)
