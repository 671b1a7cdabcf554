"""The compiled kick-speed kernel against the numpy closed forms of :mod:`heuristics.passes`."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from heuristics import _passes_kernels as pk
from heuristics.ball import BallParams
from heuristics.bang_bang import _rotation_time_trusted
from heuristics.geometry import Field
from heuristics.passes import (
    KickOrigin,
    PassCreationConfig,
    _chip_kick,
    _chip_tables_of,
    _create_passes_trusted,
    _kick_speeds_compiled,
    chip_travel,
    create_passes_to_targets,
    flat_travel,
    redirect_angle,
    straight_kick_speed,
)
from heuristics.scenes import random_world

BALLS = [BallParams(), BallParams(acc_slide=-3.6, acc_roll=-0.4, inertia_distribution=0.61)]


def _distances(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.uniform(0.0, 14.0, n)
    d[:4] = [0.0, 1e-9, 0.3, 40.0]  # degenerate, tiny, short, out of reach
    return d


@pytest.mark.parametrize("ball", BALLS)
def test_flat_and_chip_travel_of_one_pass_match_numpy(ball: BallParams) -> None:
    rng = np.random.default_rng(2)
    d = _distances(rng, 300)
    v = rng.uniform(0.0, 7.0, 300)
    v[4:6] = [0.0, 1e-13]
    flat = np.array([ball.acc_slide, ball.acc_roll, ball.inertia_distribution])
    tables = _chip_tables_of(ball, float(np.pi / 4))
    t_f, s_f = flat_travel(d, v, ball)
    t_c, s_c = chip_travel(d, v, ball)
    for i in range(d.size):
        assert pk.flat_travel_1(d[i], v[i], flat) == pytest.approx((t_f[i], s_f[i]), abs=1e-12)
        got = pk.chip_travel_1(d[i], v[i], ball.acc_roll, *tables)
        assert got == pytest.approx((t_c[i], s_c[i]), abs=1e-12)


@pytest.mark.parametrize("ball", BALLS)
@pytest.mark.parametrize("angle", [np.pi / 4, 0.3])
def test_kick_speeds_kernel_matches_numpy_closed_forms(ball: BallParams, angle: float) -> None:
    rng = np.random.default_rng(5)
    cfg = PassCreationConfig(chip_angle=float(angle))
    n = 400
    d = _distances(rng, n)
    chip = rng.random(n) < 0.5
    min_dur = np.where(rng.random(n) < 0.2, 0.0, rng.uniform(0.0, 4.0, n))
    cap_s, cap_c = 6.2, 5.0
    speed, duration, recv = np.zeros(n), np.zeros(n), np.zeros(n)
    _kick_speeds_compiled(d, chip, min_dur, cap_s, cap_c, cfg, ball, speed, duration, recv)
    st, ch = np.flatnonzero(~chip), np.flatnonzero(chip)
    v_s = straight_kick_speed(d[st], min_dur[st], cap_s, cfg, ball)
    t_s, r_s = flat_travel(d[st], v_s, ball)
    v_c, t_c, r_c = _chip_kick(d[ch], min_dur[ch], cap_c, cfg, ball)
    for rows, ref in ((st, (v_s, t_s, r_s)), (ch, (v_c, t_c, r_c))):
        for got, want in zip((speed[rows], duration[rows], recv[rows]), ref, strict=True):
            np.testing.assert_array_equal(np.isinf(got), np.isinf(want))
            fin = np.isfinite(want)
            np.testing.assert_allclose(got[fin], want[fin], rtol=0, atol=1e-9)
    # the searches ran (some speeds were lowered below the first guess) and some were capped
    assert np.any(speed[ch] == cap_c) and np.any(speed[st] < cap_s)


def test_kick_speeds_kernel_without_passes_or_without_chips() -> None:
    ball, cfg = BallParams(), PassCreationConfig()
    for chip in (np.zeros(0, bool), np.zeros(5, bool), np.ones(5, bool)):
        n = chip.size
        d = np.linspace(0.5, 6.0, n)
        out = np.zeros(n), np.zeros(n), np.zeros(n)
        _kick_speeds_compiled(d, chip, np.full(n, 1.0), 6.2, 5.0, cfg, ball, *out)
        if n and not chip.any():
            v = straight_kick_speed(d, np.full(n, 1.0), 6.2, cfg, ball)
            np.testing.assert_allclose(out[0], v, rtol=0, atol=1e-12)
        if n and chip.all():
            v_c, _, _ = _chip_kick(d, np.full(n, 1.0), 5.0, cfg, ball)
            np.testing.assert_allclose(out[0], v_c, rtol=0, atol=1e-12)


def test_generation_circles_speeds_equal_the_numpy_closed_forms() -> None:
    # generation_circles times straight passes without a minimum duration through the kernel
    ball, cfg = BallParams(), PassCreationConfig()
    d = np.concatenate([[0.0, 1e-7], np.linspace(0.01, 15.0, 200)])
    n = d.size
    v, t, s = np.empty(n), np.empty(n), np.empty(n)
    _kick_speeds_compiled(d, np.zeros(n, bool), np.zeros(n), 6.2, 6.2, cfg, ball, v, t, s)
    v_ref = straight_kick_speed(d, np.zeros(n), 6.2, cfg, ball)
    t_ref, s_ref = flat_travel(d, v_ref, ball)
    np.testing.assert_array_equal(v, v_ref)
    np.testing.assert_array_equal(t, t_ref)
    np.testing.assert_array_equal(s, s_ref)


@pytest.mark.parametrize("ball", BALLS)
def test_passes_to_targets_kernel_equals_the_array_path(ball: BallParams) -> None:
    rng = np.random.default_rng(9)
    cfg = PassCreationConfig()
    for trial in range(20):
        w = random_world(rng, Field.div_a(), 6, 6, max_ball_speed=2.0 * (trial % 2))
        o = KickOrigin(pos=tuple(w.ball_pos), shooter=1, impact_time=0.3 * (trial % 3))
        k = 40
        targets = rng.uniform([-6.0, -4.5], [6.0, 4.5], (k, 2))
        targets[0] = w.ball_pos  # degenerate
        targets[1] = w.ball_pos + 1e-8
        receivers = rng.integers(2, 6, k)
        times = rng.uniform(0.0, 3.0, k)
        got, got_reasons = create_passes_to_targets(
            w, o, targets, receivers, cfg, ball=ball, receiver_times=times
        )
        # the array path on the same interleaved requests
        slow_cfg = dataclasses.replace(cfg)  # same values, a different object
        src = np.repeat(o.pos_array[None, :], 2 * k, axis=0)
        min_dur = np.maximum(
            times - o.impact_time + cfg.receiver_preparation_time, cfg.min_pass_duration
        )
        direction = np.arctan2(targets[:, 1] - o.pos[1], targets[:, 0] - o.pos[0])
        lim = w.our_limits
        assert w.our_angular_vel is not None and w.our_orientation is not None
        prep = _rotation_time_trusted(
            w.our_angular_vel[1], w.our_orientation[1], direction, lim.vel_max_w, lim.acc_max_w
        )
        redirect = redirect_angle(w.ball_pos, o.pos_array, targets) < cfg.max_redirect_angle
        want, want_reasons = _create_passes_trusted(
            w, src, np.repeat(targets, 2, axis=0), np.full(2 * k, 1, dtype=np.int64),
            np.repeat(receivers, 2), np.tile(np.array([False, True]), k),
            np.repeat(min_dur, 2), np.repeat(prep, 2), np.full(2 * k, float(o.impact_time)),
            np.repeat(redirect, 2), slow_cfg, ball,
        )  # fmt: skip
        np.testing.assert_array_equal(got_reasons, want_reasons)
        assert len(got) == len(want) > 0
        for f in dataclasses.fields(got):
            a, b = getattr(got, f.name), getattr(want, f.name)
            assert a.dtype == b.dtype and a.shape == b.shape, f.name
            np.testing.assert_array_equal(a, b, err_msg=f.name)
        assert got_reasons[0] == got_reasons[1] == 3  # degenerate, both kicks
