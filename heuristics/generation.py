"""Pass generation (paper §2.1, spec §7): kick origins, receivers, target sampling, passes.

One call of :func:`generate_passes` per kick origin does what the reference's PassGenerator
does in a frame: build each receiver's generation circle (the reachable area of a *stopping*
robot within the approximate pass time), collect candidate targets (previously selected
target(s), previous good targets, the circle centre, random fill with minimum spacing), run
the point checks of :mod:`heuristics.filters`, create a straight and a chip pass per surviving
target (:func:`heuristics.passes.create_passes_to_targets`) and drop passes that reach our
penalty area too soon. All randomness comes from the ``rng`` argument; the previous frame's
results are plain arguments (``previous_selected``, ``previous_rated`` +
``previous_interception``), never globals.

The stages are also callable one by one (:func:`kick_origins`, :func:`considered_receivers`,
:func:`generation_circles`, :func:`candidate_targets`), as the pipeline does.

Kick origin of a rolling ball (the reference takes ball interceptions from elsewhere): the
earliest point of the ball's trajectory that the shooter reaches in time with a bang-bang move
(:func:`interception`); with no ``ball_handler`` the field player who gets there first is the
shooter, so a pass in progress makes its receiver the shooter who redirects.

Paper §2's regeneration of eliminated candidates is done by the pipeline (whole extra draws,
``PipelineConfig.retry``); ``GenerationConfig.refill_rejected_targets`` offers an in-draw
variant (random targets failing the cheap point checks are replaced by further draws).

Quirk fix (spec §7.3 [QUIRK]): the generation-circle horizon ``t`` is clamped at 0 (the
reference lets it go negative for receivers very close to the kick origin).

Speed: the candidate lists and the kick-origin interception search run as compiled loops
(:mod:`heuristics._generation_kernels`, numba), tested against the numpy formulations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from heuristics._generation_kernels import (
    candidate_lists_kernel,
    first_interception_kernel,
    interception_spots_kernel,
)
from heuristics._types import FloatArray, IntArray
from heuristics.ball import BallParams
from heuristics.bang_bang import _times_2d
from heuristics.filters import (
    PASSED,
    FilterConfig,
    FilterContext,
    _shared_ball_trajectory,
    count_rejections,
    not_reaching_our_penalty_area_soon,
    passes_cheap_checks,
    run_point_checks,
)
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS
from heuristics.kick_speeds import (
    _ball_params,
    _kick_speeds_compiled,
    flat_travel,
    straight_kick_speed,
)
from heuristics.moving_robot import _stopping_horizon_trusted
from heuristics.pass_types import (
    CREATION_REJECTION_NAMES,
    KickOrigin,
    Pass,
    PassBatch,
    PassCreationConfig,
)
from heuristics.passes import create_passes_to_targets
from heuristics.validation import check_numbers
from heuristics.world import WorldState

CodeArray = NDArray[np.int8]

TARGET_PREVIOUS_SELECTED = 0
"""Target kind: the target of a pass selected in the previous frame."""
TARGET_PREVIOUS_GOOD = 1
"""Target kind: a target of the previous frame's rated passes (best interception first)."""
TARGET_CENTER = 2
"""Target kind: the centre of the receiver's generation circle."""
TARGET_RANDOM = 3
"""Target kind: a random point of the circle."""

_KIND_CODES = np.array([TARGET_PREVIOUS_GOOD, TARGET_CENTER, TARGET_RANDOM], dtype=np.int64)


@dataclass(frozen=True)
class GenerationConfig:
    """Generation parameters (spec §7), SI units."""

    max_bot_horizon: float = 2.0
    """Generation-circle horizon cap [s]."""
    relative_bot_horizon: float = 0.9
    """Factor on the horizon."""
    min_slack_time: float = 0.15
    """Subtracted from the approximate pass time [s]."""
    max_new_targets_per_bot: int = 6
    """Per-receiver list size (previous good + centre + random)."""
    max_old_targets: int = 3
    """Previous good targets taken per receiver."""
    max_random_draws: int = 15
    """Random draws per receiver (accepted or not)."""
    min_distance_between_targets: float = 0.05
    """Random targets keep this distance to every target of the receiver's list [m]."""
    ball_moving_threshold: float = 0.2
    """Ball faster than this [m/s]: the kick origin is the shooter's interception point."""
    interception_time_step: float = 0.1
    """Sampling step of the ball trajectory when looking for the interception [s] (the first
    feasible time is refined by interpolating the time slack between samples)."""
    max_interception_time: float = 5.0
    """Interceptions later than this are not searched [s] (then: the last sample)."""
    kickable_our_area_margin: float = 0.18
    """The ball cannot be kicked in/behind our penalty area grown by this (2 robot radii)."""
    kickable_their_area_margin: float = 0.0215
    """... nor in/behind their penalty area grown by this (ball radius)."""
    refill_rejected_targets: bool = False
    """Off (default): the release's behaviour (spec §7.4), failed candidates keep their slot.
    On: random draws that fail the cheap point checks take no slot, so drawing goes on (within
    ``max_random_draws``) until the receiver has ``max_new_targets_per_bot`` viable targets (a
    per-receiver reading of paper §2's "new candidates are generated until a predefined number
    of viable options is reached"; ``IsReachable`` failures still keep their slot). The
    pipeline implements that sentence as whole extra draws (``PipelineConfig.retry``); this
    option is the in-draw alternative and needs ``filter_context``."""
    same_target_tolerance: float = 1e-6
    """Previous good targets closer than this to an already taken one are skipped [m] (the
    previous list holds a straight and a chip pass per target)."""

    def __post_init__(self) -> None:
        if not isinstance(self.refill_rejected_targets, bool):
            raise ValueError(
                "GenerationConfig.refill_rejected_targets must be a bool, "
                f"got {self.refill_rejected_targets!r}"
            )
        counts = ("max_new_targets_per_bot", "max_old_targets", "max_random_draws")
        check_numbers(self, "int >= 0", counts)
        check_numbers(
            self,
            ">= 0",
            exclude=(*counts, "refill_rejected_targets", "interception_time_step"),
        )
        check_numbers(self, "> 0", ("interception_time_step",))


_DEFAULT_GENERATION = GenerationConfig()
_DEFAULT_CREATION = PassCreationConfig()
_DEFAULT_FILTERS = FilterConfig()


@dataclass(frozen=True, eq=False)
class GenerationCircles:
    """Generation circles of the receivers: ``receivers`` (k,), ``centers`` (k, 2) [m],
    ``radii`` (k,) [m] (radius includes the robot radius), ``horizons`` (k,) [s]."""

    receivers: IntArray
    centers: FloatArray
    radii: FloatArray
    horizons: FloatArray


@dataclass(frozen=True, eq=False)
class TargetCandidates:
    """Candidate targets: ``targets`` (k, 2) [m], ``receivers`` (k,), ``kinds`` (k,) int8
    (``TARGET_*``), in construction order."""

    targets: FloatArray
    receivers: IntArray
    kinds: CodeArray

    def __len__(self) -> int:
        return int(self.targets.shape[0])


@dataclass(frozen=True, eq=False)
class GenerationResult:
    """Output of :func:`generate_passes` for one kick origin.

    Attributes:
        origin: the kick origin.
        batch: the created passes that survived every check (straight before chip per target).
        circles: the receivers' generation circles.
        candidates: every candidate target.
        target_codes: (k,) point-check codes of the candidates (``filters.PASSED`` or an index
            into ``filters.FILTER_NAMES``).
        rejections: counts by rejection name (point checks, creation, pen-area timing).
    """

    origin: KickOrigin
    batch: PassBatch
    circles: GenerationCircles
    candidates: TargetCandidates
    target_codes: CodeArray
    rejections: dict[str, int] = field(default_factory=dict)

    @property
    def receiver_targets(self) -> dict[int, FloatArray]:
        """Candidate targets per receiver, {robot row: (m, 2)} (every receiver, maybe empty)."""
        c = self.candidates
        return {int(r): c.targets[c.receivers == r] for r in self.circles.receivers}


def _field_players(world: WorldState) -> IntArray:
    rows = np.arange(world.n_ours)
    if world.our_keeper is not None and world.n_ours > 1:
        rows = rows[rows != world.our_keeper]
    return rows


def _ball_can_be_kicked(world: WorldState, config: GenerationConfig) -> bool:
    """Spec §7.1: inside the field, not in/behind our area (+2 robot radii) or theirs (+ball)."""
    fld, b = world.field, world.ball_pos
    return bool(
        fld.is_inside(b)
        and not fld.in_our_penalty_area(b, config.kickable_our_area_margin, or_behind=True)
        and not fld.in_their_penalty_area(b, config.kickable_their_area_margin, or_behind=True)
    )


def interception(
    world: WorldState,
    robots: IntArray,
    config: GenerationConfig | None = None,
    *,
    ball: BallParams | None = None,
) -> tuple[int, float, FloatArray]:
    """Earliest interception of the moving ball by one of ``robots`` (design of this project;
    the reference takes interceptions from elsewhere, spec §7.1 / §14).

    The ball trajectory is sampled every ``interception_time_step`` up to
    ``max_interception_time`` (and its rest time) where it is low enough to intercept. A robot
    can intercept at sample ``t`` when its bang-bang time to the spot in front of the ball
    (its dribbler touching the ball, on the robot's side) is at most ``t``; the first such time
    is refined by linear interpolation of the slack ``t - t_robot`` to the previous sample.
    All robots and samples are solved in one batch. Without any feasible sample the robot that
    gets to the last sample first is chosen, with that arrival time.

    Returns ``(robot row, impact time [s], interception point (2,) [m])``.
    """
    cfg = config or _DEFAULT_GENERATION
    traj = _shared_ball_trajectory(world, ball)
    t_rest = float(np.asarray(traj.time_at_rest))
    horizon = min(cfg.max_interception_time, t_rest)
    times = np.arange(0.0, horizon, cfg.interception_time_step)
    times = np.append(times, horizon)
    pos = np.asarray(traj.pos_at(times))[:, :2]  # (m, 2)
    low = np.asarray(traj.is_interceptable_at(times))
    lim = world.our_limits
    r_pos = np.ascontiguousarray(world.our_pos[robots], dtype=np.float64)  # (c, 2)
    reach = lim.center_to_dribbler + BALL_RADIUS
    c, m = r_pos.shape[0], times.shape[0]
    spots = np.empty((c * m, 2))
    dist = np.empty((c, m))
    interception_spots_kernel(
        np.ascontiguousarray(pos, dtype=np.float64), r_pos, reach, spots, dist
    )
    # the world's own finite arrays: the checked entry (bang_bang_2d_time) is not needed
    t_robot = _times_2d(
        np.repeat(r_pos, m, axis=0),
        spots,
        np.repeat(world.our_vel[robots], m, axis=0),
        np.full(c * m, lim.v_max),
        np.full(c * m, lim.acc_max),
    ).reshape(c, m)
    # first feasible sample per robot (already touching the ball counts as reached), the
    # slack's zero crossing interpolated, the earliest robot (compiled: a few dozen tiny steps)
    low_c = np.ascontiguousarray(low, dtype=np.bool_)
    best, t_best, feasible = first_interception_kernel(
        times, low_c, np.ascontiguousarray(t_robot), dist, reach
    )
    if not feasible:
        return int(robots[best]), float(t_best), pos[-1].copy()
    point = np.asarray(traj.pos_at(t_best))[:2].astype(np.float64)
    return int(robots[best]), t_best, point


def kick_origins(
    world: WorldState,
    config: GenerationConfig | None = None,
    *,
    ball: BallParams | None = None,
) -> list[KickOrigin]:
    """Where the next kick happens (spec §7.1): usually one origin, empty if none.

    Ball slower than ``ball_moving_threshold``: the ball position (impact time 0, ``at_rest``),
    if it can be kicked there, by ``world.shooter``. Rolling ball: the earliest point on its
    trajectory where the shooter can intercept it (``world.ball_handler``, else the field player
    with the earliest interception; a pass in progress towards a teammate therefore makes that
    teammate the shooter who redirects), with the remaining ball time as impact time (see
    :func:`interception`).
    """
    cfg = config or _DEFAULT_GENERATION
    if world.n_ours == 0:
        return []
    if world.ball_speed <= cfg.ball_moving_threshold and world.ball_z <= 1e-3:
        shooter = world.shooter
        if shooter is None or not _ball_can_be_kicked(world, cfg):
            return []
        return [
            KickOrigin(pos=(float(world.ball_pos[0]), float(world.ball_pos[1])), shooter=shooter)
        ]
    robots = (
        np.array([world.ball_handler]) if world.ball_handler is not None else _field_players(world)
    )
    shooter, t_impact, point = interception(world, robots, cfg, ball=ball)
    return [
        KickOrigin(
            pos=(float(point[0]), float(point[1])),
            shooter=shooter,
            impact_time=t_impact,
            at_rest=False,
        )
    ]


def considered_receivers(world: WorldState, shooter: int | None) -> IntArray:
    """Our robots that may receive (spec §7.2): all except the keeper and the shooter."""
    rows = np.arange(world.n_ours, dtype=np.int64)
    keep = np.ones(world.n_ours, dtype=bool)
    if world.our_keeper is not None:
        keep[world.our_keeper] = False
    if shooter is not None:
        if not 0 <= shooter < world.n_ours:
            raise ValueError(f"shooter={shooter} is not a row of our_pos (0..{world.n_ours - 1})")
        keep[shooter] = False
    result: IntArray = rows[keep]
    return result


def generation_circles(
    world: WorldState,
    origin: KickOrigin,
    receivers: IntArray,
    config: GenerationConfig | None = None,
    creation: PassCreationConfig | None = None,
    *,
    ball: BallParams | None = None,
) -> GenerationCircles:
    """Spec §7.3: each receiver's reachable circle of a stopping robot within the horizon
    ``t = max(0, min(max_bot_horizon, T_approx + impact_time - min_slack_time) · 0.9)``.

    ``T_approx`` is the duration of a straight pass (no minimum duration) from the origin to the
    receiver's centre (+inf if it would be rejected). The circle starts at the receiver's kicker
    (``center_to_dribbler + ball radius`` ahead) with its velocity and own limits (braking at
    ``acc_max``), radius including the robot radius. Quirk fix (spec §7.3): ``t`` is clamped at
    0, so receivers right next to the origin get a circle of robot radius at their kicker
    instead of one shifted backwards.
    """
    cfg = config or _DEFAULT_GENERATION
    ccfg = creation or _DEFAULT_CREATION
    recv = np.asarray(receivers, dtype=np.int64).reshape(-1)
    if recv.size and (recv.min() < 0 or recv.max() >= world.n_ours):
        raise ValueError(f"receivers must be rows of our_pos (0..{world.n_ours - 1}), got {recv}")
    k = recv.shape[0]
    if k == 0:
        z = np.zeros(0)
        return GenerationCircles(recv, np.zeros((0, 2)), z, z)
    o = origin.pos_array
    pos = world.our_pos[recv]
    d = np.hypot(pos[:, 0] - o[0], pos[:, 1] - o[1])
    cap = min(ccfg.max_kick_speed, world.our_limits.max_straight_kick)
    p = _ball_params(ball)
    if ccfg.kick_speed_search == "vectorised" and p.acc_roll > p.acc_slide:
        # the closed forms of straight_kick_speed + flat_travel, compiled (same values)
        t_pass, v_recv, no_chip = np.empty(k), np.empty(k), np.zeros(k, dtype=np.bool_)
        v = np.empty(k)
        _kick_speeds_compiled(d, no_chip, np.zeros(k), cap, cap, ccfg, p, v, t_pass, v_recv)
    else:
        v = straight_kick_speed(d, np.zeros(k), cap, ccfg, ball)
        t_pass, v_recv = flat_travel(d, v, ball)
    rejected = (v_recv < ccfg.min_receiving_speed) | (d < 1e-6)
    t_pass = np.where(rejected, np.inf, t_pass)
    horizon = np.minimum(cfg.max_bot_horizon, t_pass + origin.impact_time - cfg.min_slack_time)
    horizon = np.maximum(horizon * cfg.relative_bot_horizon, 0.0)  # quirk fix: clamp at 0
    lim = world.our_limits
    kicker = world.kicker_pos(ours=True, margin=BALL_RADIUS)[recv]
    center, radius = _stopping_horizon_trusted(
        kicker, world.our_vel[recv], lim.v_max, lim.acc_max, lim.acc_max, ROBOT_RADIUS, 0.0, horizon
    )
    return GenerationCircles(recv, center, radius, horizon)


def _previous_good_targets(
    circles: GenerationCircles,
    config: GenerationConfig,
    previous_rated: PassBatch | None,
    previous_interception: FloatArray | None,
) -> list[FloatArray]:
    """Per receiver (in circle order) up to ``max_old_targets`` previous targets, (j, 2) each."""
    k = circles.receivers.shape[0]
    empty = [np.zeros((0, 2)) for _ in range(k)]
    if previous_rated is None or len(previous_rated) == 0 or config.max_old_targets == 0:
        return empty
    m = len(previous_rated)
    if previous_interception is None:
        raise ValueError("previous_interception is required with previous_rated")
    score = np.asarray(previous_interception, dtype=np.float64).reshape(-1)
    if score.shape != (m,):
        raise ValueError(f"previous_interception must have shape ({m},), got {score.shape}")
    order = np.argsort(-score, kind="stable")
    recv, tgt = previous_rated.receiver[order], previous_rated.target[order]
    result = []
    for i in range(k):
        rows = np.flatnonzero(recv == circles.receivers[i])
        if rows.size == 0:
            result.append(empty[i])
            continue
        cand = tgt[rows]
        inside = np.hypot(*(cand - circles.centers[i]).T) <= circles.radii[i]
        taken: list[FloatArray] = []
        for p in cand[inside]:
            if len(taken) >= config.max_old_targets:
                break
            if all(np.hypot(*(p - q)) > config.same_target_tolerance for q in taken):
                taken.append(p)
        result.append(np.array(taken).reshape(-1, 2))
    return result


def _cheap_viability(
    ctx: FilterContext, receivers: IntArray, fixed: FloatArray, dx: FloatArray, dy: FloatArray
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """Cheap point checks of the fixed targets (k, w, 2; NaN = padding) and draws (k, d)."""
    k, w = fixed.shape[:2]
    n_draw = dx.shape[1]
    pts = np.concatenate([fixed.reshape(-1, 2), np.stack([dx, dy], axis=-1).reshape(-1, 2)])
    owner = np.concatenate([np.repeat(receivers, w), np.repeat(receivers, n_draw)])
    pad = np.isnan(pts[:, 0])
    ok = np.zeros(pts.shape[0], dtype=bool)
    ok[~pad] = passes_cheap_checks(ctx, pts[~pad], owner[~pad])
    return ok[: k * w].reshape(k, w), ok[k * w :].reshape(k, n_draw)


def candidate_targets(
    circles: GenerationCircles,
    rng: np.random.Generator,
    config: GenerationConfig | None = None,
    *,
    previous_selected: Pass | Sequence[Pass] | None = None,
    previous_rated: PassBatch | None = None,
    previous_interception: FloatArray | None = None,
    filter_context: FilterContext | None = None,
) -> TargetCandidates:
    """Spec §7.4 candidate targets, in order: previously selected targets inside their
    receiver's current circle; then per receiver up to ``max_old_targets`` previous good targets
    (``previous_rated`` sorted by ``previous_interception`` descending), the circle centre and
    random points (up to ``max_random_draws`` draws until ``max_new_targets_per_bot``).

    Random points: angle uniform in [0, 2π), radius uniform in [0, 1) times the circle radius
    (denser near the centre, as in the reference); a draw is kept if it is at least
    ``min_distance_between_targets`` from every target already in the receiver's list. Every
    receiver consumes exactly ``2 · max_random_draws`` numbers from ``rng`` (angles, then radii,
    for all receivers at once), so the stream does not depend on acceptance.

    With ``filter_context`` and ``refill_rejected_targets`` (off by default), old
    targets, centres and draws are first run through the cheap point checks
    (:func:`heuristics.filters.passes_cheap_checks`): rejected ones stay in the output (so their
    rejections are counted and can be shown) but take no slot and impose no spacing, and a
    rejected draw does not stop the filling. Without a context: the release's behaviour.
    """
    cfg = config or _DEFAULT_GENERATION
    if not isinstance(rng, np.random.Generator):
        raise ValueError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    recv_all, centers, radii = circles.receivers, circles.centers, circles.radii
    k = recv_all.shape[0]
    targets: list[FloatArray] = []
    owners: list[int] = []
    kinds: list[int] = []
    counts: list[int] = []

    def add(points: FloatArray, receiver: int, kind: int) -> None:
        if points.shape[0]:
            targets.append(points)
            owners.append(receiver)
            kinds.append(kind)
            counts.append(points.shape[0])

    previous = (
        []
        if previous_selected is None
        else (
            [previous_selected] if isinstance(previous_selected, Pass) else list(previous_selected)
        )
    )
    receiver_rows = {int(r): i for i, r in enumerate(recv_all)}
    for p in previous:
        if not isinstance(p, Pass):
            raise ValueError(f"previous_selected must hold Pass objects, got {type(p).__name__}")
        i_or_none = receiver_rows.get(p.receiver)
        if i_or_none is not None:
            t = np.array(p.target, dtype=np.float64)
            c = centers[i_or_none]
            if np.hypot(t[0] - c[0], t[1] - c[1]) <= radii[i_or_none]:
                add(t[None], p.receiver, TARGET_PREVIOUS_SELECTED)

    old = _previous_good_targets(circles, cfg, previous_rated, previous_interception)
    n_draw = cfg.max_random_draws
    angle = rng.uniform(0.0, 2.0 * np.pi, (k, n_draw))
    scale = rng.random((k, n_draw))
    rad = scale * radii[:, None]
    dx = centers[:, 0, None] + rad * np.cos(angle)  # (k, n_draw)
    dy = centers[:, 1, None] + rad * np.sin(angle)
    # fixed part of each list: old targets then the centre (padded with NaN to one length)
    fixed_len = [o.shape[0] + 1 for o in old]
    width = max(fixed_len, default=1)
    fixed = np.full((k, width, 2), np.nan)
    for i in range(k):
        fixed[i, : fixed_len[i] - 1] = old[i]
        fixed[i, fixed_len[i] - 1] = centers[i]
    limit = cfg.max_new_targets_per_bot
    fixed_all = fixed  # (the output takes the old targets and centres from here)
    if filter_context is not None and cfg.refill_rejected_targets and k and limit:
        fixed_ok, draw_ok = _cheap_viability(filter_context, recv_all, fixed, dx, dy)
        fixed = np.where(fixed_ok[..., None], fixed, np.nan)  # rejected ones impose no spacing
    else:
        fixed_ok = ~np.isnan(fixed[..., 0])
        draw_ok = np.ones(dx.shape, dtype=bool)
    recv_parts = [np.repeat(np.array(owners, dtype=np.int64), counts)]
    kind_parts = [np.repeat(np.array(kinds, dtype=np.int8), counts)]
    if limit and k:
        # per receiver row, in order: its old targets (at most ``limit``), the centre (if room
        # is left) and the shown draws (the sequential spacing rule, in a compiled loop)
        n_out = k * (width + n_draw)
        out_points = np.empty((n_out, 2))
        out_row = np.empty(n_out, dtype=np.int64)
        out_kind = np.empty(n_out, dtype=np.int64)
        m = candidate_lists_kernel(
            np.ascontiguousarray(dx),
            np.ascontiguousarray(dy),
            fixed_all,
            np.ascontiguousarray(fixed),
            np.array(fixed_len, dtype=np.int64) - 1,
            np.ascontiguousarray(fixed_ok, dtype=np.bool_),
            np.ascontiguousarray(draw_ok, dtype=np.bool_),
            int(limit),
            float(cfg.min_distance_between_targets**2),
            _KIND_CODES,
            out_points,
            out_row,
            out_kind,
        )
        if m:
            targets.append(out_points[:m])
            recv_parts.append(recv_all[out_row[:m]].astype(np.int64))
            kind_parts.append(out_kind[:m].astype(np.int8))
    if not targets:
        return TargetCandidates(
            np.zeros((0, 2)), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int8)
        )
    return TargetCandidates(
        np.concatenate(targets), np.concatenate(recv_parts), np.concatenate(kind_parts)
    )


def generate_passes(
    world: WorldState,
    origin: KickOrigin,
    rng: np.random.Generator,
    *,
    previous_selected: Pass | Sequence[Pass] | None = None,
    previous_rated: PassBatch | None = None,
    previous_interception: FloatArray | None = None,
    config: GenerationConfig | None = None,
    creation: PassCreationConfig | None = None,
    filters: FilterConfig | None = None,
    ball: BallParams | None = None,
) -> GenerationResult:
    """All candidate passes from one kick origin (spec §7.4 steps 1–4).

    Receivers (:func:`considered_receivers`) → circles (:func:`generation_circles`) → targets
    (:func:`candidate_targets`) → point checks (:func:`heuristics.filters.run_point_checks`) →
    a straight and a chip pass per surviving target
    (:func:`heuristics.passes.create_passes_to_targets`, reusing the receivers' trajectory
    times of ``IsReachable``) → drop passes reaching our penalty area too soon.

    Args:
        world: the snapshot.
        origin: the kick origin (see :func:`kick_origins`).
        rng: the only source of randomness.
        previous_selected: the pass(es) selected in the previous frame.
        previous_rated: the previous frame's rated passes and their interception scores
            ``previous_interception`` (n,) (for target reuse).
        config, creation, filters, ball: stage parameters.
    """
    ccfg = creation or _DEFAULT_CREATION
    fcfg = filters or _DEFAULT_FILTERS
    if not isinstance(origin, KickOrigin):
        raise ValueError(f"origin must be a KickOrigin, got {type(origin).__name__}")
    receivers = considered_receivers(world, origin.shooter)
    circles = generation_circles(world, origin, receivers, config, ccfg, ball=ball)
    ctx = FilterContext.build(world, origin, fcfg, previous_selected, ball=ball)
    candidates = candidate_targets(
        circles,
        rng,
        config,
        previous_selected=previous_selected,
        previous_rated=previous_rated,
        previous_interception=previous_interception,
        filter_context=ctx,
    )
    checked = run_point_checks(ctx, candidates.targets, candidates.receivers)
    rejections = count_rejections(checked.codes)
    keep = checked.codes == PASSED
    batch, reasons = create_passes_to_targets(
        world,
        origin,
        candidates.targets[keep],
        candidates.receivers[keep],
        ccfg,
        ball=ball,
        receiver_times=checked.receiver_times[keep],
    )
    for code, n in zip(*np.unique(reasons[reasons > 0], return_counts=True), strict=True):
        name = CREATION_REJECTION_NAMES[int(code) - 1]
        rejections[name] = rejections.get(name, 0) + int(n)
    soon = not_reaching_our_penalty_area_soon(
        world, batch, fcfg, ball=ball, chip_angle=ccfg.chip_angle
    )
    if not soon.all():
        rejections["NotReachingOurPenAreaSoon"] = int(np.sum(~soon))
        batch = batch.take(soon)
    return GenerationResult(origin, batch, circles, candidates, checked.codes, rejections)
