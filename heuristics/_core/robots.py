"""Moving-robot models (spec §5): how far a robot gets in a time, how long it needs for a
distance, under a speed limit and acceleration / braking limits (all positive numbers)."""

from __future__ import annotations

import math

from heuristics._jit import njit


@njit
def accelerating_time(dist: float, v0: float, v_max: float, acc: float) -> float:
    """Time [s] a robot moving at ``v0`` [m/s] towards a point ``dist`` [m] away needs to get
    there, accelerating with ``acc`` [m/s²] up to ``v_max`` [m/s] and never braking (``v0``
    above ``v_max`` counts as ``v_max``; a negative ``v0`` is a robot moving away)."""
    v0 = min(v0, v_max)
    t_acc = (v_max - v0) / acc
    d_acc = (v0 + v_max) / 2 * t_acc
    if dist <= d_acc:
        return (math.sqrt(max(v0 * v0 + 2 * acc * dist, 0.0)) - v0) / acc
    return t_acc + (dist - d_acc) / v_max


@njit
def stop_distance(v: float, t: float, v_limit: float, a: float, brk: float) -> float:
    """Largest forward distance [m] a robot at speed ``v`` [m/s] can cover and be at rest at
    ``t`` [s] (spec §5.3: brake, or accelerate towards ``v_limit`` and brake in time)."""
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
def stopping_reach(v: float, t: float, v_limit: float, a: float, brk: float) -> tuple[float, float]:
    """(forward, backward) signed distances [m] along its velocity that a robot at speed ``v``
    [m/s] can reach and be at rest at ``t`` [s] (spec §5.3): forward keeps going and stops in
    time; backward brakes, turns and comes back. Both are the braking distance at ``t`` when
    the robot cannot stop by then."""
    t_brake = v / brk
    if t_brake > t:
        braking = (v - brk * t) * t + 0.5 * brk * t * t
        return braking, braking
    forward = stop_distance(v, t, v_limit, a, brk)
    backward = 0.5 * v * t_brake - stop_distance(0.0, max(t - t_brake, 0.0), v_limit, a, brk)
    return forward, backward
