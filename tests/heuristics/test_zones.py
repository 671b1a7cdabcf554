"""Zone grid (spec §12.3)."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics.geometry import Field
from heuristics.zones import N_ZONES, NO_ZONE, OffensiveZone, ZoneGrid, ZoneGridConfig, zone_of

Z = OffensiveZone

DIV_A = {
    Z.PEN_AREA_ATTACKER_SIDE: (4.2, 6.0, -2.6, -1.8),
    Z.PEN_AREA_ATTACKER_SIDE_MIRROR: (4.2, 6.0, 1.8, 2.6),
    Z.PEN_AREA_ATTACKER_CENTER: (2.9, 4.2, -2.6, 2.6),
    Z.OPPONENT_CORNER: (2.9, 6.0, 2.6, 4.5),
    Z.OPPONENT_CORNER_MIRROR: (2.9, 6.0, -4.5, -2.6),
    Z.CLOSE_MIDFIELD_CENTER: (1.1, 2.9, -1.65, 1.65),
    Z.CLOSE_MIDFIELD_SIDE: (1.1, 2.9, 1.65, 4.5),
    Z.CLOSE_MIDFIELD_SIDE_MIRROR: (1.1, 2.9, -4.5, -1.65),
    Z.MIDFIELD: (-1.9, 1.1, -4.5, 4.5),
    Z.BACKFIELD: (-6.0, -1.9, -4.5, 4.5),
}
DIV_B = {
    Z.PEN_AREA_ATTACKER_SIDE: (3.5, 4.5, -1.8, -1.0),
    Z.PEN_AREA_ATTACKER_SIDE_MIRROR: (3.5, 4.5, 1.0, 1.8),
    Z.PEN_AREA_ATTACKER_CENTER: (2.2, 3.5, -1.8, 1.8),
    Z.OPPONENT_CORNER: (2.2, 4.5, 1.8, 3.0),
    Z.OPPONENT_CORNER_MIRROR: (2.2, 4.5, -3.0, -1.8),
    Z.CLOSE_MIDFIELD_CENTER: (0.4, 2.2, -1.65, 1.65),
    Z.CLOSE_MIDFIELD_SIDE: (0.4, 2.2, 1.65, 3.0),
    Z.CLOSE_MIDFIELD_SIDE_MIRROR: (0.4, 2.2, -3.0, -1.65),
    Z.MIDFIELD: (-2.6, 0.4, -3.0, 3.0),
    Z.BACKFIELD: (-4.5, -2.6, -3.0, 3.0),
}


@pytest.mark.parametrize(("field", "expected"), [(Field.div_a(), DIV_A), (Field.div_b(), DIV_B)])
def test_rectangles_match_the_spec(field: Field, expected: dict[OffensiveZone, tuple]) -> None:
    rects = ZoneGrid(field).rects
    assert set(rects) == set(OffensiveZone)
    for zone, (x0, x1, y0, y1) in expected.items():
        r = rects[zone]
        np.testing.assert_allclose(
            [r.x_min, r.x_max, r.y_min, r.y_max], [x0, x1, y0, y1], atol=1e-12
        )


@pytest.mark.parametrize(("field", "expected"), [(Field.div_a(), DIV_A), (Field.div_b(), DIV_B)])
def test_zone_centres_are_found(field: Field, expected: dict[OffensiveZone, tuple]) -> None:
    centres = np.array([[(x0 + x1) / 2, (y0 + y1) / 2] for x0, x1, y0, y1 in expected.values()])
    np.testing.assert_array_equal(zone_of(centres, field), [int(z) for z in expected])


def test_enum_order_is_the_lookup_order() -> None:
    assert [z.name for z in OffensiveZone] == [
        "OPPONENT_CORNER",
        "OPPONENT_CORNER_MIRROR",
        "PEN_AREA_ATTACKER_SIDE",
        "PEN_AREA_ATTACKER_SIDE_MIRROR",
        "PEN_AREA_ATTACKER_CENTER",
        "CLOSE_MIDFIELD_SIDE",
        "CLOSE_MIDFIELD_SIDE_MIRROR",
        "CLOSE_MIDFIELD_CENTER",
        "MIDFIELD",
        "BACKFIELD",
    ]
    assert N_ZONES == 10
    # a shared edge goes to the first zone in enum order: corner before attacker centre
    grid = ZoneGrid(Field.div_a())
    edge = grid.rects[Z.OPPONENT_CORNER].x_min  # shared with CLOSE_MIDFIELD_SIDE's x_max
    assert grid.rects[Z.CLOSE_MIDFIELD_SIDE].x_max == edge
    assert grid.zone_of([edge, 3.0]) == Z.OPPONENT_CORNER
    edge = grid.rects[Z.CLOSE_MIDFIELD_CENTER].x_min
    assert grid.zone_of([edge, 0.0]) == Z.CLOSE_MIDFIELD_CENTER


def test_no_zone_inside_their_penalty_area_or_outside_the_field() -> None:
    f = Field.div_a()
    pts = np.array([[5.0, 0.0], [4.5, 1.0], [6.2, 0.0], [0.0, 4.7], [-6.1, 0.0]])
    np.testing.assert_array_equal(zone_of(pts, f), [NO_ZONE] * 5)


def test_every_field_point_outside_their_area_has_a_zone() -> None:
    f = Field.div_b()
    rng = np.random.default_rng(0)
    pts = rng.uniform([-4.5, -3.0], [4.5, 3.0], size=(2000, 2))
    z = zone_of(pts, f)
    in_pa = f.in_their_penalty_area(pts)
    assert np.all(z[~in_pa] >= 0)
    assert z.shape == (2000,) and z.dtype == np.int64


def test_shapes_and_bad_input() -> None:
    f = Field.div_a()
    assert zone_of(np.zeros((3, 4, 2)), f).shape == (3, 4)
    assert zone_of([0.0, 0.0], f).shape == ()
    with pytest.raises(ValueError, match="points"):
        zone_of(np.zeros((3, 3)), f)
    with pytest.raises(ValueError, match="midfield_length"):
        ZoneGridConfig(midfield_length=0.0)
    with pytest.raises(TypeError):
        ZoneGridConfig(bogus=1.0)  # type: ignore[call-arg]
