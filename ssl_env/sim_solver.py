"""The solver work of a simulation frame (issue 12): which robots leave the pymunk solver for
the frame and how many solver iterations the rest needs (``PhysicsConfig.adaptive_solver``; the
model is in :mod:`ssl_env.physics`'s docstring).

:class:`SolverWork` is a mixin of :class:`~ssl_env.physics.Simulation`.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk
import pymunk.batch
from numpy.typing import NDArray

from ssl_env._kernels import advance_free_robots, contact_free
from ssl_env.ball_motion import BallDynamics
from ssl_env.sim_pickle import joint_impulses_of, set_joint_impulses_of
from ssl_env.sim_types import (
    _QUIET_ITERATIONS,
    _QUIET_MARGIN,
    _READ_FIELDS,
    SOLVER_ITERATIONS,
    FloatArray,
)

_NEGATIVE_ZERO_BITS = np.float64(-0.0).view(np.int64)
"""The bit pattern of ``-0.0`` as an int64."""


class SolverWork(BallDynamics):
    """Free robots and solver iterations per frame (module docstring)."""

    _joints: list[tuple[pymunk.PivotJoint, pymunk.GearJoint]]
    _joint_acc: float
    _alpha_max: float
    _joint_limits: tuple[float, float, float, float]
    _segments: FloatArray
    _free: NDArray[np.bool_]
    _detached: NDArray[np.bool_]
    _n_detached: int
    _free_impulses: FloatArray
    _last_step: float
    _state_buf: pymunk.batch.Buffer
    _robot_rows: NDArray[np.intp]
    _control_rows: NDArray[np.intp]
    _col_pos: int
    _col_vel: int
    _col_ang: int
    _col_w: int
    _write: FloatArray
    _w_col_vel: int
    _w_col_w: int

    def _choose_iterations(self, data: FloatArray) -> None:
        """The solver work of the frame from ``data``, its start read-out (robots present).

        Robots that can touch nothing during the frame (:func:`contact_free`; a kick that
        may fire counted as a ball at full kick speed) leave the solver: their joints are taken
        out of the space and their frame is computed as the joints alone would make it
        (:meth:`_finish_free_robots`). A frame in which nothing can touch anything at all
        (``PhysicsConfig.adaptive_solver``; a pending capture or kick never is) runs one
        solver iteration instead of all: only independent joints are left, which one settles.
        A kick fired during it switches back to all iterations before its ball moves.
        """
        cfg = self.config
        if not cfg.adaptive_solver:
            return
        dt = cfg.frame_dt
        g = self._holder
        bvx, bvy = self._bv
        keeps = False
        if g is not None:
            cmd = self._commands[g]
            keeps = cmd.dribble and cmd.kick is None  # no contact with its ball all frame
            # a held ball moves with its holder's velocity and turn
            w, off = self._robots[g].angular_velocity, self._hold_offset[g]
            dv = self._joint_acc + (self._alpha_max * off + w * w * off)
        elif self._z > 0.0 or self._vz > 0.0:
            dv = math.hypot(bvx, bvy) / dt  # a hop's damping: at most all of it
        else:
            dv = -cfg.ball.acc_slide
        bx, by = self._ball.position
        flags = contact_free(
            data,
            self._robot_rows,
            self._col_pos,
            self._col_vel,
            bx,
            by,
            bvx,
            bvy,
            dv * dt,
            cfg.max_kick_speed,
            self._armed,
            -1 if g is None else g,
            keeps,
            self._segments,
            cfg.robot_radius,
            cfg.ball.radius,
            dt,
            self._joint_acc,
            _QUIET_MARGIN,
            self._free,
            self._detached,
        )
        quiet = flags & 1 and self._pending is None
        self._set_iterations(_QUIET_ITERATIONS if quiet else SOLVER_ITERATIONS)
        if flags & 2:
            self._detach_free_robots(self._free)

    def _detach_free_robots(self, free: NDArray[np.bool_]) -> None:
        """Take the joints of the robots ``free`` (n,) out of the space, put the others' back
        (with the accumulated impulses they would have, their solver warm start)."""
        changed = np.flatnonzero(free != self._detached)
        space = self._space
        for g in changed.tolist():
            pivot, gear = self._joints[g]
            if free[g]:
                self._free_impulses[g] = joint_impulses_of(pivot, gear)
                space.remove(pivot, gear)
            else:
                set_joint_impulses_of(pivot, gear, self._free_impulses[g])
                space.add(pivot, gear)
        self._detached = free.copy()
        self._n_detached = int(np.count_nonzero(free))

    def _finish_free_robots(self, start: FloatArray, end: FloatArray, steps: list[float]) -> bool:
        """Give the detached robots their end-of-frame state (from ``start``, the frame's
        read-out, over the pymunk ``steps`` [s] the frame made; :func:`advance_free_robots`),
        written into ``end``, the read-out after the steps, and back into the space.

        Returns whether reading the space back now gives ``end``'s bits (so ``end`` can serve
        as the read-out): pymunk stores velocities and angles as given and a position ``p`` as
        ``R 0 + p`` (the rotated centre of gravity, at the origin, plus ``p``), which changes
        nothing but a ``-0.0`` (to ``+0.0`` unless ``R 0`` is ``-0.0`` too)."""
        mass, moment, max_force, max_torque = self._joint_limits
        advance_free_robots(
            start,
            end,
            self._robot_rows,
            self._control_rows,
            self._detached,
            self._col_pos,
            self._col_vel,
            self._col_ang,
            self._col_w,
            self._write,
            self._w_col_vel,
            self._w_col_w,
            np.array(steps),
            self._last_step,
            mass,
            moment,
            max_force,
            max_torque,
            self._free_impulses,
        )
        self._state_buf.set_float_buf(end.reshape(-1))
        pymunk.batch.set_space_bodies(self._space, _READ_FIELDS, self._state_buf)
        c = self._col_pos
        return not bool(np.any(end[:, c : c + 2].view(np.int64) == _NEGATIVE_ZERO_BITS))

    def _set_iterations(self, iterations: int) -> None:
        if iterations != self._iterations:
            self._space.iterations = iterations
            self._iterations = iterations


__all__ = ["SolverWork"]
