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
* Solver work (``PhysicsConfig.adaptive_solver``, default on; issue 12): at the start of each
  frame one compiled pass (:func:`ssl_env._kernels.contact_free`) bounds how far every two
  bodies can close during the frame (relative velocity plus the largest velocity change; a
  ball that may be kicked at full kick speed). A robot that can touch nothing leaves the
  solver for the frame: its joints are taken out of the space and its frame is computed as
  the joints alone make it (:func:`ssl_env._kernels.advance_free_robots`, pymunk's step order;
  equal to rounding), the joints rejoin with their warm start when it nears something. A frame
  in which nothing can touch anything runs one solver iteration instead of 40 (only
  independent joints left, which one settles); a kick fired in it switches back at once.
  Such a frame without a held ball skips the per-step contact bookkeeping (same bits).
  ``adaptive_solver=False`` keeps every joint in a 40-iteration solve every frame (the
  reference of ``tests/ssl_env/test_physics_adaptive.py``).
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
  compiled call, :func:`ssl_env._kernels.control_into`). The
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

Code layout: :class:`Simulation` (set-up, state, commands, the frame loop, read-outs) builds on
its parts, each a module: :mod:`ssl_env.sim_types` (config, commands, events, state, collision
set-up), :mod:`ssl_env.sim_space` (the pymunk space), :mod:`ssl_env.ball_motion` (ground and
air motion, step refinement), :mod:`ssl_env.sim_solver` (free robots, solver iterations),
:mod:`ssl_env.dribbler` (capture / hold / kick state machine),
:mod:`ssl_env.vision` (observed snapshots, noise, team frames), :mod:`ssl_env.sim_pickle`. Every
public name stays importable from ``ssl_env.physics``.

Events (:class:`Event`) of kind ``"kick"``, ``"capture"``, ``"pass_received"``,
``"interception"``, ``"touch"`` come from here; ``"out"``, ``"goal"``, ``"foul"`` from
:mod:`ssl_env.rules`.
"""

from __future__ import annotations

import copy
import math
from collections import deque
from collections.abc import Sequence
from typing import Any

import numpy as np
import pymunk
import pymunk.batch
from numpy.typing import ArrayLike, NDArray

from heuristics.geometry import BALL_RADIUS, Field
from heuristics.world import GameState, RobotLimits, WorldState
from ssl_env._kernels import control_into
from ssl_env.ball_motion import ball_ground_motion
from ssl_env.sim_pickle import (
    joint_impulses,
    set_joint_impulses,
)
from ssl_env.sim_solver import SolverWork
from ssl_env.sim_space import build_space
from ssl_env.sim_types import (
    _CT_BALL,
    _CT_ROBOT,
    _HOLD_GAP,
    _MAX_BALL_OVERLAP,
    _QUIET_ITERATIONS,
    _READ_FIELDS,
    _WRITE_FIELDS,
    SOLVER_ITERATIONS,
    TEAMS,
    Event,
    FloatArray,
    KickCommand,
    PhysicsConfig,
    RobotCommand,
    SimState,
    TeamName,
    check_team,
    other_team,
    wrap_angle,
)
from ssl_env.vision import noisy_snapshot, observed_world


def _as_array(value: ArrayLike, shape: tuple[int, ...], name: str) -> FloatArray:
    arr = np.array(value, dtype=np.float64)
    if arr.size == 0 and shape[0] == 0:
        arr = arr.reshape(shape)
    if arr.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite values")
    return arr


class Simulation(SolverWork):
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

    _fast_quiet = True
    """Step quiet frames (nothing can touch anything, no held ball) through
    :meth:`_quiet_frame`; False: through the general substep loop (the same bits; tests)."""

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
        self._joint_acc = float(np.max(self._brk, initial=1.0)) * cfg.robot_max_force_factor
        """The most a joint can accelerate a robot [m/s²] (its force limit / mass)."""
        self._alpha_max = float(np.max(self._alpha, initial=1.0)) * cfg.robot_max_force_factor
        """The most a joint can turn-accelerate a robot [rad/s²]."""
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
            blue_orientation=wrap_angle(bo),
            blue_angular_vel=np.zeros(self.n_blue),
            yellow_pos=yellow,
            yellow_vel=np.zeros((self.n_yellow, 2)),
            yellow_orientation=wrap_angle(yo),
            yellow_angular_vel=np.zeros(self.n_yellow),
        )
        self.set_state(state)

    def _build_space(self) -> None:
        built = build_space(
            self.field,
            self.config,
            self._front,
            float(np.max(self._brk, initial=1.0)),
            float(np.max(self._alpha, initial=1.0)),
        )
        built.space.on_collision(
            _CT_BALL, _CT_ROBOT, begin=self._on_begin, pre_solve=self._on_pre_solve
        )
        self._space, self._ball, self._ball_shape = built.space, built.ball, built.ball_shape
        self._robots, self._controls = built.robots, built.controls
        self._shape_robot = built.shape_robot
        self._joints = built.joints
        pivot, gear = built.joints[0] if built.joints else (None, None)
        self._joint_limits = (
            (0.0, 0.0, 0.0, 0.0)
            if pivot is None or gear is None
            else (
                float(built.robots[0].mass),
                float(built.robots[0].moment),
                float(pivot.max_force),
                float(gear.max_force),
            )
        )
        """Robot mass [kg], moment of inertia [kg m²], joint force [N] and torque [N m]."""
        self._iterations = SOLVER_ITERATIONS
        self._detached = np.zeros(self._n, dtype=bool)
        self._n_detached = 0
        self._last_step = 0.0
        """The space's last step [s] (0: none yet; pymunk scales its warm start by the ratio)."""
        """Robots whose joints are out of the space this frame (:meth:`_detach_free_robots`)."""
        self._free_impulses = np.zeros((self._n, 3))
        """Their joints' accumulated impulses (pivot x, y, gear) as the space would have them."""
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
        self._state_buf = pymunk.batch.Buffer()
        self._free = np.zeros(len(self._robots), dtype=bool)
        self._segments = np.array(
            [
                (*shape.a, *shape.b, shape.radius)
                for shape in space.static_body.shapes
                if isinstance(shape, pymunk.Segment)
            ],
            dtype=np.float64,
        ).reshape(-1, 5)
        """The static walls (k, 5): end points x0, y0, x1, y1 and radius [m] (the quiet-frame
        test's wall distances)."""

    def get_state(self) -> SimState:
        """Snapshot of the complete state (copies)."""
        rows = self._read()[self._robot_rows]
        pos = rows[:, self._col_pos : self._col_pos + 2].copy()
        vel = rows[:, self._col_vel : self._col_vel + 2].copy()
        ang = wrap_angle(rows[:, self._col_ang].copy())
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
            self._armed = np.zeros(n, dtype=bool)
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

    def _team_slice(self, team: str) -> slice:
        return slice(0, self.n_blue) if check_team(team) == "blue" else slice(self.n_blue, None)

    # ------------------------------------------------------------------ control
    def set_command(self, team: str, index: int, command: RobotCommand) -> None:
        """Command robot ``index`` of ``team`` (field frame); kept until replaced."""
        g = self._index(team, index)
        if not isinstance(command, RobotCommand):
            raise ValueError(f"command must be a RobotCommand, got {type(command).__name__}")
        self._set(g, command)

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
            # the bang-bang law for every control body, compiled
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
            self._choose_iterations(data)
        h = cfg.substep_dt
        steps: list[float] = []
        robot_pos = pos if self._n else None
        quiet = (
            self._n_detached == self._n > 0
            and self._iterations == _QUIET_ITERATIONS
            and self._holder is None
            and self._fast_quiet
        )
        if quiet:
            # nothing can touch anything: the steps without the per-step contact bookkeeping
            untouchable, steps = self._quiet_frame(pos, rng)
        elif untouchable := self._ball_untouchable(robot_pos):
            self._free_ball_frame(h)
            steps = [h] * cfg.substeps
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
                    self._set_iterations(SOLVER_ITERATIONS)
                    kicks = self._kicks
                self._substep(h, rng)
                steps.append(h)
                elapsed += h
                if self._kicks != kicks:
                    factor, h = self._refine_after_kick(robot_pos, factor, h, elapsed)
                    self._set_iterations(SOLVER_ITERATIONS)
        end = None
        if self._n_detached:
            self._cache = None
            end = self._read()
            if not self._finish_free_robots(data, end, steps):
                end = None
        self._last_step = steps[-1]
        self._frame += 1
        self._time = self._time + cfg.frame_dt
        self._cache = end  # (what the space now holds, when exact)
        self._world_cache = {}
        self._keep_ball_inside()
        if self._band == 0 and not untouchable and not quiet:
            # safety net: the contact solver may leave a squeezed ball deeper than the 1 cm
            # overlap budget (e.g. between two robots); never at rest inside a robot
            self._push_out_of_robots(_MAX_BALL_OVERLAP)
        self._remember()
        return self._events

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
            wrap_angle(rows[:, self._col_ang]),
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
        return wrap_angle(self._read()[rows, self._col_ang])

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
        ang = wrap_angle(flat.take(ang_at))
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
        if noisy:
            if rng is None:
                raise ValueError("world_state needs an rng when observation noise is configured")
            snap = noisy_snapshot(snap, cfg, self.field, rng)
        holder = None if snap[-1][1] < 0 else self._team_index(int(snap[-1][1]))
        world = observed_world(
            snap,
            t,
            self.n_blue,
            self.field,
            cfg,
            game_state,
            our_keeper,
            their_keeper,
            holder,
            their_markers,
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
    _TRANSIENT = ("_write_buf", "_read_buf", "_state_buf", "_cache", "_world_cache")

    def _plain_state(self) -> dict[str, Any]:
        state = {k: v for k, v in self.__dict__.items() if k not in self._TRANSIENT}
        state["_joint_impulses"] = joint_impulses(self._space)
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
        set_joint_impulses(self._space, impulses)
        self._space.iterations = self._iterations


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
    "check_team",
    "other_team",
]
