"""The tracker's compiled fit score against the trajectory classes' predictions, numpy's mean
and the angle score of spec §11."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics._tracking_kernels import pairwise_sum, position_fit_kernel
from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.geometry import normalize_angle, relative
from heuristics.passes import KickType, Pass, ReceiveMode
from heuristics.tracking import KickEvent, TrackingConfig, _abs_angle, _PositionFit


def random_plans(rng: np.random.Generator, n: int) -> list[Pass]:
    plans = []
    for _ in range(n):
        chip = bool(rng.random() < 0.5)
        src = rng.uniform(-4.0, 4.0, 2)
        speed = rng.uniform(0.5, 6.5)
        ang = rng.uniform(-np.pi, np.pi)
        vxy = speed * np.array([np.cos(ang), np.sin(ang)])
        vz = speed * rng.uniform(0.3, 1.0) if chip else 0.0
        plans.append(
            Pass(
                source=(float(src[0]), float(src[1])),
                target=(float(src[0] + vxy[0]), float(src[1] + vxy[1])),
                kick=KickType.CHIP if chip else KickType.STRAIGHT,
                duration=1.0,
                kick_speed=float(speed),
                receiving_speed=1.0,
                shooter=0,
                receiver=1,
                receive_mode=ReceiveMode.RECEIVE,
                preparation_time=0.0,
                kick_vel=(float(vxy[0]), float(vxy[1]), float(vz)),
            )
        )
    return plans


def _predicted_xy(plans: list[Pass], ages: np.ndarray, params: BallParams) -> np.ndarray:
    """(P, k, 2) ball positions of every plan at the sample ages, by the trajectory classes."""
    out = np.empty((len(plans), ages.size, 2))
    for i, p in enumerate(plans):
        src, vel = np.array(p.source), np.array(p.kick_vel)
        if vel[2] > 0:
            out[i] = ChipBallTrajectory.from_kick(src, vel, params).pos_at(ages)[:, :2]
        else:
            out[i] = FlatBallTrajectory.from_kick(src, vel[:2], params).pos_at(ages)
    return out


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("n_plans", [1, 3, 10])
def test_fit_scores_follow_the_trajectory_classes(seed: int, n_plans: int) -> None:
    rng = np.random.default_rng(seed)
    params = BallParams() if seed % 2 else BallParams.code_defaults()
    config = TrackingConfig(max_kick_angle_change=float(rng.uniform(0.3, 1.5)))
    plans = random_plans(rng, n_plans)
    kick = KickEvent(time=float(rng.uniform(0, 100)), kicker=0, pos=(0.3, -0.2), vel=(3.0, 0.0))
    # ages: the kick itself, touchdown and rest regions, and one before the kick
    ages = np.concatenate([[0.0, -0.01], np.sort(rng.uniform(0.0, 12.0, 300))])
    obs_xy = rng.uniform(-5.0, 5.0, (ages.size, 2))
    samples = [(kick.time + a, float(x), float(y)) for a, (x, y) in zip(ages, obs_xy, strict=True)]
    fit = _PositionFit(plans, kick, params)
    plan_dir = np.array([np.arctan2(p.kick_vel[1], p.kick_vel[0]) for p in plans])
    # one sample per frame (past the 8- and 128-sample blocks of the pairwise sum), then a block
    steps = [*range(1, 140), len(samples)]
    for j in steps:
        direction = float(rng.uniform(-4.0, 4.0))
        if j % 7 == 0:  # exactly a plan's direction: angle 0 and the +-0 ties of the minimum
            direction = float(plan_dir[0])
        got = fit.scores(samples[:j], direction, config)
        assert fit.n_samples == j
        obs = np.array(samples[:j])
        pred = _predicted_xy(plans, obs[:, 0] - kick.time, params)
        err = np.linalg.norm(pred - obs[None, :, 1:], axis=-1)
        dist = np.linalg.norm(obs[:, 1:] - np.array(kick.pos), axis=1)
        ratio = err / (config.position_tolerance + config.position_tolerance_per_metre * dist)
        np.testing.assert_allclose(fit.ratio[:, :j], ratio, rtol=1e-9, atol=1e-9)
        angle = np.abs(normalize_angle(plan_dir - direction))
        angle_fit = relative(angle, config.max_kick_angle_change, 0.0)
        ref = np.minimum(angle_fit, 1.0 - relative(np.mean(ratio, axis=1), 0.0, 1.0))
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-9)


@pytest.mark.parametrize("n", [*range(0, 40), 127, 128, 129, 255, 256, 257, 1000, 4099])
def test_pairwise_sum_is_numpys(n: int) -> None:
    rng = np.random.default_rng(n)
    row = np.zeros(n + 5)
    row[:n] = rng.standard_normal(n) * 10.0 ** rng.uniform(-3, 3, n)
    assert pairwise_sum(row, 0, n) == np.add.reduce(row[:n])
    if n > 3:
        assert pairwise_sum(row, 3, n - 3) == np.add.reduce(row[3:n])


def test_scalar_angle_equals_normalize_angle() -> None:
    rng = np.random.default_rng(3)
    values = np.concatenate(
        [rng.uniform(-20, 20, 2000), np.arange(-9, 10) * np.pi, [0.0, -0.0, 1e-12, np.pi]]
    )
    for v in values:
        assert _abs_angle(np.float64(v)) == abs(float(normalize_angle(v)))


def test_kernel_has_one_signature() -> None:
    rng = np.random.default_rng(1)
    for n in (1, 4):
        fit = _PositionFit(
            random_plans(rng, n), KickEvent(0.0, 0, (0.0, 0.0), (1.0, 0.0)), BallParams()
        )
        fit.scores([(0.0, 0.0, 0.0), (0.1, 0.2, 0.0)], 0.3, TrackingConfig())
    assert len(position_fit_kernel.signatures) == 1  # type: ignore[attr-defined]
