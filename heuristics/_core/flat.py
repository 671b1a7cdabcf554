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


# ---- the flat ball of a given state (position, velocity, spin): FlatBallTrajectory ---------

ROLLING_SLIP_TOL = 1e-5
"""|contact-point velocity| [m/s] below which a ball counts as already rolling (spec: 0.01
mm/s)."""
DIST_TOL = 1e-9
"""Distances [m] up to this much beyond the rest distance still count as reachable."""

# columns of a state row (:func:`state_row`): start position, velocity, spin; |v0|; the
# sliding acceleration and the spin's rate of change; switch time, velocity, position, speed,
# direction; the rolling acceleration; rolling duration, rest time, sliding and rolling
# distances, rest position; the mean rate of change of the speed while sliding
(
    P0X, P0Y, V0X, V0Y, W0X, W0Y, SPEED0, ASX, ASY, AWX, AWY, T_SW, VSX, VSY, PSX, PSY,
    SPEED_SW, USX, USY, ARX, ARY, T_ROLL, T_REST, D_SW, D_ROLL, PRX, PRY, A_ALONG,
) = range(28)  # fmt: skip
STATE_COLS = 28


@njit
def state_row(
    px: float,
    py: float,
    vx: float,
    vy: float,
    wx: float,
    wy: float,
    prm: FloatArray,
    row: FloatArray,
) -> None:
    """The flat ball at ``(px, py)`` [m] with velocity ``(vx, vy)`` [m/s] and spin ``(wx, wy)``
    [rad/s] (spin along the velocity: a rolling ball has ``spin = vel / r``) into ``row``
    (:data:`STATE_COLS`,). ``prm``: radius r [m], acc_slide, acc_roll [m/s², negative],
    inertia distribution I (spec §2.2). While sliding the ball decelerates with ``acc_slide``
    against the slip ``v − w·r`` of its contact point, which shrinks at ``|acc_slide|·(1 +
    1/I)`` until the contact point sticks; then it rolls with ``acc_roll`` until it stops."""
    r, a_s, a_r, inertia = prm[0], prm[1], prm[2], prm[3]
    sx, sy = vx - wx * r, vy - wy * r
    slip_speed = math.sqrt(sx * sx + sy * sy)
    speed0 = math.sqrt(vx * vx + vy * vy)
    if slip_speed < ROLLING_SLIP_TOL:
        ux, uy = (vx / speed0, vy / speed0) if speed0 > 0 else (0.0, 0.0)
        ax, ay = ux * a_r, uy * a_r
        spin_x, spin_y = ax / r, ay / r
        ts = 0.0
    else:
        ux, uy = sx / slip_speed, sy / slip_speed
        ax, ay = ux * a_s, uy * a_s
        spin_x, spin_y = ax / (r * inertia), ay / (r * inertia)
        ts = slip_speed * (inertia / (1.0 + inertia)) / -a_s
    vsx, vsy = vx + ax * ts, vy + ay * ts
    psx = px + vx * ts + 0.5 * ax * ts * ts
    psy = py + vy * ts + 0.5 * ay * ts * ts
    speed_sw = math.sqrt(vsx * vsx + vsy * vsy)
    usx, usy = (vsx / speed_sw, vsy / speed_sw) if speed_sw > 0 else (0.0, 0.0)
    d_roll = speed_sw * speed_sw / (-2.0 * a_r)
    row[P0X], row[P0Y], row[V0X], row[V0Y], row[W0X], row[W0Y] = px, py, vx, vy, wx, wy
    row[SPEED0], row[ASX], row[ASY], row[AWX], row[AWY] = speed0, ax, ay, spin_x, spin_y
    row[T_SW], row[VSX], row[VSY], row[PSX], row[PSY] = ts, vsx, vsy, psx, psy
    row[SPEED_SW], row[USX], row[USY] = speed_sw, usx, usy
    row[ARX], row[ARY] = usx * a_r, usy * a_r
    row[T_ROLL] = speed_sw / -a_r
    row[T_REST] = ts + row[T_ROLL]
    row[D_SW] = 0.5 * (speed0 + speed_sw) * ts
    row[D_ROLL] = d_roll
    row[PRX], row[PRY] = psx + usx * d_roll, psy + usy * d_roll
    row[A_ALONG] = (speed_sw - speed0) / ts if ts > 0 else a_s


@njit
def phase_times(row: FloatArray, t: float) -> tuple[float, float]:
    """(time spent sliding, time spent rolling) [s] at ``t`` [s] of the state ``row``."""
    t_sw = row[T_SW]
    s = min(max(t, 0.0), t_sw)
    tau = min(max(t, t_sw), row[T_REST]) - t_sw
    return s, tau


@njit
def state_position(row: FloatArray, t: float) -> tuple[float, float]:
    """Position [m] at ``t`` [s] (the start position for ``t < 0``, the rest position after
    rest)."""
    s, tau = phase_times(row, t)
    x = row[P0X] + s * (row[V0X] + 0.5 * row[ASX] * s) + tau * (row[VSX] + 0.5 * row[ARX] * tau)
    y = row[P0Y] + s * (row[V0Y] + 0.5 * row[ASY] * s) + tau * (row[VSY] + 0.5 * row[ARY] * tau)
    return x, y


@njit
def state_velocity(row: FloatArray, t: float) -> tuple[float, float]:
    """Velocity [m/s] at ``t`` [s] (0 from the rest time on)."""
    if t >= row[T_REST]:
        return 0.0, 0.0
    s, tau = phase_times(row, t)
    return row[V0X] + row[ASX] * s + row[ARX] * tau, row[V0Y] + row[ASY] * s + row[ARY] * tau


@njit
def state_acceleration(row: FloatArray, t: float) -> tuple[float, float]:
    """Acceleration [m/s²] at ``t`` [s]: 0 for ``t < 0``, the rolling deceleration also after
    rest (the reference's convention)."""
    if t < 0:
        return 0.0, 0.0
    if t < row[T_SW]:
        return row[ASX], row[ASY]
    return row[ARX], row[ARY]


@njit
def state_spin(row: FloatArray, t: float, radius: float) -> tuple[float, float]:
    """Spin [rad/s] at ``t`` [s]: the start spin for ``t < 0``, changing at the constant rate
    while sliding, ``vel / r`` once rolling (``radius`` r [m])."""
    if t < 0:
        return row[W0X], row[W0Y]
    if t < row[T_SW]:
        return row[W0X] - row[AWX] * t, row[W0Y] - row[AWY] * t
    vx, vy = state_velocity(row, t)
    return vx / radius, vy / radius


@njit
def state_time_by_dist(row: FloatArray, d: float, a_r: float) -> float:
    """Time [s] at which the ball is ``d >= 0`` [m] from its start; ``inf`` beyond its rest
    distance (+ :data:`DIST_TOL`). The sliding part is a straight deceleration at the mean
    rate: exact without spin and for spin along the velocity (``a_r`` = acc_roll)."""
    d_sw = row[D_SW]
    if d < d_sw:
        return segment_time(d, row[SPEED0], row[A_ALONG])
    if d <= d_sw + row[D_ROLL] + DIST_TOL:
        rolled = min(max(d - d_sw, 0.0), row[D_ROLL])
        result: float = row[T_SW] + segment_time(rolled, row[SPEED_SW], a_r)
        return result
    return math.inf


@njit
def state_time_by_vel(row: FloatArray, v: float, a_s: float, a_r: float) -> float:
    """Time [s] at which the speed has dropped to ``v >= 0`` [m/s]: 0 above the start speed,
    the rest time for ``v = 0`` (``a_s``, ``a_r``: acc_slide, acc_roll [m/s²])."""
    if v > row[SPEED0]:
        return 0.0
    if v > row[SPEED_SW]:
        sliding: float = (row[SPEED0] - v) / -a_s
        return sliding
    result: float = row[T_SW] + (row[SPEED_SW] - v) / -a_r
    return result
