"""Pass filters (spec §8): one crafted world per filter, its name, and the near miss."""

from __future__ import annotations

import math

import numpy as np
import pytest

from heuristics.filters import (
    FILTER_NAMES,
    PASSED,
    POINT_CHECK_NAMES,
    FilterConfig,
    FilterContext,
    angles_accessible,
    can_target_orientation_be_reached_in_time,
    check_target,
    check_targets,
    code_names,
    count_rejections,
    inaccessible_ball_angles,
    is_reachable,
    not_reaching_our_penalty_area_soon,
)
from heuristics.geometry import Field
from heuristics.passes import (
    CREATION_REJECTION_NAMES,
    KickOrigin,
    KickType,
    Pass,
    PassBatch,
    ReceiveMode,
    chip_travel,
    create_pass,
    flat_travel,
)
from heuristics.world import GameState, WorldState

RECEIVER = 2


def world(**kw: object) -> WorldState:
    """Div A, ball at rest at the centre, shooter 1 behind it facing +x, receiver 2 at (2, 2)."""
    base: dict[str, object] = dict(
        field=Field.div_a(),
        ball_pos=[0.0, 0.0],
        ball_vel=[0.0, 0.0],
        our_pos=[[-5.8, 0.0], [-0.2, 0.0], [2.0, 2.0], [-3.0, -3.0]],
        our_vel=None,
        their_pos=[[5.0, 4.0], [-5.0, -4.0]],
        their_vel=None,
    )
    base.update(kw)
    return WorldState(**base)  # type: ignore[arg-type]


def ctx_for(w: WorldState, **kw: object) -> FilterContext:
    origin = KickOrigin(pos=(float(w.ball_pos[0]), float(w.ball_pos[1])), shooter=1)
    return FilterContext.build(w, origin, **kw)  # type: ignore[arg-type]


def first_failure(w: WorldState, target: tuple[float, float], **kw: object) -> str | None:
    return check_target(ctx_for(w, **kw), target, RECEIVER)


def assert_pair(
    w: WorldState, name: str, fail: tuple[float, float], near: tuple[float, float], **kw: object
) -> None:
    """``fail`` is rejected by ``name``; ``near`` passes that check (and every check before)."""
    assert first_failure(w, fail, **kw) == name
    got = first_failure(w, near, **kw)
    order = POINT_CHECK_NAMES.index(name)
    assert got is None or POINT_CHECK_NAMES.index(got) > order, got


def test_names_table() -> None:
    assert FILTER_NAMES[: len(POINT_CHECK_NAMES)] == POINT_CHECK_NAMES
    assert FILTER_NAMES[-len(CREATION_REJECTION_NAMES) :] == CREATION_REJECTION_NAMES
    assert len(set(FILTER_NAMES)) == len(FILTER_NAMES)
    for name in (
        "NotInPenArea",
        "KickOffRules",
        "InFieldWithMargin",
        "KeepMinDistToBall",
        "IsNotNearGoalLine",
        "IsReachable",
        "CanBeReceivedOutsidePenArea",
        "CanTargetOrientationBeReachedInTime",
        "KeepDirectionDuringFreekick",
        "IsTargetApproachAngleAccessible",
        "inField",
        "outsideTheirPenArea",
    ):
        assert name in FILTER_NAMES


def test_a_good_target_passes_everything() -> None:
    assert first_failure(world(), (2.5, 1.0)) is None


def test_in_field() -> None:
    assert_pair(world(), "inField", (3.0, 4.55), (3.0, 4.45))


def test_not_in_our_penalty_area() -> None:
    # our area grown by 1.5 m: x <= -2.7 and |y| <= 3.3 are forbidden (spec §8.1 row 2)
    assert_pair(world(), "NotInPenArea", (-2.75, 0.0), (-2.65, 0.0))
    assert_pair(world(), "NotInPenArea", (-3.5, 3.25), (-3.5, 3.35))


def test_outside_their_penalty_area_and_standard_margin() -> None:
    assert_pair(world(), "outsideTheirPenArea", (4.19, 0.0), (4.17, 0.0))
    kick = world(game_state=GameState.FREE_KICK_US)
    assert first_failure(kick, (3.9, 0.0)) == "outsideTheirPenArea"  # margin 0.3215 there
    assert first_failure(kick, (3.85, 0.0)) != "outsideTheirPenArea"
    assert first_failure(world(), (3.9, 0.0)) is None


def test_kick_off_rules() -> None:
    w = world(game_state=GameState.KICKOFF_US)
    assert_pair(w, "KickOffRules", (1.5, 1.0), (-1.5, 1.0))
    assert first_failure(w, (-0.55, 0.2)) == "KickOffRules"  # centre circle + robot radius
    assert first_failure(w, (-0.3, 4.45)) == "KickOffRules"  # our half shrunk by the robot
    assert first_failure(world(), (1.5, 1.0)) is None


def test_in_field_with_margin() -> None:
    assert_pair(world(), "InFieldWithMargin", (3.0, 4.4), (3.0, 4.3))


def _free_kick_world(shooter_x: float) -> WorldState:
    return world(
        game_state=GameState.FREE_KICK_US, our_pos=[[-5.8, 0.0], [shooter_x, 0.0], [2, 2], [-3, -3]]
    )


def test_keep_direction_during_free_kick() -> None:
    w = world()
    previous = create_pass(w, (0, 0), (3.0, 0.0), 1, RECEIVER, KickType.STRAIGHT, 1.0, 0.0)
    assert previous is not None
    # kicker 0.0885 m from the ball centre: distance - ball radius < 0.08 -> tolerance 0.08 rad
    close = _free_kick_world(-0.16)
    at = (3.0 * math.cos(0.1), 3.0 * math.sin(0.1))
    near = (3.0 * math.cos(0.05), 3.0 * math.sin(0.05))
    assert_pair(close, "KeepDirectionDuringFreekick", at, near, previous_selected=previous)
    # without a previous pass, in normal play, or with the shooter still far away: no limit
    assert first_failure(close, at) is None
    assert first_failure(world(), at, previous_selected=previous) is None
    far = _free_kick_world(-0.3)
    assert first_failure(far, (-2.0, 2.5), previous_selected=[previous]) is None
    # halfway between 0.08 and 0.10 m the tolerance is about pi/2
    mid = _free_kick_world(-(0.0715 + 0.0215 + 0.09))
    assert first_failure(mid, (0.5, 2.9), previous_selected=previous) is None
    assert first_failure(mid, (-1.5, 2.0), previous_selected=previous) == (
        "KeepDirectionDuringFreekick"
    )
    # a previous pass from another origin (> 0.1 m away) does not constrain
    other = create_pass(w, (0.5, 0.0), (3.0, 0.0), 1, RECEIVER, KickType.STRAIGHT, 1.0, 0.0)
    assert first_failure(close, at, previous_selected=other) is None


def test_keep_min_distance_to_ball() -> None:
    assert_pair(world(), "KeepMinDistToBall", (1.4, 0.3), (1.6, 0.0))


def test_can_be_received_outside_their_penalty_area() -> None:
    # the receiver's body 9 cm behind the target must stay out of their area grown by 9 cm
    assert_pair(world(), "CanBeReceivedOutsidePenArea", (4.03, 0.0), (4.0, 0.0))


def test_target_approach_angle_accessible() -> None:
    blocked = world(their_pos=[[0.12, 0.0], [-5.0, -4.0]])
    # a pass towards -x needs the shooter on the +x side of the ball, where the opponent is
    assert_pair(blocked, "IsTargetApproachAngleAccessible", (-2.0, 0.5), (2.5, 1.0))
    # an opponent farther than two robot radii does not block
    free = world(their_pos=[[0.2, 0.0], [-5.0, -4.0]])
    assert first_failure(free, (-2.0, 0.5)) is None
    # a teammate next to the ball blocks the same way
    mate = world(our_pos=[[-5.8, 0.0], [-0.2, 0.0], [2.0, 2.0], [0.0, 0.13]])
    assert first_failure(mate, (0.2, -2.5)) == "IsTargetApproachAngleAccessible"


def test_opponents_block_approach_angles_even_with_our_shooter_at_the_ball() -> None:
    # Decision 6: one shared obstacle list. Shooter 1 stands at the ball (kicker touching it,
    # facing +x) and an opponent presses from +x: passes towards -x need the +x side, which
    # the opponent occupies, so they are removed. (The release ignored opponents here.)
    at_ball = [[-5.8, 0.0], [-0.093, 0.0], [2.0, 2.0], [-3.0, -3.0]]
    w = world(our_pos=at_ball, their_pos=[[0.13, 0.0], [-5.0, -4.0]])
    w = w.replace(our_orientation=[0.0, 0.0, 0.0, 0.0])
    kicker = w.kicker_pos(ours=True)[1]
    assert np.hypot(*(kicker - w.ball_pos)) <= 0.09  # the case the release skipped
    ranges = inaccessible_ball_angles(w, 1)
    assert ranges.shape == (1, 2)
    assert not angles_accessible([0.0], ranges)[0]  # approach from +x blocked
    assert first_failure(w, (-2.0, 0.5)) == "IsTargetApproachAngleAccessible"
    assert first_failure(w, (2.5, 1.0)) is None  # approach from -x, where the shooter is


def test_approach_angle_quirk_fix_wraps_angles() -> None:
    # an opponent on the -x side blocks the range pi +- 1.28 rad, which crosses +-pi
    w = world(their_pos=[[-0.12, 0.0], [-5.0, -4.0]], our_pos=[[-5.8, 0], [0.2, 0], [2, 2], [3, 3]])
    w = w.replace(our_orientation=[0.0, math.pi, 0.0, 0.0])
    ranges = inaccessible_ball_angles(w, 1)
    assert ranges.shape == (1, 2) and ranges[0, 1] > math.pi
    lower, upper = (2.0, -0.3), (2.0, 0.3)  # approach angles pi - 0.149 and -pi + 0.149
    assert first_failure(w, lower) == "IsTargetApproachAngleAccessible"
    assert first_failure(w, upper) == "IsTargetApproachAngleAccessible"
    raw = FilterConfig(wrap_accessibility_angles=False)
    assert first_failure(w, lower, config=raw) == "IsTargetApproachAngleAccessible"
    assert first_failure(w, upper, config=raw) is None  # the reference's raw comparison misses it


def test_ball_accessibility_math() -> None:
    # spec §13.7 PassGeneratorTest.testBallAccessibilityMath
    r1 = [[0.0, 0.2]]
    assert list(angles_accessible([0.1, 0.3], r1)) == [False, True]
    r2 = [[0.0, 0.2], [0.25, 0.4]]
    assert not angles_accessible([0.3], r2)[0]
    assert np.all(angles_accessible([-0.1, -0.4, -0.7, -0.5, math.pi / 2], r2))
    r3 = [[-0.1, 0.1]]
    assert list(angles_accessible([0.0, 0.3], r3)) == [False, True]
    r4 = [[-math.pi / 2, math.pi / 2]]
    assert list(angles_accessible([0.0, math.pi / 2 + 0.1, -math.pi / 2 - 0.1], r4)) == [
        False,
        True,
        True,
    ]
    for wrap in (True, False):
        assert np.all(angles_accessible([0.0, 3.0], np.zeros((0, 2)), wrap=wrap))


def test_inaccessible_ranges_from_penalty_area_and_rolling_ball() -> None:
    # ball right in front of their penalty area: the area's edges block approach angles
    w = world(ball_pos=[4.15, 0.0], our_pos=[[-5.8, 0], [4.0, 0.0], [2, 2], [-3, -3]])
    ranges = inaccessible_ball_angles(w, 1)
    assert ranges.shape[0] == 4
    # approaching from +x (inside the area) is blocked, from -x it is not
    assert list(angles_accessible([0.0, math.pi], ranges)) == [False, True]
    # a rolling ball has no ranges
    rolling = w.replace(ball_vel=[1.0, 0.0])
    assert inaccessible_ball_angles(rolling, 1).shape == (0, 2)


def test_is_not_near_goal_line() -> None:
    assert_pair(world(), "IsNotNearGoalLine", (5.82, 3.0), (5.78, 3.0))


def test_is_reachable_opponent_teammate_ball_and_near_miss() -> None:
    target = (2.0, -2.0)
    # receiver (2, 2) drives straight down; an opponent on the way (reached before 1 s) blocks
    blocked = world(their_pos=[[2.0, 0.8], [-5.0, -4.0]])
    near = world(their_pos=[[2.3, 0.8], [-5.0, -4.0]])
    assert first_failure(blocked, target) == "IsReachable"
    assert first_failure(near, target) is None
    # opponents are only considered for the first second of the path
    late = world(their_pos=[[2.0, -1.2], [-5.0, -4.0]])
    assert first_failure(late, target) is None
    # teammates count for the whole path
    mate = world(our_pos=[[-5.8, 0.0], [-0.2, 0.0], [2.0, 2.0], [2.0, -1.2]])
    assert first_failure(mate, target) == "IsReachable"

    # the ball lying on the way blocks (ball at rest at the kick origin, shooter beside it)
    def ball_on(x: float) -> WorldState:
        return world(
            ball_pos=[x, 0.5],
            our_pos=[[-5.8, 0.0], [x + 0.2, 0.5], [2.0, 2.0], [-3.0, -3.0]],
            our_orientation=[0.0, math.pi, 0.0, 0.0],
        )

    assert first_failure(ball_on(2.0), target) == "IsReachable"
    assert first_failure(ball_on(2.25), target) is None
    # during stop (and the opponents' restarts) the path keeps the stop radius to the ball
    stopped = ball_on(2.25).replace(game_state=GameState.STOP)
    assert first_failure(stopped, target) == "IsReachable"
    assert first_failure(ball_on(2.65).replace(game_state=GameState.STOP), target) is None
    # crossing our penalty area is not allowed
    defender = world(our_pos=[[-5.8, 0.0], [-0.2, 0.0], [-4.5, 2.6], [-3.6, 2.6]])
    ctx = ctx_for(defender)
    ok, times = is_reachable(ctx, np.array([[-4.5, -2.6], [-3.6, -2.6]]), np.array([2, 3]))
    assert list(ok) == [False, True] and np.all(times > 0)


def test_check_targets_codes_and_counts() -> None:
    w = world()
    ctx = ctx_for(w)
    targets = np.array([[3.0, 4.55], [-2.75, 0.0], [1.4, 0.3], [2.5, 1.0], [5.82, 3.0]])
    codes = check_targets(ctx, targets, np.full(5, RECEIVER))
    names = code_names(codes)
    assert names == ["inField", "NotInPenArea", "KeepMinDistToBall", None, "IsNotNearGoalLine"]
    assert codes[3] == PASSED
    assert count_rejections(codes) == {
        "inField": 1,
        "NotInPenArea": 1,
        "KeepMinDistToBall": 1,
        "IsNotNearGoalLine": 1,
    }
    assert check_targets(ctx, np.zeros((0, 2)), np.zeros(0, dtype=np.int64)).shape == (0,)


def test_orientation_reached_in_time() -> None:
    # ball rolling in from -x to the shooter at the origin
    facing = math.atan2(2.0, -2.5)
    w = world(
        ball_pos=[-2.0, 0.0],
        ball_vel=[2.0, 0.0],
        our_pos=[[-5.8, 0], [0.1, 0], [2, 2], [-3, -3]],
        our_orientation=[0.0, facing, 0.0, 0.0],
    )
    # RECEIVE: the outgoing pass makes pi/2 with the way back to the ball; REDIRECT: 0.675 rad
    receive = create_pass(w, (0, 0), (0.0, 2.5), 1, RECEIVER, KickType.STRAIGHT, 1.0, 0.0)
    redirect = create_pass(w, (0, 0), (-2.5, 2.0), 1, RECEIVER, KickType.STRAIGHT, 1.0, 0.0)
    assert receive is not None and redirect is not None
    assert receive.receive_mode is ReceiveMode.RECEIVE
    assert redirect.receive_mode is ReceiveMode.REDIRECT
    batch = PassBatch.from_passes([receive, redirect])
    # RECEIVE: turn to face the ball (angle pi); the redirect already faces its target
    t_turn = math.sqrt(2 * (math.pi - facing) / 50)
    tight = KickOrigin(pos=(0.0, 0.0), shooter=1, impact_time=t_turn + 0.14, at_rest=False)
    loose = KickOrigin(pos=(0.0, 0.0), shooter=1, impact_time=t_turn + 0.16, at_rest=False)
    assert list(can_target_orientation_be_reached_in_time(w, batch, tight)) == [False, True]
    assert list(can_target_orientation_be_reached_in_time(w, batch, loose)) == [True, True]
    rest = KickOrigin(pos=(0.0, 0.0), shooter=1)
    assert list(can_target_orientation_be_reached_in_time(w, batch, rest)) == [True, True]
    # a tiny turn (< 0.08 s) is always allowed
    small = w.replace(our_orientation=[0.0, math.pi - 0.1, 0.0, 0.0])
    late = KickOrigin(pos=(0.0, 0.0), shooter=1, impact_time=0.01, at_rest=False)
    assert can_target_orientation_be_reached_in_time(small, batch.take([0]), late)[0]


def _pen_area_batch(kick_speed: float, chip: bool) -> PassBatch:
    source = np.array([[-3.0, 0.0]])
    target = np.array([[-3.5, 0.3]])
    unit = (target - source) / np.linalg.norm(target - source)
    c = math.cos(math.pi / 4) if chip else 1.0
    vel = np.concatenate(
        [unit[0] * kick_speed * c, [kick_speed * math.sin(math.pi / 4) if chip else 0.0]]
    )
    return PassBatch(
        source=source,
        target=target,
        kick_vel=vel[None],
        kick_speed=np.array([kick_speed]),
        duration=np.array([1.0]),
        receiving_speed=np.array([1.0]),
        shooter=np.array([1]),
        receiver=np.array([RECEIVER]),
        redirect=np.array([False]),
        preparation_time=np.array([0.0]),
        impact_time=np.array([0.0]),
    )


def test_not_reaching_our_penalty_area_soon_and_chip_quirk_fix() -> None:
    w = world(ball_pos=[-3.0, 0.0], our_pos=[[-5.8, 0.0], [-2.8, 0.0], [2.0, 2.0], [-3.0, -3.0]])
    # the line ball -> target crosses the front edge x = -4.2 at 1.2 / cos(angle) from the ball
    dist = 1.2 * math.hypot(0.5, 0.3) / 0.5
    assert not not_reaching_our_penalty_area_soon(w, _pen_area_batch(4.0, False))[0]
    t_slow, _ = flat_travel(np.array([dist]), np.array([1.5]))
    assert t_slow[0] > 1.5
    assert not_reaching_our_penalty_area_soon(w, _pen_area_batch(1.5, False))[0]
    # a chip speed where the straight model says "< 1.5 s" but the chip model says ">= 1.5 s"
    speeds = np.linspace(1.0, 6.0, 501)
    t_flat, _ = flat_travel(np.full(501, dist), speeds)
    t_chip, _ = chip_travel(np.full(501, dist), speeds)
    pick = np.flatnonzero((t_flat < 1.5) & (t_chip >= 1.5))
    assert pick.size
    v = float(speeds[pick[0]])
    chip = _pen_area_batch(v, True)
    assert chip.is_chip[0]
    assert not_reaching_our_penalty_area_soon(w, chip)[0]
    quirk = FilterConfig(chip_model_for_pen_area_timing=False)
    assert not not_reaching_our_penalty_area_soon(w, chip, quirk)[0]
    # a pass away from our area is never affected
    away = world(ball_pos=[-3.0, 0.0])
    b = PassBatch.from_passes(
        [create_pass(away, (-3, 0), (-1.0, 0.5), 1, RECEIVER, KickType.STRAIGHT, 0.0, 0.0)]  # type: ignore[list-item]
    )
    assert not_reaching_our_penalty_area_soon(away, b)[0]


def test_bad_input() -> None:
    w = world()
    ctx = ctx_for(w)
    with pytest.raises(ValueError, match="targets"):
        check_targets(ctx, np.zeros((3, 3)), [2, 2, 2])
    with pytest.raises(ValueError, match="receivers"):
        check_targets(ctx, np.zeros((2, 2)), [2, 9])
    with pytest.raises(ValueError, match="receivers"):
        check_targets(ctx, np.zeros((2, 2)), [2.0, 1.0])
    with pytest.raises(ValueError, match="shooter"):
        FilterContext.build(w, KickOrigin(pos=(0.0, 0.0), shooter=7))
    with pytest.raises(ValueError, match="origin"):
        FilterContext.build(w, (0.0, 0.0))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="min_distance_to_ball"):
        FilterConfig(min_distance_to_ball=-1.0)
    with pytest.raises(ValueError, match="wrap_accessibility_angles"):
        FilterConfig(wrap_accessibility_angles=1)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="reachable_time_step"):
        FilterConfig(reachable_time_step=0.0)
    with pytest.raises(TypeError):
        FilterConfig(not_a_key=1.0)  # type: ignore[call-arg]


def test_is_reachable_matches_brute_force_on_random_worlds() -> None:
    from heuristics.bang_bang import BangBang2DBatch
    from heuristics.filters import reception_spots
    from heuristics.scenes import random_world

    rng = np.random.default_rng(4)
    cfg = FilterConfig()
    for _ in range(8):
        w = random_world(rng, Field.div_b(), 6, 6, max_robot_speed=2.0)
        ctx = FilterContext.build(w, KickOrigin(pos=tuple(w.ball_pos), shooter=1))
        targets = rng.uniform([-4.0, -2.5], [4.0, 2.5], (30, 2))
        receivers = rng.integers(2, 6, 30)
        got, times = is_reachable(ctx, targets, receivers)
        spots = reception_spots(w, w.ball_pos, targets)
        traj = BangBang2DBatch(w.our_pos[receivers], spots, w.our_vel[receivers], 3.0, 3.0)
        np.testing.assert_allclose(times, traj.total_time)
        for i in range(30):
            ts = np.minimum(np.arange(0.1, max(times[i], 0.1) + 0.05, 0.05), times[i])
            p = BangBang2DBatch(
                w.our_pos[receivers[i]], spots[i], w.our_vel[receivers[i]], 3.0, 3.0
            ).position(ts)
            ok = w.field.rect_with_boundary.with_margin(-0.09).contains(p).all()
            ok &= not w.field.in_our_penalty_area(p, 0.09).any()
            ok &= not w.field.in_their_penalty_area(p, 0.045).any()
            for j in range(w.n_ours):
                if j != receivers[i]:
                    q = w.our_pos[j] + w.our_vel[j] * ts[:, None]
                    ok &= bool(np.all(np.hypot(*(p - q).T) >= cfg.reachable_robot_clearance))
            for j in range(w.n_theirs):
                q = w.their_pos[j] + w.their_vel[j] * ts[:, None]
                early = ts <= 1.0 + 1e-9
                ok &= bool(np.all(np.hypot(*(p - q).T)[early] >= cfg.reachable_robot_clearance))
            ok &= bool(np.all(np.hypot(*(p - w.ball_pos).T) >= cfg.reachable_ball_clearance))
            assert got[i] == ok, i


def test_accessibility_is_invariant_to_full_turns() -> None:
    from hypothesis import given, settings
    from hypothesis import strategies as st

    angle = st.floats(-10.0, 10.0, allow_nan=False)

    @settings(max_examples=200, deadline=None)
    @given(a=angle, right=angle, width=st.floats(0.0, 3.0), turns=st.integers(-3, 3))
    def check(a: float, right: float, width: float, turns: int) -> None:
        ranges = np.array([[right, right + width]])
        # inside iff the angular distance to the range centre is at most half its width
        gap = abs(math.remainder(a - (right + width / 2), 2 * math.pi))
        if abs(gap - width / 2) < 1e-9:
            return  # on an edge: rounding decides
        base = angles_accessible([a], ranges)[0]
        assert base == (gap > width / 2)
        assert angles_accessible([a + 2 * np.pi * turns], ranges)[0] == base
        assert angles_accessible([a], ranges + 2 * np.pi * turns)[0] == base

    check()


@pytest.mark.parametrize("chip", [False, True])
def test_ball_at_clipped_times_equals_ball_at_distinct_times(chip: bool) -> None:
    """IsReachable evaluates the ball only at the m sample times and the k path end times; that
    is exact only because the ball models are elementwise in t."""
    from heuristics.ball import ChipBallTrajectory, FlatBallTrajectory

    traj: FlatBallTrajectory | ChipBallTrajectory
    if chip:
        traj = ChipBallTrajectory.from_state(np.array([0.5, -1, 0.0]), np.array([2.5, 1.0, 3.0]))
    else:
        traj = FlatBallTrajectory(np.array([0.5, -1]), np.array([3.0, 1.5]))
    rng = np.random.default_rng(3)
    times = 0.1 + 0.05 * np.arange(57)
    total = rng.uniform(0, 3.5, 301)
    direct = traj.pos_at(np.minimum(times[None, :], total[:, None]))[..., :2]
    split = np.where(
        (times[None, :] < total[:, None])[..., None],
        traj.pos_at(times)[None, :, :2],
        traj.pos_at(total)[:, None, :2],
    )
    assert np.array_equal(direct, split)
    # one call on the concatenated times (as IsReachable does) gives the same values again
    both = traj.pos_at(np.concatenate([times, total]))
    assert np.array_equal(both[: times.size], traj.pos_at(times))
    assert np.array_equal(both[times.size :], traj.pos_at(total))


def test_shared_ball_trajectory_is_built_once_per_world() -> None:
    from heuristics.ball import BallParams
    from heuristics.filters import _shared_ball_trajectory, ball_trajectory

    w = world(ball_vel=(1.5, -0.4))
    first = _shared_ball_trajectory(w, None)
    assert _shared_ball_trajectory(w, None) is first
    times = np.linspace(0.0, 3.0, 7)
    assert np.array_equal(first.pos_at(times), ball_trajectory(w).pos_at(times))
    other_ball = BallParams(acc_roll=-0.5)
    assert _shared_ball_trajectory(w, other_ball) is not first
    w2 = world(ball_vel=(-0.7, 0.2))
    assert np.array_equal(
        _shared_ball_trajectory(w2, None).pos_at(times), ball_trajectory(w2).pos_at(times)
    )


@pytest.mark.parametrize("state", [GameState.RUNNING, GameState.STOP, GameState.FREE_KICK_US])
def test_reachable_area_rules_equal_the_field_predicates(state: GameState) -> None:
    # the compiled IsReachable on one-sample paths without robots or ball: the area rules
    from heuristics._filter_kernels import reachable_kernel
    from heuristics.scenes import random_world

    rng = np.random.default_rng(5)
    for fld in (Field.div_a(), Field.div_b()):
        w = random_world(rng, fld, 6, 6, game_state=state)
        ctx = FilterContext.build(w, KickOrigin(pos=tuple(w.ball_pos), shooter=1))
        cfg = ctx.config
        border, ours, theirs = ctx._reachable_rects
        pts = rng.uniform(-fld.half_length - 0.4, fld.half_length + 0.4, (400, 2))
        pts[:, 1] *= fld.width / fld.length
        # points exactly on every edge (the inclusive comparisons must agree there)
        edge_pts = np.array(
            [
                e
                for r in (border, ours, theirs)
                for e in ((r.x_min, r.y_max), (r.x_max, r.y_min), (r.x_min, 0.0), (0.0, r.y_max))
            ]
        )
        pts = np.concatenate([pts, edge_pts, -edge_pts])
        standard = state.is_standard_situation or state is GameState.STOP
        margin = (
            cfg.reachable_their_area_margin_standard
            if standard
            else cfg.reachable_their_area_margin
        )
        expected = fld.rect_with_boundary.with_margin(cfg.reachable_border_margin).contains(pts)
        expected &= ~fld.in_our_penalty_area(pts, cfg.reachable_our_area_margin)
        expected &= ~fld.in_their_penalty_area(pts, margin)
        k = pts.shape[0]
        got = np.empty(k, dtype=bool)
        reachable_kernel(
            pts[:, :1].copy(), pts[:, 1:].copy(), np.zeros((k, 1)), np.zeros(1), np.zeros(k),
            np.zeros(k, dtype=np.int64), np.zeros((0, 2)), np.zeros((0, 2)),
            np.zeros(0, dtype=bool), np.zeros(0, dtype=np.int64), ctx._reachable_bounds,
            np.array([1e9]), np.array([1e9]), False, np.array([0.18, 1.0, 0.0]), got,
        )  # fmt: skip
        assert np.array_equal(got, expected)


def test_pen_area_timing_on_the_crossings_alone_equals_all_edges() -> None:
    """not_reaching_our_penalty_area_soon times only the half-lines that cross an edge; the
    result equals timing all n x 3 edge crossings and masking afterwards."""
    from heuristics.ball import BallParams
    from heuristics.geometry import segment_intersections
    from heuristics.passes import chip_travel, flat_travel

    rng = np.random.default_rng(9)
    cfg = FilterConfig()
    for ball_x in (-1.0, -3.5, 2.0):
        w = world(ball_pos=[ball_x, 0.3])
        n = 300
        kick_speed = rng.uniform(0.5, 6.5, n)
        chip = rng.random(n) < 0.5
        target = rng.uniform([-6.0, -4.5], [6.0, 4.5], (n, 2))
        target[:5] = w.ball_pos  # zero direction
        batch = PassBatch(
            source=np.tile(w.ball_pos, (n, 1)),
            target=target,
            kick_vel=np.column_stack([kick_speed, np.zeros(n), np.where(chip, 1.0, 0.0)]),
            kick_speed=kick_speed,
            duration=np.ones(n),
            receiving_speed=np.ones(n),
            shooter=np.ones(n, dtype=np.int64),
            receiver=np.full(n, 2, dtype=np.int64),
            redirect=np.zeros(n, dtype=bool),
            preparation_time=np.zeros(n),
            impact_time=np.zeros(n),
        )
        got = not_reaching_our_penalty_area_soon(w, batch, cfg)
        # the plain (n, 3) formulation
        fld, b = w.field, w.ball_pos
        direction = batch.target - b
        norm = np.hypot(direction[:, 0], direction[:, 1])
        reach = 2.0 * float(np.hypot(fld.length, fld.width)) + 1.0
        far = b + direction / np.where(norm > 1e-9, norm, 1.0)[:, None] * reach
        segs = fld.our_penalty_area.perimeter_segments
        s, _, hit = segment_intersections(b, far[:, None, :], segs[None, :, 0], segs[None, :, 1])
        hit &= (norm > 1e-9)[:, None]
        crossing = b + s[..., None] * (far - b)[:, None, :]
        dist = np.hypot(*(crossing - batch.source[:, None, :]).transpose(2, 0, 1))
        speed = np.broadcast_to(batch.kick_speed[:, None], dist.shape)
        t, _ = flat_travel(dist.ravel(), speed.ravel(), BallParams())
        t_chip, _ = chip_travel(dist.ravel(), speed.ravel(), BallParams(), math.pi / 4)
        t = np.where(np.broadcast_to(chip[:, None], dist.shape).ravel(), t_chip, t)
        too_soon = hit & (t.reshape(dist.shape) < cfg.min_pass_duration_until_reaching_penalty_area)
        expected = ~np.any(too_soon, axis=1)
        assert np.array_equal(got, expected)
        assert (~expected).sum() > 0 and expected.sum() > 0


@pytest.mark.parametrize("state", list(GameState))
def test_fused_cheap_checks_equal_the_check_functions(state: GameState) -> None:
    """run_point_checks / passes_cheap_checks evaluate the cheap checks in one compiled pass;
    its first failure per target equals the plain loop over the POINT_CHECKS functions."""
    from heuristics.filters import POINT_CHECKS, _cheap_codes, check_targets, passes_cheap_checks
    from heuristics.scenes import random_world

    rng = np.random.default_rng(21)
    # a teammate next to the ball blocks approach angles (IsTargetApproachAngleAccessible)
    blocked = world(our_pos=[[-5.8, 0.0], [-0.2, 0.0], [2.0, 2.0], [0.05, 0.12]], game_state=state)
    cases = [(fld, speed) for fld in (Field.div_a(), Field.div_b()) for speed in (0.0, 0.3, 2.0)]
    for case, (fld, speed) in enumerate([(Field.div_a(), 0.0), *cases]):
        if case == 0:
            w = blocked
            assert FilterContext.build(w, KickOrigin(pos=(0.0, 0.0), shooter=1)).inaccessible.size
        else:
            w = random_world(rng, fld, 6, 6, max_ball_speed=speed, game_state=state)
            ball = (float(w.ball_pos[0]), float(w.ball_pos[1]))
            previous = Pass(
                source=ball, target=(ball[0] + 1.0, ball[1] + 1.0), kick=KickType.STRAIGHT,
                duration=1.0, kick_speed=3.0, receiving_speed=1.0, shooter=1, receiver=2,
                receive_mode=ReceiveMode.RECEIVE, preparation_time=0.0, kick_vel=(2.1, 2.1, 0.0),
            )  # fmt: skip
            ctx = FilterContext.build(w, KickOrigin(pos=ball, shooter=1), None, previous)
            n = 500
            targets = rng.uniform(
                [-fld.half_length - 0.2, -fld.half_width - 0.2],
                [fld.half_length + 0.2, fld.half_width + 0.2],
                (n, 2),
            )
            receivers = rng.integers(2, 6, n)
            # first failure by the plain loop over the checks
            codes = np.full(n, -1)
            alive = np.ones(n, dtype=bool)
            for i, (_, check) in enumerate(POINT_CHECKS):
                ok = check(ctx, targets, receivers)
                codes[alive & ~ok] = i
                alive &= ok
            np.testing.assert_array_equal(_cheap_codes(ctx, targets), codes)
            np.testing.assert_array_equal(passes_cheap_checks(ctx, targets, receivers), codes == -1)
            assert len(set(codes.tolist())) > 3  # several checks fail somewhere
            got_codes = check_targets(ctx, targets, receivers)
            cheap_failed = codes >= 0
            assert np.array_equal(got_codes[cheap_failed], codes[cheap_failed])
            assert np.all(np.isin(got_codes[~cheap_failed], [-1, len(POINT_CHECKS)]))
