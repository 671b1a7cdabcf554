"""Ball dynamics of the simulation: the exact flat two-phase motion on the ground
(:func:`ball_ground_motion`), ballistic flight with damped hops, and how finely a frame is
stepped (free-ball frames in one go, finer steps when a contact is near or after a kick).

:class:`BallDynamics` is a mixin of :class:`~ssl_env.physics.Simulation`.
"""

from __future__ import annotations

import math

import numpy as np

from heuristics.ball import BallParams
from ssl_env._kernels import min_dist2
from ssl_env.dribbler import BallHandling
from ssl_env.sim_types import (
    _CONTACT_STEP,
    _ROBOT_SPEED_BOUND,
    FloatArray,
    _cp_get_velocity,
    _cp_set_velocity,
    _cp_space_step,
)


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


class BallDynamics(BallHandling):
    """The ball's motion per frame and substep (module docstring)."""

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
        return bool(min_dist2(robot_pos, bx, by) > reach * reach)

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
        return factor if min_dist2(robot_pos, bx, by) < reach * reach else 1

    def _free_ball_frame(self, h: float) -> None:
        """A frame in which nothing can touch the ball: its exact flat-model motion over the
        whole frame, the substeps stepped without per-substep Python work."""
        dt = self.config.frame_dt
        dx, dy, vx, vy, wx, wy = ball_ground_motion(self._bv, self._spin, dt, self.config.ball)
        body = self._ball._body
        _cp_set_velocity(body, (dx / dt, dy / dt))
        self._substep_time = self._time
        step, space = _cp_space_step, self._space._space
        for _ in range(self.config.substeps):
            step(space, h)
        self._bv = (vx, vy)
        self._spin = (wx, wy)
        _cp_set_velocity(body, self._bv)

    def _quiet_frame(
        self, robot_pos: FloatArray, rng: np.random.Generator
    ) -> tuple[bool, list[float]]:
        """The pymunk steps of a frame in which nothing can touch anything and no robot holds
        the ball (the adaptive solver's quiet frame with every robot out of the solver).

        The same steps and ball motion as :meth:`_free_ball_frame` / :meth:`_substep` with
        :meth:`_holder_substep`, bit for bit, without what only a contact, capture or kick
        needs between the steps (no holder to place the ball at, no contact that changes the
        ball's velocity to look for: the frame's check rules both out). Returns
        ``(untouchable, steps)``: whether the ball was untouchable (one motion over the frame)
        and the pymunk steps [s] made.
        """
        cfg = self.config
        h = cfg.substep_dt
        if self._ball_untouchable(robot_pos):
            self._free_ball_frame(h)
            return True, [h] * cfg.substeps
        factor = self._contact_refinement(robot_pos)
        h = cfg.substep_dt / factor
        step, space, set_velocity = _cp_space_step, self._space._space, _cp_set_velocity
        body = self._ball._body
        params = cfg.ball
        frame_dt, t0 = cfg.frame_dt, self._time
        steps: list[float] = []
        elapsed = 0.0
        while elapsed < frame_dt - 0.5 * h:
            self._substep_time = t0 + elapsed
            if self._z > 0.0 or self._vz > 0.0:
                dx, dy = self._air_motion(h)
            else:
                dx, dy, vx, vy, wx, wy = ball_ground_motion(self._bv, self._spin, h, params)
                self._bv = (vx, vy)
                self._spin = (wx, wy)
            set_velocity(body, (dx / h, dy / h))
            step(space, h)
            steps.append(h)
            elapsed += h
            if self._pending is not None:  # never expected in a quiet frame; as _substep
                self._resolve_pending(rng)
            elif self._band or self._z > 0.0:
                self._update_band()
        return False, steps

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
        body = ball._body
        _cp_set_velocity(body, (ax, ay))
        _cp_space_step(self._space._space, h)
        if self._pending is not None:
            self._resolve_pending(rng)
            return
        after = _cp_get_velocity(body)
        vx_after, vy_after = after.x, after.y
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


__all__ = ["BallDynamics", "ball_ground_motion"]
