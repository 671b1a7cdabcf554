"""Compiled kernels of the goal-kick angle ranges (:mod:`heuristics.rating.angle_range`).

The numpy formulation of the uncovered ranges and the moving obstacles is a few hundred array
operations per batch on arrays of a few hundred elements: at the pipeline's batch sizes the
cost is numpy's per-call dispatch, not the arithmetic. These kernels run the same formulas, in
the same floating-point order, one origin (and one obstacle) at a time. The tests compare them
with the numpy formulation on random inputs (``tests/heuristics/test_angle_kernels.py``).

Arrays are float64 C-contiguous unless noted; all lengths in m, times in s, angles in rad.
"""

from __future__ import annotations

import math

import numpy as np

from heuristics._core.bang_bang import PATH_AXIS, axis_position
from heuristics._jit import njit
from heuristics._types import BoolArray, FloatArray, IntArray
from heuristics.rating._interception_kernels import DX as _DX  # the moving-robot table's columns
from heuristics.rating._interception_kernels import DY as _DY
from heuristics.rating._interception_kernels import R_FAST as _R_FAST
from heuristics.rating._interception_kernels import SPEED as _SPEED
from heuristics.rating._interception_kernels import _forward_backward


@njit
def _wrap(a: float) -> float:
    # ``(a + π) mod 2π − π`` with numpy's float modulo (the divisor's sign); on [0, 2π) the
    # modulo is the identity, so the (slow) fmod only runs outside it: the same bits
    x = a + math.pi
    two_pi = 2.0 * math.pi
    if 0.0 <= x < two_pi:
        return x - math.pi
    wrapped: float = x % two_pi - math.pi
    return wrapped


@njit
def obstacle_circles_kernel(
    origins: FloatArray,
    ttk: FloatArray,
    bot_pos: FloatArray,
    bot_vel: FloatArray,
    react: FloatArray,
    is_opp: BoolArray,
    table: FloatArray,
    paths: FloatArray,
    exclude: BoolArray,
    owner: IntArray,
    use_exclude: bool,
    params: FloatArray,
    c_x: FloatArray,
    c_y: FloatArray,
    radius: FloatArray,
    active: BoolArray,
) -> None:
    """Moving-obstacle circles (spec §9.5 MovingObstacleGen) into ``c_x``, ``c_y``, ``radius``,
    ``active`` (N, k).

    ``origins`` (N, 2), ``ttk`` (N,) time to kick; bots: ``bot_pos``/``bot_vel`` (k, 2),
    ``react`` (k,) the reaction factor ``relative(|v|, 0, max_opponent_reaction_vel)`` (0
    outside the field margin), ``is_opp`` (k,), ``table`` (k, 23) the fast-robot table rows,
    ``paths`` (k, PATH_COLS) own robots' known bang-bang trajectories (flag column 0: placed on
    them at ``t_r`` instead of the constant-velocity prediction);
    ``exclude`` (n, k) per pass, row ``owner[i]`` for origin ``i`` (if ``use_exclude``).
    ``params``: time_for_bot_to_react, obstacle_radius, kick_speed, none_optimal_drive_factor,
    time_before_reaction_usage_factor, max_horizon, and the flat-kick constants of the ball at
    the kick speed: acc_slide, acc_roll, t_switch, v_switch, d_switch.
    """
    n = origins.shape[0]
    k = bot_pos.shape[0]
    t_react = params[0]
    r_obst = params[1]
    v0k = params[2]
    nodf = params[3]
    trf = params[4]
    max_h = params[5]
    a_s = params[6]
    a_r = params[7]
    t_sw = params[8]
    v_sw = params[9]
    d_sw = params[10]
    for i in range(n):
        ox = origins[i, 0]
        oy = origins[i, 1]
        tk = ttk[i]
        for j in range(k):
            t_r = tk * react[j] + t_react
            if not is_opp[j] and paths[j, 0] > 0.0:
                px = axis_position(paths[j], 1, t_r)
                py = axis_position(paths[j], 1 + PATH_AXIS, t_r)
            else:
                px = bot_pos[j, 0] + bot_vel[j, 0] * t_r
                py = bot_pos[j, 1] + bot_vel[j, 1] * t_r
            if use_exclude:
                active[i, j] = not exclude[owner[i], j]
            else:
                active[i, j] = True
            if not is_opp[j]:
                c_x[i, j] = px
                c_y[i, j] = py
                radius[i, j] = r_obst
                continue
            ex = px - ox
            ey = py - oy
            d = math.sqrt(ex * ex + ey * ey)
            # flat-kick travel time over d (inf if the ball stops before)
            if d < d_sw:
                shot = 2 * d / (v0k + math.sqrt(max(v0k * v0k + 2 * a_s * d, 0.0)))
            else:
                p = d - d_sw
                disc = v_sw * v_sw + 2 * a_r * p
                shot = math.inf
                if disc >= 0:
                    shot = t_sw + 2 * p / (v_sw + math.sqrt(max(disc, 0.0)))
            h = max(0.0, nodf * shot + trf * t_r - t_react)
            t_h = min(max_h, h)
            tm = max(t_h - table[j, _R_FAST], 0.0)
            d_react = table[j, _SPEED] * (t_h - tm)
            f, b = _forward_backward(table[j], tm)
            c_off = d_react + 0.5 * (f + b)
            c_x[i, j] = px + table[j, _DX] * c_off
            c_y[i, j] = py + table[j, _DY] * c_off
            radius[i, j] = 0.5 * (f - b) + r_obst


@njit
def uncovered_kernel(
    o: FloatArray,
    pa: FloatArray,
    pb: FloatArray,
    c_x: FloatArray,
    c_y: FloatArray,
    radii: FloatArray,
    active: BoolArray,
    goal_angle: float,
    offset: FloatArray,
    width: FloatArray,
    valid: BoolArray,
    score: FloatArray,
    target: FloatArray,
    ref_out: FloatArray,
    full_width: FloatArray,
    best: FloatArray,
) -> int:
    """Uncovered ranges of the goal segment ``pa``–``pb`` from every origin ``o`` (N, 2).

    Circles ``c_x``, ``c_y``, ``radii``, ``active`` (N, k). Writes ``offset``, ``width``,
    ``valid``, ``score`` (N, k + 1), ``target`` (N, k + 1, 2) (zero where not valid),
    ``ref_out``, ``full_width``, ``best`` (N,) (the best score, 0 if none). Returns the largest
    number of covering circles of one origin: the numpy layout has that many columns plus one
    (the callers trim).
    """
    n = o.shape[0]
    k = radii.shape[1]
    pa0 = pa[0]
    pa1 = pa[1]
    gx = pb[0] - pa0
    gy = pb[1] - pa1
    g2 = gx * gx + gy * gy
    lo = np.empty(k)
    hi = np.empty(k)
    max_cols = 0
    for i in range(n):
        ox = o[i, 0]
        oy = o[i, 1]
        vax = pa0 - ox
        vay = pa1 - oy
        vbx = pb[0] - ox
        vby = pb[1] - oy
        la = math.hypot(vax, vay)
        lb = math.hypot(vbx, vby)
        ratio = la / max(la + lb, 1e-12)
        bis_x = pa0 + gx * ratio
        bis_y = pa1 + gy * ratio
        ref = math.atan2(bis_y - oy, bis_x - ox)
        ang_a = _wrap(math.atan2(vay, vax) - ref)
        ang_b = _wrap(math.atan2(vby, vbx) - ref)
        full_lo = min(ang_a, ang_b)
        full_hi = max(ang_a, ang_b)
        reach_max = max(la, lb)
        la_safe = max(la, 1e-12)
        lb_safe = max(lb, 1e-12)
        cab = vax * vby - vay * vbx
        qx = pa0 - ox
        qy = pa1 - oy
        blocked = False
        m = 0
        for j in range(k):
            if not active[i, j]:
                continue
            r = radii[i, j]
            wx = c_x[i, j] - ox
            wy = c_y[i, j] - oy
            d = math.sqrt(wx * wx + wy * wy)
            if d <= r:
                blocked = True
                continue
            if not d <= reach_max + r:
                continue
            caw = vax * wy - vay * wx
            cwb = wx * vby - wy * vbx
            inside = (caw * cab >= 0) and (cwb * cab >= 0)
            near_a = abs(caw) / la_safe if vax * wx + vay * wy > 0 else d
            near_b = abs(cwb) / lb_safe if vbx * wx + vby * wy > 0 else d
            if not (inside or near_a <= r or near_b <= r):
                continue
            # a circle reaching into the cone: its covered range
            cx = wx + ox
            cy = wy + oy
            half = math.asin(min(max(r / d, 0.0), 1.0))
            theta = math.atan2(wy, wx)
            t_len = math.sqrt(max(d * d - r * r, 0.0))
            fx = cx - pa0
            fy = cy - pa1
            proj = (fx * gx + fy * gy) / g2
            perp2 = max(fx * fx + fy * fy - proj * proj * g2, 0.0)
            chord = math.sqrt(max(r * r - perp2, 0.0) / g2)
            hits_goal = (r * r >= perp2) and (proj + chord >= 0) and (proj - chord <= 1)
            a_r = theta + -1.0 * half
            a_l = theta + 1.0 * half
            if hits_goal:
                # a tangent point behind the goal line is replaced by the circle ∩ goal point
                # nearest to it
                s1 = min(max(proj - chord, 0.0), 1.0)
                s2 = min(max(proj + chord, 0.0), 1.0)
                i1x = pa0 + s1 * gx
                i1y = pa1 + s1 * gy
                i2x = pa0 + s2 * gx
                i2y = pa1 + s2 * gy
                for side in range(2):
                    h_ang = a_r if side == 0 else a_l
                    tx = ox + t_len * math.cos(h_ang)
                    ty = oy + t_len * math.sin(h_ang)
                    ex = tx - ox
                    ey = ty - oy
                    den = ex * gy - ey * gx
                    if abs(den) > 1e-12:
                        u = (qx * gy - qy * gx) / den
                        v = (qx * ey - qy * ex) / den
                        if u > 0 and u < 1 and v >= 0 and v <= 1:
                            d1x = i1x - tx
                            d1y = i1y - ty
                            d2x = i2x - tx
                            d2y = i2y - ty
                            if math.sqrt(d1x * d1x + d1y * d1y) <= math.sqrt(d2x * d2x + d2y * d2y):
                                nx, ny = i1x, i1y
                            else:
                                nx, ny = i2x, i2y
                            h_ang = math.atan2(ny - oy, nx - ox)
                    if side == 0:
                        a_r = h_ang
                    else:
                        a_l = h_ang
            e1 = _wrap(a_r - ref)
            e2 = _wrap(a_l - ref)
            mid = 0.5 * (e1 + e2)
            wd = abs(e2 - e1)
            # insertion into the row's list sorted by the left edge (a few circles)
            if wd > 0 and wd < math.pi:
                c_lo = mid - 0.5 * wd
                c_hi = mid + 0.5 * wd
            else:
                c_lo = math.inf
                c_hi = math.inf
            p = m
            while p > 0 and lo[p - 1] > c_lo:
                lo[p] = lo[p - 1]
                hi[p] = hi[p - 1]
                p -= 1
            lo[p] = c_lo
            hi[p] = c_hi
            m += 1
        max_cols = max(max_cols, m)
        n_cov = 0
        for j in range(m):
            if lo[j] < math.inf:
                n_cov += 1
        ref_out[i] = ref
        full_width[i] = 0.0 if blocked else full_hi - full_lo
        reach = -math.inf
        top = 0.0
        n_out = offset.shape[1]
        for g in range(n_out):
            ok = False
            g_lo = 0.0
            g_hi = 0.0
            if g <= n_cov and not blocked:
                start = full_lo if g == 0 else reach
                end = lo[g] if g < n_cov else full_hi
                g_lo = max(start, full_lo)
                g_hi = min(end, full_hi)
                ok = g_hi > g_lo + 1e-12
            if g < m:
                h = hi[g]
                if h < math.inf and h > reach:
                    reach = h
            if not ok:
                offset[i, g] = 0.0
                width[i, g] = 0.0
                valid[i, g] = False
                score[i, g] = 0.0
                target[i, g, 0] = 0.0
                target[i, g, 1] = 0.0
                continue
            off = 0.5 * (g_lo + g_hi)
            w = g_hi - g_lo
            offset[i, g] = off
            width[i, g] = w
            valid[i, g] = True
            score[i, g] = min(w / goal_angle, 1.0)
            top = max(top, score[i, g])
            ray = ref + off
            rx = math.cos(ray)
            ry = math.sin(ray)
            den = rx * gy - ry * gx
            u = (qx * gy - qy * gx) / den if abs(den) > 1e-12 else 0.0
            target[i, g, 0] = ox + u * rx
            target[i, g, 1] = oy + u * ry
        best[i] = top
    return max_cols


@njit
def finisher_samples_kernel(
    targets: FloatArray, params: FloatArray, rows: IntArray, i_row: IntArray, points: FloatArray
) -> tuple[int, int]:
    """The finisher's dribbling samples (spec §9.7, :class:`FinisherShape` approximation).

    ``targets`` (n, 2); ``params``: half_length, y_min, side_band, x_max, front_band,
    corner_radius, on_shape_tolerance, sampling_step, max_dribbling_length. Writes the passes
    whose target lies on its shape into ``rows`` (n,), and per sample along the shape within
    the dribbling length of the target its owner (index into ``rows``) into ``i_row`` and its
    point into ``points``; these must hold every sample (``n · (ceil(max length / step) + 1)``,
    see :func:`finisher_capacity`). Returns (number of rows, number of samples).
    """
    hl = params[0]
    y_min = params[1]
    side_band = params[2]
    x_max = params[3]
    front_band = params[4]
    corner_max = params[5]
    tol = params[6]
    step = params[7]
    max_len = params[8]
    n_rows = 0
    n_pts = 0
    for i in range(targets.shape[0]):
        px = targets[i, 0]
        py = targets[i, 1]
        ay = abs(py)
        w = min(max(ay, y_min), y_min + side_band)
        x1 = min(max(px, x_max - front_band), x_max)
        rc = min(corner_max, min(w, hl - x1))
        d_side = math.hypot(px - min(max(px, x1 + rc), hl), ay - w)
        d_front = math.hypot(px - x1, ay - min(max(ay, 0.0), w - rc))
        cx = x1 + rc
        cy = w - rc
        d_arc = math.inf
        if px <= cx and ay >= cy:
            d_arc = abs(math.hypot(px - cx, ay - cy) - rc)
        if not min(min(d_side, d_front), d_arc) <= tol:
            continue
        side = hl - x1 - rc
        length = 2 * side + 2 * (w - rc) + math.pi * rc
        arc = 0.5 * math.pi * rc
        front = 2 * (w - rc)
        b1 = side
        b2 = side + arc
        b3 = side + arc + front
        b4 = side + 2 * arc + front
        rc_safe = max(rc, 1e-9)
        j = 0
        while True:
            s = j * step
            if not s <= length:
                break
            j += 1
            if s < b1:
                x = hl - s
                y = -w + 0.0 * s
            elif s < b2:
                phi = -0.5 * math.pi - (s - b1) / rc_safe
                x = x1 + rc + rc * math.cos(phi)
                y = -w + rc + rc * math.sin(phi)
            elif s < b3:
                x = x1
                y = -w + rc + (s - b2)
            elif s < b4:
                phi = math.pi - (s - b3) / rc_safe
                x = x1 + rc + rc * math.cos(phi)
                y = w - rc + rc * math.sin(phi)
            else:
                x = x1 + rc + (s - b4)
                y = w + 0.0 * s
            ex = x - px
            ey = y - py
            if math.sqrt(ex * ex + ey * ey) <= max_len:
                i_row[n_pts] = n_rows
                points[n_pts, 0] = x
                points[n_pts, 1] = y
                n_pts += 1
        rows[n_rows] = i
        n_rows += 1
    return n_rows, n_pts


@njit
def redirect_kernel(
    src_best: FloatArray,
    score: FloatArray,
    valid: BoolArray,
    goal: FloatArray,
    source: FloatArray,
    target: FloatArray,
    params: FloatArray,
    out: FloatArray,
) -> None:
    """REDIRECT_GOAL_KICK (spec §9.6) per pass into ``out`` (n,).

    ``src_best`` (n,) the source's best range score; ``score``, ``valid`` (n, m) and ``goal``
    (n, m, 2) the target's uncovered ranges and their goal points; ``source``, ``target``
    (n, 2); ``params``: best improvement, min and max critical angle [rad]. The best over the
    valid ranges of ``min(relative(s − src_best, 0, best_improvement), s) · (1 −
    relative(angle, min, max))`` (0 if none).
    """
    best_imp = params[0]
    lo = params[1]
    hi = params[2]
    for i in range(score.shape[0]):
        ax = source[i, 0] - target[i, 0]
        ay = source[i, 1] - target[i, 1]
        na = math.sqrt(ax * ax + ay * ay)
        top = 0.0
        for g in range(score.shape[1]):
            if not valid[i, g]:
                continue
            s = score[i, g]
            gain = min((min(max(s - src_best[i], 0.0), best_imp) - 0.0) / (best_imp - 0.0), s)
            bx = goal[i, g, 0] - target[i, 0]
            by = goal[i, g, 1] - target[i, 1]
            nb = math.sqrt(bx * bx + by * by)
            angle = math.pi
            if na > 1e-9 and nb > 1e-9:
                angle = abs(math.atan2(ax * by - ay * bx, ax * bx + ay * by))
            reflect = 1.0 - (min(max(angle, lo), hi) - lo) / (hi - lo)
            top = max(top, reflect * gain)
        out[i] = top
