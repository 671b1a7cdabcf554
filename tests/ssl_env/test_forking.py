"""Forking an episode (ssl_env.forking): reseeded copies diverge, equally reseeded ones do not."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import pytest

import ssl_env
from ssl_env.forking import generators, reseed


def _heuristic(env: ssl_env.SslParallelEnv, infos: dict[str, dict[str, Any]]) -> dict[str, int]:
    return {a: infos[a]["heuristic_action"] for a in env.agents}


def _play(env: ssl_env.SslParallelEnv, infos: dict[str, dict[str, Any]], steps: int) -> list[bytes]:
    """Up to ``steps`` heuristic steps; the global state bytes after each."""
    states = []
    for _ in range(steps):
        if not env.agents:
            break
        _, _, _, _, infos = env.step(_heuristic(env, infos))
        if env.agents:
            states.append(env.state().tobytes())
        sim, _ = env._require()
        states.append(sim._read().tobytes())
    return states


def _started(scenario: str, seed: int) -> tuple[ssl_env.SslParallelEnv, dict[str, Any]]:
    env = ssl_env.parallel_env(scenario)
    _, infos = env.reset(seed=seed)
    return env, infos


@pytest.mark.parametrize("scenario", ["pass_3v2", "keepaway_3v2"])
def test_the_env_generator_is_the_only_one(scenario: str) -> None:
    # reseed() replaces the env's generator only; any other generator in the episode state
    # would keep the copies' noise shared, so there must be none.
    env, infos = _started(scenario, 4)
    _play(env, infos, 2)
    found = generators(env)
    assert len(found) == 1 and found[0] is env._rng


def test_same_reseed_stays_identical_other_reseed_diverges() -> None:
    env, infos = _started("pass_3v2", 7)
    a, b, c = (copy.deepcopy(env) for _ in range(3))
    reseed(a, np.random.default_rng(1))
    reseed(b, np.random.default_rng(1))
    reseed(c, np.random.default_rng(2))
    sa, sb, sc = (_play(x, infos, 8) for x in (a, b, c))
    assert sa == sb
    assert sa != sc
    # and a reseeded copy leaves the plain continuation of the original
    so = _play(copy.deepcopy(env), infos, 8)
    assert so != sa


def test_reseed_does_not_touch_the_original() -> None:
    env, _ = _started("pass_3v2", 7)
    before = env._rng.bit_generator.state
    fork = copy.deepcopy(env)
    reseed(fork, np.random.default_rng(3))
    assert env._rng.bit_generator.state == before
    assert fork._rng.bit_generator.state != before


def test_reseed_rejects_bad_arguments() -> None:
    env, _ = _started("pass_3v2", 0)
    with pytest.raises(ValueError, match=r"rng must be a numpy\.random\.Generator"):
        reseed(env, 3)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="env must be an SslParallelEnv"):
        reseed(object(), np.random.default_rng(0))
