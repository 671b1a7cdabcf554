"""Observation noise and latency overrides (issue 4): ``obs_noise_position``,
``obs_noise_velocity``, ``obs_noise_angle``, ``obs_latency``."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import ssl_env
from ssl_env.scenarios import make_config

FRAME = 1.0 / 60.0


def _positions(env: Any, obs: dict[str, Any]) -> np.ndarray:
    """Our robots' (x, y) [m] from each agent's own ``self`` block (n, 2)."""
    sl = env.layout.offsets["self"]
    scale = env.layout.position_scale
    rows = [obs[a]["observation"][sl][:2] for a in env.possible_agents]
    return np.asarray(rows, dtype=np.float64) * scale


def _play(env: Any, seed: int, steps: int) -> list[tuple[bytes, float]]:
    """Observation bytes and rewards of ``steps`` heuristic steps (stops at the episode end)."""
    obs, infos = env.reset(seed=seed)
    trace = []
    for _ in range(steps):
        trace.append((b"".join(obs[a]["observation"].tobytes() for a in sorted(obs)), 0.0))
        obs, rewards, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
        trace.append((b"", float(sum(rewards.values()))))
        if not env.agents:
            break
    return trace


def test_zero_noise_is_todays_behaviour_bit_for_bit() -> None:
    explicit = ssl_env.parallel_env(
        "pass_3v2",
        decision="fixed",
        obs_noise_position=0.0,
        obs_noise_velocity=0.0,
        obs_noise_angle=0.0,
        obs_latency=0.0,
    )
    default = ssl_env.parallel_env("pass_3v2", decision="fixed")
    assert _play(explicit, 3, 40) == _play(default, 3, 40)
    # and without noise the observed world is the simulator's true state, exactly
    obs, infos = default.reset(seed=4)
    for _ in range(10):
        obs, _, _, _, infos = default.step(
            {a: infos[a]["heuristic_action"] for a in default.agents}
        )
        if not default.agents:
            break
        truth = default._sim.robot_pos("blue")
        assert np.array_equal(default._decision.world.our_pos, truth)
        np.testing.assert_allclose(_positions(default, obs), truth, atol=1e-6)


def test_noise_same_seed_same_episode_and_differs_from_noise_free() -> None:
    kw = dict(
        decision="fixed", obs_noise_position=0.02, obs_noise_velocity=0.1, obs_noise_angle=0.02
    )
    a = _play(ssl_env.parallel_env("pass_3v2", **kw), 5, 30)
    b = _play(ssl_env.parallel_env("pass_3v2", **kw), 5, 30)
    clean = _play(ssl_env.parallel_env("pass_3v2", decision="fixed"), 5, 30)
    assert a == b
    assert a != clean


def test_noise_has_the_configured_spread_and_reaches_the_pipeline() -> None:
    sigma = 0.03
    env = ssl_env.parallel_env("pass_3v2", decision="fixed", obs_noise_position=sigma)
    obs, infos = env.reset(seed=7)
    residuals = []
    for _ in range(40):
        obs, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
        if not env.agents:
            obs, infos = env.reset()
            continue
        truth = env._sim.robot_pos("blue")
        seen = env._decision.world.our_pos  # the pipeline's input
        # the agents observe exactly what the pipeline got (float32 rounding aside)
        np.testing.assert_allclose(_positions(env, obs), seen, atol=1e-5)
        residuals.append(seen - truth)
    err = np.concatenate(residuals).reshape(-1)
    assert err.size >= 200
    assert abs(float(np.mean(err))) < 0.3 * sigma
    assert 0.8 * sigma < float(np.std(err)) < 1.2 * sigma


@pytest.mark.parametrize("frames", [1, 3])
def test_latency_delays_the_observation_by_whole_frames(frames: int) -> None:
    # one frame per decision step, so step k's observation must show the state after step k - L
    env = ssl_env.parallel_env(
        "pass_3v2", decision="fixed", control_period=FRAME, obs_latency=frames * FRAME
    )
    assert env.config.obs_latency_frames == frames
    obs, infos = env.reset(seed=2)
    truth_pos = [env._sim.robot_pos("blue")]
    truth_ball = [env._sim.ball_pos]
    checked = 0
    for k in range(1, 25):
        obs, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
        if not env.agents:
            break
        truth_pos.append(env._sim.robot_pos("blue"))
        truth_ball.append(env._sim.ball_pos)
        if k < frames:
            continue
        world = env._decision.world
        assert np.array_equal(world.our_pos, truth_pos[k - frames])
        assert np.array_equal(world.ball_pos, truth_ball[k - frames])
        assert not np.array_equal(world.our_pos, truth_pos[k]) or np.array_equal(
            truth_pos[k], truth_pos[k - frames]
        )
        np.testing.assert_allclose(_positions(env, obs), truth_pos[k - frames], atol=1e-5)
        checked += 1
    assert checked >= 10


@pytest.mark.parametrize(
    ("key", "value"),
    [
        ("obs_noise_position", -0.01),
        ("obs_noise_position", float("nan")),
        ("obs_noise_position", 1.0),
        ("obs_noise_velocity", float("inf")),
        ("obs_noise_angle", 4.0),
        ("obs_noise_angle", True),
        ("obs_noise_position", "0.1"),
        ("obs_latency", -FRAME),
        ("obs_latency", 0.01),
        ("obs_latency", 2.0),
    ],
)
def test_bad_noise_and_latency_values_are_refused(key: str, value: Any) -> None:
    with pytest.raises(ValueError, match=key):
        ssl_env.parallel_env("pass_3v2", **{key: value})


def test_latency_in_frames_is_exposed() -> None:
    assert make_config("pass_3v2", obs_latency=0.05).obs_latency_frames == 3
    assert make_config("pass_3v2").obs_latency_frames == 0
