"""Moving-robot horizon circles against spec §13.5, batching/broadcasting and invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heuristics.bang_bang import BangBang1D, BangBang2D
from heuristics.moving_robot import (
    AcceleratingRobot,
    StoppingRobot,
    _stopping_robots_trusted,
    accelerating_robot,
    stopping_robot,
)

MM = 1e-3

# --------------------------------------------------------------------------------------------
# §13.5 accelerating robot: v_max 3, a_max 4, radius 90 mm, no reaction, at (1 m, 0)
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("t", "bot_speed"),
    [(0, 0), (0.1, 0), (0.5, 0), (1, 0), (2, 0), (0, 0.4), (0.5, 0.4), (0, -5), (0.5, -5)],
)
def test_accelerating_robot_contains_the_bang_bang_trajectory(t: float, bot_speed: float) -> None:
    # (T) the robot driving full speed ahead lies on the (shrunk) horizon circle
    traj = BangBang2D((1.0, 0.0), (100.0, 0.0), (bot_speed, 0.0), 3.0, 4.0)
    robot = accelerating_robot((1.0, 0.0), (bot_speed, 0.0), 3.0, 4.0, 0.09, 0.0)
    center, radius = robot.horizon(t)
    distance = np.linalg.norm(traj.position(t) - center)
    assert abs(distance - (radius - 0.09)) < 0.001 * MM


@pytest.mark.parametrize(
    ("speed", "t", "center_x_mm", "radius_mm"),
    [
        (0, 0, 1000, 90),
        (0, 0.1, 1000, 110),
        (0, 0.5, 1000, 590),
        (0, 1.0, 1000, 1965),
        (0, 2.0, 1000, 4965),
        (0.4, 0.5, 1200, 590),
        (-5, 0.5, -1000, 90),
        (1.5, 1.0, 2109.375, 1699.375),
    ],
)
def test_accelerating_robot_reference_circles(
    speed: float, t: float, center_x_mm: float, radius_mm: float
) -> None:
    robot = accelerating_robot((1.0, 0.0), (speed, 0.0), 3.0, 4.0, 0.09, 0.0)
    center, radius = robot.horizon(t)
    np.testing.assert_allclose(center, (center_x_mm * MM, 0.0), rtol=1e-9, atol=1e-9)
    assert float(radius) == pytest.approx(radius_mm * MM, rel=1e-9)


@pytest.mark.parametrize("speed", [0.0, 1.2, 2.5, 2.6, 3.4])
def test_accelerating_robot_equals_1d_bang_bang(speed: float) -> None:
    # the robot's closed form (core.robots.towards / reach_towards) is the general 1-D
    # solution (core.bang_bang.parts_1d) for a far target, up to rounding; also past the
    # arrival (t = 12 s) and above v_max (2.6: adaptVel snaps it, 3.4: braking first)
    robot = accelerating_robot((0.0, 0.0), (0.0, speed), 2.5, 3.5, 0.0, 0.0)
    t = np.linspace(0, 12, 49)
    v0 = 2.5 if 2.5 < speed < 2.7 else speed
    forward = BangBang1D(0.0, 20.0, v0, 2.5, 3.5).position(t)
    backward = BangBang1D(0.0, -20.0, v0, 2.5, 3.5).position(t)
    f, b = robot.offsets(t)
    np.testing.assert_allclose(f, forward, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b, backward, rtol=0, atol=1e-12)


# --------------------------------------------------------------------------------------------
# §13.5 stopping robot: at (70, 30) mm, vel (v, 0), v_limit 3, a = brk = 4, radius 90 mm
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("t", "speed", "offset_mm", "radius_mm"),
    [
        (0, 2, 0, 0),
        (1, 2, 1000, 750),
        (2, 2, 1500, 3250),
        (1, 0, 0, 1000),
        (0.5, 3, 1000, 0),
        (1, 4, 2000, 0),
        (2, 4, 3500, 2500),
    ],
)
def test_stopping_robot_reference(
    t: float, speed: float, offset_mm: float, radius_mm: float
) -> None:
    pos = np.array([0.07, 0.03])
    robot = stopping_robot(pos, (speed, 0.0), 3.0, 4.0, 4.0, 0.09, 0.0)
    center, radius = robot.horizon(t)
    np.testing.assert_allclose(center - pos, (offset_mm * MM, 0.0), atol=1e-9)
    assert float(radius) - 0.09 == pytest.approx(radius_mm * MM, abs=1e-9)


def test_stopping_robot_at_rest_closed_form() -> None:
    # triangular profile a t^2 / 4 up to t = 2 v / a, then v (t - v / a) (spec §5.3)
    robot = stopping_robot((0.0, 0.0), (0.0, 0.0), 3.0, 3.0, 3.0, 0.09, 0.0)
    t = np.linspace(0, 4, 41)
    _, radius = robot.horizon(t)
    expected = np.where(t <= 2.0, 3.0 * t**2 / 4, 3.0 * (t - 1.0))
    np.testing.assert_allclose(radius - 0.09, expected, atol=1e-12)


# --------------------------------------------------------------------------------------------
# §13.5 interception-rater robots (fast 3/3, slow 1/1/2.5 + 0.08 s, radius 141.5 mm)
# --------------------------------------------------------------------------------------------

INTERCEPTION_CASES = [
    # t_h, v, t_add, fast centre, fast radius, slow centre, slow radius (mm)
    (0.5, 0.0, 0.0, 0, 516.5, 0, 185.6),
    (1.0, 0.0, 0.0, 0, 1641.5, 0, 353.1),
    (1.0, 1.0, 0.0, 916.667, 1558.167, 506.2, 435.3),
    (1.0, 2.0, 0.0, 1666.667, 1308.167, 1078.2, 263.3),
    (1.0, 0.0, 0.3, 0, 876.5, 0, 237.6),
    (2.0, 1.5, 0.0, 1500, 4266.5, 1342.2, 1349.3),
]


@pytest.mark.parametrize(("th", "v", "tadd", "fc", "fr", "sc", "sr"), INTERCEPTION_CASES)
def test_interception_rater_robots(
    th: float, v: float, tadd: float, fc: float, fr: float, sc: float, sr: float
) -> None:
    fast = accelerating_robot((0.0, 0.0), (v, 0.0), 3.0, 3.0, 0.1415, 0.0)
    slow = stopping_robot((0.0, 0.0), (v, 0.0), 1.0, 1.0, 2.5, 0.1415, 0.08)
    f_center, f_radius = fast.horizon(th, tadd)
    s_center, s_radius = slow.horizon(th, tadd)
    # reference values are rounded to 1e-3 mm (fast) and 0.1 mm (slow)
    np.testing.assert_allclose(f_center, (fc * MM, 0), atol=0.001 * MM)
    assert float(f_radius) == pytest.approx(fr * MM, abs=0.001 * MM)
    np.testing.assert_allclose(s_center, (sc * MM, 0), atol=0.05 * MM)
    assert float(s_radius) == pytest.approx(sr * MM, abs=0.05 * MM)


def test_interception_rater_batch_in_one_call() -> None:
    """All six reference rows as one batch: robots (6,), times (6,) broadcast elementwise."""
    th, v, tadd, fc, fr, sc, sr = (
        np.array(c, float) for c in zip(*INTERCEPTION_CASES, strict=True)
    )
    vel = np.stack([v, np.zeros_like(v)], axis=-1)
    fast = accelerating_robot(np.zeros((6, 2)), vel, 3.0, 3.0, 0.1415, 0.0)
    slow = stopping_robot(np.zeros((6, 2)), vel, 1.0, 1.0, 2.5, 0.1415, 0.08)
    f_center, f_radius = fast.horizon(th, tadd)
    s_center, s_radius = slow.horizon(th, tadd)
    np.testing.assert_allclose(f_center[:, 0], fc * MM, atol=0.001 * MM)
    np.testing.assert_allclose(f_radius, fr * MM, atol=0.001 * MM)
    np.testing.assert_allclose(s_center[:, 0], sc * MM, atol=0.05 * MM)
    np.testing.assert_allclose(s_radius, sr * MM, atol=0.05 * MM)


# --------------------------------------------------------------------------------------------
# reaction time, tube, clamping
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("make", ["accelerating", "stopping"])
def test_constant_velocity_during_reaction(make: str) -> None:
    vel = np.array([1.0, -2.0])
    robot = _robot(make, np.array([0.5, 0.5]), vel, reaction_time=0.2)
    t = np.array([0.0, 0.05, 0.2])
    center, radius = robot.horizon(t)
    np.testing.assert_allclose(center, 0.5 + t[:, None] * vel, atol=1e-12)
    np.testing.assert_allclose(radius, 0.09, atol=1e-12)
    # an additional reaction time extends the coasting phase
    center, radius = robot.horizon(0.3, additional_reaction_time=0.1)
    np.testing.assert_allclose(center, 0.5 + 0.3 * vel, atol=1e-12)
    assert float(radius) == pytest.approx(0.09)


@pytest.mark.parametrize("make", ["accelerating", "stopping"])
def test_negative_horizon_is_clamped(make: str) -> None:
    # spec §7.3 [QUIRK]: a negative horizon moved the circle backwards; we clamp t at 0
    robot = _robot(make, np.array([1.0, 2.0]), np.array([2.0, 0.0]), reaction_time=0.0)
    center, radius = robot.horizon(-0.4)
    np.testing.assert_array_equal(center, (1.0, 2.0))
    assert float(radius) == pytest.approx(0.09)


@pytest.mark.parametrize("make", ["accelerating", "stopping"])
def test_tube_matches_circle(make: str) -> None:
    robot = _robot(make, np.array([0.1, -0.3]), np.array([1.5, 0.8]), reaction_time=0.05)
    t = np.linspace(0, 2, 9)
    start, end, tube_radius = robot.horizon_tube(t, 0.1)
    center, radius = robot.horizon(t, 0.1)
    np.testing.assert_allclose(0.5 * (start + end), center, atol=1e-12)
    np.testing.assert_allclose(0.5 * np.linalg.norm(end - start, axis=-1) + 0.09, radius)
    np.testing.assert_array_equal(tube_radius, np.full(9, 0.09))


# --------------------------------------------------------------------------------------------
# batches and broadcasting
# --------------------------------------------------------------------------------------------


def _robot(
    make: str,
    pos: np.ndarray,
    vel: np.ndarray,
    reaction_time: float | np.ndarray = 0.0,
    v_max: float | np.ndarray = 3.0,
    acc: float | np.ndarray = 3.0,
) -> AcceleratingRobot | StoppingRobot:
    if make == "accelerating":
        return accelerating_robot(pos, vel, v_max, acc, 0.09, reaction_time)
    return stopping_robot(pos, vel, v_max, acc, 2.0 * acc, 0.09, reaction_time)


@pytest.mark.parametrize("make", ["accelerating", "stopping"])
def test_batch_equals_scalar_and_broadcasts(make: str) -> None:
    rng = np.random.default_rng(0)
    k, n, m = 5, 4, 7
    pos = rng.uniform(-3, 3, (k, 2))
    vel = rng.uniform(-3.5, 3.5, (k, 2))
    v_max = rng.uniform(1, 3, k)
    acc = rng.uniform(1, 4, k)
    react = rng.uniform(0, 0.2, k)
    robots = _robot(make, pos, vel, react, v_max, acc)
    t = rng.uniform(0, 2.5, (n, k, m))
    tadd = rng.uniform(0, 0.3, (n, 1, m))
    center, radius = robots.reshaped((k, 1)).horizon(t, tadd)
    assert center.shape == (n, k, m, 2)
    assert radius.shape == (n, k, m)
    for j in range(k):
        one = _robot(make, pos[j], vel[j], react[j], v_max[j], acc[j])
        c1, r1 = one.horizon(t[:, j, :], tadd[:, 0, :])
        np.testing.assert_array_equal(center[:, j], c1)
        np.testing.assert_array_equal(radius[:, j], r1)
    # plain numpy broadcasting against K = (k,)
    c2, r2 = robots.horizon(t[0, :, 0])
    assert c2.shape == (k, 2) and r2.shape == (k,)
    for j in range(k):
        one = _robot(make, pos[j], vel[j], react[j], v_max[j], acc[j])
        np.testing.assert_array_equal(c2[j], one.horizon(t[0, j, 0])[0])
    np.testing.assert_array_equal(
        robots.horizon(0.7)[1], robots.reshaped((k, 1)).horizon(0.7)[1][:, 0]
    )


@settings(max_examples=100, deadline=None)
@given(
    make=st.sampled_from(["accelerating", "stopping"]),
    vx=st.floats(-6, 6),
    vy=st.floats(-6, 6),
    v_max=st.floats(0.2, 5),
    acc=st.floats(0.2, 6),
    react=st.floats(0, 0.5),
)
def test_radius_is_non_decreasing_in_time(
    make: str, vx: float, vy: float, v_max: float, acc: float, react: float
) -> None:
    robot = _robot(make, np.zeros(2), np.array([vx, vy]), react, v_max, acc)
    t = np.linspace(0, 4, 200)
    center, radius = robot.horizon(t)
    assert np.all(np.diff(radius) >= -1e-9)
    assert np.all(radius >= 0.09 - 1e-12)
    assert np.all(np.isfinite(center))
    # the robot coasting on (constant velocity) stays inside the fast robot's circle
    # (only while the forward trajectory, aimed 20 m ahead as in the spec, has not started to
    # brake: with a low acceleration and a high speed it must brake early)
    speed = math.hypot(vx, vy)
    if make == "accelerating" and speed <= v_max:
        cruising = speed * t + speed**2 / (2 * acc) <= 20.0
        coast = np.array([vx, vy]) * t[cruising, None]
        gap = np.linalg.norm(coast - center[cruising], axis=-1)
        assert np.all(gap <= radius[cruising] - 0.09 + 1e-9)


# --------------------------------------------------------------------------------------------
# bad input
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"pos": (math.nan, 0.0)}, "pos"),
        ({"pos": (0.0, 0.0, 0.0)}, "pos"),
        ({"vel": 1.0}, "vel"),
        ({"v_max": 0.0}, "v_max"),
        ({"acc": -1.0}, "acc"),
        ({"radius": -0.1}, "radius"),
        ({"reaction_time": math.nan}, "reaction_time"),
        ({"pos": np.zeros((3, 2)), "vel": np.zeros((4, 2))}, "broadcast"),
    ],
)
def test_accelerating_bad_input(kwargs: dict[str, object], name: str) -> None:
    args: dict[str, object] = {
        "pos": (0.0, 0.0),
        "vel": (0.0, 0.0),
        "v_max": 3.0,
        "acc": 3.0,
        "radius": 0.09,
        "reaction_time": 0.0,
    }
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        accelerating_robot(**args)  # type: ignore[arg-type]


@pytest.mark.parametrize("name", ["v_limit", "a_limit", "brk_limit"])
def test_stopping_bad_limits(name: str) -> None:
    args: dict[str, object] = {"v_limit": 1.0, "a_limit": 1.0, "brk_limit": 2.5}
    args[name] = 0.0
    with pytest.raises(ValueError, match=name):
        stopping_robot((0.0, 0.0), (1.0, 0.0), radius=0.1, reaction_time=0.0, **args)  # type: ignore[arg-type]


def test_bad_horizon_arguments() -> None:
    robot = accelerating_robot((0.0, 0.0), (1.0, 0.0), 3.0, 3.0, 0.09, 0.0)
    with pytest.raises(ValueError, match="t must be finite"):
        robot.horizon(math.nan)
    with pytest.raises(ValueError, match="additional_reaction_time"):
        robot.horizon(1.0, -0.1)


def test_robots_do_not_alias_caller_arrays() -> None:
    pos = np.zeros((2, 2))
    vel = np.array([[1.0, 0.0], [0.0, 1.0]])
    robots = stopping_robot(pos, vel, 1.0, 1.0, 2.5, 0.1, 0.0)
    before = robots.horizon(1.0)
    pos[:] = 5.0
    vel[:] = 0.0
    after = robots.horizon(1.0)
    np.testing.assert_array_equal(before[0], after[0])
    np.testing.assert_array_equal(before[1], after[1])


def test_trusted_stopping_robots_equal_checked_ones() -> None:
    rng = np.random.default_rng(7)
    pos, vel = rng.uniform(-5, 5, (9, 2)), rng.normal(0, 1.5, (9, 2))
    vel[0] = 0.0
    args = (3.0, 2.5, 3.5, 0.09, 0.1)
    fast = _stopping_robots_trusted(pos, vel, *args)
    checked = stopping_robot(pos, vel, *args)
    t = rng.uniform(0, 2, 9)
    for a, b in zip(fast.horizon(t), checked.horizon(t), strict=True):
        assert np.array_equal(a, b)
    assert np.array_equal(fast.speed, checked.speed)
    assert np.array_equal(fast.direction, checked.direction)
    for name in ("radius", "reaction_time", "v_limit", "a_limit", "brk_limit"):
        assert np.array_equal(getattr(fast, name), getattr(checked, name))


@pytest.mark.parametrize("reaction_time", [0.0, 0.15])
def test_stopping_horizon_without_the_robots_equals_the_robots(reaction_time: float) -> None:
    from heuristics.moving_robot import _stopping_horizon_trusted, stopping_robot

    rng = np.random.default_rng(8)
    n = 200
    pos = rng.uniform(-4, 4, (n, 2))
    vel = rng.normal(0, 1.5, (n, 2))
    vel[::7] = 0.0  # at rest
    t = rng.uniform(-0.5, 3.0, n)  # negative horizons are clamped
    robots = stopping_robot(pos, vel, 2.5, 3.0, 4.0, 0.09, reaction_time)
    center, radius = robots.horizon(t)
    got_center, got_radius = _stopping_horizon_trusted(
        pos, vel, 2.5, 3.0, 4.0, 0.09, reaction_time, t
    )
    assert np.array_equal(got_center, center)
    assert np.array_equal(got_radius, radius)
