"""pymunk simulation of an SSL match: robots, ball, walls, kicks, receiving (issue 4).

Frame and units: the *field frame*; origin at the centre, SI units, **blue attacks +x**, yellow
attacks -x. Every array read-out of :class:`Simulation` is in the field frame;
:meth:`Simulation.world_state` converts to a team's attacking frame (yellow is point-mirrored).

Model
-----
* One frame is ``PhysicsConfig.frame_dt`` (1/60 s) split into ``substeps`` pymunk steps
  (default 8, i.e. 480 Hz; at least 4 = 240 Hz). Eight keep the overlap of two robots meeting
  head-on at full speed below 1 cm. A frame in which the ball may hit a robot uses 2-4 times as
  many, so that a contact starts at most 7 mm deep (pymunk starts a contact only once shapes
  overlap, by up to closing speed x step); a kick fired mid-frame switches the rest of the
  frame to the step its ball needs, before the ball moves.
* Robots are dynamic bodies (a circle of radius 0.09 m cut flat at the dribbler,
  ``RobotLimits.center_to_dribbler`` from the centre). Each is pulled by a kinematic *control
  body* through a force-limited ``PivotJoint`` (velocity) and ``GearJoint`` (rotation), so
  contacts are solved by pymunk and robots cannot tunnel through walls, robots or the ball.
  The control body's velocity comes from a bang-bang law under the team's limits
  (:class:`heuristics.world.RobotLimits`): accelerate with ``acc_max`` (``brk_max`` when slowing
  down), cruise at ``v_max``, brake with ``acc_max`` so as to stop on the target; orientation
  likewise with ``vel_max_w`` / ``acc_max_w``. It is the closed-loop form of the time-optimal
  trajectory (re-planned every frame along the line to the target, vectorised over all robots),
  so collisions and new targets need no separate re-planning (evaluated for all robots in one
  compiled call, :func:`ssl_env._kernels.control_into`, which repeats
  :func:`bang_bang_velocity_command` / :func:`bang_bang_angular_command` bit for bit). The
  arrival time matches :class:`heuristics.bang_bang.BangBang2D` within a few per cent (from
  rest within 5 %; with an
  initial velocity 0–5 % earlier, as shedding velocity may use ``brk_max``); the path of a
  moving robot can differ mid-way from the synchronised 2-D solution. (Planning
  ``BangBang2DBatch`` per command would cost ~2 ms per frame for 22 robots, and skills change
  their targets nearly every frame.)
* The ball on the ground follows the flat two-phase model (sliding, then rolling; parameters
  :class:`heuristics.ball.BallParams`) integrated exactly per substep (the simulated free roll
  equals ``FlatBallTrajectory`` to rounding); pymunk handles its contacts with robots and walls
  (restitution from :class:`PhysicsConfig`). A contact changes the spin along with the velocity,
  so a rolling ball keeps rolling after a bounce. Chip kicks fly ballistically in z with the
  chip model's damped hops; while above ``max_interceptable_height`` the ball passes over
  robots, while above the goal height over the goal walls too (``z`` is the height of the ball's
  lowest point). A ball coming down onto or beside a robot lands just outside it (moved out
  along the robot's surface normal, its velocity into the robot bounced) instead of being shot
  out sideways by a deep contact; at the end of every frame a free ball deeper than 1 cm inside
  a robot (squeezed by the contact solver) is pushed out the same way.
* Kicks fire only with the ball at (within ``dribbler_width`` of) the dribbler and the robot
  facing its target orientation (``kick_orientation_tolerance``); the ball leaves along the
  robot's actual heading plus noise. A ball arriving at the dribbler of a robot that dribbles
  (or has its kicker armed) slower than ``capture_speed`` (relative normal speed) is captured
  and then held at the dribbler; faster balls bounce. ``RobotCommand.redirect`` kicks on
  contact (one touch) instead of capturing. A held ball acts as part of its holder (another
  robot pressing on it is stopped: no stealing by pushing); a wall in the way knocks it loose.
  A fired kick disarms the robot's command.

Events (:class:`Event`) of kind ``"kick"``, ``"capture"``, ``"pass_received"``,
``"interception"``, ``"touch"`` come from here; ``"out"``, ``"goal"``, ``"foul"`` from
:mod:`ssl_env.rules`.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import pymunk
import pymunk.batch
from numpy.typing import ArrayLike, NDArray
from pymunk._chipmunk_cffi import ffi as _ffi

from heuristics.ball import BallParams
from heuristics.geometry import BALL_RADIUS, ROBOT_HEIGHT, ROBOT_RADIUS, Field
from heuristics.passes import KickType
from heuristics.world import GameState, RobotLimits, WorldState
from ssl_env._kernels import control_into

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

    def __post_init__(self) -> None:
        if not isinstance(self.ball, BallParams):
            raise ValueError(f"ball must be a BallParams, got {type(self.ball).__name__}")
        for key in ("blue_limits", "yellow_limits"):
            if not isinstance(getattr(self, key), RobotLimits):
                raise ValueError(f"{key} must be a RobotLimits, got {getattr(self, key)!r}")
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
_CONTACT_STEP = 0.007
"""Deepest a ball-robot contact may start [m] (closing speed x step); with the 3 mm the solver
leaves, under the 1 cm overlap budget."""
_AWAY_SPEED = 0.1
"""A ball leaving the dribbler faster than this [m/s] (e.g. after a bounce) is not captured."""
"""A robot that lost the ball against a wall cannot capture it again for this long [s]."""
_PUSH_GAP = 0.001
"""A ball pushed out of a robot is put this far outside its shape [m]."""
_MAX_BALL_OVERLAP = 0.01
"""Deepest a free ball may sit inside a robot's shape at the end of a frame [m]; deeper, it is
pushed out (the 1 cm overlap budget)."""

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


def _wrap(angle: FloatArray) -> FloatArray:
    wrapped: FloatArray = np.mod(angle + np.pi, 2 * np.pi) - np.pi
    return wrapped


def _wrap_scalar(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def bang_bang_velocity_command(
    pos: FloatArray,
    vel: FloatArray,
    target: FloatArray,
    v_max: FloatArray,
    acc_max: FloatArray,
    brk_max: FloatArray,
    dt: float,
) -> FloatArray:
    """Velocity [m/s] to command for the next ``dt`` [s] so each robot moves time-optimally
    to its target: accelerate with ``acc_max``, cruise at ``v_max``, brake with ``acc_max``
    to stop on the target (the bang-bang profile, re-planned every frame so disturbances and
    target changes are absorbed); velocity changes that slow the robot down may use
    ``brk_max``. All vectorised: ``pos``, ``vel``, ``target`` (n, 2); limits (n,).

    The braking curve is the discrete one, ``v² / (2a) + v dt / 2 = d``, so robots stop on the
    target without overshoot at the frame rate.
    """
    err = target - pos
    dist = np.hypot(err[:, 0], err[:, 1])
    half = 0.5 * dt * acc_max
    speed = np.sqrt(half * half + 2.0 * acc_max * dist)
    speed -= half
    np.minimum(speed, v_max, out=speed)
    np.minimum(speed, dist / dt, out=speed)
    change = err * (speed / np.maximum(dist, 1e-12))[:, None]
    change -= vel
    limit = np.where(speed < np.hypot(vel[:, 0], vel[:, 1]), brk_max, acc_max) * dt
    factor = np.minimum(1.0, limit / np.maximum(np.hypot(change[:, 0], change[:, 1]), 1e-12))
    change *= factor[:, None]
    result: FloatArray = vel + change
    return result


def bang_bang_angular_command(
    angle: FloatArray,
    angular_vel: FloatArray,
    target: FloatArray,
    w_max: FloatArray,
    alpha_max: FloatArray,
    dt: float,
) -> FloatArray:
    """Angular velocity [rad/s] to command for the next ``dt``: the 1-D bang-bang law of
    :func:`bang_bang_velocity_command` on the wrapped angle error. Shapes (n,)."""
    err = _wrap(target - angle)
    mag = np.abs(err)
    half = 0.5 * alpha_max * dt
    speed = np.sqrt(half * half + 2.0 * alpha_max * mag) - half
    speed = np.minimum(np.minimum(speed, w_max), mag / dt)
    desired = np.sign(err) * speed
    change = np.clip(desired - angular_vel, -alpha_max * dt, alpha_max * dt)
    result: FloatArray = angular_vel + change
    return result


def ball_ground_motion(
    vel: tuple[float, float],
    spin: tuple[float, float],
    h: float,
    params: BallParams,
) -> tuple[float, float, float, float, float, float]:
    """Exact flat two-phase ball motion over ``h`` seconds (spec §2.2) from velocity ``vel`` and
    rolling-equivalent spin ``spin`` = ω·r [m/s].

    Sliding: the contact slip ``c = v - ω r`` decays, the ball decelerating with ``acc_slide``
    against the slip; then rolling with ``acc_roll`` until rest. Returns
    ``(dx, dy, vx, vy, wx, wy)``: displacement [m] and the end velocity and spin.
    """
    vx, vy = vel
    wx, wy = spin
    dx = dy = 0.0
    rest = h
    cx, cy = vx - wx, vy - wy
    slip = math.hypot(cx, cy)
    if slip > 1e-6:
        a_s = params.acc_slide
        t_slide = slip / (-a_s * (1.0 + 1.0 / params.inertia_distribution))
        t = min(rest, t_slide)
        ax, ay = cx / slip * a_s, cy / slip * a_s
        dx += vx * t + 0.5 * ax * t * t
        dy += vy * t + 0.5 * ay * t * t
        vx += ax * t
        vy += ay * t
        if t < t_slide:
            inv = t / params.inertia_distribution
            return dx, dy, vx, vy, wx - ax * inv, wy - ay * inv
        rest -= t
    speed = math.hypot(vx, vy)
    if speed > 0.0 and rest > 0.0:
        a_r = params.acc_roll
        t_stop = speed / -a_r
        t = min(rest, t_stop)
        ax, ay = vx / speed * a_r, vy / speed * a_r
        dx += vx * t + 0.5 * ax * t * t
        dy += vy * t + 0.5 * ay * t * t
        if t >= t_stop:
            vx = vy = 0.0
        else:
            vx += ax * t
            vy += ay * t
    return dx, dy, vx, vy, vx, vy


def _robot_vertices(radius: float, front: float, n_arc: int = 15) -> list[tuple[float, float]]:
    """Convex outline of a robot: a circle of ``radius`` cut flat at ``x = front``."""
    phi0 = math.acos(front / radius)
    return [
        (radius * math.cos(phi), radius * math.sin(phi))
        for phi in np.linspace(phi0, 2 * math.pi - phi0, n_arc)
    ]


def _as_array(value: ArrayLike, shape: tuple[int, ...], name: str) -> FloatArray:
    arr = np.array(value, dtype=np.float64)
    if arr.size == 0 and shape[0] == 0:
        arr = arr.reshape(shape)
    if arr.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return arr


class Simulation:
    """The pymunk world. Build once per episode layout, :meth:`reset`, then per frame
    :meth:`set_command` for each robot and :meth:`step`.

    Args:
        field: the field geometry (walls at ``field.rect_with_boundary``, goals of
            ``goal_depth`` behind the goal lines).
        n_blue, n_yellow: robots per team (0 allowed).
        config: physics parameters (default :class:`PhysicsConfig`).

    A new simulation starts with the ball at the centre, blue robots on a line in the −x half
    and yellow in the +x half; call :meth:`reset` to place things.
    A pickled or deep-copied simulation continues bit-identically to the original (pymunk's
    solver caches included; copying re-bases the original's collision index, see
    ``__getstate__``); :meth:`set_state` rebuilds the space and so starts cold.
    """

    def __init__(
        self,
        field: Field,
        n_blue: int,
        n_yellow: int,
        config: PhysicsConfig | None = None,
    ) -> None:
        if not isinstance(field, Field):
            raise ValueError(f"field must be a heuristics.geometry.Field, got {field!r}")
        for name, n in (("n_blue", n_blue), ("n_yellow", n_yellow)):
            if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
                raise ValueError(f"{name} must be an int >= 0, got {n!r}")
        cfg = PhysicsConfig() if config is None else config
        if not isinstance(cfg, PhysicsConfig):
            raise ValueError(f"config must be a PhysicsConfig, got {type(cfg).__name__}")
        self.field = field
        self.config = cfg
        walls, r = field.rect_with_boundary, cfg.ball.radius
        self._ball_box = (walls.x_min + r, walls.x_max - r, walls.y_min + r, walls.y_max - r)
        """Where the ball centre may be: inside the walls by its radius (x_lo, x_hi, y_lo, y_hi)."""
        self.n_blue = int(n_blue)
        self.n_yellow = int(n_yellow)
        n = self.n_blue + self.n_yellow
        self._n = n
        blue_names: list[TeamName] = ["blue"] * self.n_blue
        yellow_names: list[TeamName] = ["yellow"] * self.n_yellow
        self._teams: list[TeamName] = blue_names + yellow_names
        self._local = list(range(self.n_blue)) + list(range(self.n_yellow))
        lim = [cfg.blue_limits] * self.n_blue + [cfg.yellow_limits] * self.n_yellow
        self._v_max = np.array([x.v_max for x in lim], dtype=np.float64)
        self._acc = np.array([x.acc_max for x in lim], dtype=np.float64)
        self._brk = np.array([x.brk_max for x in lim], dtype=np.float64)
        self._w_max = np.array([x.vel_max_w for x in lim], dtype=np.float64)
        self._alpha = np.array([x.acc_max_w for x in lim], dtype=np.float64)
        self._front = np.array([x.center_to_dribbler for x in lim], dtype=np.float64)
        self._half_chord = np.sqrt(np.maximum(cfg.robot_radius**2 - self._front**2, 0.0))
        self._hold_offset = [float(f) + cfg.ball.radius + _HOLD_GAP for f in self._front]
        """Distance robot centre -> centre of the held ball [m], per robot."""
        reach = self._front + cfg.ball.radius + cfg.dribbler_width
        # (with a relative margin far above rounding, so the bound never cuts off a real case)
        self._dribbler_reach2 = float(np.max(reach**2 + self._half_chord**2, initial=0.0)) * (
            1.0 + 1e-6
        )
        for team_limits in (cfg.blue_limits, cfg.yellow_limits):
            if not 0 < team_limits.center_to_dribbler < cfg.robot_radius:
                raise ValueError("center_to_dribbler must be in (0, robot_radius)")
        blue = np.stack(
            [np.linspace(-0.5, -field.half_length + 1.0, self.n_blue), np.zeros(self.n_blue)],
            axis=-1,
        ).reshape(-1, 2)
        yellow = np.stack(
            [np.linspace(0.5, field.half_length - 1.0, self.n_yellow), np.zeros(self.n_yellow)],
            axis=-1,
        ).reshape(-1, 2)
        self.reset(np.zeros(2), blue, yellow)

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
        ball_spin: ArrayLike | None = None,
        time: float = 0.0,
    ) -> None:
        """Place everything (field frame), robots at rest holding their positions.

        ``ball_pos`` (2,), ``ball_vel`` (2,) (default 0), ``ball_spin`` (2,) rolling-equivalent
        spin ω·r [m/s] (default ``ball_vel``: the ball *rolls*; ``(0, 0)``: it slides first, as
        after a kick), ``ball_z`` / ``ball_vel_z`` for a ball in the air (a chip's next
        touchdown uses the later-hop damping unless the spin is zero),
        ``blue_pos`` (n_blue, 2), ``yellow_pos`` (n_yellow, 2), orientations (n,) [rad]
        (default: blue faces +x, yellow −x). Raises ``ValueError`` on wrong shapes, NaN, or
        positions outside the walls.
        """
        bp = _as_array(ball_pos, (2,), "ball_pos")
        bv = np.zeros(2) if ball_vel is None else _as_array(ball_vel, (2,), "ball_vel")
        blue = _as_array(blue_pos, (self.n_blue, 2), "blue_pos")
        yellow = _as_array(yellow_pos, (self.n_yellow, 2), "yellow_pos")
        bo = (
            np.zeros(self.n_blue)
            if blue_orientation is None
            else _as_array(blue_orientation, (self.n_blue,), "blue_orientation")
        )
        yo = (
            np.full(self.n_yellow, math.pi)
            if yellow_orientation is None
            else _as_array(yellow_orientation, (self.n_yellow,), "yellow_orientation")
        )
        z, vz = float(ball_z), float(ball_vel_z)
        if not (math.isfinite(z) and math.isfinite(vz)) or z < 0:
            raise ValueError(f"ball_z must be finite and >= 0, ball_vel_z finite; got {z}, {vz}")
        walls = self.field.rect_with_boundary
        for name, pts, margin in (
            ("ball_pos", bp[None], self.config.ball.radius),
            ("blue_pos", blue, self.config.robot_radius),
            ("yellow_pos", yellow, self.config.robot_radius),
        ):
            if pts.size and not np.all(walls.with_margin(-margin).contains(pts)):
                raise ValueError(
                    f"{name} has a position outside the field walls "
                    f"(|x| <= {walls.x_max - margin:.3f}, |y| <= {walls.y_max - margin:.3f} m)"
                )
        state = SimState(
            time=float(time),
            frame=0,
            ball_pos3=np.array([bp[0], bp[1], z]),
            ball_vel3=np.array([bv[0], bv[1], vz]),
            ball_spin=bv.copy() if ball_spin is None else _as_array(ball_spin, (2,), "ball_spin"),
            ball_first_hop=ball_spin is not None and not np.any(ball_spin),
            blue_pos=blue,
            blue_vel=np.zeros((self.n_blue, 2)),
            blue_orientation=_wrap(bo),
            blue_angular_vel=np.zeros(self.n_blue),
            yellow_pos=yellow,
            yellow_vel=np.zeros((self.n_yellow, 2)),
            yellow_orientation=_wrap(yo),
            yellow_angular_vel=np.zeros(self.n_yellow),
        )
        self.set_state(state)

    def _build_space(self) -> None:
        cfg = self.config
        space = pymunk.Space()
        space.iterations = 40
        space.collision_slop = 0.0005
        # pymunk's default pushes overlaps apart by ~10 % per 1/60 s; resolve 30 % per step
        space.collision_bias = 0.7 ** (1.0 / cfg.substep_dt)
        space.sleep_time_threshold = float("inf")
        static = space.static_body
        walls = self.field.rect_with_boundary
        t = _WALL_THICKNESS
        x0, x1, y0, y1 = walls.x_min - t, walls.x_max + t, walls.y_min - t, walls.y_max + t
        shapes: list[pymunk.Shape] = []
        for a, b in (
            ((x0, y0), (x1, y0)),
            ((x1, y0), (x1, y1)),
            ((x1, y1), (x0, y1)),
            ((x0, y1), (x0, y0)),
        ):
            seg = pymunk.Segment(static, a, b, t)
            seg.elasticity = cfg.ball_wall_restitution
            seg.friction = 0.0
            seg.filter = _WALL_FILTER
            shapes.append(seg)
        gw, gd, hl, gt = (
            self.field.goal_width / 2,
            self.field.goal_depth,
            self.field.half_length,
            0.01,
        )
        for s in (1.0, -1.0):
            xg0, xg1 = s * hl, s * (hl + gd + gt)
            for a, b in (
                ((xg0, gw + gt), (xg1, gw + gt)),
                ((xg0, -gw - gt), (xg1, -gw - gt)),
                ((xg1, gw + gt), (xg1, -gw - gt)),
            ):
                seg = pymunk.Segment(static, a, b, gt)
                seg.elasticity = cfg.ball_goal_restitution
                seg.friction = 0.0
                seg.filter = _GOAL_FILTER
                shapes.append(seg)
        space.add(*shapes)

        r = cfg.ball.radius
        ball = pymunk.Body(cfg.ball_mass, float("inf"))
        ball_shape = pymunk.Circle(ball, r)
        ball_shape.elasticity = 1.0
        ball_shape.friction = 0.0
        ball_shape.collision_type = _CT_BALL
        ball_shape.filter = _BALL_FILTERS[0]
        space.add(ball, ball_shape)

        moment = pymunk.moment_for_circle(cfg.robot_mass, 0.0, cfg.robot_radius)
        force = cfg.robot_mass * float(np.max(self._brk, initial=1.0)) * cfg.robot_max_force_factor
        torque = moment * float(np.max(self._alpha, initial=1.0)) * cfg.robot_max_force_factor
        self._robots: list[pymunk.Body] = []
        self._controls: list[pymunk.Body] = []
        self._shape_robot: dict[pymunk.Shape, int] = {}
        verts = {
            front: _robot_vertices(cfg.robot_radius, front) for front in set(self._front.tolist())
        }
        for g in range(self._n):
            body = pymunk.Body(cfg.robot_mass, moment)
            shape = pymunk.Poly(body, verts[float(self._front[g])])
            shape.elasticity = cfg.ball_robot_restitution
            shape.friction = 0.2
            shape.collision_type = _CT_ROBOT
            shape.filter = _ROBOT_FILTER
            control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
            pivot = pymunk.PivotJoint(control, body, (0.0, 0.0), (0.0, 0.0))
            pivot.max_bias = 0.0
            pivot.max_force = force
            gear = pymunk.GearJoint(control, body, 0.0, 1.0)
            gear.max_bias = 0.0
            gear.max_force = torque
            space.add(body, shape, control, pivot, gear)
            self._robots.append(body)
            self._controls.append(control)
            self._shape_robot[shape] = g
        space.on_collision(_CT_BALL, _CT_ROBOT, begin=self._on_begin, pre_solve=self._on_pre_solve)
        self._space = space
        self._ball = ball
        self._ball_shape = ball_shape
        self._index_bodies()

    def _index_bodies(self) -> None:
        """The batch read-out rows of the robots and control bodies of ``self._space`` and the
        batch buffers (again after unpickling: a copied pymunk body gets a new id)."""
        space = self._space
        buf = pymunk.batch.Buffer()
        pymunk.batch.get_space_bodies(space, pymunk.batch.BodyFields.BODY_ID, buf)
        ids = list(memoryview(buf.int_buf()).cast("P"))
        row = {body_id: i for i, body_id in enumerate(ids)}
        self._n_bodies = len(ids)
        self._robot_rows = np.array([row[b.id] for b in self._robots], dtype=np.intp)
        self._control_rows = np.array([row[b.id] for b in self._controls], dtype=np.intp)
        layout = pymunk.batch.get_body_layout(_READ_FIELDS)
        self._read_stride = layout.float_stride
        self._col_pos = layout[pymunk.batch.BodyFields.POSITION][0]
        self._col_vel = layout[pymunk.batch.BodyFields.VELOCITY][0]
        self._col_ang = layout[pymunk.batch.BodyFields.ANGLE][0]
        self._col_w = layout[pymunk.batch.BodyFields.ANGULAR_VELOCITY][0]
        base = self._robot_rows * self._read_stride
        self._gather = (
            base[:, None] + (self._col_pos + np.arange(2)),
            base[:, None] + (self._col_vel + np.arange(2)),
            base + self._col_ang,
            base + self._col_w,
        )
        """Flat indices into the read-out of robot positions (n, 2), velocities (n, 2),
        angles (n,) and angular velocities (n,)."""
        wl = pymunk.batch.get_body_layout(_WRITE_FIELDS)
        self._write = np.zeros((self._n_bodies, wl.float_stride))
        self._w_col_vel = wl[pymunk.batch.BodyFields.VELOCITY][0]
        self._w_col_w = wl[pymunk.batch.BodyFields.ANGULAR_VELOCITY][0]
        self._write_buf = pymunk.batch.Buffer()
        self._read_buf = pymunk.batch.Buffer()

    def get_state(self) -> SimState:
        """Snapshot of the complete state (copies)."""
        rows = self._read()[self._robot_rows]
        pos = rows[:, self._col_pos : self._col_pos + 2].copy()
        vel = rows[:, self._col_vel : self._col_vel + 2].copy()
        ang = _wrap(rows[:, self._col_ang].copy())
        w = rows[:, self._col_w].copy()
        nb = self.n_blue
        bx, by = self._ball.position
        return SimState(
            time=self._time,
            frame=self._frame,
            ball_pos3=np.array([bx, by, self._z]),
            ball_vel3=np.array([self._bv[0], self._bv[1], self._vz]),
            ball_spin=np.array(self._spin),
            ball_first_hop=self._first_hop,
            blue_pos=pos[:nb],
            blue_vel=vel[:nb],
            blue_orientation=ang[:nb],
            blue_angular_vel=w[:nb],
            yellow_pos=pos[nb:],
            yellow_vel=vel[nb:],
            yellow_orientation=ang[nb:],
            yellow_angular_vel=w[nb:],
            holder=self._team_index(self._holder),
            last_touch=self.last_touch,
            last_kick=self.last_kick,
            kick_live=self._kick_live,
        )

    def set_state(self, state: SimState, keep_commands: bool = False) -> None:
        """Restore a snapshot. The pymunk space is rebuilt, so two simulations set to the same
        state and given the same commands and rng evolve bit-identically. Commands are reset
        to "hold position" unless ``keep_commands``."""
        if not isinstance(state, SimState):
            raise ValueError(f"state must be a SimState, got {type(state).__name__}")
        n = self._n
        pos = np.concatenate([state.blue_pos, state.yellow_pos]).reshape(n, 2)
        vel = np.concatenate([state.blue_vel, state.yellow_vel]).reshape(n, 2)
        ang = np.concatenate([state.blue_orientation, state.yellow_orientation]).reshape(n)
        w = np.concatenate([state.blue_angular_vel, state.yellow_angular_vel]).reshape(n)
        self._build_space()
        for g in range(n):
            body, control = self._robots[g], self._controls[g]
            body.position = control.position = (float(pos[g, 0]), float(pos[g, 1]))
            body.velocity = control.velocity = (float(vel[g, 0]), float(vel[g, 1]))
            body.angle = control.angle = float(ang[g])
            body.angular_velocity = control.angular_velocity = float(w[g])
        b = state.ball_pos3
        self._ball.position = (float(b[0]), float(b[1]))
        self._z = float(b[2])
        bv = state.ball_vel3
        self._bv = (float(bv[0]), float(bv[1]))
        self._vz = float(bv[2])
        self._ball.velocity = self._bv
        self._spin = (float(state.ball_spin[0]), float(state.ball_spin[1]))
        self._first_hop = bool(state.ball_first_hop)
        self._band = 0
        self._update_band()
        self._time = float(state.time)
        self._frame = int(state.frame)
        self._set_holder(self._global(state.holder))
        self._last_touch = self._global(state.last_touch)
        self._last_kick = self._global(state.last_kick)
        self._kick_live = bool(state.kick_live)
        self._no_capture_until = np.full(n, -np.inf)
        self._pending: tuple[str, int] | None = None
        self._kicks = 0
        """Kicks fired since the last set_state (step() watches it for mid-frame kicks)."""
        self._events: list[Event] = []
        self._substep_time = self._time
        self._cache: FloatArray | None = None
        self._world_cache: dict[tuple[Any, ...], WorldState] = {}
        self._history: deque[tuple[FloatArray, ...]] = deque(
            maxlen=self.config.obs_latency_frames + 1
        )
        if not keep_commands or not hasattr(self, "_commands"):
            self._commands = [RobotCommand.stop_at(pos[g], float(ang[g])) for g in range(n)]
            self._target = pos.copy()
            self._target_ori = ang.copy()
            self._v_cap = self._v_max.copy()
            self._wants_ball = np.zeros(n, dtype=bool)
        self._remember()

    def place_ball(self, pos: ArrayLike, vel: ArrayLike | None = None) -> None:
        """Put the ball at ``pos`` (2,) on the ground (released from any holder), with
        velocity ``vel`` (2,) rolling (default at rest). Robots and commands are untouched."""
        p = _as_array(pos, (2,), "pos")
        v = np.zeros(2) if vel is None else _as_array(vel, (2,), "vel")
        walls = self.field.rect_with_boundary.with_margin(-self.config.ball.radius)
        if not bool(walls.contains(p)):
            raise ValueError(f"pos {p} is outside the field walls")
        self._set_holder(None)
        self._ball.position = (float(p[0]), float(p[1]))
        self._bv = (float(v[0]), float(v[1]))
        self._ball.velocity = self._bv
        self._spin = self._bv
        self._z = self._vz = 0.0
        self._first_hop = False
        self._kick_live = False
        self._update_band()
        self._cache = None
        self._world_cache = {}

    # ------------------------------------------------------------------ indices
    def _index(self, team: str, index: int) -> int:
        t = check_team(team)
        n = self.n_blue if t == "blue" else self.n_yellow
        if isinstance(index, bool) or not isinstance(index, (int, np.integer)):
            raise ValueError(f"robot index must be an int, got {index!r}")
        if not 0 <= index < n:
            raise ValueError(f"robot index {index} out of range for team {t} ({n} robots)")
        return int(index) if t == "blue" else self.n_blue + int(index)

    def _global(self, ti: tuple[TeamName, int] | None) -> int | None:
        return None if ti is None else self._index(ti[0], ti[1])

    def _team_index(self, g: int | None) -> tuple[TeamName, int] | None:
        return None if g is None else (self._teams[g], self._local[g])

    def _team_slice(self, team: str) -> slice:
        return slice(0, self.n_blue) if check_team(team) == "blue" else slice(self.n_blue, None)

    # ------------------------------------------------------------------ control
    def set_command(self, team: str, index: int, command: RobotCommand) -> None:
        """Command robot ``index`` of ``team`` (field frame); kept until replaced."""
        g = self._index(team, index)
        if not isinstance(command, RobotCommand):
            raise ValueError(f"command must be a RobotCommand, got {type(command).__name__}")
        self._set(g, command)

    def _set(self, g: int, command: RobotCommand) -> None:
        self._commands[g] = command
        self._wants_ball[g] = command.dribble or command.kick is not None
        self._target[g] = command.target_pos
        self._target_ori[g] = command.target_orientation
        cap = self._v_max[g]
        self._v_cap[g] = cap if command.max_speed is None else min(cap, command.max_speed)

    def set_commands(
        self, team: str, commands: Sequence[RobotCommand], team_frame: bool = False
    ) -> None:
        """Command every robot of ``team``; ``team_frame=True`` means the commands are in the
        team's attacking frame (mirrored for yellow)."""
        t = check_team(team)
        n = self.n_blue if t == "blue" else self.n_yellow
        if len(commands) != n:
            raise ValueError(f"expected {n} commands for team {t}, got {len(commands)}")
        mirror = team_frame and t == "yellow"
        first = 0 if t == "blue" else self.n_blue
        for i, cmd in enumerate(commands):
            if not isinstance(cmd, RobotCommand):
                raise ValueError(f"commands[{i}] must be a RobotCommand, got {cmd!r}")
            self._set(first + i, cmd.mirrored() if mirror else cmd)

    def command(self, team: str, index: int) -> RobotCommand:
        """The current command of a robot (field frame)."""
        return self._commands[self._index(team, index)]

    # ------------------------------------------------------------------ stepping
    def step(self, rng: np.random.Generator) -> list[Event]:
        """Advance one frame (``substeps`` pymunk steps); ``rng`` draws kick noise.

        Returns the physics events of the frame in time order.
        """
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
        cfg = self.config
        self._events = []
        if self._n:
            data = self._read()
            rows = data[self._robot_rows]
            pos = rows[:, self._col_pos : self._col_pos + 2]
            out = self._write
            # the bang-bang law of bang_bang_velocity_command / bang_bang_angular_command for
            # every control body, compiled (same bits)
            control_into(
                data,
                self._robot_rows,
                self._control_rows,
                self._col_pos,
                self._col_vel,
                self._col_ang,
                self._col_w,
                self._target,
                self._target_ori,
                self._v_cap,
                self._acc,
                self._brk,
                self._w_max,
                self._alpha,
                cfg.frame_dt,
                out,
                self._w_col_vel,
                self._w_col_w,
            )
            self._write_buf.set_float_buf(out.reshape(-1))
            pymunk.batch.set_space_bodies(self._space, _WRITE_FIELDS, self._write_buf)
            self._check_dribblers(pos, rows[:, self._col_ang], rng)
        h = cfg.substep_dt
        robot_pos = pos if self._n else None
        untouchable = self._ball_untouchable(robot_pos)
        if untouchable:
            self._free_ball_frame(h)
        else:
            # a ball about to hit a robot gets finer steps: a contact only starts once the
            # shapes overlap, by up to (closing speed x step)
            factor = self._contact_refinement(robot_pos)
            h = cfg.substep_dt / factor
            elapsed = 0.0
            while elapsed < cfg.frame_dt - 0.5 * h:
                self._substep_time = self._time + elapsed
                kicks = self._kicks
                self._holder_substep(rng)
                if self._kicks != kicks:
                    factor, h = self._refine_after_kick(robot_pos, factor, h, elapsed)
                    kicks = self._kicks
                self._substep(h, rng)
                elapsed += h
                if self._kicks != kicks:
                    factor, h = self._refine_after_kick(robot_pos, factor, h, elapsed)
        self._frame += 1
        self._time = self._time + cfg.frame_dt
        self._cache = None
        self._world_cache = {}
        self._keep_ball_inside()
        if self._band == 0 and not untouchable:
            # safety net: the contact solver may leave a squeezed ball deeper than the 1 cm
            # overlap budget (e.g. between two robots); never at rest inside a robot
            self._push_out_of_robots(_MAX_BALL_OVERLAP)
        self._remember()
        return self._events

    def _ball_untouchable(self, robot_pos: FloatArray | None) -> bool:
        """Whether nothing can touch the ball during this frame: free on the ground, and
        farther from every robot, wall and goal than both can travel in a frame."""
        if self._holder is not None or self._pending is not None or self._band:
            return False
        if self._z > 0.0 or self._vz > 0.0:
            return False
        cfg = self.config
        r = cfg.ball.radius
        travel = math.hypot(self._bv[0], self._bv[1]) * cfg.frame_dt + 0.01
        bx, by = self._ball.position
        f = self.field
        if abs(bx) > f.half_length - r - travel or abs(by) > f.half_width + f.boundary_width - (
            r + travel
        ):
            return False
        if robot_pos is None:
            return True
        reach = cfg.robot_radius + r + travel + _ROBOT_SPEED_BOUND * cfg.frame_dt
        dx = robot_pos[:, 0] - bx
        dy = robot_pos[:, 1] - by
        return bool(np.min(dx * dx + dy * dy) > reach * reach)

    def _contact_refinement(self, robot_pos: FloatArray | None) -> int:
        """How many steps per substep this frame needs (1 if no free ball can reach a robot
        during the frame): enough that a contact starts at most ``_CONTACT_STEP`` deep, from
        the ball's speed plus a robot's closing speed."""
        if robot_pos is None or self._holder is not None or self._band:
            return 1
        cfg = self.config
        closing = math.hypot(self._bv[0], self._bv[1]) + _ROBOT_SPEED_BOUND * 0.7
        factor = math.ceil(closing * cfg.substep_dt / _CONTACT_STEP)
        if factor <= 1:
            return 1
        bx, by = self._ball.position
        reach = cfg.robot_radius + cfg.ball.radius + closing * cfg.frame_dt
        dx = robot_pos[:, 0] - bx
        dy = robot_pos[:, 1] - by
        return factor if bool(np.min(dx * dx + dy * dy) < reach * reach) else 1

    def _free_ball_frame(self, h: float) -> None:
        """A frame in which nothing can touch the ball: its exact flat-model motion over the
        whole frame, the substeps stepped without per-substep Python work."""
        dt = self.config.frame_dt
        dx, dy, vx, vy, wx, wy = ball_ground_motion(self._bv, self._spin, dt, self.config.ball)
        self._ball.velocity = (dx / dt, dy / dt)
        self._substep_time = self._time
        step, space = _cp_space_step, self._space._space
        for _ in range(self.config.substeps):
            step(space, h)
        self._bv = (vx, vy)
        self._spin = (wx, wy)
        self._ball.velocity = self._bv

    def _refine_after_kick(
        self, robot_pos: FloatArray | None, factor: int, h: float, elapsed: float
    ) -> tuple[int, float]:
        """``(factor, h)`` for the rest of a frame after a kick fired in it (from a held ball,
        or a contact / pending capture turned kick), ``elapsed`` [s] into it: the fast ball
        the kick made needs the finer steps at once, or it enters a robot in front by up to
        6.5 m/s x 1/480 s (the soak's 1.1-1.5 cm; the step count is otherwise chosen at the
        start of the frame, when the ball was still held or slow)."""
        finer = self._contact_refinement(robot_pos)
        if finer <= factor:
            return factor, h
        rest = self.config.frame_dt - elapsed
        return finer, rest / max(1, math.ceil(rest * finer / self.config.substep_dt - 1e-9))

    def _holder_substep(self, rng: np.random.Generator) -> None:
        """At the start of a substep: the holder kicks, lets go, or keeps the ball at its
        dribbler (a kick here happens before the substep's pymunk step, which ``step`` then
        makes with the finer steps the kicked ball needs)."""
        if self._holder is None:
            return
        g = self._holder
        cmd = self._commands[g]
        if cmd.kick is not None and self._aligned(g):
            self._kick(g, rng)
        elif not cmd.dribble and cmd.kick is None:
            self._release()
        elif not self._hold(g):
            self._drop(g)

    def _substep(self, h: float, rng: np.random.Generator) -> None:
        """One pymunk step of ``h`` [s] (after :meth:`_holder_substep`)."""
        ball = self._ball
        if self._holder is not None:
            _cp_space_step(self._space._space, h)
            self._resolve_pending(rng)
            return
        if self._z > 0.0 or self._vz > 0.0:
            dx, dy = self._air_motion(h)
        else:
            dx, dy, vx, vy, wx, wy = ball_ground_motion(self._bv, self._spin, h, self.config.ball)
            self._bv = (vx, vy)
            self._spin = (wx, wy)
        ax, ay = dx / h, dy / h
        ball.velocity = (ax, ay)
        _cp_space_step(self._space._space, h)
        if self._pending is not None:
            self._resolve_pending(rng)
            return
        vx_after, vy_after = ball.velocity
        if vx_after != ax or vy_after != ay:
            # a contact: the impulse changes velocity and (through contact friction) the spin
            # alike, so a ball that rolled keeps rolling after a bounce
            dvx, dvy = vx_after - ax, vy_after - ay
            self._bv = (self._bv[0] + dvx, self._bv[1] + dvy)
            if self._z == 0.0:
                self._spin = (self._spin[0] + dvx, self._spin[1] + dvy)
        if self._band or self._z > 0.0:
            self._update_band()

    def _air_motion(self, h: float) -> tuple[float, float]:
        """Advance a flying ball by ``h``: constant xy velocity, ballistic z, damped hops at
        touchdown (spec §3.2); the remainder of a substep after the last hop rolls."""
        p = self.config.ball
        g = p.gravity
        vx, vy = self._bv
        z, vz = self._z, self._vz
        dx = dy = 0.0
        rest = h
        while rest > 0.0:
            if z <= 0.0 and vz <= 0.0:
                ddx, ddy, vx, vy, wx, wy = ball_ground_motion((vx, vy), self._spin, rest, p)
                self._spin = (wx, wy)
                dx += ddx
                dy += ddy
                z = vz = 0.0
                break
            t_td = (vz + math.sqrt(vz * vz + 2.0 * g * max(z, 0.0))) / g
            if t_td > rest:
                dx += vx * rest
                dy += vy * rest
                z += vz * rest - 0.5 * g * rest * rest
                vz -= g * rest
                break
            dx += vx * t_td
            dy += vy * t_td
            rest -= t_td
            damp = p.chip_damping_xy_first_hop if self._first_hop else p.chip_damping_xy_other_hops
            self._first_hop = False
            vx *= damp
            vy *= damp
            vz = (g * t_td - vz) * p.chip_damping_z
            z = 0.0
            self._spin = (vx, vy)
            if vz * vz / (2.0 * g) <= p.min_hop_height:
                vz = 0.0
        self._bv = (vx, vy)
        self._z = max(z, 0.0)
        self._vz = vz if self._z > 0.0 or vz > 0.0 else 0.0
        return dx, dy

    def _dribbler_point(self, g: int, gap: float) -> tuple[float, float, float, float]:
        body = self._robots[g]
        px, py = body.position
        a = body.angle
        c, s = math.cos(a), math.sin(a)
        off = float(self._front[g]) + self.config.ball.radius + gap
        return px + c * off, py + s * off, c, s

    def _ball_xy(self) -> tuple[float, float]:
        x, y = self._ball.position
        return (float(x), float(y))

    def _room_for_ball(self, x: float, y: float, robots: bool = True) -> bool:
        """Whether a ball centred at (x, y) overlaps no wall, goal wall, or (``robots``) robot
        by more than a few mm (the holder's own front is ``_HOLD_GAP`` away)."""
        if not self._inside_walls(x, y):
            return False
        r = self.config.ball.radius
        if robots and self._space.point_query_nearest((x, y), r - 0.003, _ROBOT_QUERY):
            return False
        if abs(x) < self.field.half_length - 0.05:
            return True
        return self._space.point_query_nearest((x, y), r, _GOAL_QUERY) is None

    def _inside_walls(self, x: float, y: float) -> bool:
        x_lo, x_hi, y_lo, y_hi = self._ball_box
        return x_lo <= x <= x_hi and y_lo <= y <= y_hi

    def _hold(self, g: int) -> bool:
        """Put the ball at robot ``g``'s dribbler, moving with it; False if that is in a wall."""
        # (every substep while the ball is held: _dribbler_point inlined, the offset cached)
        body = self._robots[g]
        px, py = body.position
        a = body.angle
        c, s = math.cos(a), math.sin(a)
        off = self._hold_offset[g]
        bx, by = px + c * off, py + s * off
        # other robots are checked once a frame: a held ball pushes them away like the robot
        if not self._room_for_ball(bx, by, robots=self._substep_time == self._time):
            return False
        vx, vy = body.velocity
        w = body.angular_velocity
        v = (vx - w * off * s, vy + w * off * c)
        self._ball.position = (bx, by)
        self._ball.velocity = v
        self._bv = v
        self._spin = v
        self._z = self._vz = 0.0
        return True

    def _set_holder(self, g: int | None) -> None:
        """Who holds the ball. A held ball is re-placed at the dribbler every substep, so it
        must also *act* as part of the holder in contacts: it gets the robot's mass, and another
        robot pressing on it is stopped instead of overlapping it (no stealing by pushing)."""
        self._holder = g
        mass = self.config.ball_mass if g is None else self.config.robot_mass
        if self._ball.mass != mass:
            self._ball.mass = mass

    def _release(self) -> None:
        self._set_holder(None)
        self._spin = self._bv

    def _aligned(self, g: int) -> bool:
        err = _wrap_scalar(self._robots[g].angle - float(self._target_ori[g]))
        return abs(err) < self.config.kick_orientation_tolerance

    def _emit(self, kind: str, g: int | None, pos: tuple[float, float], **details: Any) -> None:
        team, robot = (None, None) if g is None else (self._teams[g], self._local[g])
        self._events.append(
            Event(kind, team, robot, self._substep_time, (float(pos[0]), float(pos[1])), details)
        )

    def _kicker_details(self) -> dict[str, Any]:
        ti = self._team_index(self._last_kick)
        return {
            "kicker_team": None if ti is None else ti[0],
            "kicker": None if ti is None else ti[1],
        }

    def _kick(self, g: int, rng: np.random.Generator) -> None:
        cfg = self.config
        cmd = self._commands[g]
        kick = cmd.kick
        assert kick is not None
        pos = self._ball_xy()
        if (
            self._kick_live
            and self._last_kick is not None
            and self._last_kick != g
            and self._teams[self._last_kick] == self._teams[g]
        ):
            self._emit("pass_received", g, pos, redirect=True, **self._kicker_details())
        speed = min(kick.speed, cfg.max_kick_speed)
        if cfg.kick_speed_noise > 0:
            speed *= max(0.0, 1.0 + float(rng.normal(0.0, cfg.kick_speed_noise)))
        body = self._robots[g]
        direction = body.angle
        if cfg.kick_direction_noise > 0:
            direction += float(rng.normal(0.0, cfg.kick_direction_noise))
        bx, by, _, _ = self._dribbler_point(g, _KICK_GAP)
        walls = self.field.rect_with_boundary.with_margin(-cfg.ball.radius)
        bx = min(max(bx, walls.x_min), walls.x_max)
        by = min(max(by, walls.y_min), walls.y_max)
        c, s = math.cos(direction), math.sin(direction)
        self._set_holder(None)
        self._z = 0.0
        if kick.kick is KickType.CHIP:
            horizontal = speed * math.cos(cfg.chip_angle)
            vz = speed * math.sin(cfg.chip_angle)
            self._bv = (horizontal * c, horizontal * s)
            if vz * vz / (2 * cfg.ball.gravity) <= cfg.ball.min_hop_height:
                self._vz = 0.0
                self._spin = self._bv
            else:
                self._vz = vz
                self._spin = (0.0, 0.0)
                self._first_hop = True
        else:
            self._bv = (speed * c, speed * s)
            self._vz = 0.0
            self._spin = (0.0, 0.0)
        self._ball.position = (bx, by)
        self._ball.velocity = self._bv
        self._last_kick = g
        self._last_touch = g
        self._kick_live = True
        self._kicks += 1
        self._no_capture_until[g] = self._substep_time + _KICK_NO_CAPTURE
        self._emit(
            "kick",
            g,
            (bx, by),
            kick=kick.kick,
            speed=speed,
            direction=_wrap_scalar(direction),
            redirect=cmd.redirect,
            vel3=(self._bv[0], self._bv[1], self._vz),
        )
        self._set(g, dataclasses.replace(cmd, kick=None, redirect=False))
        self._update_band()

    def _capture(self, g: int) -> None:
        pos = self._ball_xy()
        kind = "capture"
        details: dict[str, Any] = {}
        if self._kick_live and self._last_kick is not None:
            details = self._kicker_details()
            if self._teams[self._last_kick] == self._teams[g] and self._last_kick != g:
                kind = "pass_received"
                details["redirect"] = False
        self._kick_live = False
        self._set_holder(g)
        self._last_touch = g
        self._emit(kind, g, pos, **details)
        if not self._hold(g):
            self._drop(g)

    def _drop(self, g: int) -> None:
        """The ball is blocked (pinned against a wall, or another robot presses on it): let go,
        and let pymunk separate the bodies for a while instead of capturing again at once."""
        self._release()
        self._no_capture_until[g] = self._substep_time + _DROP_NO_CAPTURE

    def _resolve_pending(self, rng: np.random.Generator) -> None:
        if self._pending is None:
            return
        kind, g = self._pending
        self._pending = None
        if kind == "kick":
            self._kick(g, rng)
        else:
            self._capture(g)

    # collision callbacks (ball ↔ robot); only Python state changes happen inside them
    def _on_begin(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        g = self._shape_robot[arbiter.shapes[1]]
        if g == self._holder:
            arbiter.process_collision = False
            return
        # (another robot running into a held ball makes a plain contact, see _set_holder)
        self._touched(g, self._ball_xy())

    def _touched(self, g: int, pos: tuple[float, float]) -> None:
        """Robot ``g`` touched the free ball at ``pos``: a touch, an interception if the ball
        was a live kick of the other team."""
        self._last_touch = g
        self._emit("touch", g, pos)
        if (
            self._kick_live
            and self._last_kick is not None
            and self._teams[self._last_kick] != self._teams[g]
        ):
            self._emit("interception", g, pos, **self._kicker_details())
            self._kick_live = False

    def _on_pre_solve(self, arbiter: pymunk.Arbiter, space: pymunk.Space, data: Any) -> None:
        g = self._shape_robot[arbiter.shapes[1]]
        if g == self._holder or (self._pending is not None and self._pending[1] == g):
            arbiter.process_collision = False
            return
        # pymunk keeps a False set in begin (or an earlier pre_solve) for the whole contact:
        # a ball captured and then dropped while still touching (the soak's ball 4.4 cm inside
        # its robot for several frames) must get its contact back, so decide every step
        arbiter.process_collision = True
        if self._holder is not None:
            return  # pressing on another robot's held ball: plain contact
        if self._pending is not None:
            return
        decision = self._dribbler_decision(g)
        if decision is not None:
            self._pending = (decision, g)
            arbiter.process_collision = False

    def _dribbler_decision(self, g: int) -> str | None:
        """What robot ``g`` does with a ball at (within ``dribbler_width`` of) its dribbler:
        ``"kick"`` (armed and facing its target, or redirecting), ``"capture"`` (dribbling or
        armed, the ball not faster than ``capture_speed`` towards the dribbler and not moving
        away from it), or ``None`` (ordinary contact: the ball bounces)."""
        cmd = self._commands[g]
        if not (cmd.dribble or cmd.kick is not None):
            return None
        if self._substep_time < self._no_capture_until[g]:
            return None
        body = self._robots[g]
        px, py = body.position
        a = body.angle
        c, s = math.cos(a), math.sin(a)
        bx, by = self._ball.position
        lx = (bx - px) * c + (by - py) * s
        ly = -(bx - px) * s + (by - py) * c
        front = float(self._front[g])
        tol = self.config.dribbler_width
        half_chord = math.sqrt(self.config.robot_radius**2 - front * front)
        if not front <= lx <= front + self.config.ball.radius + tol or abs(ly) > half_chord + tol:
            return None
        hx, hy, _, _ = self._dribbler_point(g, _KICK_GAP)
        if not self._room_for_ball(hx, hy):
            return None  # pinned against a wall: no room at the dribbler, plain contact
        if cmd.kick is not None and (cmd.redirect or self._aligned(g)):
            return "kick"
        rvx, rvy = body.velocity
        bvx, bvy = self._ball.velocity
        closing = (rvx - bvx) * c + (rvy - bvy) * s
        if -_AWAY_SPEED < closing < self.config.capture_speed:
            return "capture"
        return None

    def _check_dribblers(self, pos: FloatArray, ang: FloatArray, rng: np.random.Generator) -> None:
        """Capture / kick a ball that rests at a dribbler without a pymunk contact (the contact
        callbacks only see balls that touch), vectorised over the robots that want the ball."""
        if self._holder is not None or self._band != 0 or self._z > 0.0:
            return
        wants = self._wants_ball & (self._no_capture_until <= self._time)
        if not wants.any():
            return
        bx, by = self._ball.position
        # A ball at a dribbler is within sqrt(reach² + half chord²) of the robot's centre; most
        # frames no robot is that close, which a scalar pass settles before the array test.
        near_any = self._dribbler_reach2
        for px, py in pos.tolist():
            if (bx - px) * (bx - px) + (by - py) * (by - py) <= near_any:
                break
        else:
            return
        dx, dy = bx - pos[:, 0], by - pos[:, 1]
        c, s = np.cos(ang), np.sin(ang)
        lx = dx * c + dy * s
        ly = np.abs(dy * c - dx * s)
        reach = self._front + self.config.ball.radius + self.config.dribbler_width
        near = wants & (lx >= self._front) & (lx <= reach) & (ly <= self._half_chord)
        if not near.any():
            return
        g = int(np.argmin(np.where(near, lx - self._front, np.inf)))
        self._substep_time = self._time
        decision = self._dribbler_decision(g)
        if decision is not None:
            self._pending = (decision, g)
            self._resolve_pending(rng)

    def _update_band(self) -> None:
        p = self.config.ball
        z = self._z
        band = 0 if z <= p.max_interceptable_height else (1 if z <= self.field.goal_height else 2)
        if band == 0 and self._band != 0:
            # A ball passes over robots only while above them (``z`` is the height of the ball's
            # lowest point, so above ``max_interceptable_height`` = the robot height): one that
            # comes down onto or beside a robot lands outside it, as off the robot's top or side.
            self._push_out_of_robots(0.0)
        if band != self._band:
            self._band = band
            self._ball_shape.filter = _BALL_FILTERS[band]

    def _push_out_of_robots(self, tolerance: float) -> None:
        """Move a free ball that overlaps a robot's shape by more than ``tolerance`` [m] to just
        outside it, and take away the velocity into the robot (bounced with the ball-robot
        restitution) as the contact would have: a ball never rests inside a robot.

        The robot's own shape gives the direction (pymunk's point query: nearest surface point
        and outward normal); a spot that is in a wall or another robot is tried again along the
        line from the robot's centre, turned in 30 degree steps."""
        if self._holder is not None or self._n == 0:
            return
        r = self.config.ball.radius
        for _ in range(3):  # a spot pushed into a second robot gets pushed again
            bx, by = self._ball.position
            hits = self._space.point_query((bx, by), r - tolerance, _ROBOT_QUERY)
            if not hits:
                return
            hit = min(hits, key=lambda info: info.distance)
            g = self._shape_robot[hit.shape]
            body = self._robots[g]
            cx, cy = body.position
            nx, ny = hit.gradient
            if hit.distance < 0.0 and math.hypot(bx - cx, by - cy) < 1e-9:
                nx, ny = -self._bv[0], -self._bv[1]  # dead centre: back the way it came
                norm = math.hypot(nx, ny)
                nx, ny = (nx / norm, ny / norm) if norm > 0.0 else (1.0, 0.0)
            gap = r + _PUSH_GAP
            spot = (hit.point[0] + nx * gap, hit.point[1] + ny * gap)
            if not self._room_for_ball(*spot):
                base = math.atan2(spot[1] - cy, spot[0] - cx)
                reach = self.config.robot_radius + gap
                for k in (1, -1, 2, -2, 3, -3, 4, -4, 5, -5, 6):
                    a = base + k * math.pi / 6.0
                    candidate = (cx + reach * math.cos(a), cy + reach * math.sin(a))
                    if self._room_for_ball(*candidate):
                        spot = candidate
                        nx, ny = math.cos(a), math.sin(a)
                        break
                else:
                    return  # boxed in: leave it to the contact solver
            self._ball.position = spot
            rvx, rvy = body.velocity
            into = (self._bv[0] - rvx) * nx + (self._bv[1] - rvy) * ny
            if into < 0.0:
                bounce = (1.0 + self.config.ball_robot_restitution) * into
                self._bv = (self._bv[0] - bounce * nx, self._bv[1] - bounce * ny)
                if self._z == 0.0 and self._vz == 0.0:
                    self._spin = self._bv
            self._ball.velocity = self._bv
            self._touched(g, (float(spot[0]), float(spot[1])))
            self._cache = None

    def _keep_ball_inside(self) -> None:
        """Safety net: a ball outside the walls (never expected) is put back and reflected."""
        bx, by = self._ball.position
        if self._inside_walls(bx, by):
            return
        walls = self.field.rect_with_boundary.with_margin(-self.config.ball.radius)
        vx, vy = self._bv
        if not walls.x_min <= bx <= walls.x_max:
            vx = -vx
        if not walls.y_min <= by <= walls.y_max:
            vy = -vy
        self._ball.position = (
            min(max(bx, walls.x_min), walls.x_max),
            min(max(by, walls.y_min), walls.y_max),
        )
        self._bv = (vx, vy)
        self._spin = self._bv
        self._ball.velocity = self._bv

    # ------------------------------------------------------------------ read-outs
    def _read(self) -> FloatArray:
        if self._cache is None:
            self._read_buf.clear()
            pymunk.batch.get_space_bodies(self._space, _READ_FIELDS, self._read_buf)
            raw = np.frombuffer(self._read_buf.float_buf(), dtype=np.float64)
            self._cache = raw.reshape(self._n_bodies, self._read_stride).copy()
        return self._cache

    def _remember(self) -> None:
        if self.config.obs_latency_frames > 0:
            self._history.append(self._snapshot())

    def _snapshot(self) -> tuple[FloatArray, ...]:
        rows = self._read()[self._robot_rows]
        return (
            self.ball_pos3,
            self.ball_vel3,
            np.array(self._spin),
            rows[:, self._col_pos : self._col_pos + 2].copy(),
            rows[:, self._col_vel : self._col_vel + 2].copy(),
            _wrap(rows[:, self._col_ang]),
            rows[:, self._col_w].copy(),
            np.array([self._time, -1.0 if self._holder is None else float(self._holder)]),
        )

    @property
    def time(self) -> float:
        """Simulation time [s]."""
        return self._time

    @property
    def frame(self) -> int:
        """Frames stepped since the last reset / set_state."""
        return self._frame

    @property
    def ball_pos3(self) -> FloatArray:
        """(3,) ball position [m]."""
        x, y = self._ball.position
        return np.array([x, y, self._z])

    @property
    def ball_vel3(self) -> FloatArray:
        """(3,) ball velocity [m/s]."""
        return np.array([self._bv[0], self._bv[1], self._vz])

    @property
    def ball_pos(self) -> FloatArray:
        """(2,) ball position on the ground plane [m]."""
        x, y = self._ball.position
        return np.array([x, y])

    def ball_arrays(self) -> tuple[FloatArray, FloatArray, float, float, FloatArray]:
        """``(pos (2,) [m], vel (2,) [m/s], z [m], vz [m/s], spin (2,) [m/s])``: the ball's
        ground-plane position, velocity, height, vertical speed and rolling-equivalent spin
        (fresh arrays, equal to ``ball_pos``, ``ball_vel``, ``ball_pos3[2]``,
        ``ball_vel3[2]``, ``ball_spin``)."""
        x, y = self._ball.position
        return (
            np.array([x, y]),
            np.array(self._bv),
            float(self._z),
            float(self._vz),
            np.array(self._spin),
        )

    def ball_xy(self) -> tuple[float, float]:
        """The ball position on the ground plane (x, y) [m] as floats (no array)."""
        x, y = self._ball.position
        return float(x), float(y)

    @property
    def ball_vel(self) -> FloatArray:
        """(2,) horizontal ball velocity [m/s]."""
        return np.array(self._bv)

    @property
    def ball_spin(self) -> FloatArray:
        """(2,) rolling-equivalent spin ω·r [m/s] (equals ``ball_vel`` for a rolling ball)."""
        return np.array(self._spin)

    def robot_pos(self, team: str) -> FloatArray:
        """(n, 2) robot centres [m]."""
        rows = self._robot_rows[self._team_slice(team)]
        return self._read()[rows, self._col_pos : self._col_pos + 2].copy()

    def robot_vel(self, team: str) -> FloatArray:
        """(n, 2) robot velocities [m/s]."""
        rows = self._robot_rows[self._team_slice(team)]
        return self._read()[rows, self._col_vel : self._col_vel + 2].copy()

    def robot_orientation(self, team: str) -> FloatArray:
        """(n,) orientations in [-pi, pi) [rad]."""
        rows = self._robot_rows[self._team_slice(team)]
        return _wrap(self._read()[rows, self._col_ang])

    def robot_angular_vel(self, team: str) -> FloatArray:
        """(n,) angular velocities [rad/s]."""
        rows = self._robot_rows[self._team_slice(team)]
        result: FloatArray = self._read()[rows, self._col_w].copy()
        return result

    def robot_positions(self) -> FloatArray:
        """(n_blue + n_yellow, 2) all robot centres [m], blue rows first (a fresh array)."""
        rows = self._read()[self._robot_rows]
        result: FloatArray = rows[:, self._col_pos : self._col_pos + 2]
        return result

    def team_arrays(
        self,
    ) -> tuple[
        tuple[FloatArray, FloatArray, FloatArray, FloatArray],
        tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    ]:
        """``(blue, yellow)``, each ``(pos (n, 2) [m], vel (n, 2) [m/s], orientation (n,)
        [rad] in [-pi, pi), angular_vel (n,) [rad/s])``: fresh arrays equal to
        :meth:`robot_pos`, :meth:`robot_vel`, :meth:`robot_orientation` and
        :meth:`robot_angular_vel`, from one read-out (the per-frame snapshot's fast path)."""
        # one gather per quantity from the flat read-out: fresh C-contiguous arrays, like the
        # per-team read-outs (compiled kernels downstream prefer them)
        flat = self._read().reshape(-1)
        pos_at, vel_at, ang_at, w_at = self._gather
        pos = flat.take(pos_at)
        vel = flat.take(vel_at)
        ang = _wrap(flat.take(ang_at))
        w = flat.take(w_at)
        nb = self.n_blue
        return (
            (pos[:nb], vel[:nb], ang[:nb], w[:nb]),
            (pos[nb:], vel[nb:], ang[nb:], w[nb:]),
        )

    def dribbler_pos(self, team: str) -> FloatArray:
        """(n, 2) centres of the robots' flat fronts [m]."""
        ang = self.robot_orientation(team)
        front = self._front[self._team_slice(team)]
        offset = np.stack([np.cos(ang), np.sin(ang)], axis=-1) * front[:, None]
        result: FloatArray = self.robot_pos(team) + offset
        return result

    def max_penetration(self) -> float:
        """Deepest overlap [m] between any robot and another robot, the ball (when it is low
        enough to touch robots) or a wall, from pymunk's exact shape queries (0 if none). For
        robustness checks; not needed for stepping."""
        deepest = 0.0
        shapes = list(self._shape_robot)
        if self._band == 0:
            shapes.append(self._ball_shape)
        for shape in shapes:
            for info in self._space.shape_query(shape):
                if info.shape is self._ball_shape and self._band != 0:
                    continue
                for point in info.contact_point_set.points:
                    deepest = max(deepest, -point.distance)
        return deepest

    def limits(self, team: str) -> RobotLimits:
        """The movement limits of ``team``."""
        return self.config.limits(team)

    @property
    def possession(self) -> tuple[TeamName, int] | None:
        """``(team, index)`` of the robot holding the ball at its dribbler, or ``None``."""
        return self._team_index(self._holder)

    @property
    def last_touch(self) -> tuple[TeamName, int] | None:
        """``(team, index)`` of the last robot that touched the ball, or ``None``."""
        return self._team_index(self._last_touch)

    @property
    def last_kick(self) -> tuple[TeamName, int] | None:
        """``(team, index)`` of the last robot that kicked, or ``None``."""
        return self._team_index(self._last_kick)

    @property
    def kick_live(self) -> bool:
        """True from a kick until the ball is captured or touched by the other team."""
        return self._kick_live

    def world_state(
        self,
        team: str,
        game_state: GameState = GameState.RUNNING,
        *,
        our_keeper: int | None = 0,
        their_keeper: int | None = 0,
        rng: np.random.Generator | None = None,
        their_markers: NDArray[np.bool_] | None = None,
    ) -> WorldState:
        """The world in ``team``'s attacking frame (blue as is, yellow point-mirrored).

        ``game_state`` is as seen by ``team``. With observation noise configured, ``rng`` is
        required; with latency, the state of ``obs_latency_frames`` frames ago is used.
        ``ball_handler`` is set to the holding robot when ``team`` has the ball;
        ``their_markers`` (m,) flags the opponents to treat as man-to-man markers (default none).
        """
        t = check_team(team)
        cfg = self.config
        noisy = cfg.obs_pos_noise > 0 or cfg.obs_vel_noise > 0 or cfg.obs_orientation_noise > 0
        marks = None if their_markers is None else tuple(bool(m) for m in their_markers)
        key = (t, game_state, our_keeper, their_keeper, self._frame, self.possession, marks)
        cached = None if noisy else self._world_cache.get(key)
        if cached is not None:
            return cached  # frozen, so the same snapshot can be handed out again
        snap = self._history[0] if cfg.obs_latency_frames > 0 else self._snapshot()
        ball3, vel3, spin, pos, vel, ang, w, when = snap
        if noisy:
            if rng is None:
                raise ValueError("world_state needs an rng when observation noise is configured")
            ball3 = ball3.copy()
            ball3[:2] += rng.normal(0.0, cfg.obs_pos_noise, 2)
            vel3 = vel3.copy()
            vel3[:2] += rng.normal(0.0, cfg.obs_vel_noise, 2)
            pos = pos + rng.normal(0.0, cfg.obs_pos_noise, pos.shape)
            vel = vel + rng.normal(0.0, cfg.obs_vel_noise, vel.shape)
            ang = _wrap(ang + rng.normal(0.0, cfg.obs_orientation_noise, ang.shape))
            walls = self.field.rect_with_boundary
            lo, hi = np.array([walls.x_min, walls.y_min]), np.array([walls.x_max, walls.y_max])
            pos = np.clip(pos, lo, hi)
            ball3[:2] = np.clip(ball3[:2], lo, hi)
        ours, theirs = self._team_slice(t), self._team_slice(other_team(t))
        sign = 1.0 if t == "blue" else -1.0
        turn = 0.0 if t == "blue" else math.pi
        holder = None if when[1] < 0 else self._team_index(int(when[1]))
        world = WorldState(
            field=self.field,
            ball_pos=sign * ball3[:2],
            ball_vel=sign * vel3[:2],
            our_pos=sign * pos[ours],
            our_vel=sign * vel[ours],
            their_pos=sign * pos[theirs],
            their_vel=sign * vel[theirs],
            our_orientation=_wrap(ang[ours] + turn),
            their_orientation=_wrap(ang[theirs] + turn),
            our_keeper=our_keeper,
            their_keeper=their_keeper,
            game_state=game_state,
            ball_z=float(ball3[2]),
            ball_vel_z=float(vel3[2]),
            time=float(when[0]),
            our_angular_vel=w[ours],
            their_angular_vel=w[theirs],
            our_limits=cfg.limits(t),
            their_limits=cfg.limits(other_team(t)),
            ball_handler=holder[1] if holder is not None and holder[0] == t else None,
            their_markers=their_markers,
            ball_spin=sign * spin / cfg.ball.radius,
        )
        if not noisy:
            self._world_cache[key] = world
        return world

    # ------------------------------------------------------------------ pickling
    # A copy continues bit-identically to the original. It carries everything a step reads:
    # the pymunk space pickled by pymunk itself (bodies with their unwrapped angles, shapes with
    # their hash ids, the cached contact arbiters with their accumulated impulses, the time
    # stamp and the previous step length, which scale the solver's warm start), the joints'
    # accumulated impulses, which pymunk leaves out (see _joint_impulses), and every Python-side
    # field (commands, capture timers, height band, latency history). Rebuilding the
    # space from a SimState instead lost the warm start, and the copy drifted apart within a
    # few frames of contact.
    #
    # One thing no copy can carry is pymunk's bounding-box tree: it grows with the motion
    # history, a restored space gets a fresh one, and the solver visits the contacts in the
    # order the tree reports them (robots pressing on each other, game_6v6: apart from the
    # second frame after the copy). So copying re-bases the original too: it swaps its own
    # space for a restored one (same bodies, contacts and impulses), and original and copies
    # then continue from identical trees. The price: an env that was copied continues at
    # rounding level differently from one that never was (same physics, other summation order).
    _TRANSIENT = ("_write_buf", "_read_buf", "_cache", "_world_cache")

    def _plain_state(self) -> dict[str, Any]:
        state = {k: v for k, v in self.__dict__.items() if k not in self._TRANSIENT}
        state["_joint_impulses"] = _joint_impulses(self._space)
        return state

    def __getstate__(self) -> dict[str, Any]:
        # the collision handlers are bound methods of self: the memo keeps them bound to self
        self.__setstate__(copy.deepcopy(self._plain_state(), {id(self): self}))
        return self._plain_state()

    def __copy__(self) -> Simulation:
        # a simulation owns its pymunk space; a shallow copy sharing it would step both
        return copy.deepcopy(self)

    def __setstate__(self, data: dict[str, Any]) -> None:
        state = dict(data)
        impulses = state.pop("_joint_impulses")
        self.__dict__.update(state)
        self._cache = None
        self._world_cache = {}
        self._index_bodies()
        _set_joint_impulses(self._space, impulses)


# The accumulated impulse of a pivot / gear joint (its solver warm start) lives in the C struct
# only: pymunk exposes its length (Constraint.impulse) but neither reads nor pickles the value.
# It is read and written as doubles at fixed offsets into the struct (Munk2D's cpPivotJoint:
# header, anchorA, anchorB, r1, r2, k, jAcc; cpGearJoint: header, phase, ratio, ratio_inv,
# iSum, bias, jAcc). _joint_layout_ok checks these offsets against the public accessors of a
# probe, so a pymunk with another layout restores no impulses instead of corrupting memory.
_PIVOT_IMPULSE = (25, 26)
_GEAR_IMPULSE = (18,)
_JOINT_LAYOUT: list[bool] = []
"""Memo of :func:`_joint_layout_ok` (empty until the first check)."""


def _impulse_slots(joint: pymunk.Constraint) -> tuple[Any, tuple[int, ...]]:
    doubles = _ffi.cast("double *", joint._constraint)
    return doubles, (_PIVOT_IMPULSE if isinstance(joint, pymunk.PivotJoint) else _GEAR_IMPULSE)


def _joint_layout_ok() -> bool:
    """Whether the struct offsets above match this pymunk: a probe pivot and gear joint, after
    a few steps, must show their anchors / phase and ratio, max force and impulse there."""
    if not _JOINT_LAYOUT:
        space = pymunk.Space()
        control = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        body = pymunk.Body(1.0, 1.0)
        pivot = pymunk.PivotJoint(control, body, (1.25, -0.5), (0.375, 2.0))
        gear = pymunk.GearJoint(control, body, 0.625, 1.5)
        for joint in (pivot, gear):
            joint.max_force, joint.max_bias = 75.0, 0.0
        space.add(control, body, pivot, gear)
        control.velocity, control.angular_velocity = (1.0, -2.0), 3.0
        for _ in range(3):
            space.step(1.0 / 480.0)
        p, p_at = _impulse_slots(pivot)
        g, g_at = _impulse_slots(gear)
        _JOINT_LAYOUT.append(
            [p[i] for i in range(13, 17)] == [1.25, -0.5, 0.375, 2.0]
            and [g[13], g[14]] == [0.625, 1.5]
            and p[6] == g[6] == 75.0
            and pivot.impulse > 0.0
            and math.sqrt(p[p_at[0]] ** 2 + p[p_at[1]] ** 2) == pivot.impulse
            and gear.impulse > 0.0
            and abs(g[g_at[0]]) == gear.impulse
        )
    return _JOINT_LAYOUT[0]


def _joint_impulses(space: pymunk.Space) -> list[tuple[float, ...]] | None:
    """The accumulated impulses of the space's joints in order (``None`` if unreadable)."""
    if not _joint_layout_ok():
        return None
    out = []
    for joint in space.constraints:
        doubles, at = _impulse_slots(joint)
        out.append(tuple(float(doubles[i]) for i in at))
    return out


def _set_joint_impulses(space: pymunk.Space, impulses: list[tuple[float, ...]] | None) -> None:
    joints = space.constraints
    if impulses is None or not _joint_layout_ok() or len(impulses) != len(joints):
        return
    for joint, values in zip(joints, impulses, strict=True):
        doubles, at = _impulse_slots(joint)
        for i, value in zip(at, values, strict=True):
            doubles[i] = value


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
    "ball_ground_motion",
    "bang_bang_angular_command",
    "bang_bang_velocity_command",
    "check_team",
    "other_team",
]
