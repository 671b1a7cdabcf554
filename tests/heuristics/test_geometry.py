"""Field geometry: dimensions, penalty areas, vectorised membership tests."""

import dataclasses
import pickle

import numpy as np
import pytest

from heuristics.geometry import (
    BALL_RADIUS,
    ROBOT_RADIUS,
    Field,
    Rect,
    normalize_angle,
    point_segment_distance,
    relative,
    segment_intersections,
)


def test_division_dimensions() -> None:
    a, b = Field.div_a(), Field.div_b()
    assert (a.length, a.width, a.goal_width, a.goal_depth) == (12.0, 9.0, 1.8, 0.18)
    assert (a.penalty_area_depth, a.penalty_area_width, a.boundary_width) == (1.8, 3.6, 0.3)
    assert a.center_circle_radius == 0.5
    assert (b.length, b.width, b.goal_width) == (9.0, 6.0, 1.0)
    assert (b.penalty_area_depth, b.penalty_area_width) == (1.0, 2.0)
    assert ROBOT_RADIUS == 0.09 and BALL_RADIUS == 0.0215


def test_goals_and_posts() -> None:
    f = Field.div_a()
    np.testing.assert_allclose(f.their_goal_center, [6.0, 0.0])
    np.testing.assert_allclose(f.our_goal_posts, [[-6.0, -0.9], [-6.0, 0.9]])
    np.testing.assert_allclose(f.their_goal_posts, [[6.0, -0.9], [6.0, 0.9]])


def test_inside_field_with_margin_is_vectorised_and_inclusive() -> None:
    f = Field.div_a()
    pts = np.array([[6.0, 4.5], [6.01, 0.0], [5.9, 0.0], [0.0, -4.4]])
    np.testing.assert_array_equal(f.is_inside(pts), [True, False, True, True])
    np.testing.assert_array_equal(f.is_inside(pts, margin=-0.15), [False, False, False, False])
    assert f.is_inside(np.zeros((3, 4, 2))).shape == (3, 4)
    assert bool(f.is_inside_walls([6.25, 4.75]))
    assert not bool(f.is_inside_walls([6.35, 0.0]))


def test_penalty_areas_and_margins() -> None:
    f = Field.div_a()
    # Their PA: x in [4.2, 6], |y| <= 1.8.
    assert bool(f.in_their_penalty_area([4.2, 1.8]))
    assert not bool(f.in_their_penalty_area([4.19, 0.0]))
    # Spec §8.1 row 2: our PA grown by 1.5 m forbids x <= -2.7 and |y| <= 3.3.
    assert bool(f.in_our_penalty_area([-2.7, 3.3], margin=1.5))
    assert not bool(f.in_our_penalty_area([-2.69, 0.0], margin=1.5))
    assert not bool(f.in_our_penalty_area([-5.0, 3.31], margin=1.5))
    # Behind the goal line with |y| < width/2 counts only with or_behind.
    assert not bool(f.in_their_penalty_area([6.1, 0.5]))
    assert bool(f.in_their_penalty_area([6.1, 0.5], or_behind=True))
    assert not bool(f.in_their_penalty_area([6.1, 2.0], or_behind=True))
    segs = f.their_penalty_area.perimeter_segments
    assert segs.shape == (3, 2, 2)
    np.testing.assert_allclose(segs[1], [[4.2, -1.8], [4.2, 1.8]])


def test_halves_and_center_circle() -> None:
    f = Field.div_b()
    np.testing.assert_array_equal(f.in_our_half([[-1.0, 0.0], [1.0, 0.0]]), [True, False])
    np.testing.assert_array_equal(f.in_their_half([[-1.0, 0.0], [1.0, 0.0]]), [False, True])
    assert bool(f.in_center_circle([0.3, 0.4]))
    assert not bool(f.in_center_circle([0.3, 0.41]))


def test_rect_helpers() -> None:
    r = Rect(-1.0, 1.0, -2.0, 2.0)
    np.testing.assert_allclose(r.with_margin(0.5).size, (3.0, 5.0))
    np.testing.assert_allclose(r.with_margin(-5.0).size, (0.0, 0.0))
    np.testing.assert_allclose(
        r.nearest_point([[3.0, 0.0], [0.0, -3.0]]), [[1.0, 0.0], [0.0, -2.0]]
    )


def test_math_helpers() -> None:
    np.testing.assert_allclose(
        normalize_angle([np.pi, -np.pi, 3 * np.pi / 2]), [np.pi, np.pi, -np.pi / 2]
    )
    np.testing.assert_allclose(relative([0.5, 2.0, -1.0], 0.0, 1.0), [0.5, 1.0, 0.0])
    np.testing.assert_allclose(relative(1.05, 0.9, 1.2), 0.5)
    np.testing.assert_allclose(relative([0.0, 1.0], 1.0, 0.0), [1.0, 0.0])
    s, u, hit = segment_intersections([0, 0], [2, 0], [1, -1], [1, 1])
    assert bool(hit) and s == pytest.approx(0.5) and u == pytest.approx(0.5)
    assert point_segment_distance([1.0, 1.0], [0, 0], [2, 0]) == pytest.approx(1.0)
    assert point_segment_distance([3.0, 0.0], [0, 0], [2, 0]) == pytest.approx(1.0)


def test_bad_input() -> None:
    with pytest.raises(ValueError, match="length"):
        Field(length=-1.0)
    with pytest.raises(ValueError, match="unknown field"):
        Field.from_name("div_c")
    with pytest.raises(ValueError, match="shape"):
        Field.div_a().is_inside([1.0, 2.0, 3.0])


def test_field_shapes_are_computed_once_and_follow_the_field() -> None:
    f = Field.div_b()
    assert f.rect is f.rect and f.their_penalty_area is f.their_penalty_area
    assert f.rect == Rect(-f.half_length, f.half_length, -f.half_width, f.half_width)
    g = dataclasses.replace(f, length=f.length + 2.0)
    assert g.half_length == f.half_length + 1.0 and g.rect.x_max == f.rect.x_max + 1.0
    assert g.our_penalty_area.goal_x == -g.half_length
    # the cached values take no part in equality, hashing or pickling
    assert f == Field.div_b() and hash(f) == hash(Field.div_b())
    h = pickle.loads(pickle.dumps(f))
    assert h == f and h.rect_with_boundary == Field.div_b().rect_with_boundary
