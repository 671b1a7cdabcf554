"""Flat ball model (spec §3.1, paper §1.2): the ball slides, decelerating with ``acc_slide``,
until its spin matches its speed, then rolls with ``acc_roll`` until it stops.

A kick from zero spin switches from sliding to rolling at speed ``v0 / (1 + I)`` (``I`` the
inertia distribution), after ``t_switch = v0 · I / ((1 + I) · -acc_slide)``. ``flat`` parameter
vectors are ``(acc_slide, acc_roll, inertia_distribution)``, accelerations negative [m/s²].
"""

from __future__ import annotations

import math

from heuristics._jit import njit
from heuristics._types import FloatArray


@njit
def switch(v0: float, a_s: float, inertia: float) -> tuple[float, float, float]:
    """Slide-to-roll switch of a kick at ``v0`` [m/s] from zero spin: (time [s], speed [m/s],
    distance [m])."""
    t_sw = v0 * inertia / ((1.0 + inertia) * -a_s)
    v_sw = v0 / (1.0 + inertia)
    return t_sw, v_sw, 0.5 * (v0 + v_sw) * t_sw


@njit
def along(v: float, a: float, tau: float) -> float:
    """Distance [m] covered in ``tau`` [s] from speed ``v`` under constant acceleration ``a``."""
    return v * tau + 0.5 * a * tau * tau


@njit
def segment_time(x: float, v: float, a: float) -> float:
    """Time [s] to cover ``x >= 0`` [m] from speed ``v`` under acceleration ``a``; the stable
    form ``2x / (v + sqrt(v² + 2ax))`` (0 where the ball never gets there)."""
    disc = v * v + 2.0 * a * x
    denom = v + math.sqrt(disc if disc > 0.0 else 0.0)
    return 2.0 * x / denom if denom > 0.0 else 0.0


@njit
def travel(d: float, v0: float, flat: FloatArray) -> tuple[float, float]:
    """Time [s] and speed [m/s] of a ball kicked at ``v0`` when it has rolled ``d`` [m];
    ``(inf, 0)`` beyond its rest distance, ``(0, v0)`` for ``d <= 0``."""
    a_s = flat[0]
    a_r = flat[1]
    t_switch, v_switch, d_switch = switch(v0, a_s, flat[2])
    d_rest = d_switch + v_switch * v_switch / (-2.0 * a_r)
    if d <= 0:
        return 0.0, v0
    if d < d_switch:
        q_s = math.sqrt(max(v0 * v0 + 2.0 * a_s * d, 0.0))
        return (q_s - v0) / a_s, q_s
    if d <= d_rest:
        rem = d - d_switch
        q_r = math.sqrt(max(v_switch * v_switch + 2.0 * a_r * rem, 0.0))
        return t_switch + (q_r - v_switch) / a_r, q_r
    return math.inf, 0.0


@njit
def speed_for_distance(d: float, ve: float, flat: FloatArray) -> float:
    """Kick speed [m/s] that arrives at ``d`` [m] with speed ``ve`` [m/s] (spec §6.5)."""
    a_s = flat[0]
    a_r = flat[1]
    k_s = 1.0 / (1.0 + flat[2])
    v0 = math.sqrt(ve * ve - 2.0 * a_s * d)
    if k_s * v0 > ve:
        return math.sqrt(
            (a_s * ve * ve - 2.0 * a_r * a_s * d) / (a_s * k_s**2 - a_r * k_s**2 + a_r)
        )
    return v0


@njit
def min_travel(d: float, desired: float, t: float, flat: FloatArray) -> float:
    """``minTravel`` (spec §6.5): the kick speed [m/s] ``<= desired`` whose travel time to
    ``d`` [m] is at least ``t`` [s]: the closed-form slide or roll solution, nudged down by a
    relative 1e-12 so the time is not undercut; ``desired`` when that is already slow enough."""
    a_s = flat[0]
    a_r = flat[1]
    inertia = flat[2]
    k_s = 1.0 / (1.0 + inertia)
    c = inertia / ((1.0 + inertia) * -a_s)
    safe_t = t if t > 0 else 1.0
    v_slide = (d - 0.5 * a_s * t * t) / safe_t
    qa = 0.5 * c * (1.0 - k_s) + 0.5 * a_r * c * c
    qb = t * (k_s - a_r * c)
    qc = 0.5 * a_r * t * t - d
    disc = qb * qb - 4.0 * qa * qc
    v_roll = (-qb + math.sqrt(max(disc, 0.0))) / (2.0 * qa)
    tau = t - c * v_roll
    if t <= c * v_slide:
        solved = v_slide
    elif disc >= 0 and tau >= 0 and tau <= k_s * v_roll / -a_r + 1e-12:
        solved = v_roll
    else:
        solved = math.inf
    t_desired, _ = travel(d, desired, flat)
    if t_desired < t and math.isfinite(solved):
        nudged: float = min(solved * (1.0 - 1e-12), desired)
        return nudged
    return desired
