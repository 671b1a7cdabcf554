"""Kick maths of the pass creator (spec §6.2): travel times, arrival speeds and kick speeds.

Thin, vectorised fronts over the model core (:mod:`heuristics._core.flat`,
:mod:`heuristics._core.chip`), evaluated per pass in compiled loops
(:mod:`heuristics._passes_kernels`):

* :func:`flat_travel`, :func:`chip_travel`, :func:`kick_travel`: time to a distance and the
  ball's speed there, for kicks without spin;
* :func:`flat_speed_for_distance`, :func:`chip_speed_for_touchdown`: the first guesses;
* :func:`straight_kick_speed`, :func:`chip_kick_speed`: the ``KickSpeedFactory`` searches
  (``maxEnd``, ``minTravel``) in closed form, or with ``PassCreationConfig(kick_speed_search=
  "brent")`` the reference's Brent minimisation (reference mode; it may stop a hair below the
  minimum duration, which rejects such chips, as the spec §6.5 table shows), and a bracketing
  search where the closed form does not apply (rolling not slower than sliding).

The closed forms agree with the spec §6.5 table to ~1e-3 and never undercut the minimum
duration.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike

from heuristics import _passes_kernels as _kernels
from heuristics._types import BoolArray, FloatArray
from heuristics.ball import BallParams
from heuristics.pass_types import _DEFAULT_CREATION, PassCreationConfig

_MAX_HOPS = 40


_DEFAULT_BALL = BallParams()


def _ball_params(ball: BallParams | None) -> BallParams:
    return _DEFAULT_BALL if ball is None else ball


def _flat_vector(ball: BallParams) -> FloatArray:
    """The core's flat-model vector (acc_slide, acc_roll, inertia_distribution)."""
    return np.array([ball.acc_slide, ball.acc_roll, ball.inertia_distribution])


def _pairs(
    distance: ArrayLike, kick_speed: ArrayLike
) -> tuple[FloatArray, FloatArray, tuple[int, ...]]:
    """``distance`` and ``kick_speed`` broadcast, as flat contiguous float64 rows, and the
    broadcast shape."""
    d, v = np.broadcast_arrays(
        np.asarray(distance, dtype=np.float64), np.asarray(kick_speed, dtype=np.float64)
    )
    shape = d.shape
    return np.ascontiguousarray(d).reshape(-1), np.ascontiguousarray(v).reshape(-1), shape


def _travel(
    pairs: tuple[FloatArray, FloatArray, tuple[int, ...]],
    ball: BallParams | None,
    chip_angle: float | None,
) -> tuple[FloatArray, FloatArray]:
    """Flat (``chip_angle`` None) or chip travel of the (distance, speed) ``pairs``."""
    d, v, shape = pairs
    p = _ball_params(ball)
    t, s = np.empty(d.shape), np.empty(d.shape)
    if chip_angle is None:
        _kernels.flat_travel_many(d, v, _flat_vector(p), t, s)
    else:
        v_thr, cum_t, cum_d, hop_v = _chip_tables_of(p, chip_angle)
        _kernels.chip_travel_many(d, v, p.acc_roll, v_thr, cum_t, cum_d, hop_v, t, s)
    return t.reshape(shape), s.reshape(shape)


def _closed_form(
    distance: FloatArray,
    min_duration: FloatArray,
    chip: BoolArray,
    cfg: PassCreationConfig,
    ball: BallParams,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Uncapped closed-form kick speeds, travel times and arrival speeds (n,)."""
    n = distance.shape[0]
    speed, duration, recv = np.empty(n), np.empty(n), np.empty(n)
    _kick_speeds_compiled(
        distance, chip, min_duration, math.inf, math.inf, cfg, ball, speed, duration, recv
    )
    return speed, duration, recv


def flat_travel(
    distance: FloatArray, kick_speed: FloatArray, ball: BallParams | None = None
) -> tuple[FloatArray, FloatArray]:
    """Travel time to ``distance`` and ball speed there, for straight kicks without spin.

    Args:
        distance: (n,) distances from the kick point [m], >= 0.
        kick_speed: (n,) initial ball speeds [m/s], >= 0.
        ball: ball model parameters (default: :class:`~heuristics.ball.BallParams`).

    Returns:
        ``(time (n,) [s], speed (n,) [m/s])``; time is +inf and speed 0 where the ball stops
        before ``distance``.
    """
    return _travel(_pairs(distance, kick_speed), ball, None)


@functools.lru_cache(maxsize=32)
def _chip_tables(ball: BallParams, chip_angle: float) -> tuple[FloatArray, ...]:
    """Per unit kick speed: hop thresholds, cumulative hop times/distances, hop xy speeds.

    A chip's hop ``i`` has vertical speed ``v sin(a) dz^i``: its duration scales with ``v``,
    its length with ``v²``; it is a real hop while ``v`` exceeds ``v_threshold[i]``.
    """
    if not 0.0 <= ball.chip_damping_z < 1.0:
        raise ValueError(f"BallParams.chip_damping_z must be in [0, 1), got {ball.chip_damping_z}")
    i = np.arange(_MAX_HOPS + 1, dtype=np.float64)
    damp_z = ball.chip_damping_z**i
    damp_xy = np.ones(_MAX_HOPS + 1)
    damp_xy[1:] = ball.chip_damping_xy_first_hop * ball.chip_damping_xy_other_hops ** i[:-1]
    sin_a, cos_a = np.sin(chip_angle), np.cos(chip_angle)
    g = ball.gravity
    with np.errstate(divide="ignore"):
        v_threshold = np.sqrt(2.0 * g * ball.min_hop_height) / (sin_a * damp_z)
    hop_time = 2.0 * sin_a * damp_z / g
    hop_speed = cos_a * damp_xy
    cum_time = np.concatenate([[0.0], np.cumsum(hop_time)])[: _MAX_HOPS + 1]
    cum_dist = np.concatenate([[0.0], np.cumsum(hop_speed * hop_time)])[: _MAX_HOPS + 1]
    for arr in (v_threshold, cum_time, cum_dist, hop_speed):
        arr.setflags(write=False)
    return v_threshold, cum_time, cum_dist, hop_speed


_LAST_CHIP_TABLES: list[tuple[BallParams, float, tuple[FloatArray, ...]]] = []


def _chip_tables_of(ball: BallParams, chip_angle: float) -> tuple[FloatArray, ...]:
    """:func:`_chip_tables` with a one-entry identity cache in front (the pipeline asks for the
    same ball object several times per frame; hashing the dataclass costs more than the look-up).
    """
    if _LAST_CHIP_TABLES:
        last_ball, last_angle, tables = _LAST_CHIP_TABLES[0]
        if last_ball is ball and last_angle == chip_angle:
            return tables
    tables = _chip_tables(ball, chip_angle)
    _LAST_CHIP_TABLES[:] = [(ball, chip_angle, tables)]
    return tables


def chip_travel(
    distance: FloatArray,
    kick_speed: FloatArray,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> tuple[FloatArray, FloatArray]:
    """Travel time to the horizontal ``distance`` and horizontal ball speed there (chip kicks).

    Hops lower than ``min_hop_height`` are rolled (no sliding phase), spec §3.2.

    Args:
        distance: (n,) horizontal distances from the kick point [m], >= 0.
        kick_speed: (n,) initial 3-D ball speeds [m/s], >= 0.
        ball: ball model parameters.
        chip_angle: elevation [rad].

    Returns:
        ``(time (n,) [s], speed (n,) [m/s])``; +inf / 0 where the ball stops short.
    """
    return _travel(_pairs(distance, kick_speed), ball, float(chip_angle))


def kick_travel(
    distance: FloatArray,
    kick_speed: FloatArray,
    chip: BoolArray,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> tuple[FloatArray, FloatArray]:
    """:func:`flat_travel` or :func:`chip_travel` per row (``chip`` (n,) bool)."""
    d = np.asarray(distance, dtype=np.float64)
    v = np.asarray(kick_speed, dtype=np.float64)
    c = np.asarray(chip, dtype=bool)
    t_f, s_f = flat_travel(d, v, ball)
    if not c.any():
        return t_f, s_f
    t_c, s_c = chip_travel(d, v, ball, chip_angle)
    return np.where(c, t_c, t_f), np.where(c, s_c, s_f)


def flat_speed_for_distance(
    distance: FloatArray, end_speed: FloatArray, ball: BallParams | None = None
) -> FloatArray:
    """Straight kick speed [m/s] arriving with ``end_speed`` after ``distance`` (spec §2.4)."""
    p = _ball_params(ball)
    d, ve = np.broadcast_arrays(
        np.asarray(distance, dtype=np.float64), np.asarray(end_speed, dtype=np.float64)
    )
    out = np.empty(d.shape)
    _kernels.flat_speed_for_distance_many(
        np.ascontiguousarray(d).reshape(-1),
        np.ascontiguousarray(ve).reshape(-1),
        _flat_vector(p),
        out.reshape(-1),
    )
    return out


def chip_speed_for_touchdown(
    distance: FloatArray,
    touchdown: int,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> FloatArray:
    """Chip kick speed [m/s] whose touchdown number ``touchdown`` (0 = first) is at
    ``distance`` (spec §3.4; ignores the minimum hop height like the original)."""
    p = _ball_params(ball)
    d = np.asarray(distance, dtype=np.float64)
    result: FloatArray = np.sqrt(d * p.gravity / 2.0 / _touchdown_factor(p, touchdown, chip_angle))
    return result


def _touchdown_factor(ball: BallParams, touchdown: int, chip_angle: float) -> float:
    """``f · cos α · sin α`` of the touchdown kick speed ``sqrt(d g / 2 / (f cos α sin α))``,
    ``f = Σ_{i<=touchdown} dxy_i dz^i`` (``dxy_0 = 1``, then first · other^(i-1))."""
    i = np.arange(touchdown + 1, dtype=np.float64)
    damp_xy = np.ones(touchdown + 1)
    damp_xy[1:] = ball.chip_damping_xy_first_hop * ball.chip_damping_xy_other_hops ** i[:-1]
    f = float(np.sum(damp_xy * ball.chip_damping_z**i))
    return float(f * np.cos(chip_angle) * np.sin(chip_angle))


_GRID_POINTS = 32


def _bisect_speed(
    lo: FloatArray,
    hi: FloatArray,
    keep_lower: Callable[[FloatArray], BoolArray],
    tolerance: float,
) -> tuple[FloatArray, FloatArray]:
    """Vectorised bracketing search on kick speed (a substitute for the spec's Brent, §6.2).

    ``keep_lower(v)`` is True at ``lo`` and False at ``hi``. Each round splits every bracket
    into ``_GRID_POINTS`` parts, evaluates all interior points in one call and keeps the part
    after the *last* True point (so the result is the largest speed found that satisfies the
    predicate). Returns ``(lo, hi)`` with ``keep_lower(lo)`` True (or ``lo`` unchanged) and
    ``hi - lo <= tolerance``.
    """
    n = lo.shape[0]
    if n == 0:
        return lo, hi
    # The round count must not depend on the other rows of the batch, so that a pass gets the
    # same speed whatever else is created with it: bracket widths up to 16 m/s share one count.
    width = max(float(np.max(hi - lo)), 16.0)
    rounds = int(np.ceil(np.log(width / tolerance) / np.log(_GRID_POINTS)))
    frac = np.linspace(0.0, 1.0, _GRID_POINTS + 1)
    index = np.arange(_GRID_POINTS + 1)
    rows = np.arange(n)
    for _ in range(rounds):
        pts = lo[:, None] + (hi - lo)[:, None] * frac
        ok = np.empty((n, _GRID_POINTS + 1), dtype=bool)
        ok[:, 0] = True
        ok[:, -1] = False
        ok[:, 1:-1] = keep_lower(pts[:, 1:-1].reshape(-1)).reshape(n, _GRID_POINTS - 1)
        last = np.max(np.where(ok, index, 0), axis=1)
        lo, hi = pts[rows, last], pts[rows, last + 1]
    return lo, hi


_GOLDEN = 0.5 * (3.0 - np.sqrt(5.0))


def _brent_min(
    f: Callable[[float], float], upper: float, rel: float = 1e-4, abs_: float = 1e-3
) -> float:
    """Brent minimisation of ``f`` on ``[0, upper]`` starting at ``upper`` (reference mode).

    Golden-section and parabolic steps with tolerance ``rel·|x| + abs`` as in the reference's
    optimiser (spec §6.2, §15); more than 100 evaluations give 0 (an invalid speed).
    """
    a, b = 0.0, upper
    x = v = w = upper
    d = e = 0.0
    fx = fv = fw = f(x)
    best_x, best_f = x, fx
    evaluations = 1
    while True:
        m = 0.5 * (a + b)
        tol1 = rel * abs(x) + abs_
        tol2 = 2.0 * tol1
        if abs(x - m) <= tol2 - 0.5 * (b - a):
            return best_x
        golden = True
        if abs(e) > tol1:
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0:
                p = -p
            else:
                q = -q
            r, e = e, d
            if p > q * (a - x) and p < q * (b - x) and abs(p) < abs(0.5 * q * r):
                golden = False
                d = p / q
                u = x + d
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if x <= m else -tol1
        if golden:
            e = b - x if x < m else a - x
            d = _GOLDEN * e
        u = x + (d if abs(d) >= tol1 else (tol1 if d >= 0 else -tol1))
        fu = f(u)
        evaluations += 1
        if evaluations > 100:
            return 0.0
        if fu < best_f:
            best_x, best_f = u, fu
        if fu <= fx:
            if u < x:
                b = x
            else:
                a = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v in (x, w):
                v, fv = u, fu


def _brent_speeds(
    distance: FloatArray,
    desired: FloatArray,
    goal: FloatArray,
    travel: Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]],
    use_speed: bool,
) -> FloatArray:
    """Reference mode: per pass, Brent-minimise ``|T(v) - goal|`` (or ``|v_end(v) - goal|``)."""
    out = np.empty_like(desired)
    for i in range(desired.shape[0]):
        d_i = distance[i : i + 1]
        target = float(goal[i])

        def objective(v: float, d_i: FloatArray = d_i, target: float = target) -> float:
            t, s = travel(d_i, np.array([v]))
            return abs(float((s if use_speed else t)[0]) - target)

        out[i] = _brent_min(objective, float(desired[i]))
    return out


def _min_travel(
    distance: FloatArray,
    desired: FloatArray,
    min_duration: FloatArray,
    travel: Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]],
    tolerance: float,
    brent: bool = False,
) -> FloatArray:
    """Spec §6.2 ``minTravel``: ``desired`` if the ball needs >= ``min_duration`` with it, else
    the (largest) speed with travel time ``min_duration``.

    Where no speed gives that duration (slower kicks stop short before reaching it) the result is
    the slowest speed that still arrives, which the duration check then rejects.
    """
    t_desired, _ = travel(distance, desired)
    speed = desired.copy()
    slow = t_desired < min_duration
    if not slow.any():
        return speed
    d, t_min = distance[slow], min_duration[slow]
    if brent:
        speed[slow] = _brent_speeds(d, desired[slow], t_min, travel, use_speed=False)
        return speed

    d_rep = np.repeat(d, _GRID_POINTS - 1)
    t_rep = np.repeat(t_min, _GRID_POINTS - 1)

    def long_enough(v: FloatArray) -> BoolArray:
        t, _ = travel(d_rep, v)
        result: BoolArray = t >= t_rep
        return result

    lo, hi = _bisect_speed(np.zeros_like(d), desired[slow], long_enough, tolerance)
    t_lo, _ = travel(d, lo)
    speed[slow] = np.where(np.isfinite(t_lo), lo, hi)
    return speed


def _max_end(
    distance: FloatArray,
    desired: FloatArray,
    max_end_speed: float,
    travel: Callable[[FloatArray, FloatArray], tuple[FloatArray, FloatArray]],
    tolerance: float,
    brent: bool = False,
) -> FloatArray:
    """Spec §6.2 ``maxEnd``: the largest speed <= ``desired`` arriving at <= ``max_end_speed``."""
    _, v_end = travel(distance, desired)
    speed = desired.copy()
    fast = v_end > max_end_speed
    if not fast.any():
        return speed
    d = distance[fast]
    if brent:
        goal = np.full(d.shape, max_end_speed)
        speed[fast] = _brent_speeds(d, desired[fast], goal, travel, use_speed=True)
        return speed

    d_rep = np.repeat(d, _GRID_POINTS - 1)

    def slow_enough(v: FloatArray) -> BoolArray:
        _, s = travel(d_rep, v)
        result: BoolArray = s <= max_end_speed
        return result

    lo, _ = _bisect_speed(np.zeros_like(d), desired[fast], slow_enough, tolerance)
    speed[fast] = lo
    return speed


def _as_shape(value: ArrayLike, shape: tuple[int, ...]) -> FloatArray:
    """``value`` as float64 broadcast to ``shape`` (no copy when it has that shape already)."""
    arr = np.asarray(value, dtype=np.float64)
    return arr if arr.shape == shape else np.broadcast_to(arr, shape)


def straight_kick_speed(
    distance: FloatArray,
    min_duration: FloatArray,
    max_kick_speed: FloatArray | float,
    config: PassCreationConfig | None = None,
    ball: BallParams | None = None,
) -> FloatArray:
    """Straight pass kick speed [m/s] (spec §6.2 ``KickSpeedFactory.straight``), vectorised.

    The speed that arrives at ``receiving_speed_straight`` after ``distance``, reduced until the
    ball needs at least ``min_duration``, capped at ``max_kick_speed``. All arrays (n,).
    """
    cfg = config or _DEFAULT_CREATION
    d = np.asarray(distance, dtype=np.float64)
    desired = flat_speed_for_distance(d, np.full_like(d, cfg.receiving_speed_straight), ball)

    def travel(dd: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
        return flat_travel(dd, v, ball)

    t_min = _as_shape(min_duration, d.shape)
    p = _ball_params(ball)
    if cfg.kick_speed_search == "brent" or p.acc_roll <= p.acc_slide:
        # (the closed form assumes rolling decelerates less than sliding, as real balls do)
        brent = cfg.kick_speed_search == "brent"
        v = _min_travel(d, desired, t_min, travel, cfg.speed_tolerance, brent=brent)
    else:
        v = _closed_form(d, t_min, np.zeros(d.shape, dtype=np.bool_), cfg, p)[0]
    result: FloatArray = np.minimum(v, max_kick_speed)
    return result


def chip_kick_speed(
    distance: FloatArray,
    min_duration: FloatArray,
    max_kick_speed: FloatArray | float,
    config: PassCreationConfig | None = None,
    ball: BallParams | None = None,
) -> FloatArray:
    """Chip pass kick speed [m/s] (spec §6.2 ``KickSpeedFactory.chip``), vectorised.

    Touchdown ``touchdowns_for_passes`` at the target, slowed to arrive at most at
    ``receiving_speed_chip``, then slowed until the ball needs ``min_duration``; capped.
    """
    return _chip_kick(distance, min_duration, max_kick_speed, config, ball)[0]


def _chip_kick(
    distance: FloatArray,
    min_duration: FloatArray,
    max_kick_speed: FloatArray | float,
    config: PassCreationConfig | None,
    ball: BallParams | None,
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """:func:`chip_kick_speed` plus the travel time and arrival speed of the result."""
    cfg = config or _DEFAULT_CREATION
    p = _ball_params(ball)
    d = np.asarray(distance, dtype=np.float64)
    v = chip_speed_for_touchdown(d, cfg.touchdowns_for_passes, p, cfg.chip_angle)
    t_min = _as_shape(min_duration, d.shape)
    if cfg.kick_speed_search == "brent":

        def travel(dd: FloatArray, vv: FloatArray) -> tuple[FloatArray, FloatArray]:
            return chip_travel(dd, vv, p, cfg.chip_angle)

        v = _max_end(d, v, cfg.receiving_speed_chip, travel, cfg.speed_tolerance, brent=True)
        v = _min_travel(d, v, t_min, travel, cfg.speed_tolerance, brent=True)
        v = np.minimum(v, max_kick_speed)
        t, s = travel(d, v)
        return v, t, s
    v, t, s = _closed_form(d, t_min, np.ones(d.shape, dtype=np.bool_), cfg, p)
    capped = v > max_kick_speed
    if np.any(capped):
        v = np.minimum(v, max_kick_speed)
        t, s = chip_travel(d, v, p, cfg.chip_angle)
    return v, t, s


def _kick_speeds_compiled(
    dist: FloatArray,
    chip: BoolArray,
    min_dur: FloatArray,
    cap_straight: float,
    cap_chip: float,
    cfg: PassCreationConfig,
    ball: BallParams,
    speed: FloatArray,
    duration: FloatArray,
    recv_speed: FloatArray,
) -> None:
    """Kick speeds, travel times and arrival speeds (n,) into the last three arrays, by
    :func:`heuristics._passes_kernels.kick_speeds_kernel`: the values of
    :func:`straight_kick_speed` + :func:`flat_travel` and :func:`_chip_kick` (closed forms)."""
    _kernels.kick_speeds_kernel(
        np.ascontiguousarray(dist, dtype=np.float64),
        np.ascontiguousarray(chip, dtype=np.bool_),
        np.ascontiguousarray(min_dur, dtype=np.float64),
        *_kick_model_args(cfg, ball, cap_straight, cap_chip),
        speed,
        duration,
        recv_speed,
    )


_LAST_KICK_CONSTANTS: list[
    tuple[PassCreationConfig, BallParams, tuple[FloatArray, float, tuple[FloatArray, ...]]]
] = []


def _kick_model_args(
    cfg: PassCreationConfig, ball: BallParams, cap_straight: float, cap_chip: float
) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """The kick-model arguments the compiled kernels share, in their order: flat model, straight
    (receiving speed, cap), chip (factor, gravity, receiving speed, cap) and the chip tables
    (threshold, cumulative times, cumulative distances, hop speeds)."""
    flat, factor, (v_thr, cum_t, cum_d, hop_v) = _kick_constants(cfg, ball)
    return (
        flat,
        np.array([cfg.receiving_speed_straight, cap_straight]),
        np.array([factor, ball.gravity, cfg.receiving_speed_chip, cap_chip]),
        v_thr,
        cum_t,
        cum_d,
        hop_v,
    )


def _kick_constants(
    cfg: PassCreationConfig, ball: BallParams
) -> tuple[FloatArray, float, tuple[FloatArray, ...]]:
    """The kick-speed kernel's constants: the flat model (acc_slide, acc_roll, inertia), the
    denominator of :func:`chip_speed_for_touchdown` (in its order of operations) and the chip
    tables; behind a one-entry identity cache (both arguments are frozen)."""
    if _LAST_KICK_CONSTANTS:
        last_cfg, last_ball, constants = _LAST_KICK_CONSTANTS[0]
        if last_cfg is cfg and last_ball is ball:
            return constants
    factor = _touchdown_factor(ball, cfg.touchdowns_for_passes, cfg.chip_angle)
    flat = _flat_vector(ball)
    constants = (flat, factor, _chip_tables_of(ball, float(cfg.chip_angle)))
    _LAST_KICK_CONSTANTS[:] = [(cfg, ball, constants)]
    return constants
