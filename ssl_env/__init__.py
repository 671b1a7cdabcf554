"""SSL pass selection environment: PettingZoo parallel / AEC envs and Gymnasium ids.

``import ssl_env`` registers ``ssl_env/PassSelect-v0`` (one agent: whichever of our robots has
the ball; teammates heuristic; Dict observation with action mask) and
``ssl_env/PassSelectFlat-v0`` (the same with one flat Box observation, for stable-baselines3).
Pass ``scenario=...`` and overrides to ``gymnasium.make``. Importing does not import pygame or
torch (rendering imports pygame on first use).

Note: ``ssl_env.env`` is the AEC factory function (contract), not the ``ssl_env/env.py`` module;
the module is ``sys.modules["ssl_env.env"]``.
"""

from __future__ import annotations

import gymnasium

from ssl_env.env import SslParallelEnv, env, parallel_env
from ssl_env.scenarios import SCENARIOS, RewardWeights, ScenarioConfig, make_config

__version__ = "0.1.0"

GYM_IDS = ("ssl_env/PassSelect-v0", "ssl_env/PassSelectFlat-v0")


def _register() -> None:
    registry = gymnasium.envs.registration.registry
    if GYM_IDS[0] not in registry:
        gymnasium.register(id=GYM_IDS[0], entry_point="ssl_env.wrappers:PassSelectEnv")
    if GYM_IDS[1] not in registry:
        gymnasium.register(id=GYM_IDS[1], entry_point="ssl_env.wrappers:PassSelectFlatEnv")


_register()

__all__ = [
    "GYM_IDS",
    "SCENARIOS",
    "RewardWeights",
    "ScenarioConfig",
    "SslParallelEnv",
    "env",
    "make_config",
    "parallel_env",
]
