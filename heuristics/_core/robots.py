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


@njit
def towards(
    v0: float, v_max: float, s3: float, a: float
) -> tuple[float, float, float, float, float, float]:
    """The 1-D bang-bang trajectory (spec §4.1) of a robot at 0 moving at ``v0 >= 0`` [m/s]
    towards ``s3`` [m] (the accelerating robot's ±20 m, spec §5.2) under ``v_max`` [m/s] and
    ``a`` [m/s²]: trapezoidal, cruising at ±v_max, or triangular when the target is too close
    for v_max (the peak speed ``sqrt(a·|s3| + v0²/2)`` takes its place). Returns (t1 [s], a1/2
    [m/s²], t1 + t2 [s], a3/2 [m/s²], t3 [s], |v1| [m/s]): the first part's end and half
    acceleration, the cruise's end, the braking part's half acceleration and duration, the
    cruise speed (evaluated by :func:`reach_towards`)."""
    peak = math.sqrt(a * abs(s3) + 0.5 * v0 * v0)
    sign = 1.0 if s3 > 0 else (-1.0 if s3 < 0 else 0.0)
    v1 = sign * min(v_max, max(peak, v0 if s3 > 0 else 0.0))
    a1 = -a if v0 > v1 else a
    a3 = -a if v1 > 0 else a
    t1 = (v1 - v0) / a1
    t3 = -v1 / a3
    s1 = 0.5 * (v0 + v1) * t1
    s2 = s3 - 0.5 * v1 * t3
    t2 = (s2 - s1) / v1
    t2 = 0.0 if t2 < 0.0 else t2
    return t1, 0.5 * a1, t1 + t2, 0.5 * a3, t3, abs(v1)


@njit
def reach_towards(
    tm: float, v0: float, t1: float, h1: float, v: float, t12: float, h3: float, t3: float
) -> float:
    """Signed distance [m] covered after ``tm >= 0`` [s] on a trajectory of :func:`towards`:
    ``v`` is the signed cruise speed (``+|v1|`` towards +20 m, ``-|v1|`` towards −20 m), the
    other arguments its part table. The braking part only adds where ``tm`` passes the cruise
    end."""
    tau = min(tm, t1)
    after = tm - t1
    d = tau * (v0 + h1 * tau) + v * (0.0 if after < 0.0 else after)
    if tm > t12:
        over = tm - t12
        tau3 = min(over, t3)
        d = d + (h3 * tau3 * tau3 - v * (over - tau3))
    return d
