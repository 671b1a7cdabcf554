"""Compiled kernel of :mod:`heuristics.moving_robot`: the stopping robots' horizon circles.

The pass-target generation asks for the circles of every receiver once per frame; as numpy
that was ~60 small array calls. :func:`stopping_horizon` is ``MovingRobots.horizon`` of
stopping robots in one loop, :func:`stopping_reach_many` the (forward, backward) reach behind
``StoppingRobot.forward_backward``; both evaluate :func:`heuristics._core.robots.stopping_reach`.
"""

from __future__ import annotations

import math

import numpy as np

from heuristics._core import robots
from heuristics._jit import njit
from heuristics._types import FloatArray


@njit
def stopping_horizon(
    pos: FloatArray, vel: FloatArray, t: FloatArray, limits: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Horizon circles of stopping robots: ``pos``, ``vel`` (k, 2) [m, m/s] at horizons
    ``t`` (k,) [s]; ``limits``: v_limit [m/s], a_limit, brk_limit [m/s²], radius [m],
    reaction time [s]. Returns centres (k, 2) [m] and radii (k,) [m]."""
    vl, al, bl, radius, reaction = limits[0], limits[1], limits[2], limits[3], limits[4]
    k = pos.shape[0]
    center = np.empty((k, 2))
    out = np.empty(k)
    for i in range(k):
        vx, vy = vel[i, 0], vel[i, 1]
        speed = math.sqrt(vx * vx + vy * vy)
        if speed > 0.0:
            dx, dy = vx / speed, vy / speed
        else:
            dx, dy = 0.0 / 1.0, 0.0 / 1.0
        # MovingRobots.offsets with additional_reaction_time = 0
        th = max(t[i], 0.0)
        t_react = min(reaction + 0.0, th)
        t_model = max(th - t_react, 0.0)
        d_react = speed * t_react
        forward, backward = robots.stopping_reach(speed, t_model, vl, al, bl)
        forward += d_react
        backward += d_react
        # MovingRobots.horizon
        r_dyn = 0.5 * abs(forward - backward)
        center[i, 0] = pos[i, 0] + dx * (backward + r_dyn)
        center[i, 1] = pos[i, 1] + dy * (backward + r_dyn)
        out[i] = r_dyn + radius
    return center, out


@njit
def stopping_reach_many(
    v: FloatArray,
    t: FloatArray,
    v_limit: FloatArray,
    a: FloatArray,
    brk: FloatArray,
    forward: FloatArray,
    backward: FloatArray,
) -> None:
    """:func:`heuristics._core.robots.stopping_reach` per element of the (n,) arrays."""
    for i in range(v.shape[0]):
        forward[i], backward[i] = robots.stopping_reach(v[i], t[i], v_limit[i], a[i], brk[i])


@njit
def accelerating_reach_many(
    v: FloatArray,
    t: FloatArray,
    v_max: FloatArray,
    acc: FloatArray,
    large: float,
    margin: float,
    forward: FloatArray,
    backward: FloatArray,
) -> None:
    """(forward, backward) signed distances [m] of accelerating robots (spec §5.2) at speed
    ``v`` [m/s] after ``t >= 0`` [s], per element of the (n,) arrays: adaptVel (speeds in
    ``(v_max, v_max + margin)`` count as ``v_max``), then the bang-bang trajectories towards
    ``±large`` [m] (:func:`heuristics._core.robots.towards`, evaluated by
    :func:`heuristics._core.robots.reach_towards`, as the interception rater's robot table)."""
    for i in range(v.shape[0]):
        vm = v_max[i]
        speed = v[i]
        v0 = vm if (speed > vm and speed < vm + margin) else speed
        tm = max(t[i], 0.0)
        t1, h1, t12, h3, t3, vf = robots.towards(v0, vm, large, acc[i])
        forward[i] = robots.reach_towards(tm, v0, t1, h1, vf, t12, h3, t3)
        t1, h1, t12, h3, t3, vb = robots.towards(v0, vm, -large, acc[i])
        backward[i] = robots.reach_towards(tm, v0, t1, h1, -vb, t12, h3, t3)
