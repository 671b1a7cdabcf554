"""Compiled kernels of the point checks (:mod:`heuristics.filters`).

``IsReachable`` (:func:`reachable_kernel`) and the cheap point checks
(:func:`cheap_codes_kernel`), and the pass check ``NotReachingOurPenAreaSoon``
(:func:`pen_area_soon_kernel`, timing the ball with the core's flat and chip models).

The numpy formulations ran some tens of array calls per frame on a few dozen targets (the
``IsReachable`` one sampled every receiver path on a (targets, samples) grid against the area
rules, the other robots and the ball); their dispatch was the cost. The kernels run the same
comparisons per target (``IsReachable`` with the same bounding-box pre-selection of robots),
so their booleans are those of the numpy formulations; ``tests/heuristics/test_filter_kernels.py``
and ``test_filters.py`` compare both on random inputs.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._core.chip import travel as chip_travel
from heuristics._core.flat import travel as flat_travel
from heuristics._jit import njit
from heuristics._types import BoolArray, FloatArray, IntArray


@njit
def reachable_kernel(
    px: FloatArray,
    py: FloatArray,
    t: FloatArray,
    times: FloatArray,
    total: FloatArray,
    receivers: IntArray,
    robots: FloatArray,
    vels: FloatArray,
    opponent: BoolArray,
    rows: IntArray,
    rects: FloatArray,
    ball_x: FloatArray,
    ball_y: FloatArray,
    moving_ball: bool,
    params: FloatArray,
    out: BoolArray,
) -> None:
    """``out[i]``: target ``i``'s sampled path ``px``, ``py`` (k, m) at times ``t`` (k, m) passes.

    ``times`` (m,) the sample times, ``total`` (k,) the path durations (``t = min(times,
    total)``); ``robots``/``vels`` (n, 2) every robot (constant velocity), ``opponent`` (n,),
    ``rows`` (n,) their rows (a target's own ``receivers[i]`` row is skipped); ``rects`` (12,)
    x_min, x_max, y_min, y_max of the allowed field, our and their grown penalty areas. The
    ball: with ``moving_ball`` its positions at ``times`` then at ``total`` (m + k,) in
    ``ball_x``/``ball_y``, else its position (1,). ``params``: robot clearance, opponent
    horizon, ball clearance squared.
    """
    k, m = px.shape
    n = robots.shape[0]
    clear = params[0]
    horizon = params[1]
    ball_clear2 = params[2]
    clear2 = clear * clear
    total_max = -np.inf
    for i in range(k):
        total_max = max(total_max, total[i])
    t_end = min(times[m - 1], total_max)
    # the robots' swept boxes grown by the clearance (opponents only up to the horizon)
    r_lo = np.empty((n, 2))
    r_hi = np.empty((n, 2))
    for j in range(n):
        sweep = min(t_end, horizon) if opponent[j] else t_end
        for c in range(2):
            a = robots[j, c]
            b = robots[j, c] + vels[j, c] * sweep
            r_lo[j, c] = min(a, b) - clear
            r_hi[j, c] = max(a, b) + clear
    for i in range(k):
        ok = True
        x_lo = np.inf
        x_hi = -np.inf
        y_lo = np.inf
        y_hi = -np.inf
        for s in range(m):
            x = px[i, s]
            y = py[i, s]
            x_lo = min(x_lo, x)
            x_hi = max(x_hi, x)
            y_lo = min(y_lo, y)
            y_hi = max(y_hi, y)
            if not (rects[0] <= x <= rects[1] and rects[2] <= y <= rects[3]):
                ok = False
                break
            if rects[4] <= x <= rects[5] and rects[6] <= y <= rects[7]:
                ok = False
                break
            if rects[8] <= x <= rects[9] and rects[10] <= y <= rects[11]:
                ok = False
                break
            if moving_ball:
                if times[s] < total[i]:
                    bx = ball_x[s]
                    by = ball_y[s]
                else:
                    bx = ball_x[m + i]
                    by = ball_y[m + i]
            else:
                bx = ball_x[0]
                by = ball_y[0]
            dx = x - bx
            dy = y - by
            if not dx * dx + dy * dy >= ball_clear2:
                ok = False
                break
        if ok:
            for j in range(n):
                if rows[j] == receivers[i]:
                    continue
                if not (
                    x_lo <= r_hi[j, 0]
                    and x_hi >= r_lo[j, 0]
                    and y_lo <= r_hi[j, 1]
                    and y_hi >= r_lo[j, 1]
                ):
                    continue
                for s in range(m):
                    tt = t[i, s]
                    if opponent[j] and tt > horizon + 1e-9:
                        continue
                    rx = robots[j, 0] + vels[j, 0] * tt
                    ry = robots[j, 1] + vels[j, 1] * tt
                    ex = px[i, s] - rx
                    ey = py[i, s] - ry
                    if ex * ex + ey * ey < clear2:
                        ok = False
                        break
                if not ok:
                    break
        out[i] = ok


@njit
def _in_rect(x: float, y: float, r: FloatArray) -> bool:
    """``Rect.contains`` for one point, ``r`` = (x_min, x_max, y_min, y_max)."""
    inside: bool = r[0] <= x <= r[1] and r[2] <= y <= r[3]
    return inside


@njit
def cheap_codes_kernel(
    targets: FloatArray,
    origin: FloatArray,
    rects: FloatArray,
    params: FloatArray,
    extra: BoolArray,
    use_extra: BoolArray,
    codes: NDArray[np.int8],
) -> None:
    """The first failed cheap point check (spec §8.1, ``IsReachable`` left out) per target.

    ``targets`` (k, 2), ``origin`` (2,); ``rects`` (5, 4) the field, our area grown by the
    safety distance, their area grown by the game-state margin, the field grown by
    ``field_margin`` and their area grown by ``receive_margin``; ``params``: min distance to
    the ball, receive margin, the goal-line limit on x. The checks without a closed form here
    (kick-off rules, free-kick direction, approach angle: codes 3, 5, 8) come as ``extra``
    (3, k) results, used where ``use_extra`` (3,). Writes ``codes`` (k,): -1 or the index
    into the point-check names.
    """
    ox = origin[0]
    oy = origin[1]
    min_dist = params[0]
    margin = params[1]
    limit = params[2]
    for i in range(targets.shape[0]):
        x = targets[i, 0]
        y = targets[i, 1]
        code = -1
        if not _in_rect(x, y, rects[0]):
            code = 0
        elif _in_rect(x, y, rects[1]):
            code = 1
        elif _in_rect(x, y, rects[2]):
            code = 2
        elif use_extra[0] and not extra[0, i]:
            code = 3
        elif not _in_rect(x, y, rects[3]):
            code = 4
        elif use_extra[1] and not extra[1, i]:
            code = 5
        else:
            away_x = x - ox
            away_y = y - oy
            norm = math.hypot(away_x, away_y)
            safe = norm if norm > 1e-9 else 1.0
            qx = x + away_x / safe * margin
            qy = y + away_y / safe * margin
            if not norm > min_dist:
                code = 6
            elif _in_rect(qx, qy, rects[4]):
                code = 7
            elif use_extra[2] and not extra[2, i]:
                code = 8
            elif not x < limit:
                code = 9
        codes[i] = code


@njit
def pen_area_soon_kernel(
    ball: FloatArray,
    sources: FloatArray,
    targets: FloatArray,
    kick_speed: FloatArray,
    chip: BoolArray,
    segments: FloatArray,
    reach: float,
    min_duration: float,
    flat: FloatArray,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
    out: BoolArray,
) -> None:
    """``NotReachingOurPenAreaSoon`` (spec §8.3) per pass into ``out`` (n,).

    The half-line from ``ball`` (2,) through each target (cut at ``reach`` m) is intersected
    with the ``segments`` (3, 2, 2) of our penalty area; a pass fails when the ball, kicked
    from its source at its speed, reaches a crossing in less than ``min_duration``. ``chip``
    (n,) passes are timed with the chip model (the hop tables ``v_thr``, ``cum_t``, ``cum_d``,
    ``hop_v`` of :func:`heuristics.kick_speeds._chip_tables`), the others with the flat model
    (``flat``: acc_slide, acc_roll, inertia).
    """
    bx = ball[0]
    by = ball[1]
    for i in range(targets.shape[0]):
        out[i] = True
        dx = targets[i, 0] - bx
        dy = targets[i, 1] - by
        norm = math.hypot(dx, dy)
        if not norm > 1e-9:
            continue
        fx = bx + dx / norm * reach
        fy = by + dy / norm * reach
        d0 = fx - bx
        d1 = fy - by
        for e in range(segments.shape[0]):
            q0x = segments[e, 0, 0]
            q0y = segments[e, 0, 1]
            e0 = segments[e, 1, 0] - q0x
            e1 = segments[e, 1, 1] - q0y
            w0 = q0x - bx
            w1 = q0y - by
            den = d0 * e1 - d1 * e0
            if abs(den) < 1e-12:
                continue
            s = (w0 * e1 - w1 * e0) / den
            u = (w0 * d1 - w1 * d0) / den
            if not (s >= 0 and s <= 1 and u >= 0 and u <= 1):
                continue
            cx = bx + s * (fx - bx)
            cy = by + s * (fy - by)
            dist = math.hypot(cx - sources[i, 0], cy - sources[i, 1])
            if chip[i]:
                t, _ = chip_travel(dist, kick_speed[i], flat[1], v_thr, cum_t, cum_d, hop_v)
            else:
                t, _ = flat_travel(dist, kick_speed[i], flat)
            if t < min_duration:
                out[i] = False
