"""The compiled kick maths (core flat/chip models, kick-speed searches) against the trajectory
classes and the pass requirements of spec §6.2/§6.3, and the pass creator's compiled path
against its array path."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.bang_bang import _rotation_time_trusted
from heuristics.geometry import Field
from heuristics.kick_speeds import (
    _chip_kick,
    _kick_speeds_compiled,
    chip_travel,
    flat_speed_for_distance,
    flat_travel,
    straight_kick_speed,
)
from heuristics.passes import (
    KickOrigin,
    PassCreationConfig,
    _create_passes_trusted,
    create_passes_to_targets,
    redirect_angle,
)
from heuristics.scenes import random_world

BALLS = [BallParams(), BallParams(acc_slide=-3.6, acc_roll=-0.4, inertia_distribution=0.61)]


def _distances(rng: np.random.Generator, n: int) -> np.ndarray:
    d = rng.uniform(0.0, 14.0, n)
    d[:4] = [0.0, 1e-9, 0.3, 40.0]  # degenerate, tiny, short, out of reach
    return d


@pytest.mark.parametrize("ball", BALLS)
def test_kick_travel_agrees_with_the_trajectory_classes(ball: BallParams) -> None:
    """The core's flat and chip travel (through flat_travel / chip_travel) against the
    trajectory classes' inverses (time by distance, speed by distance) on the same kicks."""
    rng = np.random.default_rng(2)
    d = _distances(rng, 300)
    v = rng.uniform(0.05, 7.0, 300)
    t_f, s_f = flat_travel(d, v, ball)
    vel = np.stack([v, np.zeros_like(v)], axis=-1)
    traj = FlatBallTrajectory.from_kick(np.zeros((300, 2)), vel, ball)
    np.testing.assert_allclose(t_f, traj.time_by_dist(d), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(s_f, traj.abs_vel_by_dist(d), rtol=1e-9, atol=1e-9)
    angle = float(np.pi / 4)
    t_c, s_c = chip_travel(d, v, ball, angle)
    vel3 = np.stack([v * np.cos(angle), np.zeros_like(v), v * np.sin(angle)], axis=-1)
    chip = ChipBallTrajectory.from_kick(np.zeros((300, 2)), vel3, ball)
    np.testing.assert_allclose(t_c, chip.time_by_dist(d), rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(s_c, chip.abs_vel_by_dist(d), rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("ball", BALLS)
@pytest.mark.parametrize("angle", [np.pi / 4, 0.3])
def test_kick_speeds_meet_the_pass_requirements(ball: BallParams, angle: float) -> None:
    """Every kick speed is within its cap; with a usable result the ball needs at least the
    minimum duration (straight: 1e-9 s rounding), arrives no faster than the receiving speed
    when the cap did not bite, and the returned time and speed are the model's."""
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
    assert np.all(speed[st] <= cap_s) and np.all(speed[ch] <= cap_c)
    t_s, r_s = flat_travel(d[st], speed[st], ball)
    t_c, r_c = chip_travel(d[ch], speed[ch], ball, float(angle))
    np.testing.assert_array_equal(duration[st], t_s)
    np.testing.assert_array_equal(recv[st], r_s)
    np.testing.assert_array_equal(duration[ch], t_c)
    np.testing.assert_array_equal(recv[ch], r_c)
    usable = np.isfinite(duration) & (recv >= cfg.min_receiving_speed)
    first = np.zeros(n)
    first[st] = flat_speed_for_distance(d[st], np.full(st.size, 3.2), ball)
    lowered = usable & (speed < np.where(chip, cap_c, cap_s)) & (speed < first) & ~chip
    assert lowered.any()
    assert np.all(duration[lowered] >= min_dur[lowered] - 1e-9)
    slow_enough = usable & chip & (speed < cap_c)
    assert np.all(recv[slow_enough] <= cfg.receiving_speed_chip + 1e-6)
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
            np.testing.assert_array_equal(out[0], v)
        if n and chip.all():
            v_c, _, _ = _chip_kick(d, np.full(n, 1.0), 5.0, cfg, ball)
            np.testing.assert_array_equal(out[0], v_c)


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
