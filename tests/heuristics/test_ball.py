"""Tests of the calibrated ball model against the spec's reference values (§2.4, §3.6, §13.4,
§13.6) plus invariants (hypothesis), batch-versus-scalar agreement and input validation.

Reference values printed with few digits are compared at the printed precision (half a unit
of the last printed digit, see :func:`assert_printed`). Inverse times in the rolling phase of
the reference include a +1 µs nudge that our cleaner inverse omits (module docstring); those
expectations are shifted by exactly 1 µs before the comparison (:func:`ref_time`).
"""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heuristics.ball import (
    DEFAULT_CHIP_ANGLE,
    BallParams,
    ChipBallTrajectory,
    FlatBallTrajectory,
    chip_kick_speed_for_peak_height,
    chip_kick_speed_for_touchdown,
    chip_kick_vel,
    chip_max_distance_over,
    chip_min_distance_over,
    chip_time_for_kick,
    chip_vel_for_kick,
    chip_vel_for_kick_by_time,
    flat_kick_speed_for_dist,
    flat_time_for_kick,
    flat_vel_for_kick,
    flat_vel_for_kick_by_time,
    trajectory_from_kick,
    trajectory_from_state,
)

MM = 1e-3
REF_NUDGE = 1e-6  # [s] the reference adds this to inverse times in the rolling phase

# §13.4 and §13.6 use test parameters that differ from the Division A defaults
FLAT_TEST_PARAMS = BallParams(acc_slide=-3.6, acc_roll=-0.4, inertia_distribution=0.61)
CHIP_TEST_PARAMS = BallParams(
    acc_slide=-3.6, acc_roll=-0.4, inertia_distribution=0.667, chip_damping_z=0.6
)
DIV_A = BallParams()


def assert_printed(actual: Any, printed: str, scale: float = 1.0) -> None:
    """``actual`` (SI) equals the reference ``printed`` (in units of ``scale``) to the printed
    precision: within half a unit of the last printed digit (plus float noise)."""
    decimals = len(printed.split(".")[1]) if "." in printed else 0
    tol = 0.5 * 10.0**-decimals * (1 + 1e-9) + 1e-12
    value = float(actual) / scale
    assert abs(value - float(printed)) <= tol, f"{value!r} != {printed} (±{tol:g})"


def ref_time(t: Any, rolling: Any) -> float:
    """Our inverse time as the reference reports it (with its rolling-phase nudge)."""
    return float(t) + REF_NUDGE if bool(rolling) else float(t)


def ref_speed_at_dist(traj: FlatBallTrajectory | ChipBallTrajectory, d: Any, rolling: Any) -> float:
    """The reference's speed at a distance: the (xy) speed at its nudged time."""
    t = float(traj.time_by_dist(d))
    assert float(traj.abs_vel_by_dist(d)) == pytest.approx(float(traj.abs_vel_at(t)), rel=1e-15)
    return float(traj.abs_vel_at(ref_time(t, rolling)))


# ---------------------------------------------------------------------------------------------
# BallParams
# ---------------------------------------------------------------------------------------------


def test_params_defaults_are_the_division_a_values() -> None:
    p = BallParams()
    assert (p.radius, p.acc_slide, p.acc_roll, p.inertia_distribution) == (0.0215, -3.0, -0.26, 0.5)
    assert (
        p.chip_damping_xy_first_hop,
        p.chip_damping_xy_other_hops,
        p.chip_damping_z,
    ) == (0.75, 0.95, 0.5)
    assert (p.min_hop_height, p.max_interceptable_height, p.gravity) == (0.01, 0.15, 9.81)
    assert p.switch_speed_ratio == pytest.approx(2 / 3, rel=1e-15)
    assert math.isclose(DEFAULT_CHIP_ANGLE, math.pi / 4, rel_tol=1e-15)


def test_params_code_defaults_and_overrides() -> None:
    p = BallParams.code_defaults()
    assert (
        p.chip_damping_xy_first_hop,
        p.chip_damping_xy_other_hops,
        p.chip_damping_z,
    ) == (0.8, 0.85, 0.47)
    assert p.acc_slide == -3.0
    assert BallParams.code_defaults(acc_roll=-0.4).acc_roll == -0.4


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("radius", 0.0),
        ("acc_slide", 3.0),
        ("acc_slide", 0.0),
        ("acc_roll", float("-inf")),
        ("acc_roll", float("nan")),
        ("inertia_distribution", -0.1),
        ("chip_damping_xy_first_hop", 0.0),
        ("chip_damping_xy_other_hops", 1.2),
        ("chip_damping_z", 1.0),
        ("min_hop_height", 0.0),
        ("max_interceptable_height", -0.15),
        ("gravity", 0.0),
        ("gravity", "9.81"),
        ("radius", True),
    ],
)
def test_params_reject_bad_values_naming_the_field(key: str, value: object) -> None:
    with pytest.raises(ValueError, match=key):
        BallParams(**{key: value})  # type: ignore[arg-type]


def test_params_reject_unknown_keys_and_are_frozen() -> None:
    with pytest.raises(TypeError, match="acc_slid"):
        BallParams(acc_slid=-3.0)  # type: ignore[call-arg]
    p = BallParams()
    with pytest.raises(AttributeError):
        p.radius = 0.03  # type: ignore[misc]
    assert isinstance(BallParams(gravity=10).gravity, float)


# ---------------------------------------------------------------------------------------------
# Flat ball: §2.4 table (Division A parameters)
# ---------------------------------------------------------------------------------------------

# kick, tSwitch, dSwitch mm, vSwitch mm/s, tRest, dRest mm, t(1 m), t(3 m), t(6 m), v at 3 m
FLAT_TABLE = [
    ("1.0", "0.111111", "92.5926", "666.667", "2.675214", "947.293", None, None, None, "0"),
    (
        "2.0", "0.222222", "370.370", "1333.33", "5.350427", "3789.17",
        "0.718454", "2.886576", None, "0.640601",
    ),
    (
        "3.2", "0.355556", "948.148", "2133.33", "8.560684", "9700.28",
        "0.379898", "1.381503", "3.225544", "1.866587",
    ),
    (
        "4.0", "0.444444", "1481.48", "2666.67", "10.700855", "15156.7",
        "0.279241", "1.030642", "2.308233", "2.514255",
    ),
    (
        "5.0", "0.555556", "2314.81", "3333.33", "13.376068", "23682.3",
        "0.213700", "0.762787", "1.713395", "3.279453",
    ),
    (
        "6.2", "0.688889", "3559.26", "4133.33", "16.586325", "36414.0",
        "0.168129", "0.559646", "1.290786", "4.521062",
    ),
]  # fmt: skip


@pytest.mark.parametrize("row", FLAT_TABLE, ids=[r[0] for r in FLAT_TABLE])
def test_flat_reference_table(row: tuple[str | None, ...]) -> None:
    kick, t_sw, d_sw, v_sw, t_rest, d_rest, t1, t3, t6, v3 = row
    assert kick is not None
    traj = FlatBallTrajectory.from_kick([0.0, 0.0], [float(kick), 0.0], DIV_A)
    assert_printed(traj.t_switch, t_sw or "")
    assert_printed(traj.dist_switch, d_sw or "", MM)
    assert_printed(np.linalg.norm(traj.vel_switch), v_sw or "", MM)
    assert_printed(traj.time_at_rest, t_rest or "")
    assert_printed(traj.dist_at_rest, d_rest or "", MM)
    assert_printed(np.linalg.norm(traj.final_pos), d_rest or "", MM)
    for dist, expected in ((1.0, t1), (3.0, t3), (6.0, t6)):
        t = float(traj.time_by_dist(dist))
        if expected is None:
            assert t == math.inf
        else:
            assert_printed(ref_time(t, dist > traj.dist_switch), expected)
    assert_printed(ref_speed_at_dist(traj, 3.0, traj.dist_switch < 3.0), v3 or "")


def test_flat_zero_spin_switch_follows_the_inertia_distribution() -> None:
    # Decision 2: the switch is derived from I (|v_switch| = |v0| / (1 + I)), not kSwitch 0.64
    for inertia in (0.4, 0.5, 0.61, 0.66):
        params = BallParams(inertia_distribution=inertia)
        traj = FlatBallTrajectory.from_kick([0.0, 0.0], [5.0, 0.0], params)
        assert np.linalg.norm(traj.vel_switch) == pytest.approx(5.0 / (1 + inertia), rel=1e-12)
        expected = 5.0 * inertia / ((1 + inertia) * 3.0)
        assert float(traj.t_switch) == pytest.approx(expected, rel=1e-12)


INIT_VEL_FOR_DIST = {  # d mm: (vEnd 3.2, vEnd 0, vEnd 1.5)
    500: ("3.638681", "0.726512", "2.257319"),
    1000: ("4.029888", "1.027443", "2.371352"),
    2000: ("4.715930", "1.453024", "2.584366"),
    3000: ("4.894373", "1.779583", "2.781112"),
    5000: ("5.105503", "2.297432", "3.137812"),
    8000: ("5.406763", "2.906048", "3.607323"),
}


def test_flat_kick_speed_for_dist_reference() -> None:
    dists = np.array(sorted(INIT_VEL_FOR_DIST)) * MM
    end_vels = np.array([3.2, 0.0, 1.5])
    speeds = flat_kick_speed_for_dist(dists[:, None], end_vels[None, :], DIV_A)
    assert speeds.shape == (6, 3)
    for i, d_mm in enumerate(sorted(INIT_VEL_FOR_DIST)):
        for j, printed in enumerate(INIT_VEL_FOR_DIST[d_mm]):
            assert_printed(speeds[i, j], printed)
    # the contract: a kick of that speed has the requested speed at that distance
    reached = flat_vel_for_kick(dists[:, None], speeds, DIV_A)
    np.testing.assert_allclose(
        reached[:, [0, 2]], speeds[:, [0, 2]] * 0 + end_vels[[0, 2]], rtol=1e-9
    )
    np.testing.assert_allclose(reached[:, 1], 0.0, atol=1e-6)


TIME_FOR_KICK_4 = {  # d mm: (t, speed at arrival)
    500: ("0.131483", "3.605551"),
    1000: ("0.279241", "3.162278"),
    2000: ("0.640769", "2.615622"),
    3000: ("1.030642", "2.514255"),
    5000: ("1.861827", "2.298147"),
    8000: ("3.281186", "1.929114"),
}


def test_flat_time_for_kick_reference() -> None:
    dists = np.array(sorted(TIME_FOR_KICK_4)) * MM
    times = flat_time_for_kick(dists, 4.0, DIV_A)
    speeds = flat_vel_for_kick_by_time(4.0, times, DIV_A)
    np.testing.assert_allclose(speeds, flat_vel_for_kick(dists, 4.0, DIV_A), rtol=1e-12)
    traj = FlatBallTrajectory.from_kick([0, 0], [4.0, 0], DIV_A)
    for i, d_mm in enumerate(sorted(TIME_FOR_KICK_4)):
        t_ref, v_ref = TIME_FOR_KICK_4[d_mm]
        rolling = bool(dists[i] > traj.dist_switch)
        assert_printed(ref_time(times[i], rolling), t_ref)
        assert_printed(ref_speed_at_dist(traj, dists[i], rolling), v_ref)
    assert flat_time_for_kick(8.0, 1.0, DIV_A) == math.inf
    assert flat_vel_for_kick(8.0, 1.0, DIV_A) == 0.0


# ---------------------------------------------------------------------------------------------
# Flat ball: §13.4 (aS -3.6, aR -0.4, I 0.61)
# ---------------------------------------------------------------------------------------------


@pytest.fixture
def fast_flat() -> FlatBallTrajectory:
    return FlatBallTrajectory.from_kick([0.0, 0.0], [8.0, 0.0], FLAT_TEST_PARAMS)


def test_flat_13_4_asserted_values(fast_flat: FlatBallTrajectory) -> None:
    traj = fast_flat
    np.testing.assert_allclose(traj.pos_at(0.1), [0.782, 0.0], atol=1e-9)
    np.testing.assert_allclose(traj.vel_at(0.2), [7.28, 0.0], atol=1e-9)
    np.testing.assert_allclose(traj.acc_at(0.1), [-3.6, 0.0], atol=1e-12)
    np.testing.assert_allclose(traj.acc_at(math.inf), [-0.4, 0.0], atol=1e-12)
    for method in (traj.pos_at, traj.vel_at, traj.acc_at):
        late, inf = method(1e6), method(math.inf)
        assert np.all(np.isfinite(late))
        np.testing.assert_array_equal(late, inf)
    np.testing.assert_array_equal(traj.vel_at(math.inf), [0.0, 0.0])
    assert traj.time_by_dist(1.0) > 0
    dists = np.linspace(0.0, float(traj.dist_at_rest), 11)
    times = traj.time_by_dist(dists)
    assert np.all(np.isfinite(times))
    assert np.all(np.diff(times) > 0)


def test_flat_13_4_computed_values(fast_flat: FlatBallTrajectory) -> None:
    traj = fast_flat
    assert_printed(traj.t_switch, "0.841960")
    assert_printed(traj.pos_switch[0], "5459.666", MM)
    assert_printed(traj.vel_switch[0], "4968.944", MM)
    assert float(traj.vel_switch[0]) == pytest.approx(8.0 / 1.61, rel=1e-12)
    assert_printed(traj.time_at_rest, "13.264320")
    assert_printed(traj.final_pos[0], "36322.673", MM)
    assert_printed(traj.spin_at(0.1)[0], "27.449")
    by_dist = {
        1000: ("0.128728", "7.536577"),
        2000: ("0.265909", "7.042727"),
        4000: ("0.574178", "5.932959"),
        6000: ("0.951183", "4.925255"),
        8000: ("1.364180", "4.760056"),
        10000: ("1.792034", "4.588914"),
    }
    dists = np.array(sorted(by_dist)) * MM
    times = traj.time_by_dist(dists)
    for i, d_mm in enumerate(sorted(by_dist)):
        rolling = bool(dists[i] > traj.dist_switch)
        assert_printed(ref_time(times[i], rolling), by_dist[d_mm][0])
        assert_printed(ref_speed_at_dist(traj, dists[i], rolling), by_dist[d_mm][1])
    for v, printed in (
        (6.0, "0.555556"),
        (3.0, "5.764320"),
        (1.0, "10.764320"),
        (0.0, "13.264320"),
    ):
        assert_printed(traj.time_by_vel(v), printed)
    assert traj.time_by_vel(9.0) == 0.0


def test_flat_13_4_time_by_pos_and_state_reconstruction() -> None:
    traj = FlatBallTrajectory.from_kick([0.027, 0.006], [1.809768, -1.078481], FLAT_TEST_PARAMS)
    target = [1.67856, -0.978201]
    assert_printed(ref_time(float(traj.time_by_pos(target)), True), "1.766239")
    assert_printed(traj.time_at_rest, "3.493070")
    assert_printed(traj.final_pos[0], "2190.879", MM)
    assert_printed(traj.final_pos[1], "-1283.504", MM)
    # the reference's fromState: the state (with spin) at 1.52 s; the ball rolls by then
    t0 = 1.52
    later = FlatBallTrajectory(traj.pos_at(t0), traj.vel_at(t0), traj.spin_at(t0), FLAT_TEST_PARAMS)
    assert float(later.t_switch) == 0.0
    assert_printed(ref_time(float(later.time_by_pos(target)), True), "0.246239")
    np.testing.assert_allclose(later.final_pos, traj.final_pos, atol=1e-9)
    t = np.linspace(0.0, 3.0, 31)
    np.testing.assert_allclose(later.pos_at(t), traj.pos_at(t + t0), atol=1e-9)


def test_flat_rolling_ball() -> None:
    traj = FlatBallTrajectory.from_rolling([0.0, 0.0], [1.0, 0.0], FLAT_TEST_PARAMS)
    assert float(traj.t_switch) == 0.0
    assert float(traj.time_at_rest) == pytest.approx(2.5, rel=1e-12)
    np.testing.assert_allclose(traj.final_pos, [1.25, 0.0], rtol=1e-12)
    segments = traj.travel_segments
    assert int(segments.count) == 1
    ((t0, t1, start, end),) = segments.to_list()
    assert t0 == 0.0
    assert t1 == pytest.approx(2.5, rel=1e-12)
    np.testing.assert_allclose(start, [0.0, 0.0])
    np.testing.assert_allclose(end, [1.25, 0.0], rtol=1e-12)
    assert np.all(np.isnan(segments.times[1]))


def test_flat_state_before_kick_and_segments(fast_flat: FlatBallTrajectory) -> None:
    traj = fast_flat
    np.testing.assert_array_equal(traj.pos_at(-1.0), [0.0, 0.0])
    np.testing.assert_array_equal(traj.vel_at(-math.inf), [8.0, 0.0])
    np.testing.assert_array_equal(traj.acc_at(-0.5), [0.0, 0.0])
    np.testing.assert_array_equal(traj.spin_at(-0.5), [0.0, 0.0])
    segs = traj.travel_segments.to_list()
    assert len(segs) == 2
    assert segs[0][1] == segs[1][0] == pytest.approx(float(traj.t_switch))
    np.testing.assert_allclose(segs[0][3], traj.pos_switch)
    np.testing.assert_allclose(segs[1][3], traj.final_pos)
    assert traj.interceptable_segments().to_list()[1][1] == pytest.approx(13.26432022, rel=1e-9)


def test_flat_rolling_segment_and_phase_predicates(fast_flat: FlatBallTrajectory) -> None:
    ((t0, t1, start, end),) = fast_flat.rolling_segment.to_list()
    assert t0 == float(fast_flat.t_switch)
    assert t1 == float(fast_flat.time_at_rest)
    np.testing.assert_array_equal(start, fast_flat.pos_switch)
    np.testing.assert_array_equal(end, fast_flat.final_pos)
    t = np.array([0.0, 0.5, 0.9, 20.0])
    np.testing.assert_array_equal(fast_flat.is_rolling_at(t), [False, False, True, True])
    assert np.all(fast_flat.is_interceptable_at(t))


def test_factories_pick_the_model() -> None:
    chip = trajectory_from_kick([0.0, 0.0], [2.0, 0.0, 2.0])
    flat = trajectory_from_kick([0.0, 0.0], [2.0, 0.0, 0.0])
    assert isinstance(chip, ChipBallTrajectory)
    assert isinstance(flat, FlatBallTrajectory)
    assert float(flat.t_switch) > 0  # kicked without spin: slides first
    airborne = trajectory_from_state(chip.pos_at(0.2), chip.vel_at(0.2))
    assert isinstance(airborne, ChipBallTrajectory)
    np.testing.assert_allclose(airborne.final_pos, chip.final_pos, atol=1e-9)
    ground = trajectory_from_state([1.0, 0.0, 0.0], [1.0, 0.0, 0.0], spin=[1.0 / 0.0215, 0.0])
    assert isinstance(ground, FlatBallTrajectory)
    assert float(ground.t_switch) == 0.0
    with pytest.raises(ValueError, match="pos3"):
        trajectory_from_state([0.0, 0.0, -0.5], [1.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="vel3"):
        trajectory_from_kick(np.zeros(2), np.zeros((2, 3)))


def test_flat_with_adjusted_initial_pos() -> None:
    traj = FlatBallTrajectory.from_kick([0.0, 0.0], [3.0, 1.0])
    moved = traj.with_adjusted_initial_pos([1.0, 2.0], 0.5)
    np.testing.assert_allclose(moved.pos_at(0.5), [1.0, 2.0], atol=1e-12)
    np.testing.assert_allclose(moved.vel_at(0.7), traj.vel_at(0.7), atol=1e-12)


def test_flat_spin_sets_the_switch_where_the_contact_point_sticks() -> None:
    params = DIV_A
    vel = np.array([3.0, 1.0])
    spin = np.array([40.0, -120.0])  # side spin and back spin
    traj = FlatBallTrajectory(np.zeros(2), vel, spin, params)
    ts = float(traj.t_switch)
    assert ts > 0
    slip = traj.vel_switch - traj.spin_at(ts - 1e-12) * params.radius
    np.testing.assert_allclose(slip, 0.0, atol=1e-9)
    # continuity of position and velocity at the switch
    np.testing.assert_allclose(traj.pos_at(ts - 1e-9), traj.pos_at(ts + 1e-9), atol=1e-8)
    np.testing.assert_allclose(traj.vel_at(ts - 1e-9), traj.vel_at(ts + 1e-9), atol=1e-7)


# ---------------------------------------------------------------------------------------------
# Chip ball: §13.6 (aR -0.4, chip 0.75 / 0.95 / 0.6), kick (3, 0, 3) m/s
# ---------------------------------------------------------------------------------------------


@pytest.fixture
def chip() -> ChipBallTrajectory:
    return ChipBallTrajectory.from_kick([0.0, 0.0], [3.0, 0.0, 3.0], CHIP_TEST_PARAMS)


def test_chip_13_6_touchdowns_and_rest(chip: ChipBallTrajectory) -> None:
    td = chip.touchdown_locations
    assert td.shape == (4, 2)
    for got, printed in zip(
        td[:, 0], ("1834.862", "2660.550", "3131.193", "3399.459"), strict=True
    ):
        assert_printed(got, printed, MM)
    np.testing.assert_array_equal(td[:, 1], 0.0)
    assert_printed(chip.time_at_rest, "6.153621")
    assert_printed(chip.final_pos[0], "8051.212", MM)
    assert chip.final_pos.shape == (3,)
    assert chip.final_pos[2] == 0.0


def test_chip_13_6_states(chip: ChipBallTrajectory) -> None:
    expected = {  # t: (pos mm, vel m/s)
        0.1: (("300", "0", "250.95"), ("3.0", "0", "2.019")),
        0.3: (("900", "0", "458.55"), (None, None, "0.057")),
        0.7: (("2033.716", "0", "120.770"), ("2.25", "0", "0.933")),
        1.0: (("2706.307", "0", "20.872"), ("2.1375", "0", "0.870")),
        2.0: (("4600.698", "0", "0"), ("1.661", "0", "0")),
    }
    for t, (pos_ref, vel_ref) in expected.items():
        pos, vel = chip.pos_at(t), chip.vel_at(t)
        assert pos.shape == vel.shape == (3,)
        for k in range(3):
            assert_printed(pos[k], pos_ref[k], MM)
            if vel_ref[k] is not None:
                assert_printed(vel[k], vel_ref[k] or "")
    assert_printed(chip.spin_at(0.7)[0], "104.651")
    np.testing.assert_allclose(chip.acc_at(0.7), [0.0, 0.0, -9.81])
    np.testing.assert_allclose(chip.acc_at(2.0), [-0.4, 0.0, 0.0])


def test_chip_13_6_asserted_limits(chip: ChipBallTrajectory) -> None:
    for method in (chip.pos_at, chip.vel_at, chip.acc_at):
        late, inf = method(1e6), method(math.inf)
        assert np.all(np.isfinite(late))
        np.testing.assert_array_equal(late, inf)
    np.testing.assert_array_equal(chip.vel_at(math.inf), [0.0, 0.0, 0.0])
    np.testing.assert_allclose(chip.acc_at(math.inf), [-0.4, 0.0, 0.0])
    dists = np.linspace(0.0, float(chip.final_pos[0]), 11)
    times = chip.time_by_dist(dists)
    assert np.all(np.isfinite(times))
    assert np.all(np.diff(times) > 0)


def test_chip_13_6_inverses(chip: ChipBallTrajectory) -> None:
    by_dist = {
        500: ("0.166667", "3.0"),
        1000: ("0.333333", "3.0"),
        1835: ("0.611682", "2.25"),
        2000: ("0.685015", "2.25"),
        2500: ("0.907238", "2.25"),
        3000: ("1.137400", "2.1375"),
        4000: ("1.652949", "1.800269"),
    }
    dists = np.array(sorted(by_dist)) * MM
    times = chip.time_by_dist(dists)
    speeds = chip.abs_vel_by_dist(dists)
    t_roll = float(chip.rolling_segment.t_start[0])
    for i, d_mm in enumerate(sorted(by_dist)):
        rolling = bool(times[i] > t_roll)
        assert_printed(ref_time(times[i], rolling), by_dist[d_mm][0])
        assert_printed(ref_speed_at_dist(chip, dists[i], rolling), by_dist[d_mm][1])
        assert speeds[i] == float(chip.abs_vel_at(times[i]))
    for v, printed in ((3.0, "0.611621"), (2.5, "0.611621"), (2.0, "1.330887"), (1.0, "3.653621")):
        assert_printed(chip.time_by_vel(v), printed)
    assert_printed(chip.time_by_vel(0.0), "6.153621")
    assert chip.time_by_dist(8.06) == math.inf
    assert chip.abs_vel_by_dist(8.06) == 0.0


def test_chip_13_6_segments(chip: ChipBallTrajectory) -> None:
    segs = chip.interceptable_segments()
    expected = [("0", "164.802"), ("1670.060", "2122.712"), ("2372.701", "8051.212")]
    listed = segs.to_list()
    assert len(listed) == 3
    for (t0, t1, start, end), (s_ref, e_ref) in zip(listed, expected, strict=True):
        assert_printed(start[0], s_ref, MM)
        assert_printed(end[0], e_ref, MM)
        assert 0 <= t0 < t1
        # the time interval belongs to the xy segment and the ball is low there
        np.testing.assert_allclose(chip.pos_at(t0)[:2], start, atol=1e-12)
        np.testing.assert_allclose(chip.pos_at(t1)[:2], end, atol=1e-12)
        inside = np.linspace(t0, t1, 50)
        assert np.all(chip.pos_at(inside)[:, 2] <= 0.15 + 1e-12)
        assert np.all(chip.is_interceptable_at(inside[1:-1]))
    # between the segments the ball is above the height
    for (_, t1, _, _), (t0_next, _, _, _) in itertools.pairwise(listed):
        assert not np.any(chip.is_interceptable_at(np.linspace(t1, t0_next, 20)[1:-1]))
    rolling = chip.rolling_segment.to_list()
    assert len(rolling) == 1
    assert_printed(rolling[0][2][0], "3399.459", MM)
    assert_printed(rolling[0][3][0], "8051.212", MM)
    assert np.all(chip.is_rolling_at(np.linspace(rolling[0][0], 7.0, 20)))
    assert not chip.is_rolling_at(0.5)


def test_chip_13_6_from_state(chip: ChipBallTrajectory) -> None:
    later = ChipBallTrajectory.from_state(
        chip.pos_at(0.3), chip.vel_at(0.3), CHIP_TEST_PARAMS, chip.spin_at(0.3)
    )
    assert_printed(later.time_at_rest, "5.853621")
    np.testing.assert_allclose(later.final_pos, chip.final_pos, atol=1e-9)
    np.testing.assert_allclose(later.pos_at(0.0), chip.pos_at(0.3), atol=1e-12)
    np.testing.assert_allclose(later.pos_at(-1.0), chip.pos_at(0.3), atol=0)
    t = np.linspace(0.0, 6.0, 61)
    np.testing.assert_allclose(later.pos_at(t), chip.pos_at(t + 0.3), atol=1e-9)


@pytest.mark.parametrize("t0", [0.02, 0.3, 0.58, 0.7, 0.9, 1.2, 2.0])
def test_chip_from_state_agrees_with_the_original(chip: ChipBallTrajectory, t0: float) -> None:
    later = ChipBallTrajectory.from_state(
        chip.pos_at(t0), chip.vel_at(t0), CHIP_TEST_PARAMS, chip.spin_at(t0)
    )
    # distances: measured from the new initial position
    d = np.linspace(0.0, 8.0, 41)
    d0 = float(chip.dist_at(t0))
    np.testing.assert_allclose(later.time_by_dist(d), chip.time_by_dist(d + d0) - t0, atol=1e-9)
    # speeds already passed give "now" (0), like the flat ball
    expected_t = np.maximum(chip.time_by_vel([2.2, 1.0]) - t0, 0.0)
    np.testing.assert_allclose(later.time_by_vel([2.2, 1.0]), expected_t, atol=1e-9)
    # interceptable segments: the original ones from t0 on
    expected = []
    for a, b, start, end in chip.interceptable_segments().to_list():
        if b > t0:
            if a < t0:
                a, start = t0, chip.pos_at(t0)[:2]
            expected.append((a - t0, b - t0, start, end))
    got = later.interceptable_segments().to_list()
    assert len(got) == len(expected)
    for (a, b, start, end), (ea, eb, estart, eend) in zip(got, expected, strict=True):
        assert a == pytest.approx(ea, abs=1e-9)
        assert b == pytest.approx(eb, abs=1e-9)
        np.testing.assert_allclose(start, estart, atol=1e-9)
        np.testing.assert_allclose(end, eend, atol=1e-9)


def test_chip_13_6_repeated_state_reconstruction_keeps_rest_point(chip: ChipBallTrajectory) -> None:
    # testGetPosByVel: ten re-creations from the state a tenth of the total time later
    step = float(chip.time_at_rest) / 10
    traj = chip
    for _ in range(10):
        traj = ChipBallTrajectory.from_state(
            traj.pos_at(step), traj.vel_at(step), CHIP_TEST_PARAMS, traj.spin_at(step)
        )
        np.testing.assert_allclose(traj.pos_by_vel(0.0), chip.final_pos, atol=1e-6)


def test_chip_13_6_consultant() -> None:
    p = CHIP_TEST_PARAMS
    assert float(chip_min_distance_over(3.0, 0.15, params=p)) == pytest.approx(
        188.89098770912403 * MM, rel=1e-9
    )
    assert float(chip_max_distance_over(3.0, 0.15, params=p)) == pytest.approx(
        728.5402049514264 * MM, rel=1e-9
    )
    assert chip_min_distance_over(1.0, 10.0, params=p) == math.inf
    assert chip_max_distance_over(1.0, 10.0, params=p) == 0.0
    v_peak = chip_kick_speed_for_peak_height(0.2, params=p)
    assert_printed(v_peak, "2.801428")
    assert float(chip_min_distance_over(v_peak, 0.2, params=p)) == pytest.approx(
        float(chip_max_distance_over(v_peak, 0.2, params=p)), abs=1e-7
    )
    expected = {
        500: ("2.214723", "1.839228", "1.695377"),
        1000: ("3.132092", "2.601061", "2.397626"),
        2000: ("4.429447", "3.678455", "3.390755"),
        3000: ("5.424942", "4.505169", "4.152809"),
    }
    dists = np.array(sorted(expected)) * MM
    speeds = chip_kick_speed_for_touchdown(dists[:, None], np.arange(3)[None, :], params=p)
    assert speeds.shape == (4, 3)
    for i, d_mm in enumerate(sorted(expected)):
        for n, printed in enumerate(expected[d_mm]):
            assert_printed(speeds[i, n], printed)


def test_chip_kick_speed_for_touchdown_hits_the_touchdown() -> None:
    # ChipBallConsultantTest: d = 0..2900 mm step 100, n = 0..2, kick (v cos45, 0, v sin45)
    p = CHIP_TEST_PARAMS
    dists = np.arange(0, 3000, 100) * MM
    checked = 0
    for n in range(3):
        speeds = chip_kick_speed_for_touchdown(dists, n, params=p)
        vel = np.stack(
            [speeds * math.cos(math.pi / 4), 0 * speeds, speeds * math.sin(math.pi / 4)], -1
        )
        traj = ChipBallTrajectory.from_kick(np.zeros(2), vel, p)
        td = traj.touchdown_locations  # (30, n_hops, 2)
        for i, d in enumerate(dists):
            if n < int(traj.hop_count[i]):
                assert td[i, n, 0] == pytest.approx(d, abs=1e-9)
                checked += 1
    assert checked > 50


# ---------------------------------------------------------------------------------------------
# Chip ball: §3.6 (Division A) and the §3.4 consultant times
# ---------------------------------------------------------------------------------------------

CHIP_TABLE = {  # d mm: v(td0), v(td6), T(d, v(td6)), speed there, T(d, 4), speed there
    1000: ("3.132092", "2.397920", "0.682037", "1.165592", "0.353553", "2.828427"),
    2000: ("4.429447", "3.391170", "0.966996", "1.594110", "0.750595", "2.121320"),
    3000: ("5.424942", "4.153318", "1.184323", "1.952378", "1.257163", "1.850001"),
    4000: ("6.264184", "4.795839", "1.367538", "2.254412", "1.819960", "1.703674"),
    6000: ("7.672027", "5.873679", "1.678059", "2.647210", "3.123567", "1.364736"),
}


def _chip_is_rolling_at_dist(d: float, speed: float, params: BallParams) -> bool:
    traj = ChipBallTrajectory.from_kick(np.zeros(2), chip_kick_vel([1.0, 0.0], speed), params)
    return bool(traj.time_by_dist(d) > traj.rolling_segment.t_start[0])


@pytest.mark.parametrize("d_mm", sorted(CHIP_TABLE))
def test_chip_reference_table(d_mm: int) -> None:
    v0_ref, v6_ref, t6_ref, s6_ref, t4_ref, s4_ref = CHIP_TABLE[d_mm]
    d = d_mm * MM
    assert_printed(chip_kick_speed_for_touchdown(d, 0, params=DIV_A), v0_ref)
    v6 = float(chip_kick_speed_for_touchdown(d, 6, DEFAULT_CHIP_ANGLE, DIV_A))
    assert_printed(v6, v6_ref)
    for speed, t_ref, s_ref in ((v6, t6_ref, s6_ref), (4.0, t4_ref, s4_ref)):
        t = float(chip_time_for_kick(d, speed, params=DIV_A))
        rolling = _chip_is_rolling_at_dist(d, speed, DIV_A)
        assert_printed(ref_time(t, rolling), t_ref)
        v_ref_time = float(chip_vel_for_kick_by_time(speed, ref_time(t, rolling), params=DIV_A))
        assert_printed(v_ref_time, s_ref)
        v_at_dist = float(chip_vel_for_kick(d, speed, params=DIV_A))
        assert v_at_dist == float(chip_vel_for_kick_by_time(speed, t, params=DIV_A))


def test_chip_consultant_is_vectorised() -> None:
    dists = np.array(sorted(CHIP_TABLE)) * MM
    v6 = chip_kick_speed_for_touchdown(dists, 6, params=DIV_A)
    times = chip_time_for_kick(dists, v6, params=DIV_A)
    assert times.shape == (5,)
    for d, v, t in zip(dists, v6, times, strict=True):
        assert float(chip_time_for_kick(d, v, params=DIV_A)) == t
    grid = chip_time_for_kick(dists[:, None], np.array([3.0, 4.0, 5.0]), params=DIV_A)
    assert grid.shape == (5, 3)
    assert float(grid[2, 1]) == float(chip_time_for_kick(dists[2], 4.0, params=DIV_A))


@pytest.mark.parametrize(
    ("params", "touchdowns", "t_rest", "rest"),
    [
        (DIV_A, ("1630.989", "2242.610", "2533.129"), "8.372552", "9581.741"),
        (BallParams.code_defaults(), ("1630.989", "2244.241", "2489.235"), "7.262854", "7628.989"),
    ],
    ids=["div_a", "code_defaults"],
)
def test_chip_4_mps_reference(
    params: BallParams, touchdowns: tuple[str, ...], t_rest: str, rest: str
) -> None:
    traj = ChipBallTrajectory.from_kick([0.0, 0.0], chip_kick_vel([1.0, 0.0], 4.0), params)
    td = traj.touchdown_locations
    assert td.shape == (len(touchdowns), 2)
    for got, printed in zip(td[:, 0], touchdowns, strict=True):
        assert_printed(got, printed, MM)
    assert_printed(traj.time_at_rest, t_rest)
    assert_printed(traj.final_pos[0], rest, MM)


def test_chip_code_default_dampings_v_td6() -> None:
    expected = ("2.458075", "3.476243", "4.257510", "4.916149", "6.021029")
    dists = np.array([1000, 2000, 3000, 4000, 6000]) * MM
    speeds = chip_kick_speed_for_touchdown(dists, 6, params=BallParams.code_defaults())
    for got, printed in zip(speeds, expected, strict=True):
        assert_printed(got, printed)


def test_chip_damping_depends_on_spin() -> None:
    vel = [2.0, 0.0, 3.0]
    no_spin = ChipBallTrajectory.from_kick([0.0, 0.0], vel, DIV_A)
    spinning = ChipBallTrajectory.from_kick([0.0, 0.0], vel, DIV_A, spin=[2.0 / 0.0215, 0.0])
    np.testing.assert_allclose(no_spin.hop_vel_xy[1, 0], 2.0 * 0.75)
    np.testing.assert_allclose(no_spin.hop_vel_xy[2, 0], 2.0 * 0.75 * 0.95)
    np.testing.assert_allclose(spinning.hop_vel_xy[1, 0], 2.0 * 0.95)
    np.testing.assert_allclose(no_spin.hop_vz[1], 3.0 * 0.5)


def test_chip_kick_vel() -> None:
    v = chip_kick_vel([[3.0, 4.0], [0.0, 0.0]], 2.0)
    np.testing.assert_allclose(v[0], [0.6 * math.sqrt(2), 0.8 * math.sqrt(2), math.sqrt(2)])
    np.testing.assert_allclose(v[1], [0.0, 0.0, math.sqrt(2)])
    v30 = chip_kick_vel([1.0, 0.0], [1.0, 2.0], math.radians(30))
    assert v30.shape == (2, 3)
    np.testing.assert_allclose(v30[:, 2], [0.5, 1.0])


def test_chip_without_hops_rolls_without_sliding() -> None:
    traj = ChipBallTrajectory.from_kick([0.0, 0.0], [2.0, 0.0, 0.0], DIV_A)
    assert traj.n_hops == 0
    assert traj.touchdown_locations.shape == (0, 2)
    assert float(traj.time_at_rest) == pytest.approx(2.0 / 0.26, rel=1e-12)
    np.testing.assert_allclose(traj.acc_at(0.1), [-0.26, 0.0, 0.0])
    assert traj.interceptable_segments().to_list()[0][0] == 0.0
    flat = FlatBallTrajectory.from_rolling([0.0, 0.0], [2.0, 0.0], DIV_A)
    t = np.linspace(0, 9, 19)
    np.testing.assert_allclose(traj.pos_at(t)[:, :2], flat.pos_at(t), atol=1e-12)


# ---------------------------------------------------------------------------------------------
# Batches equal per-element results
# ---------------------------------------------------------------------------------------------


def test_flat_batch_equals_scalar() -> None:
    rng = np.random.default_rng(3)
    pos = rng.uniform(-4, 4, (5, 2))
    vel = rng.uniform(-5, 5, (5, 2))
    vel[2] = 0.0  # a ball at rest in the batch
    spin = rng.uniform(-100, 100, (5, 2))
    spin[[0, 2]] = 0.0
    batch = FlatBallTrajectory(pos[:, None], vel[:, None], spin[:, None])
    assert batch.batch_shape == (5, 1)
    t = rng.uniform(-0.5, 8, (5, 7))
    d = rng.uniform(0, 6, (5, 7))
    v = rng.uniform(0, 5, (7,))
    got = {
        "pos": batch.pos_at(t),
        "vel": batch.vel_at(t),
        "acc": batch.acc_at(t),
        "spin": batch.spin_at(t),
        "tbd": batch.time_by_dist(d),
        "tbv": batch.time_by_vel(v),
        "vbd": batch.abs_vel_by_dist(d),
    }
    assert got["pos"].shape == (5, 7, 2)
    assert got["tbd"].shape == (5, 7)
    assert got["tbv"].shape == (5, 7)
    for i in range(5):
        one = FlatBallTrajectory(pos[i], vel[i], spin[i])
        for j in range(7):
            np.testing.assert_array_equal(got["pos"][i, j], one.pos_at(t[i, j]))
            np.testing.assert_array_equal(got["vel"][i, j], one.vel_at(t[i, j]))
            np.testing.assert_array_equal(got["acc"][i, j], one.acc_at(t[i, j]))
            np.testing.assert_array_equal(got["spin"][i, j], one.spin_at(t[i, j]))
            assert got["tbd"][i, j] == one.time_by_dist(d[i, j])
            assert got["tbv"][i, j] == one.time_by_vel(v[j])
            assert got["vbd"][i, j] == one.abs_vel_by_dist(d[i, j])
        np.testing.assert_array_equal(batch.final_pos[i, 0], one.final_pos)
        assert batch.time_at_rest[i, 0] == one.time_at_rest
        np.testing.assert_array_equal(batch[i, 0].pos_at(t[i]), one.pos_at(t[i]))
    segs = batch.travel_segments
    assert segs.times.shape == (5, 1, 2, 2)
    assert segs.points.shape == (5, 1, 2, 2, 2)
    assert int(segs.count[2, 0]) == 1  # the ball at rest "rolls" for zero time


def test_chip_batch_equals_scalar() -> None:
    rng = np.random.default_rng(4)
    n = 6
    pos = rng.uniform(-4, 4, (n, 2))
    vel = np.concatenate([rng.uniform(-4, 4, (n, 2)), rng.uniform(0, 5, (n, 1))], axis=-1)
    vel[1, 2] = 0.0  # no hops
    vel[3, 2] = 0.3  # a hop below min_hop_height
    batch = ChipBallTrajectory.from_kick(pos[:, None], vel[:, None])
    t = rng.uniform(-0.5, 8, (n, 9))
    d = rng.uniform(0, 8, (n, 9))
    v = rng.uniform(0, 5, (9,))
    pos_b, vel_b, acc_b, spin_b = (
        batch.pos_at(t),
        batch.vel_at(t),
        batch.acc_at(t),
        batch.spin_at(t),
    )
    tbd, tbv, vbd = batch.time_by_dist(d), batch.time_by_vel(v), batch.abs_vel_by_dist(d)
    assert pos_b.shape == (n, 9, 3)
    assert spin_b.shape == (n, 9, 2)
    assert tbv.shape == (n, 9)
    segs = batch.interceptable_segments(0.1)
    assert segs.times.shape[:2] == (n, 1)
    for i in range(n):
        one = ChipBallTrajectory.from_kick(pos[i], vel[i])
        np.testing.assert_array_equal(pos_b[i], one.pos_at(t[i]))
        np.testing.assert_array_equal(vel_b[i], one.vel_at(t[i]))
        np.testing.assert_array_equal(acc_b[i], one.acc_at(t[i]))
        np.testing.assert_array_equal(spin_b[i], one.spin_at(t[i]))
        np.testing.assert_array_equal(tbd[i], one.time_by_dist(d[i]))
        np.testing.assert_array_equal(tbv[i], one.time_by_vel(v))
        np.testing.assert_array_equal(vbd[i], one.abs_vel_by_dist(d[i]))
        assert batch.time_at_rest[i, 0] == one.time_at_rest
        k = int(one.hop_count)
        np.testing.assert_array_equal(batch.touchdown_locations[i, 0, :k], one.touchdown_locations)
        assert np.all(np.isnan(batch.touchdown_locations[i, 0, k:]))
        mine = one.interceptable_segments(0.1)
        assert int(segs.count[i, 0]) == int(mine.count)
        c = int(mine.count)
        np.testing.assert_array_equal(segs.times[i, 0, :c], mine.times[:c])
        np.testing.assert_array_equal(segs.points[i, 0, :c], mine.points[:c])
        assert np.all(np.isnan(segs.times[i, 0, c:]))
        np.testing.assert_array_equal(batch[i, 0].pos_at(t[i]), one.pos_at(t[i]))
    assert int(batch.hop_count[1, 0]) == 0
    assert int(batch.hop_count[3, 0]) == 0


def test_chip_batch_from_state_equals_scalar() -> None:
    base = ChipBallTrajectory.from_kick([0.0, 0.0], [2.0, 1.0, 3.5])
    times = np.array([0.0, 0.2, 0.5, 0.9, 1.3, 3.0])
    batch = ChipBallTrajectory.from_state(
        base.pos_at(times), base.vel_at(times), spin=base.spin_at(times)
    )
    q = np.linspace(0, 5, 11)
    got = batch[:, None].pos_at(q)
    assert got.shape == (6, 11, 3)
    for i, t0 in enumerate(times):
        one = ChipBallTrajectory.from_state(base.pos_at(t0), base.vel_at(t0), spin=base.spin_at(t0))
        np.testing.assert_array_equal(got[i], one.pos_at(q))
        np.testing.assert_allclose(got[i], base.pos_at(q + t0), atol=1e-9)


# ---------------------------------------------------------------------------------------------
# Properties
# ---------------------------------------------------------------------------------------------

speeds = st.floats(0.05, 8.0)
angles = st.floats(-math.pi, math.pi)


@settings(max_examples=60, deadline=None)
@given(speed=speeds, angle=angles, x=st.floats(-6, 6), y=st.floats(-4.5, 4.5))
def test_flat_properties(speed: float, angle: float, x: float, y: float) -> None:
    vel = speed * np.array([math.cos(angle), math.sin(angle)])
    traj = FlatBallTrajectory.from_kick([x, y], vel)
    t_rest = float(traj.time_at_rest)
    t = np.linspace(0.0, 1.2 * t_rest, 200)
    dist = traj.dist_at(t)
    speed_t = traj.abs_vel_at(t)
    assert np.all(np.diff(dist) >= -1e-12)
    assert np.all(np.diff(speed_t) <= 1e-12)
    assert float(dist[-1]) == pytest.approx(float(traj.dist_at_rest), rel=1e-9, abs=1e-12)
    np.testing.assert_array_equal(traj.vel_at(t_rest + np.array([0.0, 1.0, 1e6])), 0.0)
    assert traj.time_by_dist(float(traj.dist_at_rest) + 1e-6) == math.inf
    assert traj.time_by_dist(float(traj.dist_at_rest)) == pytest.approx(t_rest, abs=1e-6)
    # the inverse recovers the time before rest
    before = t[t < 0.98 * t_rest]
    np.testing.assert_allclose(traj.time_by_dist(traj.dist_at(before)), before, atol=1e-7)
    np.testing.assert_allclose(traj.time_by_vel(traj.abs_vel_at(before)), before, atol=1e-9)
    # pos lies on the kick line
    rel = traj.pos_at(t) - [x, y]
    cross = rel[:, 0] * vel[1] - rel[:, 1] * vel[0]
    np.testing.assert_allclose(cross / speed, 0.0, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(speed=speeds, angle=angles, lift=st.floats(0.05, 1.5))
def test_chip_properties(speed: float, angle: float, lift: float) -> None:
    chip_angle = min(lift, 1.5)
    direction = [math.cos(angle), math.sin(angle)]
    traj = ChipBallTrajectory.from_kick([0.5, -0.2], chip_kick_vel(direction, speed, chip_angle))
    k = int(traj.hop_count)
    times = traj.touchdown_times[:k]
    heights = traj.hop_heights[:k]
    assert np.all(np.diff(times) > 0)
    assert np.all(np.diff(heights) < 0)
    assert np.all(heights > traj.params.min_hop_height)
    td_dist = np.linalg.norm(traj.touchdown_locations[:k] - [0.5, -0.2], axis=-1)
    assert np.all(np.diff(td_dist) >= 0)
    t_rest = float(traj.time_at_rest)
    t = np.linspace(0.0, 1.1 * t_rest, 300)
    pos = traj.pos_at(t)
    assert np.all(pos[:, 2] >= 0)
    assert np.all(pos[:, 2] <= heights[0] + 1e-12 if k else pos[:, 2] == 0)
    dist = traj.dist_at(t)
    assert np.all(np.diff(dist) >= -1e-12)
    assert np.all(np.diff(traj.abs_vel_at(t)) <= 1e-12)
    before = t[t < 0.98 * t_rest]
    np.testing.assert_allclose(traj.time_by_dist(traj.dist_at(before)), before, atol=1e-7)
    # the touchdowns are where z returns to 0
    np.testing.assert_allclose(traj.pos_at(times)[:, 2], 0.0, atol=1e-12)
    # every interceptable segment lies below the height
    for t0, t1, _, _ in traj.interceptable_segments().to_list():
        z = traj.pos_at(np.linspace(t0, t1, 30))[:, 2]
        assert np.all(z <= traj.params.max_interceptable_height + 1e-9)


@settings(max_examples=60, deadline=None)
@given(
    vx=st.floats(-6, 6),
    vy=st.floats(-6, 6),
    wx=st.floats(-300, 300),
    wy=st.floats(-300, 300),
)
def test_flat_with_spin_properties(vx: float, vy: float, wx: float, wy: float) -> None:
    params = DIV_A
    traj = FlatBallTrajectory(np.zeros(2), [vx, vy], [wx, wy], params)
    ts, t_rest = float(traj.t_switch), float(traj.time_at_rest)
    assert 0 <= ts <= t_rest < math.inf
    # the contact point sticks at the switch; from then on spin = v / r
    slip = traj.vel_switch - traj.spin_at(ts - 1e-12 if ts > 0 else ts) * params.radius
    np.testing.assert_allclose(slip, 0.0, atol=1e-6)
    t = np.sort(np.concatenate([np.linspace(0, 1.1 * t_rest, 101), [ts]]))
    np.testing.assert_allclose(
        traj.spin_at(t[t >= ts]) * params.radius, traj.vel_at(t[t >= ts]), atol=1e-12
    )
    # position is the integral of velocity (trapezoid on a fine grid) and continuous
    fine = np.linspace(0, 1.05 * t_rest, 4001)
    vel = traj.vel_at(fine)
    integral = np.concatenate(
        [np.zeros((1, 2)), np.cumsum(0.5 * (vel[1:] + vel[:-1]) * np.diff(fine)[:, None], axis=0)]
    )
    step = fine[1] - fine[0]
    np.testing.assert_allclose(traj.pos_at(fine), integral, atol=20 * step * step * 3.0 + 1e-9)
    # the rolling phase decelerates with acc_roll
    speed = traj.abs_vel_at(t[(t > ts) & (t < t_rest)])
    assert np.all(np.diff(speed) <= 1e-12)


@settings(max_examples=40, deadline=None)
@given(
    speed=st.floats(0.5, 7.0),
    chip_angle=st.floats(0.2, 1.3),
    frac=st.floats(0.0, 1.0),
)
def test_chip_from_state_property(speed: float, chip_angle: float, frac: float) -> None:
    traj = ChipBallTrajectory.from_kick([0.0, 0.0], chip_kick_vel([0.6, -0.8], speed, chip_angle))
    t0 = frac * float(traj.time_at_rest)
    later = ChipBallTrajectory.from_state(traj.pos_at(t0), traj.vel_at(t0), spin=traj.spin_at(t0))
    q = np.linspace(0.0, float(later.time_at_rest) + 0.5, 57)
    np.testing.assert_allclose(later.pos_at(q), traj.pos_at(q + t0), atol=1e-8)
    np.testing.assert_allclose(later.vel_at(q), traj.vel_at(q + t0), atol=1e-8)
    assert float(later.time_at_rest) == pytest.approx(float(traj.time_at_rest) - t0, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(distance=st.floats(0.1, 8.0), end_vel=st.floats(0.0, 4.0))
def test_flat_kick_speed_for_dist_contract(distance: float, end_vel: float) -> None:
    v0 = float(flat_kick_speed_for_dist(distance, end_vel))
    assert v0 >= end_vel
    assert float(flat_vel_for_kick(distance, v0)) == pytest.approx(end_vel, abs=1e-6)


# ---------------------------------------------------------------------------------------------
# Bad input
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: FlatBallTrajectory.from_kick([np.nan, 0.0], [1.0, 0.0]), "pos"),
        (lambda: FlatBallTrajectory.from_kick([0.0, 0.0], [np.inf, 0.0]), "vel"),
        (lambda: FlatBallTrajectory.from_kick([0.0, 0.0, 0.0], [1.0, 0.0]), "pos"),
        (lambda: FlatBallTrajectory.from_kick([0.0, 0.0], 1.0), "vel"),
        (lambda: FlatBallTrajectory.from_kick([0.0, 0.0], ["a", "b"]), "vel"),
        (lambda: FlatBallTrajectory(np.zeros((3, 2)), np.zeros((4, 2))), "pos"),
        (lambda: FlatBallTrajectory(np.zeros(2), np.ones(2), [1.0]), "spin"),
        (lambda: FlatBallTrajectory.from_kick([0, 0], [1, 0], params=0.5), "params"),  # type: ignore[arg-type]
        (lambda: FlatBallTrajectory.from_kick([0, 0], [1, 0]).pos_at(np.nan), "t"),
        (lambda: FlatBallTrajectory.from_kick([0, 0], [1, 0]).time_by_dist(-1.0), "d"),
        (lambda: FlatBallTrajectory.from_kick([0, 0], [1, 0]).time_by_vel(-0.1), "v"),
        (lambda: FlatBallTrajectory.from_kick([0, 0], [1, 0]).time_by_pos([1.0]), "p"),
        (lambda: ChipBallTrajectory.from_kick([0, 0], [1.0, 0.0]), "vel3"),
        (lambda: ChipBallTrajectory.from_kick([0, 0], [1.0, 0.0, -1.0]), "vel3"),
        (lambda: ChipBallTrajectory.from_state([0, 0, -0.1], [1.0, 0.0, 1.0]), "pos3"),
        (lambda: ChipBallTrajectory.from_state([0, 0, np.nan], [1.0, 0.0, 1.0]), "pos3"),
        (lambda: ChipBallTrajectory.from_kick([0, 0], [1, 0, 1]).pos_at([0.0, np.nan]), "t"),
        (lambda: ChipBallTrajectory.from_kick([0, 0], [1, 0, 1]).time_by_dist(np.nan), "d"),
        (
            lambda: ChipBallTrajectory.from_kick([0, 0], [1, 0, 1]).interceptable_segments(0),
            "height",
        ),
        (lambda: flat_kick_speed_for_dist(-1.0, 1.0), "distance"),
        (lambda: flat_kick_speed_for_dist(1.0, np.nan), "end_vel"),
        (lambda: flat_time_for_kick(1.0, -2.0), "kick_speed"),
        (lambda: chip_kick_speed_for_touchdown(1.0, -1), "touchdown_index"),
        (lambda: chip_kick_speed_for_touchdown(1.0, 1.5), "touchdown_index"),
        (lambda: chip_kick_speed_for_touchdown(1.0, 0, chip_angle=math.pi / 2), "chip_angle"),
        (lambda: chip_kick_speed_for_peak_height(-0.1), "height"),
        (lambda: chip_min_distance_over(3.0, 0.15, chip_angle=0.0), "chip_angle"),
        (lambda: chip_kick_vel([1.0, 0.0, 0.0], 1.0), "direction_xy"),
        (lambda: chip_kick_vel([1.0, 0.0], -1.0), "speed"),
    ],
)
def test_bad_input_names_the_argument(call: object, name: str) -> None:
    with pytest.raises(ValueError, match=name):
        call()  # type: ignore[operator]


def test_to_list_needs_a_single_trajectory() -> None:
    batch = FlatBallTrajectory.from_kick(np.zeros((2, 2)), np.ones((2, 2)))
    with pytest.raises(ValueError, match="single trajectory"):
        batch.travel_segments.to_list()


@settings(max_examples=150, deadline=None)
@given(
    vx=st.floats(-6.5, 6.5),
    vy=st.floats(-6.5, 6.5),
    wx=st.floats(-300.0, 300.0),
    wy=st.floats(-300.0, 300.0),
    spin_kind=st.integers(0, 2),
)
def test_flat_ball_properties(vx: float, vy: float, wx: float, wy: float, spin_kind: int) -> None:
    # the compiled state functions (heuristics._core.flat) against the model's properties:
    # position and velocity continuous at the slide/roll switch and at rest; without side
    # spin the speed does not increase and the distance and speed inverses undo dist_at and
    # abs_vel_at; a single ball equals a batch of one
    v = np.array([vx, vy])
    w = None if spin_kind == 0 else (v / DIV_A.radius if spin_kind == 1 else np.array([wx, wy]))
    p0 = np.array([0.3, -0.2])
    one = FlatBallTrajectory(p0, v, w, DIV_A)
    batch = FlatBallTrajectory(p0[None], v[None], None if w is None else w[None], DIV_A)
    assert one.batch_shape == () and np.shape(one.abs_vel_at(0.7)) == ()
    t = np.linspace(-0.5, float(one.time_at_rest) + 1.0, 400)
    assert one.pos_at(t.reshape(20, 20)).shape == (20, 20, 2)
    for name in ("pos_at", "vel_at", "acc_at", "spin_at", "time_by_dist"):
        q = t.clip(0) if name == "time_by_dist" else t
        a, b = getattr(one, name)(q), getattr(batch, name)(q[:, None])[:, 0]
        np.testing.assert_array_equal(a, b, err_msg=name)
    for edge in (float(one.t_switch), float(one.time_at_rest)):
        before, after = one.pos_at(np.array([edge - 1e-9, edge + 1e-9]))
        assert np.linalg.norm(after - before) < 1e-7
    ts = float(one.t_switch)
    if ts > 1e-6:
        vb, va = one.vel_at(np.array([ts - 1e-9, ts + 1e-9]))
        assert np.linalg.norm(va - vb) < 1e-7
    tt = t[(t >= 0) & (t < float(one.time_at_rest))]
    if spin_kind != 2:  # spin along the velocity: a straight line, the inverses are exact
        # (with other spin a slipping ball can speed up: spin at rest sets it moving)
        assert np.all(np.diff(one.abs_vel_at(t[t >= 0])) <= 1e-12)
        np.testing.assert_allclose(one.time_by_dist(one.dist_at(tt)), tt, rtol=0, atol=1e-6)
        moving = one.abs_vel_at(tt) > 1e-6
        np.testing.assert_allclose(
            one.time_by_vel(one.abs_vel_at(tt[moving])), tt[moving], rtol=0, atol=1e-6
        )
    assert one.time_by_dist(float(one.dist_at_rest) + 1e-3) == np.inf
