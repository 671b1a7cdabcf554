"""Compiled kernel of :mod:`heuristics.moving_robot`: the stopping robots' horizon circles.

The pass-target generation asks for the circles of every receiver once per frame; as numpy
that was ~60 small array calls. The loop here repeats ``MovingRobots.offsets``,
``StoppingRobot.forward_backward`` and ``MovingRobots.horizon`` operation for operation (IEEE,
no fast-math), so the values are the same bit for bit (the tests compare).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._jit import njit

FloatArray = NDArray[np.float64]


@njit
def _stop_distance(v: float, t: float, v_limit: float, a: float, brk: float) -> float:
    """Largest forward distance [m] from speed ``v`` ending at rest at ``t`` (spec §5.3;
    ``moving_robot._stop_distance``)."""
    t_brake = v / brk
    if t_brake > t:
        dv = brk * t
        result: float = (v - dv) * t + 0.5 * dv * t
        return result
    t_rem = max(t - t_brake, 0.0)
    t_acc = max(v_limit - v, 0.0) / a
    t_ab = min(t_rem, 2 * t_acc)
    t_const = t_rem - t_ab
    v_peak = v + 0.5 * t_ab * a
    return 0.5 * v * t_brake + (v * t_ab + (v_peak - v) * t_ab * 0.5) + v_peak * t_const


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
        # StoppingRobot.forward_backward
        t_brake = speed / bl
        if t_brake > t_model:
            braking = (speed - bl * t_model) * t_model + 0.5 * bl * t_model * t_model
            forward = d_react + braking
            backward = d_react + braking
        else:
            forward = d_react + _stop_distance(speed, t_model, vl, al, bl)
            back = 0.5 * speed * t_brake - _stop_distance(
                0.0, max(t_model - t_brake, 0.0), vl, al, bl
            )
            backward = d_react + back
        # MovingRobots.horizon
        r_dyn = 0.5 * abs(forward - backward)
        center[i, 0] = pos[i, 0] + dx * (backward + r_dyn)
        center[i, 1] = pos[i, 1] + dy * (backward + r_dyn)
        out[i] = r_dyn + radius
    return center, out
