"""Pass creation (spec §6): ball-model helpers, kick-speed searches, §6.5 table, pass creator."""

from __future__ import annotations

import math

import numpy as np
import pytest

from heuristics.ball import BallParams, FlatBallTrajectory
from heuristics.bang_bang import bang_bang_2d_time, rotation_time
from heuristics.geometry import BALL_RADIUS, Field
from heuristics.passes import (
    CREATION_REJECTION_NAMES,
    REJECT_DEGENERATE,
    REJECT_DURATION,
    KickOrigin,
    KickType,
    PassBatch,
    PassCreationConfig,
    ReceiveMode,
    chip_speed_for_touchdown,
    chip_travel,
    create_pass,
    create_passes,
    create_passes_to_targets,
    flat_speed_for_distance,
    flat_travel,
    redirect_angle,
    straight_kick_speed,
)
from heuristics.world import RobotLimits, WorldState


def world(**kw: object) -> WorldState:
    base: dict[str, object] = dict(
        field=Field.div_a(),
        ball_pos=[0.0, 0.0],
        ball_vel=[0.0, 0.0],
        our_pos=[[-5.0, 0.0], [0.0, -0.2], [2.0, 1.0]],
        our_vel=None,
        their_pos=[[3.0, 3.0]],
        their_vel=None,
    )
    base.update(kw)
    return WorldState(**base)  # type: ignore[arg-type]


# ---------------------------------------------------------------- ball-model helpers
def test_flat_travel_matches_spec_table() -> None:
    # spec §2.4: t(1 m), t(3 m), t(6 m) and speed at 3 m for kicks of 2.0 / 3.2 / 6.2 m/s
    t, s = flat_travel(np.array([1.0, 3.0, 6.0, 3.0]), np.array([2.0, 3.2, 6.2, 4.0]))
    # the reference adds a 1e-6 s guard in the rolling branch
    np.testing.assert_allclose(t, [0.718454, 1.381503, 1.290786, 1.030642], atol=3e-6)
    assert s[3] == pytest.approx(2.514255, abs=1e-6)
    t, s = flat_travel(np.array([1.0, 6.0]), np.array([1.0, 2.0]))
    assert np.all(np.isinf(t)) and np.all(s == 0)


def test_flat_travel_agrees_with_ball_module() -> None:
    rng = np.random.default_rng(3)
    d = rng.uniform(0.0, 9.0, 200)
    v = rng.uniform(0.5, 6.5, 200)
    t, s = flat_travel(d, v)
    traj = FlatBallTrajectory.from_kick(np.zeros((200, 2)), np.stack([v, np.zeros(200)], -1))
    t_ref = traj.time_by_dist(d)
    finite = np.isfinite(t_ref)
    np.testing.assert_array_equal(np.isfinite(t), finite)
    np.testing.assert_allclose(t[finite], t_ref[finite], atol=1e-6)
    speed_ref = traj.abs_vel_at(np.where(finite, t_ref, 0.0))
    np.testing.assert_allclose(s[finite], speed_ref[finite], atol=1e-5)


def test_chip_travel_matches_spec_table() -> None:
    # spec §3.6: T(d, v(td6)), xy speed at d, and T(d, 4 m/s)
    d = np.array([1.0, 2.0, 3.0, 4.0, 6.0])
    v6 = np.array([2.397920, 3.391170, 4.153318, 4.795839, 5.873679])
    t, s = chip_travel(d, v6)
    np.testing.assert_allclose(t, [0.682037, 0.966996, 1.184323, 1.367538, 1.678059], atol=2e-6)
    np.testing.assert_allclose(s, [1.165592, 1.594110, 1.952378, 2.254412, 2.647210], atol=2e-6)
    t, s = chip_travel(d, np.full(5, 4.0))
    np.testing.assert_allclose(t, [0.353553, 0.750595, 1.257163, 1.819960, 3.123567], atol=2e-6)
    np.testing.assert_allclose(s, [2.828427, 2.121320, 1.850001, 1.703674, 1.364736], atol=2e-6)
    # beyond the rest position (9.581741 m for 4 m/s) the ball never arrives
    t, s = chip_travel(np.array([9.5, 9.7]), np.array([4.0, 4.0]))
    assert np.isfinite(t[0]) and np.isinf(t[1]) and s[1] == 0


def test_kick_speed_inverses_match_spec() -> None:
    d = np.array([0.5, 1.0, 2.0, 3.0, 5.0, 8.0])
    np.testing.assert_allclose(
        flat_speed_for_distance(d, np.full(6, 3.2)),
        [3.638681, 4.029888, 4.715930, 4.894373, 5.105503, 5.406763],
        atol=1e-6,
    )
    np.testing.assert_allclose(
        flat_speed_for_distance(d, np.zeros(6)),
        [0.726512, 1.027443, 1.453024, 1.779583, 2.297432, 2.906048],
        atol=1e-6,
    )
    d = np.array([1.0, 2.0, 3.0, 4.0, 6.0])
    np.testing.assert_allclose(
        chip_speed_for_touchdown(d, 0), [3.132092, 4.429447, 5.424942, 6.264184, 7.672027], 1e-6
    )
    np.testing.assert_allclose(
        chip_speed_for_touchdown(d, 6), [2.397920, 3.391170, 4.153318, 4.795839, 5.873679], 1e-6
    )
    code = BallParams.code_defaults()
    np.testing.assert_allclose(
        chip_speed_for_touchdown(d, 6, code),
        [2.458075, 3.476243, 4.257510, 4.916149, 6.021029],
        atol=1e-6,
    )


# ---------------------------------------------------------------- spec §6.5 table
# (d, min duration, straight (v0, T, v_recv) or None, chip (v0, T, v_recv) or None = rejected)
TABLE = [
    (1.0, 0.0, (4.029888, 0.276629, 3.200000), (2.397920, 0.682037, 1.165592)),
    (1.0, 1.0, (1.565008, 1.000030, 0.828542), (1.861983, 1.000084, 0.782756)),
    (1.0, 1.5, (1.215159, 1.499362, 0.455377), (1.473336, 1.500569, 0.434974)),
    (2.0, 0.0, (4.715930, 0.505310, 3.2), (3.391170, 0.966996, 1.594110)),
    (2.0, 1.0, (2.862936, 1.000023, 1.731325), (3.320117, 1.000109, 1.546832)),
    (2.0, 1.5, (2.124162, 1.499979, 1.087478), None),
    (3.0, 0.0, (4.894373, 0.785802, 3.2), (4.153318, 1.184323, 1.952378)),
    (3.0, 1.0, (4.092994, 0.999904, 2.586930), (4.153318, 1.184323, 1.952378)),
    (3.0, 1.5, (3.007893, 1.500730, 1.701967), (3.574400, 1.500190, 1.555196)),
    (4.0, 0.0, (5.001053, 1.071193, 3.2), (4.795839, 1.367538, 2.254412)),
    (4.0, 1.0, (5.001053, 1.071193, 3.2), (4.795839, 1.367538, 2.254412)),
    (4.0, 1.5, (3.871596, 1.499833, 2.302954), None),
    (6.0, 0.0, (5.207860, 1.624447, 3.2), (5.5, 1.874305, 2.400015)),
    (6.0, 1.5, (5.207860, 1.624447, 3.2), (5.5, 1.874305, 2.400015)),
    (8.0, 0.0, (5.406763, 2.156554, 3.2), (5.5, 2.749083, 2.172573)),
    (8.0, 2.0, (5.406763, 2.156554, 3.2), (5.5, 2.749083, 2.172573)),
]


def _table_world() -> WorldState:
    # ball at rest at the kick point (RECEIVE), TIGERs kicker caps 6.2 / 5.5
    return world(our_pos=[[-5.0, 0.0], [-0.2, 0.0], [3.0, 2.0]])


@pytest.mark.parametrize("search", ["vectorised", "brent"])
def test_reference_pass_table(search: str) -> None:
    cfg = PassCreationConfig(kick_speed_search=search)
    w = _table_world()
    for d, min_dur, straight, chip in TABLE:
        for kick, expected in ((KickType.STRAIGHT, straight), (KickType.CHIP, chip)):
            p = create_pass(w, (0.0, 0.0), (d, 0.0), 1, 2, kick, min_dur, 0.0, config=cfg)
            if expected is None:
                if search == "brent":
                    assert p is None, (d, min_dur, kick)
                else:
                    # Brent's tolerance stops a hair below the minimum duration and chips have
                    # no slack; the bisection ends on the feasible side and keeps the pass.
                    assert p is not None and p.duration >= min_dur, (d, min_dur, kick)
                continue
            assert p is not None, (d, min_dur, kick)
            tol = 1e-5 if search == "brent" else 2e-3
            assert p.kick_speed == pytest.approx(expected[0], abs=tol), (d, min_dur, kick)
            assert p.duration == pytest.approx(expected[1], abs=tol), (d, min_dur, kick)
            assert p.receiving_speed == pytest.approx(expected[2], abs=tol), (d, min_dur, kick)
            assert p.kick is kick and p.is_chip == (kick is KickType.CHIP)
            assert p.receive_mode is ReceiveMode.RECEIVE
            if search == "vectorised" and min_dur > expected[1] + 0.01:
                raise AssertionError("capped passes must not be listed with a larger min duration")


def test_brent_rejections_are_duration_rejections() -> None:
    cfg = PassCreationConfig(kick_speed_search="brent")
    w = _table_world()
    n = 2
    _, reasons = create_passes(
        w, np.zeros((n, 2)), [[2.0, 0.0], [4.0, 0.0]], 1, 2, [1, 1], [1.5, 1.5], 0.0, 0.0, cfg
    )
    assert [CREATION_REJECTION_NAMES[r - 1] for r in reasons] == ["PassDurationBelowMin"] * 2


def test_straight_slack_only_for_straight() -> None:
    # brent row (1 m, 1.5 s): the straight pass needs 1.499362 s (< 1.5 but within 0.01 s)
    cfg = PassCreationConfig(kick_speed_search="brent")
    w = _table_world()
    assert create_pass(w, (0, 0), (1.0, 0), 1, 2, KickType.STRAIGHT, 1.5, 0.0, config=cfg)
    no_slack = PassCreationConfig(kick_speed_search="brent", straight_duration_slack=0.0)
    assert (
        create_pass(w, (0, 0), (1.0, 0), 1, 2, KickType.STRAIGHT, 1.5, 0.0, config=no_slack) is None
    )


def test_kick_caps_come_from_robot_limits() -> None:
    w = _table_world().replace(our_limits=RobotLimits(max_straight_kick=4.0, max_chip_kick=3.0))
    s = create_pass(w, (0, 0), (6.0, 0), 1, 2, KickType.STRAIGHT, 0.0, 0.0)
    c = create_pass(w, (0, 0), (3.0, 0), 1, 2, KickType.CHIP, 0.0, 0.0)
    assert s is not None and s.kick_speed == pytest.approx(4.0)
    assert c is not None and c.kick_speed == pytest.approx(3.0)
    assert s.receiving_speed < 3.2


def test_vectorised_matches_single_and_fields() -> None:
    w = _table_world()
    rng = np.random.default_rng(0)
    n = 40
    src = rng.uniform(-3, 3, (n, 2))
    tgt = rng.uniform(-3, 3, (n, 2))
    kicks = rng.integers(0, 2, n)
    mind = rng.uniform(0, 2, n)
    prep = rng.uniform(0, 0.3, n)
    batch, reasons = create_passes(w, src, tgt, 1, 2, kicks, mind, prep, 0.25)
    assert isinstance(batch, PassBatch) and len(batch) == int(np.sum(reasons == 0))
    singles = [
        create_pass(
            w, src[i], tgt[i], 1, 2, KickType(int(kicks[i])), mind[i], prep[i], impact_time=0.25
        )
        for i in range(n)
    ]
    assert [p is not None for p in singles] == list(reasons == 0)
    accepted = [p for p in singles if p is not None]
    assert batch.to_passes() == accepted
    for p in accepted:
        assert p.impact_time == 0.25 and p.shooter == 1 and p.receiver == 2
        kv = np.array(p.kick_vel)
        assert np.linalg.norm(kv) == pytest.approx(p.kick_speed)
        if p.is_chip:
            assert kv[2] == pytest.approx(p.kick_speed * math.sin(math.pi / 4))
        else:
            assert kv[2] == 0.0
        direction = np.arctan2(kv[1], kv[0])
        assert direction == pytest.approx(p.direction, abs=1e-9)


def test_every_accepted_pass_respects_min_duration_and_speed() -> None:
    w = _table_world()
    rng = np.random.default_rng(1)
    n = 300
    tgt = rng.uniform(-5, 5, (n, 2))
    mind = rng.uniform(0, 3, n)
    kicks = rng.integers(0, 2, n)
    batch, reasons = create_passes(w, np.zeros((n, 2)), tgt, 1, 2, kicks, mind, 0.0)
    ok = reasons == 0
    assert np.all(batch.duration >= mind[ok] - 1e-12)
    assert np.all(batch.receiving_speed >= 0.1)
    assert np.all(batch.kick_speed <= np.where(batch.is_chip, 5.5, 6.2) + 1e-12)
    assert set(np.unique(reasons)) <= {0, 1, 2}


def test_degenerate_and_unreachable() -> None:
    w = _table_world()
    _, reasons = create_passes(
        w, np.zeros((3, 2)), [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0]], 1, 2, [0, 0, 1], [0, 20, 20], 0
    )
    assert reasons[0] == REJECT_DEGENERATE
    assert reasons[1] == REJECT_DURATION and reasons[2] == REJECT_DURATION


# ---------------------------------------------------------------- receive mode (spec §6.4)
def test_redirect_angle_and_receive_mode() -> None:
    o = np.array([1.0, 0.0])
    # ball at rest at the origin: angle undefined -> pi -> RECEIVE
    assert redirect_angle(o, o, [3.0, 0.0]) == pytest.approx(math.pi)
    # incoming from (0,0), outgoing straight back: pi; outgoing at 90 degrees: pi/2
    assert redirect_angle([0.0, 0.0], o, [0.0, 0.0]) == pytest.approx(0.0)
    assert redirect_angle([0.0, 0.0], o, [1.0, 2.0]) == pytest.approx(math.pi / 2)
    a = np.linspace(0.0, math.pi, 13)
    out = o + np.stack([np.cos(a), np.sin(a)], -1) * 2.0
    got = redirect_angle(np.array([0.0, 0.0]), o, out)
    np.testing.assert_allclose(got, math.pi - a, atol=1e-12)
    # just below / above the 1.2 rad threshold
    w = world(ball_pos=[0.0, 0.0], our_pos=[[-5.0, 0.0], [1.0, 0.0], [4.0, 2.0]])
    for angle, mode in ((1.19, ReceiveMode.REDIRECT), (1.21, ReceiveMode.RECEIVE)):
        # outgoing direction makes `angle` with the vector back to the ball (pointing -x)
        tgt = o + 3.0 * np.array([math.cos(math.pi - angle), math.sin(math.pi - angle)])
        p = create_pass(w, o, tgt, 1, 2, KickType.STRAIGHT, 1.0, 0.0)
        assert p is not None and p.receive_mode is mode
    forced = create_pass(
        w, o, [4.0, 0.0], 1, 2, KickType.STRAIGHT, 1.0, 0.0, receive_mode=ReceiveMode.RECEIVE
    )
    assert forced is not None and forced.receive_mode is ReceiveMode.RECEIVE


def test_pass_creator_min_duration_preparation_and_order() -> None:
    w = world(
        our_pos=[[-5.0, 0.0], [0.1, 0.0], [4.0, 3.0], [-2.0, -1.0]],
        our_orientation=[0.0, 0.5, 0.0, 0.0],
        our_angular_vel=[0.0, 1.0, 0.0, 0.0],
    )
    origin = KickOrigin(pos=(0.0, 0.0), shooter=1)
    targets = np.array([[4.0, 1.5], [-2.0, -2.5], [4.1, 3.0]])
    receivers = np.array([2, 3, 2])
    batch, reasons = create_passes_to_targets(w, origin, targets, receivers)
    assert reasons.shape == (6,)
    kept = np.flatnonzero(reasons == 0)
    np.testing.assert_array_equal(batch.target, np.repeat(targets, 2, axis=0)[kept])
    np.testing.assert_array_equal(batch.is_chip, np.tile([False, True], 3)[kept])
    # expected minimum durations and preparation times, recomputed from the spec formulas
    unit = targets / np.linalg.norm(targets, axis=1)[:, None]
    dest = targets + unit * (w.our_limits.center_to_dribbler + BALL_RADIUS)
    t_recv = bang_bang_2d_time(w.our_pos[receivers], dest, w.our_vel[receivers], 3.0, 3.0)
    min_dur = np.maximum(t_recv + 0.3, 1.0)
    assert min_dur[2] == 1.0 and min_dur[0] > 1.0
    prep = rotation_time(1.0, 0.5, np.arctan2(targets[:, 1], targets[:, 0]), 20.0, 50.0)
    rows = kept // 2
    np.testing.assert_allclose(batch.preparation_time, prep[rows])
    assert np.all(batch.duration + 0.01 >= min_dur[rows])
    assert np.all(batch.shooter == 1) and np.all(batch.receiver == receivers[rows])
    # a rolling ball: the impact time reduces the required duration
    later = KickOrigin(pos=(0.0, 0.0), shooter=1, impact_time=1.0, at_rest=False)
    batch2, _ = create_passes_to_targets(w, later, targets[:1], receivers[:1])
    assert np.all(batch2.impact_time == 1.0)
    assert batch2.duration[0] <= batch.duration[0] + 1e-9


# ---------------------------------------------------------------- bad input
def test_bad_input_raises() -> None:
    w = _table_world()
    with pytest.raises(ValueError, match="kick"):
        create_pass(w, (0, 0), (1, 0), 1, 2, 3, 1.0, 0.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="receiver"):
        create_pass(w, (0, 0), (1, 0), 1, 7, KickType.CHIP, 1.0, 0.0)
    with pytest.raises(ValueError, match="shooter"):
        create_pass(w, (0, 0), (1, 0), 1.5, 2, KickType.CHIP, 1.0, 0.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="source"):
        create_pass(w, (0, 0, 0), (1, 0), 1, 2, KickType.CHIP, 1.0, 0.0)
    with pytest.raises(ValueError, match="min_durations"):
        create_pass(w, (0, 0), (1, 0), 1, 2, KickType.CHIP, -1.0, 0.0)
    with pytest.raises(ValueError, match="targets"):
        create_passes(w, np.zeros((2, 2)), np.zeros((3, 2)), 1, 2, 0, 0.0, 0.0)
    with pytest.raises(ValueError, match="kicks"):
        create_passes(w, np.zeros((2, 2)), np.ones((2, 2)), 1, 2, [0, 2], 0.0, 0.0)
    with pytest.raises(ValueError, match="sources"):
        create_passes(w, np.full((2, 2), np.nan), np.ones((2, 2)), 1, 2, 0, 0.0, 0.0)
    with pytest.raises(ValueError, match="kick_speed_search"):
        PassCreationConfig(kick_speed_search="newton")
    with pytest.raises(ValueError, match="chip_angle"):
        PassCreationConfig(chip_angle=2.0)
    with pytest.raises(ValueError, match="receiving_speed_straight"):
        PassCreationConfig(receiving_speed_straight=0.0)
    with pytest.raises(ValueError, match="touchdowns_for_passes"):
        PassCreationConfig(touchdowns_for_passes=-1)
    with pytest.raises(TypeError):
        PassCreationConfig(unknown_key=1.0)  # type: ignore[call-arg]
    with pytest.raises(ValueError, match="impact_time"):
        KickOrigin(pos=(0.0, 0.0), shooter=1, impact_time=-1.0)
    with pytest.raises(ValueError, match="shooter"):
        create_passes_to_targets(w, KickOrigin(pos=(0.0, 0.0), shooter=9), [[1.0, 0.0]], [2])


def test_closed_form_straight_search_equals_bisection() -> None:
    from heuristics.kick_speeds import _min_travel

    rng = np.random.default_rng(5)
    d = rng.uniform(0.2, 9.0, 500)
    t_min = rng.uniform(0.0, 4.0, 500)
    desired = flat_speed_for_distance(d, np.full(500, 3.2))
    params = BallParams()
    closed = straight_kick_speed(d, t_min, math.inf, ball=params)
    bisected = _min_travel(d, desired, t_min, lambda dd, v: flat_travel(dd, v, params), 1e-7)
    t_closed, _ = flat_travel(d, closed)
    feasible = t_closed >= t_min
    # where a solution exists both agree; elsewhere both give a too-short pass (rejected)
    np.testing.assert_allclose(closed[feasible], bisected[feasible], atol=1e-6)
    t_bis, _ = flat_travel(d, bisected)
    assert np.all(~np.isfinite(t_bis[~feasible]) | (t_bis[~feasible] < t_min[~feasible]))
    assert feasible.mean() > 0.5


def test_chip_closed_form_search_matches_bracketing() -> None:
    from heuristics.kick_speeds import _chip_kick, _max_end, _min_travel

    rng = np.random.default_rng(9)
    n = 2000
    d = rng.uniform(0.3, 11.0, n)
    t_min = rng.uniform(0.0, 3.0, n)
    params, cfg = BallParams(), PassCreationConfig()

    def travel(dd: np.ndarray, vv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return chip_travel(dd, vv, params)

    v6 = chip_speed_for_touchdown(d, 6)
    # maxEnd alone (no minimum duration)
    closed, t1, s1 = _chip_kick(d, np.zeros(n), math.inf, cfg, params)
    np.testing.assert_allclose(closed, _max_end(d, v6, 2.5, travel, 1e-8), atol=1e-6)
    t_chk, s_chk = chip_travel(d, closed)
    np.testing.assert_array_equal(t1, t_chk)
    np.testing.assert_array_equal(s1, s_chk)
    assert np.all(s1 <= 2.5)
    fast, t_fast, _ = _chip_kick(d, t_min, math.inf, cfg, params)
    grid = _min_travel(d, closed, t_min, travel, 1e-8)
    np.testing.assert_array_equal(t_fast, chip_travel(d, fast)[0])
    t_grid, s_grid = chip_travel(d, grid)
    ok_fast = np.isfinite(t_fast) & (t_fast >= t_min)
    # (chips that barely reach the target arrive with ~0 m/s and are rejected anyway; there
    # T(v) is too steep for a 1e-10 nudge, so they are left out)
    ok_grid = np.isfinite(t_grid) & (t_grid >= t_min) & (s_grid >= 0.1)
    # wherever the bracketing search finds a usable long-enough chip, the closed form does
    # too, and it is never slower than needed (it is the largest such speed)
    assert np.all(ok_fast[ok_grid])
    assert np.all(fast[ok_grid] >= grid[ok_grid] - 1e-6)
    # and where a solution exists it takes the minimum duration (up to rounding)
    need = ok_fast & (t_min > 0) & (fast < closed)
    np.testing.assert_allclose(t_fast[need], t_min[need], atol=3e-6)


def test_straight_search_without_closed_form() -> None:
    # rolling decelerates at least as much as sliding: the bracketing search is used instead
    from heuristics.passes import straight_kick_speed

    params = BallParams(acc_slide=-1.0, acc_roll=-1.5)
    d = np.array([1.0, 2.0, 3.0])
    t_min = np.array([1.0, 1.5, 0.0])
    v = straight_kick_speed(d, t_min, 6.2, ball=params)
    t, _ = flat_travel(d, v, params)
    assert np.all(t >= t_min)
    np.testing.assert_allclose(t[:2], t_min[:2], atol=2e-3)
    v_desired = flat_speed_for_distance(d[2:], np.array([3.2]), params)
    np.testing.assert_allclose(v[2], min(v_desired[0], 6.2))


@pytest.mark.parametrize("moving", [False, True])
def test_pass_creator_equals_the_checked_create_passes(moving: bool) -> None:
    """create_passes_to_targets builds its request arrays itself and skips create_passes'
    argument checks; the passes and reasons must be those of the checked entry point."""
    from heuristics.passes import KickOrigin, PassCreationConfig
    from heuristics.scenes import random_world

    rng = np.random.default_rng(11 + moving)
    cfg = PassCreationConfig()
    for _ in range(6):
        w = random_world(rng, Field.div_b(), 6, 6, max_ball_speed=2.0 if moving else 0.0)
        origin = KickOrigin(
            pos=(float(w.ball_pos[0]) + 0.3, float(w.ball_pos[1])),
            shooter=1,
            impact_time=0.4 if moving else 0.0,
            at_rest=not moving,
        )
        k = 25
        targets = rng.uniform([-4.0, -2.8], [4.0, 2.8], (k, 2))
        targets[0] = origin.pos  # degenerate
        receivers = rng.integers(2, 6, k)
        t_recv = rng.uniform(0.0, 3.0, k)
        batch, reasons = create_passes_to_targets(
            w, origin, targets, receivers, cfg, receiver_times=t_recv
        )
        o = origin.pos_array
        min_dur = np.maximum(
            t_recv - origin.impact_time + cfg.receiver_preparation_time, cfg.min_pass_duration
        )
        direction = np.arctan2(targets[:, 1] - o[1], targets[:, 0] - o[0])
        lim = w.our_limits
        assert w.our_angular_vel is not None and w.our_orientation is not None
        prep = rotation_time(
            w.our_angular_vel[1], w.our_orientation[1], direction, lim.vel_max_w, lim.acc_max_w
        )
        redirect = redirect_angle(w.ball_pos, o, targets) < cfg.max_redirect_angle
        expected, expected_reasons = create_passes(
            w,
            np.tile(o, (2 * k, 1)),
            np.repeat(targets, 2, axis=0),
            1,
            np.repeat(receivers, 2),
            np.tile([0, 1], k),
            np.repeat(min_dur, 2),
            np.repeat(prep, 2),
            origin.impact_time,
            cfg,
            redirect=np.repeat(redirect, 2),
        )
        assert np.array_equal(reasons, expected_reasons)
        assert len(batch) == len(expected) > 0
        for name in expected.__dataclass_fields__:
            got, want = getattr(batch, name), getattr(expected, name)
            assert got.dtype == want.dtype and np.array_equal(got, want), name


def test_chip_tables_identity_cache_follows_the_ball() -> None:
    from heuristics.kick_speeds import _chip_tables, _chip_tables_of

    a = BallParams()
    b = BallParams(chip_damping_z=0.5 * a.chip_damping_z + 0.2)
    first = _chip_tables_of(a, math.pi / 4)
    assert _chip_tables_of(a, math.pi / 4) is first
    other = _chip_tables_of(b, math.pi / 4)
    assert not np.array_equal(other[0], first[0])
    assert all(
        np.array_equal(x, y) for x, y in zip(other, _chip_tables(b, math.pi / 4), strict=True)
    )
    steeper = _chip_tables_of(b, math.pi / 3)
    assert not np.array_equal(steeper[1], other[1])
