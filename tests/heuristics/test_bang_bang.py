"""Bang-bang trajectories against the reference values of spec §13.1-13.3 and §6.4, plus
invariants (hypothesis) and input validation."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heuristics import _bang_bang_solver as bbs
from heuristics import bang_bang as bb
from heuristics.bang_bang import (
    BangBang1D,
    BangBang1DBatch,
    BangBang2D,
    BangBang2DBatch,
    bang_bang_2d_time,
    rotation_time,
)

TOL = 1e-4  # spec decision 4

# --------------------------------------------------------------------------------------------
# §13.1 1-D, v_max 2, a_max 3: (s0, s1, v0) -> parts (t_end, acc, v0, s0), total time
# --------------------------------------------------------------------------------------------

Case1D = tuple[tuple[float, float, float], list[tuple[float, float, float, float]], float]
CASES_1D: dict[str, Case1D] = {
    "A": (
        (0, 0.5, 0.5),
        [(0.258252, 3, 0.5, 0), (0.683170, -3, 1.274755, 0.229167)],
        0.683170,
    ),
    "B": (
        (0, 2.0, 0.5),
        [(0.5, 3, 0.5, 0), (0.854167, 0, 2, 0.625), (1.520833, -3, 2, 1.333333)],
        1.520833,
    ),
    "C": (
        (0, 2.0, 2.5),
        [(0.166667, -3, 2.5, 0), (0.645833, 0, 2, 0.375), (1.3125, -3, 2, 1.333333)],
        1.3125,
    ),
    "D": (
        (0, 0.5, -1.0),
        [(0.804738, 3, -1, 0), (1.276142, -3, 1.414214, 0.166667)],
        1.276142,
    ),
    "E": (
        (0, 2.0, -1.0),
        [(1.0, 3, -1, 0), (1.416667, 0, 2, 0.5), (2.083333, -3, 2, 1.333333)],
        2.083333,
    ),
    "F": (
        (0, 0.5, 3.0),
        [(1.577350, -3, 3, 0), (2.154701, 3, -1.732051, 1.0)],
        2.154701,
    ),
    "G": (
        (0, 0.5, 5.0),
        [(2.333333, -3, 5, 0), (3.5, 0, -2, 3.5), (4.166667, 3, -2, 1.166667)],
        4.166667,
    ),
    "backward": (
        (0, -1.0, 0),
        [(0.577350, -3, 0, 0), (1.154701, 3, -1.732051, -0.5)],
        1.154701,
    ),
    "at_target": ((1, 1, 0), [(0, 3, 0, 1), (0, -3, 0, 1)], 0.0),
    "adapt_vel": (
        (0, 3, 2.1),
        [(0, 3, 2, 0), (1.166667, 0, 2, 0), (1.833333, -3, 2, 2.333333)],
        1.833333,
    ),
}


@pytest.mark.parametrize("name", sorted(CASES_1D))
def test_1d_reference_parts(name: str) -> None:
    (s0, s1, v0), parts, total = CASES_1D[name]
    traj = BangBang1D(s0, s1, v0, 2.0, 3.0)
    assert traj.total_time == pytest.approx(total, abs=TOL)
    assert len(traj.parts) == len(parts)
    np.testing.assert_allclose(np.array(traj.parts), np.array(parts, dtype=float), atol=TOL)
    # (T) assertions: exact arrival at rest, parts in time order
    assert traj.position(traj.total_time) == pytest.approx(s1, abs=1e-6)
    assert traj.velocity(traj.total_time) == 0.0
    ends = [p.t_end for p in traj.parts]
    assert ends == sorted(ends)


@pytest.mark.parametrize(
    ("name", "t", "pos", "vel"),
    [("A", 0.25, 0.21875, 1.25), ("F", 0.25, 0.65625, 2.25), ("G", 0.25, 1.15625, 4.25)],
)
def test_1d_reference_evaluation(name: str, t: float, pos: float, vel: float) -> None:
    (s0, s1, v0), _, _ = CASES_1D[name]
    traj = BangBang1D(s0, s1, v0, 2.0, 3.0)
    assert traj.position(t) == pytest.approx(pos, abs=TOL)
    assert traj.velocity(t) == pytest.approx(vel, abs=TOL)
    assert isinstance(traj.position(t), float)


def test_1d_case_c_final_position() -> None:
    traj = BangBang1D(0, 2.0, 2.5, 2.0, 3.0)
    assert traj.position(traj.total_time) == pytest.approx(1.99999976, abs=1e-6)


def test_1d_evaluation_outside_the_time_range() -> None:
    traj = BangBang1D(0.3, -1.2, 1.0, 2.0, 3.0)
    assert traj.position(-5.0) == 0.3
    assert traj.velocity(-5.0) == 1.0
    assert traj.acceleration(-5.0) == traj.parts[0].acc
    late = np.array([traj.total_time + 1e-9, 100.0, 1e6])
    np.testing.assert_array_equal(traj.position(late), -1.2)
    np.testing.assert_array_equal(traj.velocity(late), 0.0)
    np.testing.assert_array_equal(traj.acceleration(late), 0.0)


def test_1d_array_evaluation_keeps_shape_and_matches_scalar() -> None:
    traj = BangBang1D(0, 2.0, -1.0, 2.0, 3.0)
    t = np.linspace(-0.5, 3, 24).reshape(4, 6)
    pos = traj.position(t)
    assert pos.shape == (4, 6)
    expected = [traj.position(float(x)) for x in t.ravel()]
    np.testing.assert_array_equal(pos.ravel(), expected)


def test_adapt_vel_is_signed_in_1d() -> None:
    # adaptVel compares the signed velocity (spec §4.1): +2.1 is snapped to 2, -2.1 is not.
    assert BangBang1D(0, 3, 2.1, 2.0, 3.0).parts[0].v0 == 2.0
    assert BangBang1D(0, -3, -2.1, 2.0, 3.0).parts[0].v0 == -2.1
    assert BangBang1D(0, 3, 2.3, 2.0, 3.0).parts[0].v0 == 2.3


# --------------------------------------------------------------------------------------------
# §13.2 2-D synchronous
# --------------------------------------------------------------------------------------------

CASES_2D = [
    # s0, s1, v0, v_max, a_max, T, Tx, Ty, x parts, y parts
    (
        (0, 0),
        (1, 2),
        (0, 0),
        2,
        3,
        1.784705,
        1.784705,
        1.784700,
        [
            (0.666667, 1.341635, 0, 0),
            (1.118038, 0, 0.894424, 0.298141),
            (1.784705, -1.341635, 0.894424, 0.701859),
        ],
        [
            (0.666667, 2.683284, 0, 0),
            (1.118033, 0, 1.788856, 0.596285),
            (1.784700, -2.683284, 1.788856, 1.403715),
        ],
    ),
    (
        (0, 0),
        (1, 2),
        (0.5, -0.3),
        2,
        3,
        1.843096,
        1.842586,
        1.843096,
        [
            (0.170883, 1.008503, 0.5, 0),
            (1.175920, 0, 0.672336, 0.100166),
            (1.842586, -1.008503, 0.672336, 0.775888),
        ],
        [
            (0.772846, 2.825406, -0.3, 0),
            (1.176429, 0, 1.883604, 0.611941),
            (1.843096, -2.825406, 1.883604, 1.372132),
        ],
    ),
    (
        (-1, 2),
        (3, -1),
        (1.5, 1.0),
        3,
        3,
        2.747914,
        2.747914,
        2.747691,
        [
            (0.161950, 1.789869, 1.5, -1),
            (1.747914, 0, 1.789869, -0.733603),
            (2.747914, -1.789869, 1.789869, 2.105066),
        ],
        [
            (1.415357, -2.407565, 1.0, 2.0),
            (1.747691, 0, -2.407565, 1.003896),
            (2.747691, 2.407565, -2.407565, 0.203782),
        ],
    ),
    (
        (0, 0),
        (0, 0),
        (1, 0),
        2,
        3,
        0.804738,
        0.804738,
        0.0,
        [(0.569036, -3, 1, 0), (0.804738, 3, -0.707107, 0.083333)],
        None,
    ),
    (
        (0, 0),
        (3, 0),
        (0, 0),
        3,
        4,
        1.75,
        1.75,
        0.0,
        [(0.75, 4, 0, 0), (1.0, 0, 3, 1.125), (1.75, -4, 3, 1.875)],
        None,
    ),
]


@pytest.mark.parametrize("case", CASES_2D, ids=range(len(CASES_2D)))
def test_2d_reference(case: tuple) -> None:  # type: ignore[type-arg]
    s0, s1, v0, vm, am, total, tx, ty, x_parts, y_parts = case
    traj = BangBang2D(s0, s1, v0, vm, am)
    assert traj.total_time == pytest.approx(total, abs=TOL)
    assert traj.x.total_time == pytest.approx(tx, abs=TOL)
    assert traj.y.total_time == pytest.approx(ty, abs=TOL)
    np.testing.assert_allclose(np.array(traj.x.parts), np.array(x_parts, float), atol=TOL)
    if y_parts is not None:
        np.testing.assert_allclose(np.array(traj.y.parts), np.array(y_parts, float), atol=TOL)
    else:  # y gets a vanishing share of the limits and has nothing to do
        assert all(p.t_end == 0.0 for p in traj.y.parts)
    np.testing.assert_allclose(traj.position(traj.total_time), s1, atol=1e-9)


def test_2d_reference_evaluation() -> None:
    traj = BangBang2D((0, 0), (1, 2), (0, 0), 2, 3)
    np.testing.assert_allclose(traj.position(0.5), (0.168, 0.335), atol=1e-3)
    np.testing.assert_allclose(traj.velocity(0.5), (0.671, 1.342), atol=1e-3)


def test_2d_accuracy() -> None:
    # (T) testAccuracy: a tiny y offset/velocity must not change the total time
    s0 = (-677.6483764648438e-3, 0.011869861744344234e-3)
    s1 = (-186.5e-3, -0.0)
    a = BangBang2D(s0, s1, (0.09700202941894531, 4.835854306293186e-4), 2, 2)
    b = BangBang2D(s0, s1, (0.09700202941894531, 0.0), 2, 2)
    assert a.total_time == pytest.approx(b.total_time, abs=1e-4)
    assert a.total_time == pytest.approx(0.944978595, abs=TOL)
    assert b.total_time == pytest.approx(0.944978476, abs=TOL)


def _monte_carlo_problems(rng: np.random.Generator, n: int, vel_scale: float) -> tuple:  # type: ignore[type-arg]
    s0 = (rng.random((n, 2)) - 0.5) * 10
    s1 = (rng.random((n, 2)) - 0.5) * 10
    v0 = (rng.random((n, 2)) - 0.5) * vel_scale
    return s0, s1, v0


def _check_arrival(traj: BangBang2DBatch, s1: np.ndarray) -> None:
    total = traj.total_time
    assert np.all(total >= 0)
    for axis in (traj.x, traj.y):
        assert np.all(np.diff(axis.part_end_times, axis=-1) >= 0)
    assert np.all(np.linalg.norm(traj.velocity(total), axis=-1) < 1e-3)
    assert np.all(np.abs(traj.position(total) - s1) < 1e-5)
    # arrival is also reached from within the last part (not only by the "at rest" branch)
    just_before = np.maximum(total - 1e-9, 0.0)
    assert np.all(np.abs(traj.position(just_before) - s1) < 1e-5)


@pytest.mark.parametrize("vel_scale", [2.0, 4.0], ids=["within_limit", "above_v_max"])
def test_2d_monte_carlo(vel_scale: float) -> None:
    rng = np.random.default_rng(0)
    s0, s1, v0 = _monte_carlo_problems(rng, 1000, vel_scale)
    _check_arrival(BangBang2DBatch(s0, s1, v0, 2.0, 3.0), s1)


@pytest.mark.parametrize("vel_scale", [2.0, 4.0], ids=["within_limit", "above_v_max"])
def test_async_monte_carlo(vel_scale: float) -> None:
    rng = np.random.default_rng(0)
    s0, s1, v0 = _monte_carlo_problems(rng, 1000, vel_scale)
    angle = (rng.random(1000) - 0.5) * 2 * np.pi
    direction = np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    _check_arrival(BangBang2DBatch.asynchronous(s0, s1, v0, 2.0, 3.0, direction), s1)


def test_2d_synchronous_axes_finish_together() -> None:
    rng = np.random.default_rng(1)
    s0, s1, v0 = _monte_carlo_problems(rng, 500, 2.0)
    traj = BangBang2DBatch(s0, s1, v0, 2.0, 3.0)
    tx, ty = traj.x.total_time, traj.y.total_time
    # the bisection stops at SYNC_ACCURACY or runs out of steps with one axis at ~0 s
    both_move = (np.abs(s1 - s0) > 0.05).all(axis=-1)
    assert np.all(np.abs(tx - ty)[both_move] < 1e-3)


# --------------------------------------------------------------------------------------------
# §13.3 asynchronous and orientation
# --------------------------------------------------------------------------------------------


def test_async_reference_and_mirror() -> None:
    traj = BangBang2D.asynchronous((1, 1), (2, 2), (1, 1), 2, 3, (1, 1))
    assert traj.total_time == pytest.approx(1.333333, abs=TOL)
    assert traj.total_time_to_primary_direction == pytest.approx(0.0, abs=TOL)
    np.testing.assert_allclose(traj.position(0.3), (1.3, 1.3), atol=TOL)
    mirror = BangBang2D.asynchronous((-1, -1), (-2, -2), (-1, -1), 2, 3, (-1, -1))
    np.testing.assert_allclose(mirror.position(0.0), (-1, -1), atol=1e-9)
    np.testing.assert_allclose(mirror.velocity(0.0), (-1, -1), atol=1e-9)
    np.testing.assert_allclose(mirror.position(10.0), (-2, -2), atol=1e-9)
    np.testing.assert_allclose(mirror.velocity(10.0), (0, 0), atol=1e-12)
    t = np.linspace(0, 2, 9)
    np.testing.assert_allclose(mirror.position(t), -traj.position(t), atol=1e-9)


def test_async_reference_primary_direction() -> None:
    traj = BangBang2D.asynchronous((0, 0), (2, 1), (0, 0), 2, 3, (1, 0))
    assert traj.total_time == pytest.approx(2.080880, abs=TOL)
    assert traj.total_time_to_primary_direction == pytest.approx(1.373773, abs=TOL)
    np.testing.assert_allclose(traj.position(0.5), (0.265, 0.265), atol=1e-3)
    # the perpendicular axis gets the bigger share: it is on the line before arriving
    assert traj.total_time_to_primary_direction < traj.total_time
    sync = BangBang2D((0, 0), (2, 1), (0, 0), 2, 3)
    assert sync.total_time <= traj.total_time


def test_orientation_goes_the_short_way() -> None:
    traj = BangBang1D.orientation(3.0, -3.0, 0.0, 10.0, 20.0)
    assert traj.total_time == pytest.approx(0.237985, abs=TOL)
    assert traj.position(traj.total_time) == pytest.approx(-3.0000003, abs=1e-6)
    assert traj.position(0.1) == pytest.approx(3.0999999, abs=1e-6)
    t = np.linspace(0, 0.3, 31)
    pos = traj.position(t)
    assert np.all((pos > -np.pi) & (pos <= np.pi))
    assert np.all(traj.velocity(t) >= 0)  # counter-clockwise across +pi: the short way


def test_orientation_batch() -> None:
    batch = BangBang1DBatch.orientation([3.0, 0.0, 7.0], [-3.0, 1.0, 0.0], 0.0, 10.0, 20.0)
    single = [BangBang1D.orientation(a, b, 0.0, 10.0, 20.0) for a, b in [(3, -3), (0, 1), (7, 0)]]
    np.testing.assert_allclose(batch.total_time, [s.total_time for s in single])
    np.testing.assert_allclose(
        batch.final_position, [math.remainder(b, 2 * math.pi) for b in (-3.0, 1.0, 0.0)], atol=1e-12
    )


# --------------------------------------------------------------------------------------------
# §6.4 rotation time
# --------------------------------------------------------------------------------------------

ROTATION_CASES = [
    (0, 0, 1, 0.200000),
    (0, 0, 3, 0.346410),
    (0, 0, -0.05, 0.044721),
    (5, 0, -1, 0.323607),
    (0, 3, -3, 0.106430),
    (10, 0, 0.2, 0.019089),
]


@pytest.mark.parametrize(("v0", "s0", "s2", "expected"), ROTATION_CASES)
def test_rotation_time_reference(v0: float, s0: float, s2: float, expected: float) -> None:
    assert float(rotation_time(v0, s0, s2, 20.0, 50.0)) == pytest.approx(expected, abs=1e-6)


def test_rotation_time_vectorised() -> None:
    v0, s0, s2, expected = (np.array(c, float) for c in zip(*ROTATION_CASES, strict=True))
    result = rotation_time(v0.reshape(2, 3), s0.reshape(2, 3), s2.reshape(2, 3), 20.0, 50.0)
    assert result.shape == (2, 3)
    np.testing.assert_allclose(result.ravel(), expected, atol=1e-6)


def test_rotation_time_zero_angle_is_zero() -> None:
    # Deviation from the reference formula (documented in rotation_time): no jump at s == 0.
    assert float(rotation_time(0.0, 1.0, 1.0, 20.0, 50.0)) == 0.0
    assert float(rotation_time(0.0, 1.0, 1.0 + 1e-12, 20.0, 50.0)) < 1e-5
    assert float(rotation_time(0.0, 1.0, 1.0 - 1e-12, 20.0, 50.0)) < 1e-5


# --------------------------------------------------------------------------------------------
# batches: shapes and equality with the scalar classes
# --------------------------------------------------------------------------------------------


def test_batch_shapes() -> None:
    rng = np.random.default_rng(3)
    s0, s1, v0 = _monte_carlo_problems(rng, 5, 2.0)
    traj = BangBang2DBatch(s0, s1, v0, 2.0, np.full(5, 3.0))
    assert traj.total_time.shape == (5,)
    assert traj.position(0.3).shape == (5, 2)
    assert traj.position(np.full(5, 0.3)).shape == (5, 2)
    assert traj.velocity(np.zeros((5, 7))).shape == (5, 7, 2)
    assert traj.acceleration(np.zeros((1, 7))).shape == (5, 7, 2)
    np.testing.assert_array_equal(traj.position(0.0), s0)
    assert bang_bang_2d_time(s0, s1, v0, 2.0, 3.0).shape == (5,)
    with pytest.raises(ValueError, match="leading axes"):
        traj.position(np.zeros(4))
    one = BangBang2D(s0[0], s1[0], v0[0], 2.0, 3.0)
    assert one.position(0.1).shape == (2,)
    assert one.position(np.zeros((3, 4))).shape == (3, 4, 2)


def test_batch_per_robot_limits_match_scalar() -> None:
    rng = np.random.default_rng(4)
    s0, s1, v0 = _monte_carlo_problems(rng, 20, 4.0)
    vm = rng.uniform(0.5, 3.5, 20)
    am = rng.uniform(0.5, 5.0, 20)
    batch = BangBang2DBatch(s0, s1, v0, vm, am)
    t = rng.uniform(0, 4, (20, 6))
    pos = batch.position(t)
    for i in range(20):
        one = BangBang2D(s0[i], s1[i], v0[i], vm[i], am[i])
        assert batch.total_time[i] == one.total_time
        np.testing.assert_array_equal(pos[i], one.position(t[i]))
    np.testing.assert_array_equal(bang_bang_2d_time(s0, s1, v0, vm, am), batch.total_time)


def test_merged_replans_selected_rows() -> None:
    rng = np.random.default_rng(5)
    s0, s1, v0 = _monte_carlo_problems(rng, 6, 2.0)
    old = BangBang2DBatch(s0, s1, v0, 2.0, 3.0)
    new_target = s1 + 1.0
    new = BangBang2DBatch.asynchronous(s0, new_target, v0, 2.0, 3.0, np.array([1.0, 0.5]))
    mask = np.array([True, False, True, False, False, True])
    merged = old.merged(mask, new)
    t = rng.uniform(0, 3, (6, 5))
    np.testing.assert_array_equal(merged.position(t)[mask], new.position(t)[mask])
    np.testing.assert_array_equal(merged.position(t)[~mask], old.position(t)[~mask])
    np.testing.assert_array_equal(merged.total_time, np.where(mask, new.total_time, old.total_time))
    with pytest.raises(ValueError, match="mask"):
        old.merged(np.ones(5, bool), new)
    one_d = BangBang1DBatch(s0[:, 0], s1[:, 0], v0[:, 0], 2.0, 3.0)
    other = BangBang1DBatch(s0[:, 0], new_target[:, 0], v0[:, 0], 2.0, 3.0)
    np.testing.assert_array_equal(
        one_d.merged(mask, other).total_time, np.where(mask, other.total_time, one_d.total_time)
    )
    with pytest.raises(ValueError, match="same kind"):
        one_d.merged(mask, BangBang1DBatch.orientation(s0[:, 0], s1[:, 0], 0.0, 2.0, 3.0))


# --------------------------------------------------------------------------------------------
# hypothesis properties
# --------------------------------------------------------------------------------------------

coord = st.floats(-8, 8, allow_nan=False)
speed = st.floats(-5, 5, allow_nan=False)
limit = st.floats(0.1, 6, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(s0=coord, s1=coord, v0=speed, vm=limit, am=limit)
def test_1d_properties(s0: float, s1: float, v0: float, vm: float, am: float) -> None:
    traj = BangBang1D(s0, s1, v0, vm, am)
    parts = traj.parts
    ends = [p.t_end for p in parts]
    assert ends == sorted(ends) and ends[0] >= 0
    assert math.isclose(traj.total_time, ends[-1])
    # exact arrival
    assert traj.position(traj.total_time) == s1
    assert traj.velocity(traj.total_time) == 0.0
    assert abs(traj.position(np.nextafter(traj.total_time, 0.0)) - s1) < 1e-9 * (1 + abs(s1))
    # |v| within the limit after the first part, never above the initial speed before it
    t = np.linspace(0, traj.total_time, 101)
    vel = traj.velocity(t)
    after = t >= parts[0].t_end
    assert np.all(np.abs(vel[after]) <= vm + 1e-9)
    assert np.all(np.abs(vel) <= max(abs(v0), vm) + 1e-9)
    assert np.all(np.abs(traj.acceleration(t)) <= am + 1e-12)
    # continuity: the velocity is the derivative of the position
    mid = 0.5 * (t[1:] + t[:-1])
    dt = np.diff(t)
    ok = dt > 0
    np.testing.assert_allclose(
        (np.diff(traj.position(t)))[ok],
        (traj.velocity(mid) * dt)[ok],
        atol=1e-9 + 0.5 * am * dt.max() ** 2,
    )


@settings(max_examples=100, deadline=None)
@given(
    s0=st.tuples(coord, coord),
    s1=st.tuples(coord, coord),
    v0=st.tuples(speed, speed),
    vm=limit,
    am=limit,
)
def test_2d_properties(
    s0: tuple[float, float],
    s1: tuple[float, float],
    v0: tuple[float, float],
    vm: float,
    am: float,
) -> None:
    traj = BangBang2D(s0, s1, v0, vm, am)
    total = traj.total_time
    np.testing.assert_array_equal(traj.position(total), s1)
    np.testing.assert_array_equal(traj.velocity(total), (0.0, 0.0))
    for axis in (traj.x, traj.y):
        ends = [p.t_end for p in axis.parts]
        assert ends == sorted(ends)
    # the robot speed never exceeds the limit once both axes left their first part
    start = max(traj.x.parts[0].t_end, traj.y.parts[0].t_end)
    t = np.linspace(start, total, 50)
    assert np.all(np.linalg.norm(traj.velocity(t), axis=-1) <= vm * (1 + 1e-9) + 1e-9)
    assert np.all(np.linalg.norm(traj.acceleration(t), axis=-1) <= am * (1 + 1e-9) + 1e-9)


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 12))
def test_2d_batch_equals_loop(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    s0, s1, v0 = _monte_carlo_problems(rng, n, 5.0)
    batch = BangBang2DBatch(s0, s1, v0, 2.0, 3.0)
    t = rng.uniform(-0.5, 5, (n, 4))
    for i in range(n):
        one = BangBang2D(s0[i], s1[i], v0[i], 2.0, 3.0)
        assert batch.total_time[i] == one.total_time
        np.testing.assert_array_equal(batch.position(t)[i], one.position(t[i]))
        np.testing.assert_array_equal(batch.velocity(t)[i], one.velocity(t[i]))
        np.testing.assert_array_equal(batch.acceleration(t)[i], one.acceleration(t[i]))


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(1, 12))
def test_1d_batch_equals_loop(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    s0, s1 = rng.uniform(-5, 5, (2, n))
    v0 = rng.uniform(-4, 4, n)
    vm, am = rng.uniform(0.2, 4, (2, n))
    batch = BangBang1DBatch(s0, s1, v0, vm, am)
    t = rng.uniform(-0.5, 8, (n, 3))
    pos = batch.position(t)
    for i in range(n):
        one = BangBang1D(s0[i], s1[i], v0[i], vm[i], am[i])
        assert batch.total_time[i] == one.total_time
        np.testing.assert_array_equal(pos[i], one.position(t[i]))


# --------------------------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"v_max": 0.0}, "v_max"),
        ({"v_max": -1.0}, "v_max"),
        ({"a_max": math.nan}, "a_max"),
        ({"a_max": 0.0}, "a_max"),
        ({"s0": math.nan}, "s0"),
        ({"s1": math.inf}, "s1"),
        ({"v0": math.nan}, "v0"),
        ({"s0": [0.0, 1.0]}, "s0"),
    ],
)
def test_1d_bad_input(kwargs: dict[str, object], name: str) -> None:
    args: dict[str, object] = {"s0": 0.0, "s1": 1.0, "v0": 0.0, "v_max": 2.0, "a_max": 3.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        BangBang1D(**args)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"v_max": 0.0}, "v_max"),
        ({"a_max": -3.0}, "a_max"),
        ({"s0": (math.nan, 0.0)}, "s0"),
        ({"s1": (0.0, 1.0, 2.0)}, "s1"),
        ({"v0": 1.0}, "v0"),
        ({"v0": (0.0, math.inf)}, "v0"),
    ],
)
def test_2d_bad_input(kwargs: dict[str, object], name: str) -> None:
    args: dict[str, object] = {
        "s0": (0.0, 0.0),
        "s1": (1.0, 1.0),
        "v0": (0.0, 0.0),
        "v_max": 2.0,
        "a_max": 3.0,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        BangBang2D(**args)  # type: ignore[arg-type]


def test_batch_bad_input() -> None:
    with pytest.raises(ValueError, match="broadcast"):
        BangBang2DBatch(np.zeros((3, 2)), np.zeros((4, 2)), np.zeros((3, 2)), 2.0, 3.0)
    with pytest.raises(ValueError, match="v_max"):
        BangBang2DBatch(np.zeros((3, 2)), np.ones((3, 2)), np.zeros((3, 2)), [2.0, 0.0, 1.0], 3.0)
    with pytest.raises(ValueError, match="primary_direction"):
        BangBang2D.asynchronous((0, 0), (1, 1), (0, 0), 2.0, 3.0, (0.0, 0.0))
    with pytest.raises(ValueError, match="t must not be NaN"):
        BangBang1D(0, 1, 0, 2, 3).position(np.array([0.0, math.nan]))
    with pytest.raises(ValueError, match="w_max"):
        BangBang1D.orientation(0.0, 1.0, 0.0, 0.0, 3.0)
    with pytest.raises(ValueError, match="a_max"):
        rotation_time(0.0, 0.0, 1.0, 20.0, -50.0)


# --------------------------------------------------------------------------------------------
# The compiled α bisection (node tables, then evaluated cos/sin) against the plain loop
# --------------------------------------------------------------------------------------------


def _reference_alpha(
    s0: np.ndarray, s1: np.ndarray, v0: np.ndarray, vm: np.ndarray, am: np.ndarray, asyn: bool
) -> np.ndarray:
    """The spec §4.2 loop, all problems stepped together, on the 1-D solver's total times:
    (n, 2) inputs (v0 after adaptVel), (n,) limits -> the final α, (n,)."""
    s0_xy, s1_xy, v0_xy = (np.moveaxis(x, -1, 0) for x in (s0, s1, v0))
    alpha = np.full(vm.shape, math.pi / 4)
    alpha_used = alpha
    done = np.zeros(vm.shape, dtype=bool)
    for inc in bbs._INCREMENTS:
        alpha_used = alpha
        angle = alpha + (math.pi / 2 - alpha) * 0.5 if asyn else alpha
        share = np.stack([np.cos(angle), np.sin(angle)])
        tx, ty = bbs._generate_1d(s0_xy, s1_xy, v0_xy, vm * share, am * share).total_time
        done = done | (np.abs(tx - ty) < bb.SYNC_ACCURACY)
        if done.all():
            break
        alpha = np.where(done, alpha, np.where(tx > ty, alpha - inc, alpha + inc))
    return alpha_used


def _random_problems(
    rng: np.random.Generator, n: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    s0 = rng.uniform(-6, 6, (n, 2))
    s1 = rng.uniform(-6, 6, (n, 2))
    v0 = rng.normal(0, 1.5, (n, 2))
    s1[: n // 4] = s0[: n // 4]  # already there
    v0[n // 4 : n // 3] = 0.0
    vm = rng.uniform(0.5, 4.0, n)
    am = rng.uniform(0.5, 5.0, n)
    return s0, s1, v0, vm, am


@pytest.mark.parametrize("asyn", [False, True])
@pytest.mark.parametrize("n", [1, 3, 7, 30, 100, 400, 1200])
def test_fast_bisection_equals_reference_loop(n: int, asyn: bool) -> None:
    rng = np.random.default_rng(n + 1000 * asyn)
    s0, s1, v0_raw, vm, am = _random_problems(rng, n)
    v0 = bbs._adapt_vel_2d(v0_raw, vm)
    alpha, total = bbs._bisect_alpha(
        np.moveaxis(s0, -1, 0).copy(), np.moveaxis(s1, -1, 0).copy(),
        np.moveaxis(v0, -1, 0).copy(), vm, am, asyn,
    )  # fmt: skip
    expected = _reference_alpha(s0, s1, v0, vm, am, asyn)
    assert np.array_equal(alpha, expected)
    if not asyn:
        assert np.array_equal(total, BangBang2DBatch(s0, s1, v0_raw, vm, am).total_time)


@pytest.mark.parametrize("n", [0, 1, 5, 64, 700])
def test_time_only_path_equals_batch_total_time(n: int) -> None:
    rng = np.random.default_rng(n)
    s0, s1, v0, vm, am = _random_problems(rng, n)
    v0[::5] *= 3.0  # some above v_max (adaptVel window and beyond)
    for limits in ((vm, am), (2.5, 3.0)):
        batch = BangBang2DBatch(s0, s1, v0, *limits).total_time
        assert np.array_equal(bang_bang_2d_time(s0, s1, v0, *limits), batch)
    grid = bang_bang_2d_time(s0.reshape(-1, 1, 2), s1.reshape(-1, 1, 2), v0.reshape(-1, 1, 2), 2, 3)
    assert grid.shape == (n, 1)


@pytest.mark.parametrize("depth", [1, 3, 6, 16])
@pytest.mark.parametrize("asyn", [False, True])
def test_bisection_leaving_the_node_tables_equals_reference_loop(
    depth: int, asyn: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    # Steps past _TABLE_DEPTH compute α, cos and sin themselves; the hand-over must keep the
    # loop's α bit for bit (a shallow table forces it for every problem).
    monkeypatch.setattr(bbs, "_TABLE_DEPTH", depth)
    rng = np.random.default_rng(depth + 10 * asyn)
    for n in (1, 7, 60, 300):
        s0, s1, v0_raw, vm, am = _random_problems(rng, n)
        v0 = bbs._adapt_vel_2d(v0_raw, vm)
        alpha, _ = bbs._bisect_alpha(
            np.moveaxis(s0, -1, 0).copy(), np.moveaxis(s1, -1, 0).copy(),
            np.moveaxis(v0, -1, 0).copy(), vm, am, asyn,
        )  # fmt: skip
        assert np.array_equal(alpha, _reference_alpha(s0, s1, v0, vm, am, asyn))


@pytest.mark.parametrize("asyn", [False, True])
def test_alpha_tables_hold_the_loop_values(asyn: bool) -> None:
    alpha, share = bbs._alpha_tables(asyn)
    # node 2g+1 is α_g - inc, 2g+2 is α_g + inc, inc of the parent's depth
    rng = np.random.default_rng(3)
    for g in rng.integers(0, (alpha.size - 1) // 2, 50):
        depth = int(math.log2(g + 1))
        assert alpha[2 * g + 1] == alpha[g] - bbs._INCREMENTS[depth]
        assert alpha[2 * g + 2] == alpha[g] + bbs._INCREMENTS[depth]
    angle = alpha + (math.pi / 2 - alpha) * 0.5 if asyn else alpha
    assert np.array_equal(share, np.stack([np.cos(angle), np.sin(angle)]))
    assert not share.flags.writeable


@pytest.mark.parametrize("n", [1, 6, 90])
def test_sync_paths_equal_the_batch(n: int) -> None:
    rng = np.random.default_rng(n + 7)
    s0, s1, v0, _, _ = _random_problems(rng, n)
    v0[::4] *= 2.5  # some above v_max
    batch = BangBang2DBatch(s0, s1, v0, 2.5, 3.2)
    paths = bb._sync_paths_trusted(s0, s1, v0, 2.5, 3.2)
    assert np.array_equal(paths.total_time, batch.total_time)
    t = np.minimum(np.linspace(-0.1, 6.0, 40)[None, :], paths.total_time[:, None])
    xy = paths.positions(t)
    assert xy.shape == (2, n, 40)
    assert np.array_equal(np.moveaxis(xy, 0, -1), batch.position(t))  # (-0.0 == 0.0)
