"""Pass generation (spec §7): kick origins, receivers, circles, candidate targets, passes."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.typing import NDArray

from heuristics.filters import FILTER_NAMES, PASSED
from heuristics.generation import (
    TARGET_CENTER,
    TARGET_PREVIOUS_GOOD,
    TARGET_PREVIOUS_SELECTED,
    TARGET_RANDOM,
    GenerationCircles,
    GenerationConfig,
    candidate_targets,
    considered_receivers,
    generate_passes,
    generation_circles,
    kick_origins,
)
from heuristics.geometry import Field
from heuristics.passes import KickOrigin, KickType, PassBatch, create_pass
from heuristics.world import WorldState


def world(**kw: object) -> WorldState:
    base: dict[str, object] = dict(
        field=Field.div_a(),
        ball_pos=[0.0, 0.0],
        ball_vel=[0.0, 0.0],
        our_pos=[[-5.8, 0.0], [-0.2, 0.0], [2.0, 2.0], [1.0, -2.5], [-2.0, 3.0], [3.5, -0.5]],
        our_vel=None,
        their_pos=[[5.0, 4.0], [-5.0, -4.0], [2.5, 0.5]],
        their_vel=None,
    )
    base.update(kw)
    return WorldState(**base)  # type: ignore[arg-type]


ORIGIN = KickOrigin(pos=(0.0, 0.0), shooter=1)


# ---------------------------------------------------------------- kick origins (spec §7.1)
def test_ball_at_rest_is_the_origin() -> None:
    (o,) = kick_origins(world())
    assert o.pos == (0.0, 0.0) and o.shooter == 1 and o.at_rest and o.impact_time == 0.0
    w = world(ball_handler=4)
    assert kick_origins(w)[0].shooter == 4


def test_no_origin_where_the_ball_cannot_be_kicked() -> None:
    # inside our penalty area grown by two robot radii, or outside the field
    assert kick_origins(world(ball_pos=[-4.1, 0.0])) == []
    assert kick_origins(world(ball_pos=[3.0, 4.6])) == []
    assert kick_origins(world(ball_pos=[4.19, 0.0])) == []
    assert len(kick_origins(world(ball_pos=[-3.9, 0.0]))) == 1
    empty = world(our_pos=np.zeros((0, 2)), our_keeper=None)
    assert kick_origins(empty) == []


def test_rolling_ball_towards_a_teammate_makes_it_the_shooter() -> None:
    # a pass in progress from (-2, 0) to robot 3 waiting at (2, -0.1): it redirects
    w = world(
        ball_pos=[-2.0, 0.0],
        ball_vel=[3.0, 0.0],
        our_pos=[[-5.8, 0.0], [-2.3, 1.5], [1.0, 3.0], [2.0, -0.1], [-2.0, 3.0], [4.0, -3.0]],
    )
    (o,) = kick_origins(w)
    assert o.shooter == 3 and not o.at_rest
    # the interception point lies on the ball path between the ball and the robot (it drives
    # towards the ball to meet it as early as possible)
    assert abs(o.pos[1]) < 1e-9
    assert -2.0 < o.pos[0] <= 2.0
    # and the impact time is the ball's travel time to it
    from heuristics.passes import flat_travel

    t, _ = flat_travel(np.array([o.pos[0] + 2.0]), np.array([3.0]))
    assert o.impact_time == pytest.approx(float(t[0]), abs=0.02)
    # the keeper is never chosen while field players exist
    assert o.shooter != w.our_keeper


def test_rolling_ball_interception_is_reachable_in_time() -> None:
    w = world(ball_pos=[0.0, 0.0], ball_vel=[1.5, 1.0])
    (o,) = kick_origins(w)
    from heuristics.bang_bang import bang_bang_2d_time

    t = bang_bang_2d_time(
        w.our_pos[o.shooter][None], np.array([o.pos]), w.our_vel[o.shooter][None], 3.0, 3.0
    )
    # the robot must get its dribbler (not its centre) to the ball: allow the dribbler offset
    assert float(t[0]) <= o.impact_time + 0.2
    assert o.impact_time > 0


# ---------------------------------------------------------------- receivers (spec §7.2)
def test_receivers_exclude_keeper_and_shooter() -> None:
    w = world()
    assert list(considered_receivers(w, 1)) == [2, 3, 4, 5]
    assert list(considered_receivers(w.replace(our_keeper=None), 1)) == [0, 2, 3, 4, 5]
    assert list(considered_receivers(w, None)) == [1, 2, 3, 4, 5]
    with pytest.raises(ValueError, match="shooter"):
        considered_receivers(w, 9)


# ---------------------------------------------------------------- circles (spec §7.3)
@pytest.mark.parametrize(
    ("distance", "radius_mm"),
    [(1.0, 99.7), (2.0, 166.7), (3.0, 335.6), (4.0, 605.5), (6.0, 1410.7), (8.0, 2520.0)],
)
def test_generation_circle_radius(distance: float, radius_mm: float) -> None:
    w = world(our_pos=[[-5.8, 0.0], [-4.5, 0.3], [-4.0 + distance, 0.0]], their_pos=[[5, 4]])
    origin = KickOrigin(pos=(-4.0, 0.0), shooter=1)
    circles = generation_circles(w, origin, np.array([2]))
    assert circles.radii[0] * 1000 == pytest.approx(radius_mm, abs=0.15)
    # a resting receiver's circle is centred on its kicker (ball radius ahead of the dribbler)
    kicker = w.kicker_pos(ours=True, margin=0.0215)[2]
    np.testing.assert_allclose(circles.centers[0], kicker, atol=1e-12)


def test_generation_circle_uses_impact_time() -> None:
    w = world()
    base = generation_circles(w, ORIGIN, np.array([2, 3]))
    later = generation_circles(
        w, KickOrigin(pos=(0.0, 0.0), shooter=1, impact_time=0.5, at_rest=False), np.array([2, 3])
    )
    assert np.all(later.horizons > base.horizons)
    assert np.all(later.radii > base.radii)
    assert np.all(base.horizons <= 0.9 * 2.0 + 1e-12)


def test_generation_circle_horizon_clamped_at_zero() -> None:
    # quirk fix (spec §7.3): a receiver 5 cm from the origin gets t = 0, not a negative horizon
    w = world(
        our_pos=[[-5.8, 0.0], [-0.5, 0.0], [0.05, 0.0]],
        our_vel=[[0.0, 0.0], [0.0, 0.0], [1.0, 0.5]],
        their_pos=[[5, 4]],
    )
    circles = generation_circles(w, ORIGIN, np.array([2]))
    assert circles.horizons[0] == 0.0
    assert circles.radii[0] == pytest.approx(0.09)
    kicker = w.kicker_pos(ours=True, margin=0.0215)[2]
    np.testing.assert_allclose(circles.centers[0], kicker, atol=1e-12)  # not shifted backwards


# ---------------------------------------------------------------- targets (spec §7.4)
def _circles() -> GenerationCircles:
    return generation_circles(world(), ORIGIN, np.array([2, 3, 4, 5]))


def test_targets_deterministic_and_rng_driven() -> None:
    c = _circles()
    a = candidate_targets(c, np.random.default_rng(7))
    b = candidate_targets(c, np.random.default_rng(7))
    d = candidate_targets(c, np.random.default_rng(8))
    np.testing.assert_array_equal(a.targets, b.targets)
    np.testing.assert_array_equal(a.receivers, b.receivers)
    assert a.targets.shape != d.targets.shape or not np.array_equal(a.targets, d.targets)


def test_target_limits_spacing_and_circle() -> None:
    c = _circles()
    cfg = GenerationConfig()
    t = candidate_targets(c, np.random.default_rng(0), cfg)
    for i, r in enumerate(c.receivers):
        mine = t.receivers == r
        assert 1 <= mine.sum() <= cfg.max_new_targets_per_bot
        kinds = t.kinds[mine]
        assert kinds[0] == TARGET_CENTER and np.all(kinds[1:] == TARGET_RANDOM)
        pts = t.targets[mine]
        np.testing.assert_allclose(pts[0], c.centers[i])
        assert np.all(np.hypot(*(pts - c.centers[i]).T) <= c.radii[i] + 1e-12)
        gaps = np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1))
        assert np.all(gaps[~np.eye(len(pts), dtype=bool)] >= cfg.min_distance_between_targets)
    # a large circle is filled up to the limit
    big = int(np.argmax(c.radii))
    assert np.sum(t.receivers == c.receivers[big]) == cfg.max_new_targets_per_bot


def test_tiny_circle_limits_random_targets_by_spacing() -> None:
    circles = GenerationCircles(
        receivers=np.array([2]),
        centers=np.array([[1.0, 1.0]]),
        radii=np.array([0.06]),
        horizons=np.array([0.1]),
    )
    t = candidate_targets(circles, np.random.default_rng(3))
    pts = t.targets
    assert len(t) < 6
    gaps = np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1))
    assert np.all(gaps[~np.eye(len(pts), dtype=bool)] >= 0.05)
    none = candidate_targets(
        circles, np.random.default_rng(3), GenerationConfig(max_random_draws=0)
    )
    assert len(none) == 1 and none.kinds[0] == TARGET_CENTER


def test_previous_selected_and_previous_good_targets() -> None:
    w = world()
    c = _circles()
    i2 = int(np.flatnonzero(c.receivers == 2)[0])
    inside = c.centers[i2] + np.array([0.3 * c.radii[i2], 0.0])
    outside = c.centers[i2] + np.array([1.5 * c.radii[i2], 0.0])
    sel_in = create_pass(w, (0, 0), inside, 1, 2, KickType.STRAIGHT, 1.0, 0.0)
    sel_out = create_pass(w, (0, 0), outside, 1, 2, KickType.STRAIGHT, 1.0, 0.0)
    assert sel_in is not None and sel_out is not None
    # previous rated passes to receiver 2: four targets inside (straight + chip each), one out
    ring = [
        c.centers[i2] + 0.5 * c.radii[i2] * np.array([np.cos(a), np.sin(a)]) for a in (0, 1, 2, 3)
    ]
    prev = []
    for p in [*ring, outside]:
        for kick in (KickType.STRAIGHT, KickType.CHIP):
            made = create_pass(w, (0, 0), p, 1, 2, kick, 1.0, 0.0)
            assert made is not None
            prev.append(made)
    batch = PassBatch.from_passes(prev)
    # interception scores: the outside target is best, then ring 3, 2, 1, 0
    score = np.array([0.1, 0.1, 0.2, 0.2, 0.3, 0.3, 0.4, 0.4, 0.9, 0.9])
    t = candidate_targets(
        c,
        np.random.default_rng(0),
        previous_selected=[sel_in, sel_out],
        previous_rated=batch,
        previous_interception=score,
    )
    assert t.kinds[0] == TARGET_PREVIOUS_SELECTED and t.receivers[0] == 2
    np.testing.assert_allclose(t.targets[0], inside)
    assert np.sum(t.kinds == TARGET_PREVIOUS_SELECTED) == 1  # the one outside is not taken
    mine = (t.receivers == 2) & (t.kinds != TARGET_PREVIOUS_SELECTED)
    kinds = t.kinds[mine]
    assert list(kinds[:4]) == [TARGET_PREVIOUS_GOOD] * 3 + [TARGET_CENTER]
    np.testing.assert_allclose(t.targets[mine][:3], [ring[3], ring[2], ring[1]])
    assert mine.sum() <= 6
    # other receivers have no previous targets
    assert np.all(t.kinds[t.receivers == 3] != TARGET_PREVIOUS_GOOD)


def test_bad_target_input() -> None:
    c = _circles()
    with pytest.raises(ValueError, match="rng"):
        candidate_targets(c, 42)  # type: ignore[arg-type]
    batch = PassBatch.from_passes(
        [create_pass(world(), (0, 0), (2, 2), 1, 2, KickType.CHIP, 1.0, 0.0)]  # type: ignore[list-item]
    )
    with pytest.raises(ValueError, match="previous_interception"):
        candidate_targets(c, np.random.default_rng(0), previous_rated=batch)
    with pytest.raises(ValueError, match="previous_interception"):
        candidate_targets(
            c, np.random.default_rng(0), previous_rated=batch, previous_interception=np.ones(3)
        )
    with pytest.raises(ValueError, match="max_new_targets_per_bot"):
        GenerationConfig(max_new_targets_per_bot=-1)
    with pytest.raises(ValueError, match="interception_time_step"):
        GenerationConfig(interception_time_step=0.0)
    with pytest.raises(ValueError, match="refill_rejected_targets"):
        GenerationConfig(refill_rejected_targets=1)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        GenerationConfig(bogus=1)  # type: ignore[call-arg]


# ---------------------------------------------------------------- the whole stage
def test_generate_passes_straight_and_chip_per_surviving_target() -> None:
    w = world()
    r = generate_passes(w, ORIGIN, np.random.default_rng(0))
    passed = r.candidates.targets[r.target_codes == PASSED]
    assert len(passed) > 0 and len(r.batch) > 0
    assert len(r.batch) <= 2 * len(passed)
    # every pass starts at the origin, goes to a surviving target of its receiver
    np.testing.assert_allclose(r.batch.source, np.zeros((len(r.batch), 2)))
    for tgt, recv in zip(r.batch.target, r.batch.receiver, strict=True):
        hit = np.all(r.candidates.targets == tgt, axis=1) & (r.candidates.receivers == recv)
        assert np.any(hit & (r.target_codes == PASSED))
    assert set(r.batch.receiver) <= {2, 3, 4, 5}
    assert np.all(r.batch.shooter == 1)
    assert set(r.rejections) <= set(FILTER_NAMES)
    total_rejected = sum(v for k, v in r.rejections.items() if k in FILTER_NAMES[:11])
    assert total_rejected == int(np.sum(r.target_codes != PASSED))
    # both kick devices appear, straight before chip for the same target
    assert r.batch.is_chip.any() and (~r.batch.is_chip).any()
    targets = r.receiver_targets
    assert set(targets) == {2, 3, 4, 5}
    assert sum(len(v) for v in targets.values()) == len(r.candidates)


def test_generate_passes_is_deterministic() -> None:
    w = world()
    a = generate_passes(w, ORIGIN, np.random.default_rng(11))
    b = generate_passes(w, ORIGIN, np.random.default_rng(11))
    np.testing.assert_array_equal(a.batch.target, b.batch.target)
    np.testing.assert_array_equal(a.batch.kick_speed, b.batch.kick_speed)
    assert a.rejections == b.rejections


def test_generate_passes_counts_rejections_by_name() -> None:
    # receivers right next to our penalty area: their targets fail NotInPenArea
    w = world(our_pos=[[-5.8, 0.0], [-0.2, 0.0], [-3.5, 1.0], [-3.5, -1.0]])
    r = generate_passes(w, ORIGIN, np.random.default_rng(0))
    assert r.rejections.get("NotInPenArea", 0) > 0
    assert r.rejections["NotInPenArea"] == int(
        np.sum(r.target_codes == FILTER_NAMES.index("NotInPenArea"))
    )


def test_generate_with_previous_frame_reuses_its_selected_target() -> None:
    w = world()
    first = generate_passes(w, ORIGIN, np.random.default_rng(0))
    chosen = first.batch.get(0)
    scores = np.linspace(1.0, 0.0, len(first.batch))
    second = generate_passes(
        w,
        ORIGIN,
        np.random.default_rng(1),
        previous_selected=chosen,
        previous_rated=first.batch,
        previous_interception=scores,
    )
    assert second.candidates.kinds[0] == TARGET_PREVIOUS_SELECTED
    np.testing.assert_allclose(second.candidates.targets[0], chosen.target)
    assert np.any(np.all(np.isclose(second.batch.target, chosen.target), axis=1))


def test_refill_rejected_targets_option() -> None:
    # receiver 2 stands at the edge of the NotInPenArea zone (x <= -2.7): part of its circle is
    # forbidden. With refill, drawing goes on until 6 viable targets; the release wastes slots.
    from heuristics.filters import FilterContext, passes_cheap_checks

    w = world(our_pos=[[-5.8, 0.0], [-0.2, 0.0], [-2.75, 0.0], [2.0, 2.0]])
    c = generation_circles(w, ORIGIN, considered_receivers(w, 1))
    ctx = FilterContext.build(w, ORIGIN)
    paper_cfg = GenerationConfig(refill_rejected_targets=True)
    paper_viable, release_viable = [], []
    for seed in range(6):
        paper = candidate_targets(c, np.random.default_rng(seed), paper_cfg, filter_context=ctx)
        release = candidate_targets(c, np.random.default_rng(seed), filter_context=ctx)
        plain = candidate_targets(c, np.random.default_rng(seed))
        np.testing.assert_array_equal(release.targets, plain.targets)  # no context: release
        for got, out in ((paper, paper_viable), (release, release_viable)):
            mine = got.receivers == 2
            ok = passes_cheap_checks(ctx, got.targets[mine], got.receivers[mine])
            out.append(int(ok.sum()))
            assert ok.sum() <= 6
        assert np.sum(release.receivers == 2) <= 6
        # rejected draws stay in the output (their rejections are counted)
        assert np.sum(paper.receivers == 2) >= paper_viable[-1]
    assert all(p >= r for p, r in zip(paper_viable, release_viable, strict=True))
    assert sum(paper_viable) > sum(release_viable)
    assert max(paper_viable) == 6


def _spaced_draws(
    ok: NDArray[np.bool_],
    eligible: NDArray[np.bool_],
    close: NDArray[np.bool_],
    room: NDArray[np.int64],
) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
    """The numpy formulation of the spacing rule that the candidate-list kernel replaced.

    The sequential spacing rule of :func:`candidate_targets`, for all receivers at once.

    Per receiver row (k rows of ``n`` draws in draw order): a draw is *kept* if it is
    ``eligible`` (passes the cheap checks and is far from the fixed targets) and not ``close``
    (k, n, n) to a draw kept before it; draws not ``ok`` are shown without taking a slot; the
    scan stops before the first draw met with ``room`` (k,) draws already kept. Returns
    ``(shown, kept)`` (k, n).

    The greedy choice depends on earlier choices only through close earlier draws, so instead
    of a loop over draws it runs in rounds: a draw is decided once every eligible close earlier
    draw is (at least the first undecided draw of each row is, so a round always makes
    progress; with the spacing rare, one or two rounds decide everything).
    """
    n = ok.shape[1]
    earlier = close & eligible[:, None, :] & np.tri(n, k=-1, dtype=bool)  # (k, j, q<j)
    has_earlier = earlier.any(axis=-1)
    kept = eligible & ~has_earlier
    decided = ~eligible | kept
    while not decided.all():
        pending = ~decided
        ready = pending & ~np.any(earlier & pending[:, None, :], axis=-1)
        blocked = np.any(earlier & kept[:, None, :], axis=-1)
        kept |= ready & ~blocked
        decided |= ready
    kept_before = np.cumsum(kept, axis=1) - kept
    scanned = kept_before < np.asarray(room)[:, None]
    return (kept | ~ok) & scanned, kept & scanned


def _spaced_draws_loop(
    ok: np.ndarray, eligible: np.ndarray, close: np.ndarray, room: np.ndarray
) -> np.ndarray:
    """The per-draw loop the vectorised rule replaced (reference): (k, n) shown draws."""
    shown = np.zeros(ok.shape, dtype=bool)
    for i in range(ok.shape[0]):
        kept: list[int] = []
        for j in range(ok.shape[1]):
            if len(kept) >= room[i]:
                break
            if not ok[i, j]:
                shown[i, j] = True
            elif eligible[i, j] and not any(close[i, j, q] for q in kept):
                kept.append(j)
                shown[i, j] = True
    return shown


@pytest.mark.parametrize("spacing", [0.0, 0.05, 0.3, 0.8, 2.0])
def test_spaced_draws_equal_sequential_loop(spacing: float) -> None:
    rng = np.random.default_rng(int(spacing * 100))
    for _ in range(20):
        k, n = int(rng.integers(0, 6)), int(rng.integers(0, 40))
        pts = rng.uniform(-1, 1, (k, n, 2))
        close = np.hypot(*(pts[:, :, None] - pts[:, None, :]).transpose(3, 0, 1, 2)) < spacing
        ok = rng.random((k, n)) < 0.8
        eligible = ok & (rng.random((k, n)) < 0.9)
        room = rng.integers(-1, n + 2, k)
        shown, kept = _spaced_draws(ok, eligible, close, room)
        assert np.array_equal(shown, _spaced_draws_loop(ok, eligible, close, room))
        assert not np.any(kept & ~eligible)
        assert np.all(np.count_nonzero(kept, axis=1) <= np.maximum(room, 0))


def _lists_reference(
    dx: np.ndarray,
    dy: np.ndarray,
    fixed_all: np.ndarray,
    fixed: np.ndarray,
    n_old: np.ndarray,
    fixed_ok: np.ndarray,
    draw_ok: np.ndarray,
    limit: int,
    min_d2: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The numpy assembly of candidate_targets before its kernel: (points, rows, kinds)."""
    width = fixed.shape[1]
    d_fixed = (dx[..., None] - fixed[:, None, :, 0]) ** 2 + (
        dy[..., None] - fixed[:, None, :, 1]
    ) ** 2
    d_draws = (dx[:, :, None] - dx[:, None, :]) ** 2 + (dy[:, :, None] - dy[:, None, :]) ** 2
    shown, _ = _spaced_draws(
        draw_ok,
        draw_ok & np.all(~(d_fixed < min_d2), axis=-1),
        d_draws < min_d2,
        limit - np.count_nonzero(fixed_ok[:, :limit], axis=1),
    )
    j = np.arange(width)[None, :]
    take_fixed = (j < np.minimum(n_old, limit)[:, None]) | (
        (j == n_old[:, None]) & (n_old < limit)[:, None]
    )
    row, col = np.nonzero(np.concatenate([take_fixed, shown], axis=1))
    points = np.concatenate([fixed_all, np.stack([dx, dy], axis=-1)], axis=1)
    kind = np.concatenate(
        [
            np.where(j < n_old[:, None], TARGET_PREVIOUS_GOOD, TARGET_CENTER),
            np.full(dx.shape, TARGET_RANDOM),
        ],
        axis=1,
    )
    return points[row, col], row, kind[row, col]


@pytest.mark.parametrize("spacing", [0.0, 0.1, 0.4, 1.5])
def test_candidate_lists_kernel_equals_numpy_formulation(spacing: float) -> None:
    from heuristics._generation_kernels import candidate_lists_kernel
    from heuristics.generation import _KIND_CODES

    rng = np.random.default_rng(int(spacing * 10) + 3)
    for _ in range(30):
        k, n, w = int(rng.integers(1, 6)), int(rng.integers(0, 30)), int(rng.integers(1, 4))
        dx, dy = rng.uniform(-1, 1, (k, n)), rng.uniform(-1, 1, (k, n))
        n_old = rng.integers(0, w, k)
        fixed_all = np.full((k, w, 2), np.nan)
        for i in range(k):
            fixed_all[i, : n_old[i] + 1] = rng.uniform(-1, 1, (n_old[i] + 1, 2))
        fixed_ok = ~np.isnan(fixed_all[..., 0]) & (rng.random((k, w)) < 0.8)
        fixed = np.where(fixed_ok[..., None], fixed_all, np.nan)
        draw_ok = rng.random((k, n)) < 0.85
        limit = int(rng.integers(0, n + w + 2))
        args = (dx, dy, fixed_all, fixed, n_old, fixed_ok, draw_ok, limit, spacing**2)
        want_pts, want_row, want_kind = _lists_reference(*args)
        size = k * (w + n)
        pts, rows, kinds = np.empty((size, 2)), np.empty(size, np.int64), np.empty(size, np.int64)
        m = candidate_lists_kernel(*args, _KIND_CODES, pts, rows, kinds)
        assert m == want_row.size
        np.testing.assert_array_equal(pts[:m], want_pts)
        np.testing.assert_array_equal(rows[:m], want_row)
        np.testing.assert_array_equal(kinds[:m], want_kind)
