"""SSL pass selection environment: PettingZoo parallel / AEC envs and Gymnasium ids.

``import ssl_env`` registers ``ssl_env/PassSelect-v3`` (one agent: whichever of our robots has
the ball; teammates heuristic; Dict observation with action mask) and
``ssl_env/PassSelectFlat-v3`` (the same with one flat Box observation, for stable-baselines3).
The version is :data:`ssl_env.version.ENV_VERSION`; the ids derive from it.
Pass ``scenario=...`` and overrides to ``gymnasium.make`` (``infos="numeric"`` for clients that
stack infos into arrays, :mod:`ssl_env.infos`); an unknown keyword raises
:class:`UnknownOverrideError`, both a ``ValueError`` and a ``TypeError``. Importing does not
import pygame or torch (rendering imports pygame on first use).

Note: ``ssl_env.env`` is the AEC factory function (contract), not the ``ssl_env/env.py`` module;
the module is ``sys.modules["ssl_env.env"]``.
"""

from __future__ import annotations

import gymnasium

from ssl_env.aec import DoneAgentActionError, SslAecEnv
from ssl_env.env import SslParallelEnv, env, parallel_env
from ssl_env.infos import INFO_MODES
from ssl_env.scenarios import (
    SCENARIOS,
    RewardWeights,
    ScenarioConfig,
    UnknownOverrideError,
    make_config,
)
from ssl_env.version import ENV_NAME, ENV_VERSION, GYM_FLAT_ID, GYM_ID

__version__ = "0.1.0"

GYM_IDS = (GYM_ID, GYM_FLAT_ID)


def _register() -> None:
    registry = gymnasium.envs.registration.registry
    if GYM_IDS[0] not in registry:
        gymnasium.register(id=GYM_IDS[0], entry_point="ssl_env.wrappers:PassSelectEnv")
    if GYM_IDS[1] not in registry:
        gymnasium.register(id=GYM_IDS[1], entry_point="ssl_env.wrappers:PassSelectFlatEnv")


_register()

__all__ = [
    "ENV_NAME",
    "ENV_VERSION",
    "GYM_FLAT_ID",
    "GYM_ID",
    "GYM_IDS",
    "INFO_MODES",
    "SCENARIOS",
    "DoneAgentActionError",
    "RewardWeights",
    "ScenarioConfig",
    "SslAecEnv",
    "SslParallelEnv",
    "UnknownOverrideError",
    "env",
    "make_config",
    "parallel_env",
]
