"""The compiled kick-speed kernel against the numpy closed forms of :mod:`heuristics.passes`."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics import _passes_kernels as pk
from heuristics.ball import BallParams
from heuristics.passes import (
    PassCreationConfig,
    _chip_kick,
    _chip_tables_of,
    _kick_speeds_compiled,
    chip_travel,
    flat_travel,
    straight_kick_speed,
)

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
