"""pymunk simulation of an SSL match: robots, ball, walls, kicks, receiving (issue 4).

Frame and units: the *field frame*; origin at the centre, SI units, **blue attacks +x**, yellow
attacks -x. Every array read-out of :class:`Simulation` is in the field frame;
:meth:`Simulation.world_state` converts to a team's attacking frame (yellow is point-mirrored).

Model
-----
* One frame is ``PhysicsConfig.frame_dt`` (1/60 s) split into ``substeps`` pymunk steps
  (>= 4, i.e. >= 240 Hz).
* Robots are dynamic bodies (a circle of radius 0.09 m cut flat at the dribbler,
  ``RobotLimits.center_to_dribbler`` from the centre). Each is pulled by a kinematic *control
  body* through a force-limited ``PivotJoint`` (velocity) and ``GearJoint`` (rotation), so
  contacts are solved by pymunk and robots cannot tunnel through walls, robots or the ball.
  The control body's velocity comes from a bang-bang law under the team's limits
  (:class:`heuristics.world.RobotLimits`): accelerate with ``acc_max`` (``brk_max`` when slowing
  down), cruise at ``v_max``, brake so as to stop on the target; orientation likewise with
  ``vel_max_w`` / ``acc_max_w``.
* The ball on the ground follows the flat two-phase model (sliding, then rolling; parameters
  :class:`heuristics.ball.BallParams`) integrated exactly per substep; pymunk handles its
  contacts with robots and walls (restitution from :class:`PhysicsConfig`). Chip kicks fly
  ballistically in z with the chip model's damped hops; while above
  ``max_interceptable_height`` the ball passes over robots, while above the goal height over the
  goal walls too.
* Kicks fire only with the ball at the dribbler and the robot facing its target orientation;
  a ball arriving at the dribbler of a robot that dribbles slower than
  ``capture_speed`` (relative normal speed) is captured and then held at the dribbler; faster
  balls bounce. ``RobotCommand.redirect`` kicks on contact (one touch) instead of capturing.

Events (:class:`Event`) of kind ``"kick"``, ``"capture"``, ``"pass_received"``,
``"interception"``, ``"touch"`` come from here; ``"out"``, ``"goal"``, ``"foul"`` from
:mod:`ssl_env.rules`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics.ball import BallParams
from heuristics.geometry import BALL_RADIUS, ROBOT_HEIGHT, ROBOT_RADIUS, Field
from heuristics.passes import KickType
from heuristics.world import GameState, RobotLimits, WorldState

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
        substeps: pymunk steps per frame (>= 4 so the physics runs at >= 240 Hz).
        ball: ball model parameters the simulator uses.
        ball_mass: [kg].
        robot_mass: [kg].
        robot_radius, robot_height: [m].
        blue_limits, yellow_limits: movement / kicker limits per team.
        ball_robot_restitution: coefficient of restitution ball ↔ robot body.
        ball_wall_restitution: ball ↔ field boundary walls and goal walls.
        robot_restitution: robot ↔ robot / wall.
        robot_max_force_factor: joint force limit as a multiple of ``robot_mass * brk_max``
            (> 1 so a robot tracks its commanded velocity within a substep or two).
        max_kick_speed: kick speeds are clipped to this [m/s] before noise.
        chip_angle: elevation of chip kicks [rad].
        kick_speed_noise: std of multiplicative kick speed noise (fraction of the speed).
        kick_direction_noise: std of the kick direction noise [rad].
        kick_orientation_tolerance: a kick fires only with |orientation - target orientation|
            below this [rad].
        capture_speed: balls arriving at a dribbling robot's dribbler with a relative normal
            speed below this are captured [m/s]; faster ones bounce.
        dribbler_width: tolerance around the flat front's chord for "at the dribbler" [m].
        obs_pos_noise: std of observation noise on positions [m] (``world_state`` only).
        obs_vel_noise: std of observation noise on velocities [m/s].
        obs_orientation_noise: std of orientation noise [rad].
        obs_latency_frames: ``world_state`` reports the state this many frames ago.
    """

    frame_dt: float = 1.0 / 60.0
    substeps: int = 4
    ball: BallParams = field(default_factory=BallParams)
    ball_mass: float = 0.046
    robot_mass: float = 2.5
    robot_radius: float = ROBOT_RADIUS
    robot_height: float = ROBOT_HEIGHT
    blue_limits: RobotLimits = field(default_factory=RobotLimits.ours)
    yellow_limits: RobotLimits = field(default_factory=RobotLimits.theirs)
    ball_robot_restitution: float = 0.5
    ball_wall_restitution: float = 0.6
    robot_restitution: float = 0.1
    robot_max_force_factor: float = 2.0
    max_kick_speed: float = 6.5
    chip_angle: float = math.pi / 4
    kick_speed_noise: float = 0.0
    kick_direction_noise: float = 0.0
    kick_orientation_tolerance: float = 0.05
    capture_speed: float = 1.5
    dribbler_width: float = 0.01
    obs_pos_noise: float = 0.0
    obs_vel_noise: float = 0.0
    obs_orientation_noise: float = 0.0
    obs_latency_frames: int = 0

    def __post_init__(self) -> None:
        if not isinstance(self.substeps, int) or self.substeps < 4:
            raise ValueError(f"substeps must be an int >= 4 (>= 240 Hz), got {self.substeps!r}")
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
        for key in positive:
            value = getattr(self, key)
            if not np.isfinite(value) or value <= 0:
                raise ValueError(f"PhysicsConfig.{key} must be positive and finite, got {value!r}")
        non_negative = (
            "kick_speed_noise",
            "kick_direction_noise",
            "dribbler_width",
            "obs_pos_noise",
            "obs_vel_noise",
            "obs_orientation_noise",
        )
        for key in non_negative:
            value = getattr(self, key)
            if not np.isfinite(value) or value < 0:
                raise ValueError(f"PhysicsConfig.{key} must be >= 0 and finite, got {value!r}")
        for key in ("ball_robot_restitution", "ball_wall_restitution", "robot_restitution"):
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
        pos = np.asarray(self.target_pos, dtype=np.float64)
        if pos.shape != (2,) or not np.all(np.isfinite(pos)):
            raise ValueError(
                f"target_pos must be a finite (x, y) pair [m], got {self.target_pos!r}"
            )
        object.__setattr__(self, "target_pos", (float(pos[0]), float(pos[1])))
        if not np.isfinite(self.target_orientation):
            raise ValueError(
                f"target_orientation must be finite [rad], got {self.target_orientation!r}"
            )
        object.__setattr__(self, "target_orientation", float(self.target_orientation))
        if self.redirect and self.kick is None:
            raise ValueError("redirect=True needs a kick command (the one-touch kick)")
        if self.max_speed is not None and (not np.isfinite(self.max_speed) or self.max_speed <= 0):
            raise ValueError(
                f"max_speed must be positive and finite or None, got {self.max_speed!r}"
            )

    def mirrored(self) -> RobotCommand:
        """The same command expressed in the point-mirrored frame (yellow's attacking frame)."""
        angle = (self.target_orientation + 2 * math.pi) % (2 * math.pi) - math.pi
        return dataclasses.replace(
            self,
            target_pos=(-self.target_pos[0], -self.target_pos[1]),
            target_orientation=angle,
        )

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
        details: kind-specific data (e.g. ``kick``: ``{"kick": KickType, "speed", "direction",
            "redirect"}``; ``pass_received`` / ``interception``: ``{"kicker_team",
            "kicker"}``; ``foul``: ``{"foul": name}``; ``out``: ``{"line": ...}``).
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


class Simulation:
    """The pymunk world. Build once per episode layout, :meth:`reset`, then per frame
    :meth:`set_command` for each robot and :meth:`step`.

    Args:
        field: the field geometry (walls at ``field.rect_with_boundary``, goals of
            ``goal_depth``).
        n_blue, n_yellow: robots per team (0 allowed).
        config: physics parameters (default :class:`PhysicsConfig`).
    """

    def __init__(
        self,
        field: Field,
        n_blue: int,
        n_yellow: int,
        config: PhysicsConfig | None = None,
    ) -> None:
        raise NotImplementedError

    # ------------------------------------------------------------------ setup
    def reset(
        self,
        ball_pos: ArrayLike,
        blue_pos: ArrayLike,
        yellow_pos: ArrayLike,
        *,
        ball_vel: ArrayLike | None = None,
        blue_orientation: ArrayLike | None = None,
        yellow_orientation: ArrayLike | None = None,
        ball_z: float = 0.0,
        ball_vel_z: float = 0.0,
        time: float = 0.0,
    ) -> None:
        """Place everything (field frame), robots at rest holding their positions.

        ``ball_pos`` (2,), ``ball_vel`` (2,) (default 0; a ground ball starts *rolling*),
        ``blue_pos`` (n_blue, 2), ``yellow_pos`` (n_yellow, 2), orientations (n,) [rad]
        (default: blue faces +x, yellow -x). Raises ``ValueError`` on wrong shapes, NaN, or
        positions outside the walls.
        """
        raise NotImplementedError

    def get_state(self) -> SimState:
        """Snapshot of the complete state (copies)."""
        raise NotImplementedError

    def set_state(self, state: SimState) -> None:
        """Restore a snapshot. The pymunk space is rebuilt, so two simulations set to the same
        state and given the same commands and rng evolve bit-identically."""
        raise NotImplementedError

    def place_ball(self, pos: ArrayLike, vel: ArrayLike | None = None) -> None:
        """Put the ball at ``pos`` (2,) on the ground (released from any holder)."""
        raise NotImplementedError

    # ------------------------------------------------------------------ control
    def set_command(self, team: str, index: int, command: RobotCommand) -> None:
        """Command robot ``index`` of ``team`` (field frame); kept until replaced."""
        raise NotImplementedError

    def set_commands(
        self, team: str, commands: Sequence[RobotCommand], team_frame: bool = False
    ) -> None:
        """Command every robot of ``team``; ``team_frame=True`` means the commands are in the
        team's attacking frame (mirrored for yellow)."""
        raise NotImplementedError

    def command(self, team: str, index: int) -> RobotCommand:
        """The current command of a robot."""
        raise NotImplementedError

    def step(self, rng: np.random.Generator) -> list[Event]:
        """Advance one frame (``substeps`` pymunk steps); ``rng`` draws kick noise."""
        raise NotImplementedError

    # ------------------------------------------------------------------ read-outs
    @property
    def time(self) -> float:
        """Simulation time [s]."""
        raise NotImplementedError

    @property
    def ball_pos3(self) -> FloatArray:
        """(3,) ball position [m]."""
        raise NotImplementedError

    @property
    def ball_vel3(self) -> FloatArray:
        """(3,) ball velocity [m/s]."""
        raise NotImplementedError

    @property
    def ball_pos(self) -> FloatArray:
        """(2,) ball position on the ground plane [m]."""
        raise NotImplementedError

    @property
    def ball_vel(self) -> FloatArray:
        """(2,) horizontal ball velocity [m/s]."""
        raise NotImplementedError

    def robot_pos(self, team: str) -> FloatArray:
        """(n, 2) robot centres [m]."""
        raise NotImplementedError

    def robot_vel(self, team: str) -> FloatArray:
        """(n, 2) robot velocities [m/s]."""
        raise NotImplementedError

    def robot_orientation(self, team: str) -> FloatArray:
        """(n,) orientations in (-pi, pi] [rad]."""
        raise NotImplementedError

    def robot_angular_vel(self, team: str) -> FloatArray:
        """(n,) angular velocities [rad/s]."""
        raise NotImplementedError

    def dribbler_pos(self, team: str) -> FloatArray:
        """(n, 2) centres of the robots' flat fronts [m]."""
        raise NotImplementedError

    @property
    def possession(self) -> tuple[TeamName, int] | None:
        """``(team, index)`` of the robot holding the ball at its dribbler, or ``None``."""
        raise NotImplementedError

    @property
    def last_touch(self) -> tuple[TeamName, int] | None:
        """``(team, index)`` of the last robot that touched the ball, or ``None``."""
        raise NotImplementedError

    @property
    def last_kick(self) -> tuple[TeamName, int] | None:
        """``(team, index)`` of the last robot that kicked, or ``None``."""
        raise NotImplementedError

    def world_state(
        self,
        team: str,
        game_state: GameState = GameState.RUNNING,
        *,
        our_keeper: int | None = 0,
        their_keeper: int | None = 0,
        rng: np.random.Generator | None = None,
    ) -> WorldState:
        """The world in ``team``'s attacking frame (blue as is, yellow point-mirrored).

        ``game_state`` is as seen by ``team``. With observation noise configured, ``rng`` is
        required; with latency, the state of ``obs_latency_frames`` frames ago is used.
        ``ball_handler`` is set to the holding robot when ``team`` has the ball.
        """
        raise NotImplementedError


__all__ = [
    "BALL_RADIUS",
    "TEAMS",
    "Event",
    "KickCommand",
    "PhysicsConfig",
    "RobotCommand",
    "SimState",
    "Simulation",
    "TeamName",
    "check_team",
    "other_team",
]
