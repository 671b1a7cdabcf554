"""Properties of the model core (heuristics/_core): monotonicity, inverses and continuity at
the phase switches, on the spec's ball and robot models (hypothesis)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heuristics._core import bang_bang as core_bb
from heuristics._core import chip as core_chip
from heuristics._core import flat as core_flat
from heuristics._core import robots as core_robots
from heuristics.ball import BallParams
from heuristics.kick_speeds import _chip_tables

BALL = BallParams()
FLAT = np.array([BALL.acc_slide, BALL.acc_roll, BALL.inertia_distribution])
TABLES = _chip_tables(BALL, math.pi / 4)

speeds = st.floats(0.05, 8.0)
dists = st.floats(0.0, 20.0)
fraction = st.floats(0.0, 1.0)


@settings(max_examples=200, deadline=None)
@given(v0=speeds, d1=dists, d2=dists)
def test_flat_travel_time_rises_and_speed_falls_with_distance(
    v0: float, d1: float, d2: float
) -> None:
    lo, hi = min(d1, d2), max(d1, d2)
    t_lo, s_lo = core_flat.travel(lo, v0, FLAT)
    t_hi, s_hi = core_flat.travel(hi, v0, FLAT)
    assert t_hi >= t_lo and s_hi <= s_lo + 1e-12


@settings(max_examples=200, deadline=None)
@given(v0=speeds)
def test_flat_travel_is_continuous_at_the_slide_roll_switch(v0: float) -> None:
    t_sw, v_sw, d_sw = core_flat.switch(v0, BALL.acc_slide, BALL.inertia_distribution)
    assert v_sw == pytest.approx(v0 / (1 + BALL.inertia_distribution))
    before = core_flat.travel(d_sw * (1 - 1e-9), v0, FLAT)
    after = core_flat.travel(d_sw * (1 + 1e-9), v0, FLAT)
    assert before[0] == pytest.approx(t_sw, rel=1e-6, abs=1e-9)
    assert after[0] == pytest.approx(t_sw, rel=1e-6, abs=1e-9)
    assert before[1] == pytest.approx(v_sw, rel=1e-6) and after[1] == pytest.approx(v_sw, rel=1e-6)


@settings(max_examples=200, deadline=None)
@given(d=st.floats(0.05, 12.0), ve=st.floats(0.0, 4.0))
def test_speed_for_distance_inverts_travel(d: float, ve: float) -> None:
    v0 = core_flat.speed_for_distance(d, ve, FLAT)
    _, speed = core_flat.travel(d, v0, FLAT)
    assert speed == pytest.approx(ve, abs=1e-7)


@settings(max_examples=200, deadline=None)
@given(v=speeds, a=st.floats(-5.0, -0.1), share=fraction)
def test_segment_time_inverts_the_distance_along(v: float, a: float, share: float) -> None:
    tau = share * v / -a  # up to the stop
    x = core_flat.along(v, a, tau)
    assert core_flat.segment_time(x, v, a) == pytest.approx(tau, rel=1e-7, abs=1e-7)


@settings(max_examples=200, deadline=None)
@given(v0=speeds, d1=dists, d2=dists)
def test_chip_travel_time_rises_with_distance(v0: float, d1: float, d2: float) -> None:
    lo, hi = min(d1, d2), max(d1, d2)
    t_lo, _ = core_chip.travel(lo, v0, BALL.acc_roll, *TABLES)
    t_hi, _ = core_chip.travel(hi, v0, BALL.acc_roll, *TABLES)
    assert t_hi >= t_lo - 1e-12


@settings(max_examples=200, deadline=None)
@given(d1=dists, d2=dists, v0=st.floats(-3.0, 3.0))
def test_accelerating_time_rises_with_distance(d1: float, d2: float, v0: float) -> None:
    lo, hi = min(d1, d2), max(d1, d2)
    assert core_robots.accelerating_time(hi, v0, 3.0, 2.5) >= core_robots.accelerating_time(
        lo, v0, 3.0, 2.5
    )


@settings(max_examples=200, deadline=None)
@given(v=st.floats(0.0, 4.0), t1=st.floats(0.0, 3.0), t2=st.floats(0.0, 3.0))
def test_stopping_reach_forward_grows_with_time_and_is_continuous_at_the_brake(
    v: float, t1: float, t2: float
) -> None:
    vl, a, brk = 3.0, 3.0, 6.0
    lo, hi = min(t1, t2), max(t1, t2)
    f_lo, b_lo = core_robots.stopping_reach(v, lo, vl, a, brk)
    f_hi, _ = core_robots.stopping_reach(v, hi, vl, a, brk)
    assert f_hi >= f_lo - 1e-12 and f_lo >= b_lo - 1e-12
    t_brake = v / brk
    left = core_robots.stopping_reach(v, t_brake * (1 - 1e-9), vl, a, brk)
    right = core_robots.stopping_reach(v, t_brake * (1 + 1e-9) + 1e-15, vl, a, brk)
    assert left[0] == pytest.approx(right[0], abs=1e-6)
    assert left[1] == pytest.approx(right[1], abs=1e-6)


@settings(max_examples=300, deadline=None)
@given(
    s0=st.floats(-6.0, 6.0),
    s1=st.floats(-6.0, 6.0),
    v0=st.floats(-4.0, 4.0),
    vm=st.floats(0.3, 4.0),
    a=st.floats(0.3, 6.0),
)
def test_bang_bang_1d_total_time_and_parts_agree_and_arrive(
    s0: float, s1: float, v0: float, vm: float, a: float
) -> None:
    out = np.empty((4, 3))
    s_end, n_parts = core_bb.parts_1d(s0, s1, v0, vm, a, out)
    assert s_end == s1 and n_parts in (2, 3)
    t = core_bb.axis_time(s0, s1, v0, 0.5 * v0 * abs(v0), 0.5 * v0 * v0, s1 - s0, vm, a)
    assert t == out[0, 2]
    # the last part ends at rest on the target
    q = n_parts - 1
    dt = out[0, 2] - out[0, q - 1]
    assert out[2, q] + out[1, q] * dt == pytest.approx(0.0, abs=1e-6)
    assert out[3, q] + (out[2, q] + 0.5 * out[1, q] * dt) * dt == pytest.approx(s1, abs=1e-6)


@settings(max_examples=200, deadline=None)
@given(d1=st.floats(0.0, 5.0), d2=st.floats(0.0, 5.0), a=st.floats(0.5, 6.0))
def test_frame_speed_is_the_discrete_braking_curve(d1: float, d2: float, a: float) -> None:
    dt = 1 / 60
    v = core_bb.frame_speed(d1, a, dt)
    assert v * v / (2 * a) + v * dt / 2 == pytest.approx(d1, abs=1e-9)
    lo, hi = min(d1, d2), max(d1, d2)
    assert core_bb.frame_speed(hi, a, dt) >= core_bb.frame_speed(lo, a, dt)


def _row(s0: float, s1: float, v0: float, vm: float, a: float) -> np.ndarray:
    """A PATH_AXIS row of core.bang_bang.parts_1d (the layout axis_position reads)."""
    out = np.empty((4, 3))
    s_end, _ = core_bb.parts_1d(s0, s1, v0, vm, a, out)
    return np.concatenate([out.reshape(-1), [s_end]])


@settings(max_examples=200, deadline=None)
@given(
    v0=st.floats(0.0, 4.0),
    vm=st.floats(0.5, 4.0),
    a=st.floats(0.5, 6.0),
    ts=st.lists(st.floats(0.0, 15.0), min_size=1, max_size=8),
)
def test_accelerating_robot_reach_is_the_1d_bang_bang(
    v0: float, vm: float, a: float, ts: list[float]
) -> None:
    # core.robots.towards / reach_towards (the interception rater's and AcceleratingRobot's
    # fast robot) is the general 1-D solution towards ±20 m, also past the arrival
    for sign in (1.0, -1.0):
        t1, h1, t12, h3, t3, v = core_robots.towards(v0, vm, sign * 20.0, a)
        row = _row(0.0, sign * 20.0, v0, vm, a)
        for t in ts:
            reach = core_robots.reach_towards(t, v0, t1, h1, sign * v, t12, h3, t3)
            assert reach == pytest.approx(core_bb.axis_position(row, 0, t), abs=1e-9)


@settings(max_examples=200, deadline=None)
@given(
    s0=st.floats(-5.0, 5.0),
    s1=st.floats(-5.0, 5.0),
    v0=st.floats(-4.0, 4.0),
    vm=st.floats(0.5, 4.0),
    a=st.floats(0.5, 6.0),
)
def test_bang_bang_axis_state_is_continuous_and_consistent(
    s0: float, s1: float, v0: float, vm: float, a: float
) -> None:
    # position and velocity continuous at every part switch, velocity the derivative of the
    # position, acceleration that of the velocity, at rest on the target at the end
    row = _row(s0, s1, v0, vm, a)
    for k in range(3):
        te = float(row[k])
        if k < 2 and te >= float(row[k + 1]):  # a zero-length part: no switch there
            continue
        for f in (core_bb.axis_position, core_bb.axis_velocity):
            assert abs(f(row, 0, te + 1e-9) - f(row, 0, max(te - 1e-9, 0.0))) < 1e-6
    h = 1e-6
    for t in np.linspace(0.0, float(row[2]), 7)[1:-1]:
        if np.min(np.abs(row[:3] - t)) < 1e-4:
            continue
        dp = core_bb.axis_position(row, 0, t + h) - core_bb.axis_position(row, 0, t - h)
        dv = core_bb.axis_velocity(row, 0, t + h) - core_bb.axis_velocity(row, 0, t - h)
        assert dp / (2 * h) == pytest.approx(core_bb.axis_velocity(row, 0, t), abs=1e-5)
        assert dv / (2 * h) == pytest.approx(core_bb.axis_acceleration(row, 0, t), abs=1e-4)
    end = float(row[2]) + 1.0
    assert core_bb.axis_position(row, 0, end) == s1 + 0.0
    assert core_bb.axis_velocity(row, 0, end) == 0.0
    assert core_bb.axis_acceleration(row, 0, end) == 0.0
