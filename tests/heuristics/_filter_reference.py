"""Numpy reference formulations of ``IsReachable`` and ``NotReachingOurPenAreaSoon`` (the
code before their compiled kernels)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from heuristics.ball import BallParams
from heuristics.bang_bang import _sync_paths_trusted
from heuristics.filters import FilterConfig, FilterContext, _shared_ball_trajectory, reception_spots
from heuristics.geometry import segment_intersections
from heuristics.passes import PassBatch, chip_travel, flat_travel
from heuristics.world import GameState, WorldState

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


def is_reachable_reference(
    ctx: FilterContext, targets: FloatArray, receivers: NDArray[np.int64]
) -> tuple[BoolArray, FloatArray]:
    """The former numpy formulation of :func:`heuristics.filters.is_reachable` (same contract
    and result; see its docstring)."""
    w, cfg = ctx.world, ctx.config
    k = targets.shape[0]
    if k == 0:
        return np.zeros(0, dtype=bool), np.zeros(0)
    spots = reception_spots(w, ctx.origin.pos_array, targets)
    lim = w.our_limits
    paths = _sync_paths_trusted(
        w.our_pos[receivers], spots, w.our_vel[receivers], lim.v_max, lim.acc_max
    )
    total = paths.total_time
    total_max = float(total.max())
    n_samples = max(
        1, int(np.ceil((total_max - cfg.reachable_start_time) / cfg.reachable_time_step)) + 1
    )
    times = cfg.reachable_start_time + cfg.reachable_time_step * np.arange(n_samples)
    t = np.minimum(times[None, :], total[:, None])  # (k, m): the end is sampled at rest
    px, py = paths.positions(t)  # (k, m) each
    ok = _path_in_allowed_area(ctx, px, py)
    # other robots, predicted with constant velocity; opponents only count for the first
    # ``reachable_opponent_horizon`` seconds. Only (target, robot) pairs whose bounding boxes
    # (sampled path / the robot's swept positions, grown by the clearance) overlap are
    # sampled; the others cannot collide.
    robots, vels, opponent, rows = ctx._robot_table
    if rows.size:
        clear = cfg.reachable_robot_clearance
        t_end = min(float(times[-1]), total_max)  # = t.max(): t[i, j] = min(times[j], total[i])
        sweep = np.where(opponent, min(t_end, cfg.reachable_opponent_horizon), t_end)
        far_end = robots + vels * sweep[:, None]
        r_lo, r_hi = np.minimum(robots, far_end) - clear, np.maximum(robots, far_end) + clear
        # per coordinate: reducing (k, m, 2) over its middle axis is ~9x slower in numpy
        near = (px.min(axis=1)[:, None] <= r_hi[None, :, 0]) & (
            px.max(axis=1)[:, None] >= r_lo[None, :, 0]
        )
        near &= py.min(axis=1)[:, None] <= r_hi[None, :, 1]
        near &= py.max(axis=1)[:, None] >= r_lo[None, :, 1]
        near &= rows != receivers[:, None]  # (k, n)
        ti, ri = np.nonzero(near)
        if ti.size:
            tt = t[ti]  # (P, m)
            rx = robots[ri, 0, None] + vels[ri, 0, None] * tt
            ry = robots[ri, 1, None] + vels[ri, 1, None] * tt
            d2 = (px[ti] - rx) ** 2 + (py[ti] - ry) ** 2
            hit = d2 < clear * clear
            # (the horizon is inclusive; 1e-9 absorbs the rounding of 0.1 + 0.05 j)
            hit &= ~(opponent[ri, None] & (tt > cfg.reachable_opponent_horizon + 1e-9))
            collided = np.zeros(k, dtype=bool)
            collided[ti[np.any(hit, axis=1)]] = True
            ok &= ~collided[:, None]
    if w.ball_speed > 1e-6 or w.ball_z > 1e-3 or abs(w.ball_vel_z) > 1e-3:
        # t[i, j] is times[j] or total[i]: evaluate the ball at those m + k times only (the
        # model is elementwise in t, so the values are the same as at t itself), in one call
        ball_traj = _shared_ball_trajectory(w, ctx.ball)
        at = ball_traj.pos_at(np.concatenate([times, total]))
        m = times.shape[0]
        early = times[None, :] < total[:, None]
        bx = np.where(early, at[None, :m, 0], at[m:, 0, None])
        by = np.where(early, at[None, :m, 1], at[m:, 1, None])
        dx, dy = px - bx, py - by
    else:
        dx, dy = px - w.ball_pos[0], py - w.ball_pos[1]
    keep_away = w.game_state in (GameState.STOP, GameState.FREE_KICK_THEM, GameState.KICKOFF_THEM)
    clearance = cfg.reachable_stop_clearance if keep_away else cfg.reachable_ball_clearance
    ok &= dx * dx + dy * dy >= clearance**2
    result: BoolArray = np.all(ok, axis=-1)
    return result, total


def _path_in_allowed_area(ctx: FilterContext, px: FloatArray, py: FloatArray) -> BoolArray:
    """IsReachable's area rules for sampled points (x, y arrays of one shape): inside the field
    plus boundary grown by ``reachable_border_margin``, outside our penalty area grown by
    ``reachable_our_area_margin`` and theirs grown by the game-state margin.

    The same comparisons as ``Rect.contains``; the field rectangle and the areas' y ranges are
    symmetric about 0 (``[-h, h]`` exactly), where ``-h <= v <= h`` is ``|v| <= h``."""
    border, ours, theirs = ctx._reachable_rects
    ay = np.abs(py)
    if border.x_min == -border.x_max and border.y_min == -border.y_max:
        ok = (np.abs(px) <= border.x_max) & (ay <= border.y_max)
    else:  # (every Field is centred; kept for safety)
        ok = (px >= border.x_min) & (px <= border.x_max)
        ok &= (py >= border.y_min) & (py <= border.y_max)
    for area in (ours, theirs):
        if area.y_min == -area.y_max:
            inside = (px >= area.x_min) & (px <= area.x_max) & (ay <= area.y_max)
        else:
            inside = (px >= area.x_min) & (px <= area.x_max)
            inside &= (py >= area.y_min) & (py <= area.y_max)
        ok &= ~inside
    return ok


def not_reaching_our_penalty_area_soon_reference(
    world: WorldState,
    batch: PassBatch,
    config: FilterConfig | None = None,
    *,
    ball: BallParams | None = None,
    chip_angle: float = float(np.pi / 4),
) -> BoolArray:
    """Spec §8.3: keep a pass unless the ball reaches our penalty area in under
    ``min_pass_duration_until_reaching_penalty_area``, (n,) bool.

    The half-line from the current ball position through the target is intersected with the
    three field-side edges of our penalty area; the kick's travel time to each crossing decides.
    Quirk fix: chip passes are timed with the chip model (``chip_model_for_pen_area_timing``).
    """
    cfg = config or FilterConfig()
    n = len(batch)
    if n == 0:
        return np.zeros(0, dtype=bool)
    fld = world.field
    b = world.ball_pos
    direction = batch.target - b
    norm = np.hypot(direction[:, 0], direction[:, 1])
    reach = 2.0 * float(np.hypot(fld.length, fld.width)) + 1.0
    far = b + direction / np.where(norm > 1e-9, norm, 1.0)[:, None] * reach
    segs = fld.our_penalty_area.perimeter_segments  # (3, 2, 2)
    s, _, hit = segment_intersections(b, far[:, None, :], segs[None, :, 0], segs[None, :, 1])
    hit &= (norm > 1e-9)[:, None]
    result: BoolArray = np.ones(n, dtype=bool)
    # only the crossings decide, and every step below is elementwise: time those alone
    row, edge = np.nonzero(hit)
    if row.size == 0:
        return result
    crossing = b + s[row, edge, None] * (far[row] - b)  # (h, 2)
    src = batch.source[row]
    dist = np.hypot(crossing[:, 0] - src[:, 0], crossing[:, 1] - src[:, 1])
    speed = batch.kick_speed[row]
    t, _ = flat_travel(dist, speed, ball)
    chip = batch.is_chip[row]
    if cfg.chip_model_for_pen_area_timing and chip.any():
        t_chip, _ = chip_travel(dist, speed, ball, chip_angle)
        t = np.where(chip, t_chip, t)
    result[row[t < cfg.min_pass_duration_until_reaching_penalty_area]] = False
    return result
