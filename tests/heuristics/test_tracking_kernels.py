"""The tracker's compiled position score equals the numpy ball models bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics._tracking_kernels import position_ratio_kernel
from heuristics.ball import BallParams
from heuristics.passes import KickType, Pass, ReceiveMode
from heuristics.tracking import KickEvent, TrackingConfig, _PositionFit
from tests.heuristics._tracking_reference import predicted_xy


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


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("n_plans", [1, 3, 10])
def test_position_ratios_equal_numpy_models(seed: int, n_plans: int) -> None:
    rng = np.random.default_rng(seed)
    params = BallParams() if seed % 2 else BallParams.code_defaults()
    plans = random_plans(rng, n_plans)
    kick = KickEvent(time=float(rng.uniform(0, 100)), kicker=0, pos=(0.3, -0.2), vel=(3.0, 0.0))
    # ages: the kick itself, frame steps, touchdown and rest regions, and a few before the kick
    ages = np.concatenate([[0.0, -0.01], np.sort(rng.uniform(0.0, 12.0, 300))])
    obs_xy = rng.uniform(-5.0, 5.0, (ages.size, 2))
    samples = [(kick.time + a, float(x), float(y)) for a, (x, y) in zip(ages, obs_xy, strict=True)]
    config = TrackingConfig()
    fit = _PositionFit(plans, kick, params)
    # one sample at a time (the frame update), then a block, as the tracker may do
    for j in range(1, 41):
        fit.extend(samples[:j], config)
    fit.extend(samples, config)
    assert fit.n_samples == len(samples)
    obs = np.array(samples)
    age = obs[:, 0] - kick.time
    pred = predicted_xy(plans, age, params)
    err = np.linalg.norm(pred - obs[None, :, 1:], axis=-1)
    dist = np.linalg.norm(obs[:, 1:] - np.array(kick.pos), axis=1)
    tol = config.position_tolerance + config.position_tolerance_per_metre * dist
    ref = err / tol
    np.testing.assert_array_equal(fit.ratio[:, : fit.n_samples], ref)
    np.testing.assert_array_equal(fit.mean_ratio(), np.mean(ref, axis=1))


def test_kernel_has_one_signature() -> None:
    rng = np.random.default_rng(1)
    for n in (1, 4):
        fit = _PositionFit(
            random_plans(rng, n), KickEvent(0.0, 0, (0.0, 0.0), (1.0, 0.0)), BallParams()
        )
        fit.extend([(0.0, 0.0, 0.0), (0.1, 0.2, 0.0)], TrackingConfig())
    assert len(position_ratio_kernel.signatures) == 1  # type: ignore[attr-defined]
