"""The dribbler and kicker: capture, hold, release, kick and redirect (a state machine over
the ball holder, the pending contact decision and the capture timers), and the ball's height
band against robots and goals.

A mixin of :class:`~ssl_env.physics.Simulation` over the shared state of
:class:`~ssl_env.sim_types.SimulationFields`; the model is in :mod:`ssl_env.physics`'s docstring.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pymunk
import pymunk.space

from heuristics.passes import KickType
from ssl_env.sim_types import (
    _AWAY_SPEED,
    _BALL_FILTERS,
    _DROP_NO_CAPTURE,
    _GOAL_QUERY,
    _KICK_GAP,
    _KICK_NO_CAPTURE,
    _PUSH_GAP,
    _ROBOT_QUERY,
    Event,
    FloatArray,
    RobotCommand,
    SimulationFields,
    TeamName,
    wrap_angle_scalar,
)

_cp: Any = pymunk.space.lib  # type: ignore[attr-defined]
"""Chipmunk's C functions (what pymunk's body properties call)."""


class BallHandling(SimulationFields):
    """Dribbler, kicker and ball height band of the simulation (module docstring)."""

    def _team_index(self, g: int | None) -> tuple[TeamName, int] | None:
        return None if g is None else (self._teams[g], self._local[g])

    def _set(self, g: int, command: RobotCommand) -> None:
        self._commands[g] = command
        self._wants_ball[g] = command.dribble or command.kick is not None
        self._armed[g] = command.kick is not None
        self._target[g] = command.target_pos
        self._target_ori[g] = command.target_orientation
        cap = self._v_max[g]
        self._v_cap[g] = cap if command.max_speed is None else min(cap, command.max_speed)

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
        # (every substep while the ball is held: _dribbler_point inlined, the offset cached,
        # chipmunk's getters and setters called directly: the values of pymunk's properties)
        body = self._robots[g]._body
        p = _cp.cpBodyGetPosition(body)
        a = _cp.cpBodyGetAngle(body)
        c, s = math.cos(a), math.sin(a)
        off = self._hold_offset[g]
        bx, by = p.x + c * off, p.y + s * off
        # other robots are checked once a frame: a held ball pushes them away like the robot
        if not self._room_for_ball(bx, by, robots=self._substep_time == self._time):
            return False
        rv = _cp.cpBodyGetVelocity(body)
        w = _cp.cpBodyGetAngularVelocity(body)
        v = (rv.x - w * off * s, rv.y + w * off * c)
        ball = self._ball._body
        _cp.cpBodySetPosition(ball, (bx, by))
        _cp.cpBodySetVelocity(ball, v)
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
        err = wrap_angle_scalar(self._robots[g].angle - float(self._target_ori[g]))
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
            direction=wrap_angle_scalar(direction),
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
        self._cache = None


__all__ = ["BallHandling"]
