"""Compiled kernels of the pass creator's kick speeds (:mod:`heuristics.passes`).

The closed-form kick-speed searches (straight ``minTravel``, chip ``maxEnd`` and ``minTravel``,
spec §6.5) one pass at a time, with the ball models of the core (:mod:`heuristics._core.flat`,
:mod:`heuristics._core.chip`): :func:`kick_speeds_kernel` gives every pass's kick speed,
travel time and arrival speed, :func:`passes_to_targets_kernel` whole passes to targets.

``flat`` parameter vector: acc_slide, acc_roll, inertia_distribution. ``chip`` tables: the
per-unit-speed hop tables of :func:`heuristics.kick_speeds._chip_tables` (thresholds, cumulative
times, cumulative distances, hop speeds), each ``(_MAX_HOPS + 1,)``.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from heuristics._core.chip import search as chip_search
from heuristics._core.chip import travel as chip_travel
from heuristics._core.flat import min_travel as flat_min_travel
from heuristics._core.flat import speed_for_distance as flat_speed_for_distance
from heuristics._core.flat import travel as flat_travel
from heuristics._jit import njit
from heuristics._types import BoolArray, FloatArray


@njit
def kick_speeds_kernel(
    dist: FloatArray,
    chip: BoolArray,
    min_dur: FloatArray,
    flat: FloatArray,
    straight_params: FloatArray,
    chip_params: FloatArray,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
    speed: FloatArray,
    duration: FloatArray,
    recv_speed: FloatArray,
) -> None:
    """Kick speed, travel time and arrival speed of every pass (n,), as
    ``_create_passes_trusted`` computes them with the default closed-form searches.

    ``straight_params``: receiving_speed_straight, straight cap. ``chip_params``: the chip's
    first-guess factor ``f·cos·sin`` of :func:`heuristics.passes.chip_speed_for_touchdown`,
    gravity, receiving_speed_chip, chip cap.
    """
    n = dist.shape[0]
    a_r = flat[1]
    ve = straight_params[0]
    cap_s = straight_params[1]
    n_chip = 0
    for i in range(n):
        if chip[i]:
            n_chip += 1
            continue
        d = dist[i]
        desired = flat_speed_for_distance(d, ve, flat)
        v = flat_min_travel(d, desired, min_dur[i], flat)
        v = min(v, cap_s)
        speed[i] = v
        duration[i], recv_speed[i] = flat_travel(d, v, flat)
    if n_chip == 0:
        return
    idx = np.empty(n_chip, dtype=np.int64)
    m = 0
    for i in range(n):
        if chip[i]:
            idx[m] = i
            m += 1
    factor = chip_params[0]
    g = chip_params[1]
    cap_c = chip_params[3]
    d_c = np.empty(n_chip)
    v_c = np.empty(n_chip)
    t_c = np.empty(n_chip)
    s_c = np.empty(n_chip)
    goal = np.empty(n_chip)
    t_min = np.empty(n_chip)
    for q in range(n_chip):
        d = dist[idx[q]]
        d_c[q] = d
        v = math.sqrt(d * g / 2.0 / factor)
        v_c[q] = v
        t_c[q], s_c[q] = chip_travel(d, v, a_r, v_thr, cum_t, cum_d, hop_v)
        goal[q] = chip_params[2]
        t_min[q] = min_dur[idx[q]]
    chip_search(d_c, v_c, t_c, s_c, goal, a_r, v_thr, cum_t, cum_d, hop_v, False)
    chip_search(d_c, v_c, t_c, s_c, t_min, a_r, v_thr, cum_t, cum_d, hop_v, True)
    for q in range(n_chip):
        i = idx[q]
        if v_c[q] > cap_c:
            v = min(v_c[q], cap_c)
            speed[i] = v
            duration[i], recv_speed[i] = chip_travel(d_c[q], v, a_r, v_thr, cum_t, cum_d, hop_v)
        else:
            speed[i] = v_c[q]
            duration[i] = t_c[q]
            recv_speed[i] = s_c[q]


@njit
def passes_to_targets_kernel(
    origin: FloatArray,
    targets: FloatArray,
    receivers: NDArray[np.int64],
    min_dur: FloatArray,
    prep: FloatArray,
    redirect: BoolArray,
    shooter: int,
    impact: float,
    flat: FloatArray,
    straight_params: FloatArray,
    chip_params: FloatArray,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
    creation: FloatArray,
    out_src: FloatArray,
    out_tgt: FloatArray,
    out_kv: FloatArray,
    out_s: FloatArray,
    out_i: NDArray[np.int64],
    out_b: BoolArray,
    reasons: NDArray[np.int8],
) -> int:
    """A straight and a chip pass from ``origin`` (2,) per target (k, 2), as
    ``create_passes_to_targets`` builds them (requests ordered target 0 straight, target 0
    chip, target 1 straight, ...), with the default closed-form kick speeds.

    ``receivers``, ``min_dur``, ``prep``, ``redirect`` (k,) per target; ``creation``:
    min_receiving_speed, straight_duration_slack, cos and sin of the chip angle. Writes the
    (2k,) ``reasons`` (0 accepted, else the rejection code) and, for the m accepted passes in
    order, ``out_src``, ``out_tgt`` (2k, 2), ``out_kv`` (2k, 3) the kick velocity, ``out_s``
    (5, 2k) rows kick speed, duration, receiving speed, preparation time, impact time,
    ``out_i`` (2, 2k) rows shooter, receiver and ``out_b`` (2k,) redirect. Returns m.
    """
    k = targets.shape[0]
    n = 2 * k
    dist = np.empty(n)
    chip = np.empty(n, dtype=np.bool_)
    t_min = np.empty(n)
    for i in range(n):
        j = i // 2
        dx = targets[j, 0] - origin[0]
        dy = targets[j, 1] - origin[1]
        dist[i] = math.hypot(dx, dy)
        chip[i] = i % 2 == 1
        t_min[i] = min_dur[j]
    speed = np.zeros(n)
    duration = np.zeros(n)
    recv_speed = np.zeros(n)
    kick_speeds_kernel(
        dist,
        chip,
        t_min,
        flat,
        straight_params,
        chip_params,
        v_thr,
        cum_t,
        cum_d,
        hop_v,
        speed,
        duration,
        recv_speed,
    )
    min_recv = creation[0]
    slack_straight = creation[1]
    cos_a = creation[2]
    sin_a = creation[3]
    m = 0
    for i in range(n):
        j = i // 2
        slack = 0.0 if chip[i] else slack_straight
        code = 0
        if recv_speed[i] < min_recv:
            code = 2
        if duration[i] + slack < t_min[i]:
            code = 1
        if dist[i] < 1e-6:
            code = 3
        reasons[i] = code
        if code != 0:
            continue
        dx = targets[j, 0] - origin[0]
        dy = targets[j, 1] - origin[1]
        safe = dist[i] if dist[i] > 0 else 1.0
        v = speed[i]
        horizontal = (cos_a if chip[i] else 1.0) * v
        out_src[m, 0] = origin[0]
        out_src[m, 1] = origin[1]
        out_tgt[m, 0] = targets[j, 0]
        out_tgt[m, 1] = targets[j, 1]
        out_kv[m, 0] = dx / safe * horizontal
        out_kv[m, 1] = dy / safe * horizontal
        out_kv[m, 2] = sin_a * v if chip[i] else 0.0
        out_s[0, m] = v
        out_s[1, m] = duration[i]
        out_s[2, m] = recv_speed[i]
        out_s[3, m] = prep[j]
        out_s[4, m] = impact
        out_i[0, m] = shooter
        out_i[1, m] = receivers[j]
        out_b[m] = redirect[j]
        m += 1
    return m


@njit
def flat_travel_many(
    d: FloatArray, v: FloatArray, flat: FloatArray, t_out: FloatArray, s_out: FloatArray
) -> None:
    """:func:`heuristics._core.flat.travel` per element of ``d``, ``v`` (n,) into ``t_out``,
    ``s_out`` (n,)."""
    for i in range(d.shape[0]):
        t_out[i], s_out[i] = flat_travel(d[i], v[i], flat)


@njit
def chip_travel_many(
    d: FloatArray,
    v: FloatArray,
    a_r: float,
    v_thr: FloatArray,
    cum_t: FloatArray,
    cum_d: FloatArray,
    hop_v: FloatArray,
    t_out: FloatArray,
    s_out: FloatArray,
) -> None:
    """:func:`heuristics._core.chip.travel` per element of ``d``, ``v`` (n,) into ``t_out``,
    ``s_out`` (n,)."""
    for i in range(d.shape[0]):
        t_out[i], s_out[i] = chip_travel(d[i], v[i], a_r, v_thr, cum_t, cum_d, hop_v)


@njit
def flat_speed_for_distance_many(
    d: FloatArray, ve: FloatArray, flat: FloatArray, out: FloatArray
) -> None:
    """:func:`heuristics._core.flat.speed_for_distance` per element (n,) into ``out``."""
    for i in range(d.shape[0]):
        out[i] = flat_speed_for_distance(d[i], ve[i], flat)
