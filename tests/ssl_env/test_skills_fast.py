"""The compiled skills kernels against the ball trajectory classes and the moving-robot model,
and the quick rejects of the penalty-area routing against the plain Liang–Barsky test."""

from __future__ import annotations

import math

import numpy as np

from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.geometry import Field
from ssl_env import _skills_kernels as kernels
from ssl_env import skills

FIELDS = (Field.div_a(), Field.div_b())


def test_flat_path_matches_the_flat_trajectory() -> None:
    """The sampled flat path equals ``FlatBallTrajectory(...).pos_at`` (sliding, rolling, at
    rest; with and without spin) to rounding, and so does its time at rest."""
    gen = np.random.default_rng(4)
    params = BallParams()
    times = np.concatenate([[0.0], np.linspace(0.0, 8.0, 201), gen.uniform(0.0, 8.0, 30)])
    for i in range(300):
        pos, vel = gen.uniform(-4.0, 4.0, 2), gen.normal(size=2) * gen.choice([0.0, 1.0, 5.0])
        spin = vel / params.radius * gen.uniform(0.0, 1.0) if i % 2 else np.zeros(2)
        traj = FlatBallTrajectory(pos, vel, spin, params)
        coeffs, t_rest = skills._flat_coeffs(
            (float(pos[0]), float(pos[1])),
            (float(vel[0]), float(vel[1])),
            (float(spin[0] * params.radius), float(spin[1] * params.radius)),
            params,
        )
        assert t_rest == np.float64(traj.time_at_rest) or math.isclose(
            t_rest, float(traj.time_at_rest), rel_tol=1e-12, abs_tol=1e-12
        )
        got = kernels.flat_path(times, coeffs)
        np.testing.assert_allclose(got, traj.pos_at(times), rtol=0, atol=1e-9)


def test_first_reachable_is_the_first_sample_a_robot_from_rest_reaches() -> None:
    """first_reachable for robots at rest: the first low-enough sample whose distance ``d`` the
    robot covers in the sample time minus its reaction time, accelerating with ``a`` up to
    ``v`` (``sqrt(2d/a)`` below ``v²/2a``, else ``v/a + (d - v²/2a)/v``), else the last one."""
    gen = np.random.default_rng(6)
    times = np.linspace(0.0, 3.0, 61)
    v_max, acc = 3.0, 2.5
    for _ in range(200):
        start, heading = gen.uniform(-3.0, 3.0, 2), gen.normal(size=2)
        path = start + np.outer(times, heading)
        low = gen.random(times.size) < 0.9
        rp = gen.uniform(-4.0, 4.0, (3, 2))
        reaction = float(gen.choice([0.0, 0.2]))
        limits = np.array([v_max, acc, reaction, 100.0, 100.0])
        points, when = kernels.first_reachable(path, times, low, rp, np.zeros((3, 2)), limits)
        for k in range(3):
            dist = np.hypot(*(path - rp[k]).T)
            d_acc = v_max**2 / (2 * acc)
            need = np.where(
                dist <= d_acc, np.sqrt(2 * dist / acc), v_max / acc + (dist - d_acc) / v_max
            )
            ok = np.flatnonzero((need + reaction <= times + 1e-9) & low)
            expected = int(ok[0]) if ok.size else times.size - 1
            assert when[k] == times[expected]
            np.testing.assert_array_equal(points[k], path[expected])


def _liang_barsky(
    p: tuple[float, float], q: tuple[float, float], box: tuple[float, float, float, float]
) -> bool:
    t0, t1 = 0.0, 1.0
    dx, dy = q[0] - p[0], q[1] - p[1]
    for step, low, high, start in ((dx, box[0], box[1], p[0]), (dy, box[2], box[3], p[1])):
        if abs(step) < 1e-12:
            if not low <= start <= high:
                return False
            continue
        a, b = (low - start) / step, (high - start) / step
        t0, t1 = max(t0, min(a, b)), min(t1, max(a, b))
        if t0 > t1:
            return False
    return True


def test_segment_quick_rejects_agree_with_liang_barsky() -> None:
    gen = np.random.default_rng(7)
    box = (4.0, 7.0, -1.5, 1.5)
    for _ in range(20000):
        p = tuple(gen.uniform(-8.0, 8.0, 2) if gen.random() < 0.5 else gen.normal(4.0, 0.3, 2))
        q = tuple(gen.uniform(-8.0, 8.0, 2) if gen.random() < 0.5 else gen.normal(4.0, 0.3, 2))
        got = skills._segment_hits_box(p, q, box)  # type: ignore[arg-type]
        assert got == _liang_barsky(p, q, box)  # type: ignore[arg-type]


def test_routes_go_straight_or_to_a_front_corner() -> None:
    gen = np.random.default_rng(8)
    for field in FIELDS:
        front = field.half_length - field.penalty_area_depth
        for _ in range(3000):
            a, b = gen.normal(0.0, 1.0, (2, 2)) * (1.5, 1.5) + (
                front * gen.choice([-1.0, 1.0], 2),
                gen.choice([-1.0, 0.0, 1.0], 2) * field.penalty_area_width / 2,
            )
            p, q = (float(a[0]), float(b[0])), (float(a[1]), float(b[1]))
            for keeper in (False, True):
                got = skills.route_around_penalty_areas(field, p, q, keeper, 0.05)
                if got != q:
                    assert abs(abs(got[0]) - (front - 0.05 - 0.0)) < 0.5
                    assert abs(got[0]) < field.half_length


def test_chip_path_matches_the_chip_trajectory() -> None:
    """The compiled chip path equals ``ChipBallTrajectory.from_state(...).pos_at`` to rounding
    (hops, falling balls, balls too low to hop, spin), and so does its time at rest."""
    gen = np.random.default_rng(11)
    params = BallParams()
    times = np.concatenate([[-0.1], np.linspace(0.0, 6.0, 301), gen.uniform(0.0, 6.0, 50)])
    for i in range(400):
        pos, vel = gen.uniform(-4.0, 4.0, 2), gen.normal(size=2) * gen.choice([0.0, 1.0, 4.0])
        z = float(gen.choice([0.0, 0.001, gen.uniform(0.0, 1.0)]))
        vz = float(gen.choice([0.0, 0.1, gen.uniform(-3.0, 5.0)]))
        if z == 0.0 and vz < 0:
            vz = -vz
        spin = gen.normal(size=2) * 20.0 if i % 2 else None
        traj = ChipBallTrajectory.from_state(
            np.array([pos[0], pos[1], z]), np.array([vel[0], vel[1], vz]), params, spin=spin
        )
        hops, roll, t_rest = skills._chip_tables(
            (float(pos[0]), float(pos[1])),
            (float(vel[0]), float(vel[1])),
            z,
            vz,
            spin is not None,
            params,
        )
        assert t_rest == float(traj.time_at_rest)
        assert len(hops) == traj.n_hops
        got = kernels.chip_path(times, hops, roll)
        np.testing.assert_allclose(got, traj.pos_at(times), rtol=0, atol=1e-12)
