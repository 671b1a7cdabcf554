"""How passes are built (spec §6); the value types (paper §1.1) live in
:mod:`heuristics.pass_types` and are re-exported here, the kick maths in
:mod:`heuristics.kick_speeds`.

* :func:`create_pass` (one pass, DESIGN.md contract) and :func:`create_passes` (many at once,
  no Python loop per pass) implement the PassFactory of spec §6.2–6.3: straight passes get the
  speed that arrives at 3.2 m/s, reduced until the ball needs the minimum duration; chips the
  speed of touchdown 6 at the target, reduced to arrive at <= 2.5 m/s, then until the minimum
  duration. Rejections: ``duration + 0.01 < min_duration`` (straight), ``duration <
  min_duration`` (chip), receiving speed < 0.1 m/s (includes targets the ball never reaches).
* :func:`create_passes_to_targets` is the PassCreator of spec §6.4 (minimum duration from the
  receiver's bang-bang time, preparation time from the shooter's rotation, receive mode from
  the redirect angle), a straight and a chip pass per target.
* :class:`KickOrigin` is where and by whom the next kick happens (spec §6.1, §7.1).

The kick-speed searches are closed-form (:mod:`heuristics.kick_speeds`); with them (the default)
the batch creators evaluate every pass in compiled loops (:mod:`heuristics._passes_kernels`
over the model core).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics._passes_kernels import passes_to_targets_kernel
from heuristics.ball import BallParams
from heuristics.bang_bang import _rotation_time_trusted, bang_bang_2d_time
from heuristics.geometry import BALL_RADIUS
from heuristics.kick_speeds import (
    _ball_params,
    _chip_kick,
    _kick_model_args,
    _kick_speeds_compiled,
    chip_kick_speed,
    chip_speed_for_touchdown,
    chip_travel,
    flat_speed_for_distance,
    flat_travel,
    kick_travel,
    straight_kick_speed,
)
from heuristics.pass_types import (
    _DEFAULT_CREATION,
    ACCEPTED,
    CREATION_REJECTION_NAMES,
    REJECT_DEGENERATE,
    REJECT_DURATION,
    REJECT_RECEIVING_SPEED,
    KickOrigin,
    KickType,
    Pass,
    PassBatch,
    PassCreationConfig,
    ReceiveMode,
)
from heuristics.world import WorldState

__all__ = [
    "ACCEPTED",
    "CREATION_REJECTION_NAMES",
    "REJECT_DEGENERATE",
    "REJECT_DURATION",
    "REJECT_RECEIVING_SPEED",
    "KickOrigin",
    "KickType",
    "Pass",
    "PassBatch",
    "PassCreationConfig",
    "ReceiveMode",
    "chip_kick_speed",
    "chip_speed_for_touchdown",
    "chip_travel",
    "create_pass",
    "create_passes",
    "create_passes_to_targets",
    "flat_speed_for_distance",
    "flat_travel",
    "kick_travel",
    "receiver_arrival_times",
    "redirect_angle",
    "straight_kick_speed",
]

from heuristics._types import BoolArray, FloatArray, IntArray


def redirect_angle(
    sender: ArrayLike, receiver_pos: ArrayLike, receiver_target: ArrayLike
) -> FloatArray:
    """Angle between the incoming ball and the outgoing pass at the receiver (spec §6.4) [rad].

    ``|angle(sender - receiver_pos, receiver_target - receiver_pos)|`` in [0, pi]; pi where one
    of the vectors is (nearly) zero, so a ball at rest at the kick point means RECEIVE.
    Arrays (..., 2) broadcast; result (...).
    """
    pos = np.asarray(receiver_pos, dtype=np.float64)
    a = np.asarray(sender, dtype=np.float64) - pos
    b = np.asarray(receiver_target, dtype=np.float64) - pos
    cross = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    dot = np.sum(a * b, axis=-1)
    angle = np.abs(np.arctan2(cross, dot))
    zero = (np.linalg.norm(a, axis=-1) < 1e-6) | (np.linalg.norm(b, axis=-1) < 1e-6)
    result: FloatArray = np.where(zero, np.pi, angle)
    return result


def _index_array(value: ArrayLike, n: int, count: int, name: str) -> IntArray:
    arr = np.asarray(value)
    if arr.ndim == 0:
        arr = np.full(n, arr)
    if arr.shape != (n,) or (arr.size and not np.issubdtype(arr.dtype, np.integer)):
        raise ValueError(
            f"{name} must be robot indices of shape ({n},), got {arr.shape} {arr.dtype}"
        )
    if arr.size and (arr.min() < 0 or arr.max() >= count):
        raise ValueError(f"{name} must be valid rows of our_pos (0..{count - 1}), got {arr}")
    return arr.astype(np.int64)


def _float_array(value: ArrayLike, n: int, name: str, minimum: float = 0.0) -> FloatArray:
    arr = np.asarray(value, dtype=np.float64)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {arr.shape}")
    if not np.all(np.isfinite(arr)) or (arr.size and arr.min() < minimum):
        raise ValueError(f"{name} must be finite and >= {minimum}, got {arr}")
    return arr


def create_passes(
    world: WorldState,
    sources: ArrayLike,
    targets: ArrayLike,
    shooters: ArrayLike,
    receivers: ArrayLike,
    kicks: ArrayLike,
    min_durations: ArrayLike,
    preparation_times: ArrayLike,
    impact_times: ArrayLike = 0.0,
    config: PassCreationConfig | None = None,
    *,
    ball: BallParams | None = None,
    redirect: ArrayLike | None = None,
) -> tuple[PassBatch, NDArray[np.int8]]:
    """Build ``n`` passes at once (spec §6.2–6.3, ``PassFactory``), vectorised over passes.

    Args:
        world: the snapshot (kick speed caps from ``world.our_limits``; ball position for the
            receive mode).
        sources, targets: (n, 2) kick and reception points [m].
        shooters, receivers: (n,) robot rows of ``our_pos`` (scalars broadcast).
        kicks: (n,) ``KickType`` values (0 straight, 1 chip) or bools (True = chip).
        min_durations: (n,) minimum ball travel times [s].
        preparation_times: (n,) times before the kick [s] (stored in the pass).
        impact_times: (n,) time until the ball reaches ``sources`` (0 at rest) [s] (stored).
        config: creation parameters.
        ball: ball model parameters.
        redirect: (n,) bool receive modes; ``None`` decides by the redirect angle of the current
            ball position (spec §6.4: REDIRECT below ``max_redirect_angle``).

    Returns:
        ``(batch, reasons)``: the accepted passes in input order, and (n,) int8 codes (0 =
        accepted, ``i >= 1``: ``CREATION_REJECTION_NAMES[i - 1]``). Straight passes are rejected
        when ``duration + straight_duration_slack < min_duration``, chips when ``duration <
        min_duration``; both when the receiving speed is below ``min_receiving_speed`` (which
        includes targets the ball never reaches).
    """
    cfg = config or _DEFAULT_CREATION
    src = np.asarray(sources, dtype=np.float64)
    tgt = np.asarray(targets, dtype=np.float64)
    if src.ndim != 2 or src.shape[1] != 2 or not np.all(np.isfinite(src)):
        raise ValueError(f"sources must be finite points of shape (n, 2), got {src.shape}")
    n = src.shape[0]
    if tgt.shape != (n, 2) or not np.all(np.isfinite(tgt)):
        raise ValueError(f"targets must be finite points of shape ({n}, 2), got {tgt.shape}")
    shooter = _index_array(shooters, n, world.n_ours, "shooters")
    receiver = _index_array(receivers, n, world.n_ours, "receivers")
    kick_arr = np.asarray(kicks)
    if kick_arr.ndim == 0:
        kick_arr = np.full(n, kick_arr)
    if kick_arr.shape != (n,) or (kick_arr.size and not np.all((kick_arr == 0) | (kick_arr == 1))):
        raise ValueError(
            f"kicks must be ({n},) KickType values (0 straight, 1 chip) or bools, got {kick_arr}"
        )
    chip = kick_arr.astype(bool)
    min_dur = _float_array(min_durations, n, "min_durations")
    prep = _float_array(preparation_times, n, "preparation_times")
    impact = _float_array(impact_times, n, "impact_times")
    if redirect is None:
        redirect_arr = redirect_angle(world.ball_pos, src, tgt) < cfg.max_redirect_angle
    else:
        redirect_arr = np.asarray(redirect, dtype=bool)
        if redirect_arr.ndim == 0:
            redirect_arr = np.full(n, bool(redirect_arr))
        if redirect_arr.shape != (n,):
            raise ValueError(f"redirect must have shape ({n},), got {redirect_arr.shape}")
    return _create_passes_trusted(
        world, src, tgt, shooter, receiver, chip, min_dur, prep, impact, redirect_arr, cfg, ball
    )


def _create_passes_trusted(
    world: WorldState,
    src: FloatArray,
    tgt: FloatArray,
    shooter: IntArray,
    receiver: IntArray,
    chip: BoolArray,
    min_dur: FloatArray,
    prep: FloatArray,
    impact: FloatArray,
    redirect_arr: BoolArray,
    cfg: PassCreationConfig,
    ball: BallParams | None,
) -> tuple[PassBatch, NDArray[np.int8]]:
    """:func:`create_passes` for checked arrays (internal callers build them): ``src``,
    ``tgt`` finite (n, 2); ``shooter``, ``receiver`` int64 rows; ``chip``, ``redirect_arr``
    bool; ``min_dur``, ``prep``, ``impact`` finite >= 0, all (n,)."""
    n = src.shape[0]
    delta = tgt - src
    dist = np.hypot(delta[:, 0], delta[:, 1])
    cap_straight = min(cfg.max_kick_speed, world.our_limits.max_straight_kick)
    cap_chip = min(cfg.max_kick_speed, world.our_limits.max_chip_kick)
    speed, duration, recv_speed = np.zeros(n), np.zeros(n), np.zeros(n)
    p = _ball_params(ball)
    if cfg.kick_speed_search == "vectorised" and p.acc_roll > p.acc_slide:
        # the closed-form searches, one pass at a time in a compiled loop (same formulas)
        _kick_speeds_compiled(
            dist, chip, min_dur, cap_straight, cap_chip, cfg, p, speed, duration, recv_speed
        )
        straight_idx = chip_idx = np.zeros(0, dtype=np.intp)
    else:
        straight_idx = np.flatnonzero(~chip)
        chip_idx = np.flatnonzero(chip)
    if straight_idx.size:
        d_s = dist[straight_idx]
        v_s = straight_kick_speed(d_s, min_dur[straight_idx], cap_straight, cfg, ball)
        speed[straight_idx] = v_s
        duration[straight_idx], recv_speed[straight_idx] = flat_travel(d_s, v_s, ball)
    if chip_idx.size:
        v_c, t_c, s_c = _chip_kick(dist[chip_idx], min_dur[chip_idx], cap_chip, cfg, ball)
        speed[chip_idx], duration[chip_idx], recv_speed[chip_idx] = v_c, t_c, s_c

    slack = np.where(chip, 0.0, cfg.straight_duration_slack)
    reasons = np.zeros(n, dtype=np.int8)
    reasons[recv_speed < cfg.min_receiving_speed] = REJECT_RECEIVING_SPEED
    reasons[duration + slack < min_dur] = REJECT_DURATION
    reasons[dist < 1e-6] = REJECT_DEGENERATE

    keep = reasons == ACCEPTED
    unit = delta[keep] / np.where(dist[keep] > 0, dist[keep], 1.0)[:, None]
    v = speed[keep]
    horizontal = np.where(chip[keep], np.cos(cfg.chip_angle), 1.0) * v
    kick_vel = np.column_stack(
        [unit * horizontal[:, None], np.where(chip[keep], np.sin(cfg.chip_angle) * v, 0.0)]
    )
    batch = PassBatch(
        source=src[keep],
        target=tgt[keep],
        kick_vel=kick_vel,
        kick_speed=v,
        duration=duration[keep],
        receiving_speed=recv_speed[keep],
        shooter=shooter[keep],
        receiver=receiver[keep],
        redirect=redirect_arr[keep],
        preparation_time=prep[keep],
        impact_time=impact[keep],
    )
    return batch, reasons


def create_pass(
    world: WorldState,
    source: ArrayLike,
    target: ArrayLike,
    shooter: int,
    receiver: int,
    kick: KickType,
    min_duration: float,
    preparation_time: float,
    *,
    receive_mode: ReceiveMode | None = None,
    impact_time: float = 0.0,
    config: PassCreationConfig | None = None,
    ball: BallParams | None = None,
) -> Pass | None:
    """One pass (DESIGN.md contract; spec §6.2–6.3), or ``None`` when it is rejected.

    Args:
        world: the snapshot (kick speed caps, ball position for the receive mode).
        source, target: (2,) kick and reception points [m].
        shooter, receiver: rows of ``our_pos``.
        kick: ``KickType.STRAIGHT`` or ``KickType.CHIP``.
        min_duration: the ball must need at least this long [s] (straight: 0.01 s slack).
        preparation_time: time before the kick [s].
        receive_mode: ``None`` decides by the redirect angle (spec §6.4).
        impact_time: time until the ball reaches ``source`` [s] (0 at rest).
        config, ball: creation and ball parameters.

    See :func:`create_passes` for the many-passes version used by the pipeline.
    """
    if not isinstance(kick, KickType):
        raise ValueError(f"kick must be a KickType (STRAIGHT or CHIP), got {kick!r}")
    if receive_mode is not None and not isinstance(receive_mode, ReceiveMode):
        raise ValueError(f"receive_mode must be a ReceiveMode or None, got {receive_mode!r}")
    src = np.asarray(source, dtype=np.float64)
    tgt = np.asarray(target, dtype=np.float64)
    if src.shape != (2,) or tgt.shape != (2,):
        raise ValueError(f"source and target must have shape (2,), got {src.shape}, {tgt.shape}")
    for name, value in (("shooter", shooter), ("receiver", receiver)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
            raise ValueError(f"{name} must be a robot index (int), got {value!r}")
    batch, _ = create_passes(
        world,
        src[None],
        tgt[None],
        np.array([shooter]),
        np.array([receiver]),
        np.array([int(kick)]),
        np.array([min_duration], dtype=np.float64),
        np.array([preparation_time], dtype=np.float64),
        np.array([impact_time], dtype=np.float64),
        config,
        ball=ball,
        redirect=None if receive_mode is None else np.array([receive_mode is ReceiveMode.REDIRECT]),
    )
    return batch.get(0) if len(batch) else None


# --------------------------------------------------------------------------------------------
# PassCreator (spec §6.4): minimum duration, preparation time and receive mode per target.


def receiver_arrival_times(
    world: WorldState, origin: ArrayLike, targets: ArrayLike, receivers: ArrayLike
) -> FloatArray:
    """Bang-bang time [s] each receiver needs to its reception spot (spec §6.4), (k,).

    The spot lies ``center_to_dribbler + BALL_RADIUS`` behind the target, seen from ``origin``,
    so the receiver's dribbler meets the ball at the target.
    """
    o = np.asarray(origin, dtype=np.float64)
    tgt = np.asarray(targets, dtype=np.float64)
    recv = np.asarray(receivers, dtype=np.int64)
    if tgt.shape[0] == 0:
        return np.zeros(0)
    away = tgt - o
    norm = np.hypot(away[:, 0], away[:, 1])
    unit = away / np.where(norm > 1e-9, norm, 1.0)[:, None]
    dest = tgt + unit * (world.our_limits.center_to_dribbler + BALL_RADIUS)
    lim = world.our_limits
    return bang_bang_2d_time(world.our_pos[recv], dest, world.our_vel[recv], lim.v_max, lim.acc_max)


def create_passes_to_targets(
    world: WorldState,
    origin: KickOrigin,
    targets: ArrayLike,
    receivers: ArrayLike,
    config: PassCreationConfig | None = None,
    *,
    ball: BallParams | None = None,
    receiver_times: ArrayLike | None = None,
) -> tuple[PassBatch, NDArray[np.int8]]:
    """The pass creator of spec §6.4: a straight and a chip pass from ``origin`` per target.

    Per target: ``min_duration = max(t_receiver - impact_time + receiver_preparation_time,
    min_pass_duration)`` with ``t_receiver`` from :func:`receiver_arrival_times`; preparation
    time = the shooter's rotation time to the pass direction; REDIRECT when the redirect angle
    (current ball -> origin -> target) is below ``max_redirect_angle``.

    Args:
        world: the snapshot.
        origin: kick point, shooter and impact time.
        targets: (k, 2) reception points [m]; receivers: (k,) rows of ``our_pos``.
        receiver_times: (k,) precomputed :func:`receiver_arrival_times` (e.g. from the
            ``IsReachable`` filter, which plans the same trajectories), or ``None``.

    Returns:
        ``(batch, reasons)`` as :func:`create_passes`, for the ``2k`` requests ordered
        ``[target 0 straight, target 0 chip, target 1 straight, ...]``.
    """
    cfg = config or _DEFAULT_CREATION
    tgt = np.asarray(targets, dtype=np.float64).reshape(-1, 2)
    k = tgt.shape[0]
    recv = _index_array(receivers, k, world.n_ours, "receivers")
    if not 0 <= origin.shooter < world.n_ours:
        raise ValueError(f"origin.shooter={origin.shooter} is not a row of our_pos")
    if k == 0:
        return PassBatch.empty(), np.zeros(0, dtype=np.int8)
    o = origin.pos_array
    if receiver_times is None:
        t_recv = receiver_arrival_times(world, o, tgt, recv)
    else:
        t_recv = _float_array(receiver_times, k, "receiver_times")
    min_dur = np.maximum(
        t_recv - origin.impact_time + cfg.receiver_preparation_time, cfg.min_pass_duration
    )
    assert world.our_orientation is not None and world.our_angular_vel is not None
    lim = world.our_limits
    s = origin.shooter
    direction = np.arctan2(tgt[:, 1] - o[1], tgt[:, 0] - o[0])
    prep = _rotation_time_trusted(
        world.our_angular_vel[s], world.our_orientation[s], direction, lim.vel_max_w, lim.acc_max_w
    )
    redirect = redirect_angle(world.ball_pos, o, tgt) < cfg.max_redirect_angle
    p = _ball_params(ball)
    if cfg.kick_speed_search == "vectorised" and p.acc_roll > p.acc_slide:
        return _passes_to_targets_compiled(
            world, o, tgt, recv, min_dur, prep, redirect, s, origin, cfg, p
        )
    # (the arrays create_passes would check and convert: all finite, rows valid, kicks 0/1)
    return _create_passes_trusted(
        world,
        np.repeat(o[None, :], 2 * k, axis=0),
        np.repeat(tgt, 2, axis=0),
        np.full(2 * k, s, dtype=np.int64),
        np.repeat(recv, 2),
        np.tile(np.array([False, True]), k),
        np.repeat(min_dur, 2),
        np.repeat(prep, 2),
        np.full(2 * k, float(origin.impact_time)),
        np.repeat(redirect, 2),
        cfg,
        ball,
    )


def _passes_to_targets_compiled(
    world: WorldState,
    o: FloatArray,
    tgt: FloatArray,
    recv: IntArray,
    min_dur: FloatArray,
    prep: FloatArray,
    redirect: BoolArray,
    shooter: int,
    origin: KickOrigin,
    cfg: PassCreationConfig,
    ball: BallParams,
) -> tuple[PassBatch, NDArray[np.int8]]:
    """:func:`create_passes_to_targets`' straight and chip pass per target by
    :func:`heuristics._passes_kernels.passes_to_targets_kernel` (the values of
    :func:`_create_passes_trusted` on the interleaved requests, in one compiled pass)."""
    k = tgt.shape[0]
    n = 2 * k
    cap_straight = min(cfg.max_kick_speed, world.our_limits.max_straight_kick)
    cap_chip = min(cfg.max_kick_speed, world.our_limits.max_chip_kick)
    src, dst, kv = np.empty((n, 2)), np.empty((n, 2)), np.empty((n, 3))
    scalars, ints = np.empty((5, n)), np.empty((2, n), dtype=np.int64)
    flags, reasons = np.empty(n, dtype=np.bool_), np.empty(n, dtype=np.int8)
    m = passes_to_targets_kernel(
        np.ascontiguousarray(o, dtype=np.float64),
        np.ascontiguousarray(tgt, dtype=np.float64),
        np.ascontiguousarray(recv, dtype=np.int64),
        np.ascontiguousarray(min_dur, dtype=np.float64),
        np.ascontiguousarray(prep, dtype=np.float64),
        np.ascontiguousarray(redirect, dtype=np.bool_),
        int(shooter),
        float(origin.impact_time),
        *_kick_model_args(cfg, ball, cap_straight, cap_chip),
        np.array(
            [
                cfg.min_receiving_speed,
                cfg.straight_duration_slack,
                np.cos(cfg.chip_angle),
                np.sin(cfg.chip_angle),
            ]
        ),
        src,
        dst,
        kv,
        scalars,
        ints,
        flags,
        reasons,
    )
    batch = PassBatch(
        source=src[:m],
        target=dst[:m],
        kick_vel=kv[:m],
        kick_speed=scalars[0, :m],
        duration=scalars[1, :m],
        receiving_speed=scalars[2, :m],
        shooter=ints[0, :m],
        receiver=ints[1, :m],
        redirect=flags[:m],
        preparation_time=scalars[3, :m],
        impact_time=scalars[4, :m],
    )
    return batch, reasons
