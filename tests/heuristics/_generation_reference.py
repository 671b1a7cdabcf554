"""Numpy reference formulation of the kick-origin interception (the code before its kernels)."""

from __future__ import annotations

import numpy as np

from heuristics.ball import BallParams
from heuristics.bang_bang import _times_2d
from heuristics.filters import _shared_ball_trajectory
from heuristics.generation import _DEFAULT_GENERATION, GenerationConfig
from heuristics.geometry import BALL_RADIUS
from heuristics.world import WorldState

FloatArray = np.ndarray
IntArray = np.ndarray


def interception_reference(
    world: WorldState,
    robots: IntArray,
    config: GenerationConfig | None = None,
    *,
    ball: BallParams | None = None,
) -> tuple[int, float, FloatArray]:
    """The former numpy formulation of :func:`heuristics.generation.interception` (same
    contract and result; see its docstring)."""
    cfg = config or _DEFAULT_GENERATION
    traj = _shared_ball_trajectory(world, ball)
    t_rest = float(np.asarray(traj.time_at_rest))
    horizon = min(cfg.max_interception_time, t_rest)
    times = np.arange(0.0, horizon, cfg.interception_time_step)
    times = np.append(times, horizon)
    pos = np.asarray(traj.pos_at(times))[:, :2]  # (m, 2)
    low = np.asarray(traj.is_interceptable_at(times))
    lim = world.our_limits
    r_pos = world.our_pos[robots]  # (c, 2)
    side = r_pos[:, None, :] - pos[None, :, :]  # (c, m, 2)
    norm = np.hypot(side[..., 0], side[..., 1])
    reach = lim.center_to_dribbler + BALL_RADIUS
    spot = pos[None] + side / np.where(norm > 1e-9, norm, 1.0)[..., None] * reach
    c, m = side.shape[:2]
    # the world's own finite arrays: the checked entry (bang_bang_2d_time) is not needed
    t_robot = _times_2d(
        np.repeat(r_pos, m, axis=0),
        spot.reshape(-1, 2),
        np.repeat(world.our_vel[robots], m, axis=0),
        np.full(c * m, lim.v_max),
        np.full(c * m, lim.acc_max),
    ).reshape(c, m)
    # already touching the ball counts as reached
    t_robot = np.where(norm <= reach, 0.0, t_robot)
    slack = times[None, :] - t_robot  # >= 0: the robot is there in time
    feasible = (slack >= 0) & low[None, :]
    if not feasible.any():
        last = int(np.argmin(t_robot[:, -1]))
        return int(robots[last]), float(max(t_robot[last, -1], times[-1])), pos[-1].copy()
    first = np.where(feasible.any(axis=1), np.argmax(feasible, axis=1), m)
    t_hit = np.full(c, np.inf)
    for_robot = np.flatnonzero(first < m)
    j = first[for_robot]
    t_hit[for_robot] = times[j]
    prev = for_robot[j > 0]
    jp = first[prev]
    s0, s1 = slack[prev, jp - 1], slack[prev, jp]
    # interpolate the zero crossing of the slack (s0 < 0 <= s1) between the two samples
    frac = np.where(s1 - s0 > 0, -s0 / np.where(s1 - s0 > 0, s1 - s0, 1.0), 1.0)
    ok_prev = low[jp - 1]
    t_hit[prev] = np.where(
        ok_prev, times[jp - 1] + np.clip(frac, 0.0, 1.0) * (times[jp] - times[jp - 1]), times[jp]
    )
    best = int(np.argmin(t_hit))
    t_best = float(t_hit[best])
    point = np.asarray(traj.pos_at(t_best))[:2].astype(np.float64)
    return int(robots[best]), t_best, point
