"""Simulator types and parameters: team names, :class:`PhysicsConfig`, robot commands,
events, the state snapshot, the pymunk collision set-up, and the state fields the simulator's
parts share (:class:`SimulationFields`). Re-exported by :mod:`ssl_env.physics`."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import pymunk
import pymunk.batch
from numpy.typing import ArrayLike, NDArray

from heuristics.ball import BallParams
from heuristics.geometry import ROBOT_HEIGHT, ROBOT_RADIUS, Field
from heuristics.passes import KickType
from heuristics.validation import check_numbers
from heuristics.world import RobotLimits

FloatArray = NDArray[np.float64]

TeamName = Literal["blue", "yellow"]
TEAMS: tuple[TeamName, TeamName] = ("blue", "yellow")


def check_team(team: str) -> TeamName:
    """Return ``team`` if it is ``"blue"`` or ``"yellow"``; raise ``ValueError`` otherwise."""
    if team == "blue":
        return "blue"
    if team == "yellow":
        return "yellow"
    raise ValueError(f"team must be 'blue' or 'yellow', got {team!r}")


def other_team(team: str) -> TeamName:
    """The opposing team's name."""
    return "yellow" if check_team(team) == "blue" else "blue"


@dataclass(frozen=True)
class PhysicsConfig:
    """Simulator parameters (SI units). Independent of the pipeline's config on purpose.

    ``ball`` equals the pipeline's default :class:`BallParams`, but is a separate value so
    users can study model mismatch (simulate one ball, plan with another).

    Attributes:
        frame_dt: one simulation frame [s] (the env's decision rate is a multiple of it).
        substeps: pymunk steps per frame (>= 4 so the physics runs at >= 240 Hz; default 8).
        ball: ball model parameters the simulator uses.
        ball_mass: [kg].
        robot_mass: [kg].
        robot_radius: [m].
        robot_height: [m]; informational (a ball touches robots while below
            ``ball.max_interceptable_height``, 0.15 m by default, the SSL robot height).
        blue_limits, yellow_limits: movement / kicker limits per team.
        ball_robot_restitution: coefficient of restitution ball ↔ robot body.
        ball_wall_restitution: ball ↔ field boundary walls.
        ball_goal_restitution: ball ↔ goal walls (the net absorbs most of the energy).
        robot_max_force_factor: joint force limit as a multiple of ``robot_mass * brk_max``
            (> 1 so a robot tracks its commanded velocity within a substep or two).
        max_kick_speed: kick speeds are clipped to this [m/s] before noise.
        chip_angle: elevation of chip kicks [rad].
        kick_speed_noise: std of multiplicative kick speed noise (fraction of the speed).
        kick_direction_noise: std of the kick direction noise [rad].
        kick_orientation_tolerance: a kick fires only with |orientation - target orientation|
            below this [rad].
        capture_speed: balls arriving at a dribbling robot's dribbler with a relative normal
            speed below this are captured [m/s]; faster ones bounce. Above the pipeline's
            3.2 m/s target receiving speed, so planned passes can be received.
        dribbler_width: tolerance around the flat front's chord for "at the dribbler" [m].
        obs_pos_noise: std of observation noise on positions [m] (``world_state`` only).
        obs_vel_noise: std of observation noise on velocities [m/s].
        obs_orientation_noise: std of orientation noise [rad].
        obs_latency_frames: ``world_state`` reports the state this many frames ago.
        adaptive_solver: solve only what can touch (module docstring of
            :mod:`ssl_env.physics`): robots that can touch nothing this frame are moved as their
            joints alone would move them, outside the solver, and a frame in which nothing can
            touch anything solves with one iteration instead of ``SOLVER_ITERATIONS`` (the
            same motion to rounding; 1.2-1.5x the raw frames/s under random commands, more
            where robots keep apart). ``False``: every joint in every frame's full solve (the
            reference the tests compare against).
    """

    frame_dt: float = 1.0 / 60.0
    substeps: int = 8
    ball: BallParams = field(default_factory=BallParams)
    ball_mass: float = 0.046
    robot_mass: float = 2.5
    robot_radius: float = ROBOT_RADIUS
    robot_height: float = ROBOT_HEIGHT
    blue_limits: RobotLimits = field(default_factory=RobotLimits.ours)
    yellow_limits: RobotLimits = field(default_factory=RobotLimits.theirs)
    ball_robot_restitution: float = 0.5
    ball_wall_restitution: float = 0.6
    ball_goal_restitution: float = 0.0
    robot_max_force_factor: float = 2.0
    max_kick_speed: float = 6.5
    chip_angle: float = math.pi / 4
    kick_speed_noise: float = 0.0
    kick_direction_noise: float = 0.0
    kick_orientation_tolerance: float = 0.02
    capture_speed: float = 4.0
    dribbler_width: float = 0.01
    obs_pos_noise: float = 0.0
    obs_vel_noise: float = 0.0
    obs_orientation_noise: float = 0.0
    obs_latency_frames: int = 0
    adaptive_solver: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.ball, BallParams):
            raise ValueError(f"ball must be a BallParams, got {type(self.ball).__name__}")
        for key in ("blue_limits", "yellow_limits"):
            if not isinstance(getattr(self, key), RobotLimits):
                raise ValueError(f"{key} must be a RobotLimits, got {getattr(self, key)!r}")
        if not isinstance(self.substeps, int) or self.substeps < 4:
            raise ValueError(f"substeps must be an int >= 4 (>= 240 Hz), got {self.substeps!r}")
        if not isinstance(self.adaptive_solver, bool):
            raise ValueError(f"adaptive_solver must be a bool, got {self.adaptive_solver!r}")
        if not isinstance(self.obs_latency_frames, int) or self.obs_latency_frames < 0:
            raise ValueError(
                f"obs_latency_frames must be an int >= 0, got {self.obs_latency_frames!r}"
            )
        positive = (
            "frame_dt",
            "ball_mass",
            "robot_mass",
            "robot_radius",
            "robot_height",
            "max_kick_speed",
            "robot_max_force_factor",
            "kick_orientation_tolerance",
            "capture_speed",
        )
        check_numbers(self, "> 0", positive)
        non_negative = (
            "kick_speed_noise",
            "kick_direction_noise",
            "dribbler_width",
            "obs_pos_noise",
            "obs_vel_noise",
            "obs_orientation_noise",
        )
        check_numbers(self, ">= 0", non_negative)
        for key in ("ball_robot_restitution", "ball_wall_restitution", "ball_goal_restitution"):
            value = getattr(self, key)
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"PhysicsConfig.{key} must be in [0, 1], got {value!r}")
        if not 0.0 < self.chip_angle < math.pi / 2:
            raise ValueError(f"chip_angle must be in (0, pi/2) rad, got {self.chip_angle!r}")

    @property
    def substep_dt(self) -> float:
        """Duration of one pymunk step [s]."""
        return self.frame_dt / self.substeps

    def limits(self, team: str) -> RobotLimits:
        """The limits of ``team`` ("blue" or "yellow")."""
        return self.blue_limits if check_team(team) == "blue" else self.yellow_limits

    def replace(self, **changes: Any) -> PhysicsConfig:
        """A copy with some fields replaced; unknown keys raise ``TypeError`` naming them."""
        unknown = set(changes) - set(self.__dataclass_fields__)
        if unknown:
            raise TypeError(f"unknown PhysicsConfig field(s): {sorted(unknown)}")
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class KickCommand:
    """Arm the kicker: fires when the ball is at the dribbler and the robot faces its target.

    Attributes:
        kick: straight or chip (chip at ``PhysicsConfig.chip_angle``).
        speed: initial ball speed [m/s] (3-D speed for a chip), clipped to ``max_kick_speed``.
    """

    kick: KickType
    speed: float

    def __post_init__(self) -> None:
        if not isinstance(self.kick, KickType):
            raise ValueError(f"kick must be a KickType, got {self.kick!r}")
        if not np.isfinite(self.speed) or self.speed <= 0:
            raise ValueError(f"kick speed must be positive and finite [m/s], got {self.speed!r}")


@dataclass(frozen=True)
class RobotCommand:
    """What one robot should do this frame, in the **field frame** (blue attacks +x).

    Attributes:
        target_pos: (2,) position to drive to [m].
        target_orientation: orientation to turn to [rad]; the kick direction.
        dribble: switch the dribbler on (capture slow balls, hold the ball).
        kick: arm the kicker (fires with the ball at the dribbler, facing target_orientation).
        redirect: one-touch: kick the ball on contact (needs ``kick``) instead of capturing it.
        max_speed: optional speed cap below the team's ``v_max`` [m/s].
    """

    target_pos: tuple[float, float]
    target_orientation: float = 0.0
    dribble: bool = False
    kick: KickCommand | None = None
    redirect: bool = False
    max_speed: float | None = None

    def __post_init__(self) -> None:
        # Skills build several commands per robot and frame: plain float checks (no numpy
        # round trip) keep this cheap; the values stored are the same floats.
        target = self.target_pos
        try:
            if len(target) != 2:
                raise TypeError
            x, y = float(target[0]), float(target[1])
            angle = float(self.target_orientation)
        except (TypeError, ValueError):
            x = y = angle = math.nan
            if not isinstance(self.target_orientation, (int, float, np.number)):
                raise ValueError(
                    f"target_orientation must be finite [rad], got {self.target_orientation!r}"
                ) from None
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError(
                f"target_pos must be a finite (x, y) pair [m], got {self.target_pos!r}"
            )
        if not math.isfinite(angle):
            raise ValueError(
                f"target_orientation must be finite [rad], got {self.target_orientation!r}"
            )
        set_ = object.__setattr__
        set_(self, "target_pos", (x, y))
        set_(self, "target_orientation", angle)
        if self.redirect and self.kick is None:
            raise ValueError("redirect=True needs a kick command (the one-touch kick)")
        cap = self.max_speed
        if cap is not None and (not math.isfinite(cap) or cap <= 0):
            raise ValueError(
                f"max_speed must be positive and finite or None, got {self.max_speed!r}"
            )

    def mirrored(self) -> RobotCommand:
        """The same command expressed in the point-mirrored frame (yellow's attacking frame)."""
        angle = (self.target_orientation + 2 * math.pi) % (2 * math.pi) - math.pi
        # the fields are valid already: a copy without __post_init__ (every opponent command
        # is mirrored every frame)
        out = object.__new__(RobotCommand)
        fields = out.__dict__
        fields.update(self.__dict__)
        fields["target_pos"] = (-self.target_pos[0], -self.target_pos[1])
        fields["target_orientation"] = angle
        return out

    @classmethod
    def stop_at(cls, pos: ArrayLike, orientation: float) -> RobotCommand:
        """Hold position ``pos`` (2,) facing ``orientation``."""
        p = np.asarray(pos, dtype=np.float64)
        return cls(target_pos=(float(p[0]), float(p[1])), target_orientation=float(orientation))


@dataclass(frozen=True)
class Event:
    """Something that happened during a frame.

    Attributes:
        kind: ``"kick"``, ``"capture"``, ``"pass_received"``, ``"interception"``, ``"touch"``
            (physics) or ``"out"``, ``"goal"``, ``"foul"``, ``"game_state"`` (rules).
        team: the team that acted (kicker, receiver, scorer, offender; ``None`` if nobody).
        robot: its row index, or ``None``.
        time: simulation time [s].
        position: (x, y) where it happened, field frame [m].
        details: kind-specific data:

            * ``kick``: ``kick`` (KickType), ``speed`` [m/s] (after noise), ``direction``
              [rad], ``redirect`` (bool), ``vel3`` (initial ball velocity, 3 floats);
            * ``pass_received``: ``kicker_team``, ``kicker``, ``redirect`` (received by a
              team-mate of the last kicker: captured, or redirected on);
            * ``interception``: ``kicker_team``, ``kicker`` (first touch by the other team
              while the kick was live);
            * ``capture``: empty, or ``kicker_team`` / ``kicker`` of a live kick;
            * ``touch``: empty (every new ball–robot contact);
            * rules: ``goal``: ``own_goal``; ``out``: ``line``, ``restart_team``,
              ``placement``; ``foul``: ``foul`` (:class:`ssl_env.rules.Foul` value);
              ``game_state``: ``stage``.
    """

    kind: str
    team: TeamName | None
    robot: int | None
    time: float
    position: tuple[float, float]
    details: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True, eq=False)
class SimState:
    """Complete simulator state (field frame); enough to rebuild a :class:`Simulation`.

    Attributes:
        time: [s]; frame: frame counter.
        ball_pos3: (3,) [m]; ball_vel3: (3,) [m/s]; ball_spin: (2,) rolling-equivalent surface
            speed ω·r [m/s]; ball_first_hop: a chip that has not touched down yet.
        blue_pos / yellow_pos: (n, 2) [m]; *_vel: (n, 2) [m/s]; *_orientation: (n,) [rad];
        *_angular_vel: (n,) [rad/s].
        holder: ``(team, index)`` of the robot holding the ball, or ``None``.
        last_touch: ``(team, index)`` of the last robot that touched the ball, or ``None``.
        last_kick: ``(team, index)`` of the last kicker, or ``None``.
        kick_live: the last kick has not been captured or touched by the other team yet.
    """

    time: float
    frame: int
    ball_pos3: FloatArray
    ball_vel3: FloatArray
    ball_spin: FloatArray
    ball_first_hop: bool
    blue_pos: FloatArray
    blue_vel: FloatArray
    blue_orientation: FloatArray
    blue_angular_vel: FloatArray
    yellow_pos: FloatArray
    yellow_vel: FloatArray
    yellow_orientation: FloatArray
    yellow_angular_vel: FloatArray
    holder: tuple[TeamName, int] | None = None
    last_touch: tuple[TeamName, int] | None = None
    last_kick: tuple[TeamName, int] | None = None
    kick_live: bool = False


_CAT_WALL = 0b0001
_CAT_GOAL = 0b0010
_CAT_ROBOT = 0b0100
_CAT_BALL = 0b1000
_CT_BALL = 1
_CT_ROBOT = 2
_WALL_THICKNESS = 0.05
_KICK_GAP = 0.002
"""The kicked ball starts this far in front of the dribbler [m] (no immediate re-contact)."""
_KICK_NO_CAPTURE = 0.1
"""A kicker cannot capture the ball again for this long after its kick [s]."""
_HOLD_GAP = 0.0005
_DROP_NO_CAPTURE = 0.25
_ROBOT_SPEED_BOUND = 5.0
"""No robot moves faster than this [m/s] (v_max 3 plus being pushed), for contact look-ahead."""
_cp_space_step = pymunk.space.lib.cpSpaceStep  # type: ignore[attr-defined]
"""Chipmunk's step. Called directly (pymunk's ``Space.step`` only adds bookkeeping for
objects added or removed in callbacks, which this simulation never does)."""
_cp_set_velocity = pymunk.space.lib.cpBodySetVelocity  # type: ignore[attr-defined]
"""Chipmunk's velocity setter (what ``Body.velocity = v`` calls, without its Python layers)."""
_cp_get_velocity = pymunk.space.lib.cpBodyGetVelocity  # type: ignore[attr-defined]
"""Chipmunk's velocity getter (a struct with ``x``, ``y``: the values of ``Body.velocity``)."""
SOLVER_ITERATIONS = 40
"""pymunk solver iterations of a frame in which contacts may occur (robots pressing on each
other, the ball at a robot or wall)."""
_QUIET_ITERATIONS = 1
"""Solver iterations of a frame without contacts (``PhysicsConfig.adaptive_solver``)."""
_QUIET_MARGIN = 0.02
"""Extra gap [m] a frame without contacts keeps between any two bodies (above pymunk's
collision slop and the held ball's wobble at the dribbler)."""
_CONTACT_STEP = 0.007
"""Deepest a ball-robot contact may start [m] (closing speed x step); with the 3 mm the solver
leaves, under the 1 cm overlap budget."""
_AWAY_SPEED = 0.1
"""A ball leaving the dribbler faster than this [m/s] (e.g. after a bounce) is not captured."""
_PUSH_GAP = 0.001
"""A ball pushed out of a robot is put this far outside its shape [m]."""
_MAX_BALL_OVERLAP = 0.01
"""Deepest a free ball may sit inside a robot's shape at the end of a frame [m]; deeper, it is
pushed out (the 1 cm overlap budget)."""
"""A robot that lost the ball against a wall cannot capture it again for this long [s]."""

# ball height bands: 0 = touches robots, 1 = above robots (below the crossbar), 2 = above the goal
_BALL_FILTERS = (
    pymunk.ShapeFilter(categories=_CAT_BALL, mask=_CAT_WALL | _CAT_GOAL | _CAT_ROBOT),
    pymunk.ShapeFilter(categories=_CAT_BALL, mask=_CAT_WALL | _CAT_GOAL),
    pymunk.ShapeFilter(categories=_CAT_BALL, mask=_CAT_WALL),
)
_ROBOT_FILTER = pymunk.ShapeFilter(
    categories=_CAT_ROBOT, mask=_CAT_WALL | _CAT_GOAL | _CAT_ROBOT | _CAT_BALL
)
_WALL_FILTER = pymunk.ShapeFilter(categories=_CAT_WALL)
_ROBOT_QUERY = pymunk.ShapeFilter(mask=_CAT_ROBOT)
_GOAL_QUERY = pymunk.ShapeFilter(mask=_CAT_GOAL)
_GOAL_FILTER = pymunk.ShapeFilter(categories=_CAT_GOAL)

_READ_FIELDS = (
    pymunk.batch.BodyFields.POSITION
    | pymunk.batch.BodyFields.VELOCITY
    | pymunk.batch.BodyFields.ANGLE
    | pymunk.batch.BodyFields.ANGULAR_VELOCITY
)
_WRITE_FIELDS = pymunk.batch.BodyFields.VELOCITY | pymunk.batch.BodyFields.ANGULAR_VELOCITY


def wrap_angle(angle: FloatArray) -> FloatArray:
    """Angles (n,) [rad] wrapped into [-pi, pi)."""
    wrapped: FloatArray = np.mod(angle + np.pi, 2 * np.pi) - np.pi
    return wrapped


def wrap_angle_scalar(angle: float) -> float:
    """One angle [rad] wrapped into [-pi, pi)."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


class SimulationFields:
    """The simulator's state that its parts (:mod:`ssl_env.dribbler`,
    :mod:`ssl_env.ball_motion`, :class:`~ssl_env.physics.Simulation`) share; set by
    ``Simulation.__init__`` / ``set_state``. Robots are indexed globally, blue rows first."""

    config: PhysicsConfig
    field: Field
    _space: pymunk.Space
    _ball: pymunk.Body
    _ball_shape: pymunk.Circle
    _robots: list[pymunk.Body]
    """Robot bodies by global index."""
    _shape_robot: dict[pymunk.Shape, int]
    _teams: list[TeamName]
    _local: list[int]
    """Team-local index of each global robot."""
    _time: float
    """Simulation time [s] at the start of the current frame."""
    _substep_time: float
    """Simulation time [s] at the start of the current substep."""
    _events: list[Event]
    _bv: tuple[float, float]
    """Horizontal ball velocity [m/s]."""
    _spin: tuple[float, float]
    """Rolling-equivalent spin ω·r [m/s]."""
    _z: float
    _vz: float
    _first_hop: bool
    """The next touchdown of a chipped ball is its first (first-hop damping)."""
    _band: int
    """Ball height band: 0 touches robots, 1 above robots, 2 above the goal."""
    _n: int
    """Number of robots (both teams)."""
    _cache: FloatArray | None
    """The frame's robot state rows, read once per frame (``None``: stale)."""
    _holder: int | None
    _pending: tuple[str, int] | None
    """A capture / kick decided in a contact callback, resolved after the pymunk step."""
    _kicks: int
    _kick_live: bool
    _last_kick: int | None
    _last_touch: int | None
    _no_capture_until: FloatArray
    _commands: list[RobotCommand]
    _wants_ball: NDArray[np.bool_]
    _armed: NDArray[np.bool_]
    """Robots whose command has a kick armed."""
    _target: FloatArray
    _target_ori: FloatArray
    _v_max: FloatArray
    _v_cap: FloatArray
    _front: FloatArray
    _half_chord: FloatArray
    _hold_offset: list[float]
    _dribbler_reach2: float
    _ball_box: tuple[float, float, float, float]
    _iterations: int
    """The pymunk space's current solver iterations."""


__all__ = [
    "SOLVER_ITERATIONS",
    "TEAMS",
    "Event",
    "FloatArray",
    "KickCommand",
    "PhysicsConfig",
    "RobotCommand",
    "SimState",
    "SimulationFields",
    "TeamName",
    "check_team",
    "other_team",
    "wrap_angle",
    "wrap_angle_scalar",
]
