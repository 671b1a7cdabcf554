"""The RLlib pieces of :mod:`train.rllib`: the multi-agent env adapter and the masked RLModule.

This module imports ``ray`` at the top, so only :mod:`train.rllib` imports it (lazily) and the
rest of ``train`` works without Ray. Ray workers unpickle these classes by reference, so every
node needs this checkout importable (same path, or ``PYTHONPATH``), as the README describes.

* :class:`SslPassMultiAgentEnv` — ``ssl_env.parallel_env`` as an RLlib ``MultiAgentEnv``. Each
  agent observes ``Dict(observation=Box(d [+ n]), action_mask=Box(n) float32)``: the
  ``observation`` entry is the env's feature vector, with the one-hot of
  ``info["heuristic_action"]`` appended when ``heuristic_hint`` is on (the same input
  :class:`agents.LearnedAgent` builds for a ``heuristic_hint`` policy). Infos are dropped (RLlib
  would carry strings and lists between processes for nothing). All our robots end together in
  ssl_env, so ``__all__`` is the env's episode end; a time-out is a truncation (RLlib bootstraps
  the value there), not a termination.
* :class:`MaskedMLPModule` — a ``TorchRLModule`` with the value-function API: a policy MLP with
  exactly the layers and parameter names of :func:`agents.learned.build_actor` (so its weights
  are a ``policy.pt`` as they are) and a separate value MLP of the same widths. Masked actions get
  logit :data:`MASKED_LOGIT` (not ``-inf``: the entropy and the log-probabilities stay finite),
  so they are never sampled and carry no gradient.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from gymnasium import spaces
from ray.rllib.core.columns import Columns
from ray.rllib.core.rl_module.apis.value_function_api import ValueFunctionAPI
from ray.rllib.core.rl_module.torch import TorchRLModule
from ray.rllib.env.multi_agent_env import MultiAgentEnv

__all__ = ["MASKED_LOGIT", "MaskedMLPModule", "SslPassMultiAgentEnv", "make_env"]

MASKED_LOGIT = -1.0e9
"""Logit of a masked action: ``exp`` underflows to 0, ``0 · logit`` stays 0 in the entropy."""


class SslPassMultiAgentEnv(MultiAgentEnv):  # type: ignore[misc]
    """``ssl_env.parallel_env(scenario, **overrides)`` for RLlib.

    Args:
        config: ``{"scenario": str, "overrides": dict, "heuristic_hint": bool}`` (RLlib passes
            its ``EnvContext``, a dict).
    """

    def __init__(self, config: dict[str, Any] | None = None) -> None:
        super().__init__()
        from train.evaluate import make_env as make_parallel

        config = dict(config or {})
        self.env = make_parallel(str(config["scenario"]), "parallel", **config.get("overrides", {}))
        self.hint = bool(config.get("heuristic_hint", False))
        first = self.env.possible_agents[0]
        base = self.env.observation_space(first)
        act = self.env.action_space(first)
        self.n_actions = int(act.n)
        feat = base["observation"]
        if self.hint:
            feat = spaces.Box(
                np.concatenate([feat.low, np.zeros(self.n_actions, np.float32)]).astype(np.float32),
                np.concatenate([feat.high, np.ones(self.n_actions, np.float32)]).astype(np.float32),
                dtype=np.float32,
            )
        space = spaces.Dict(
            {
                "observation": feat,
                "action_mask": spaces.Box(0.0, 1.0, (self.n_actions,), np.float32),
            }
        )
        self.possible_agents = list(self.env.possible_agents)
        self.agents = []
        self.observation_spaces = dict.fromkeys(self.possible_agents, space)
        self.action_spaces = dict.fromkeys(self.possible_agents, act)

    def _obs(self, obs: dict[str, Any], infos: dict[str, Any]) -> dict[str, Any]:
        out = {}
        for agent, o in obs.items():
            vec = np.asarray(o["observation"], dtype=np.float32)
            if self.hint:
                from agents.learned import heuristic_hint

                vec = np.concatenate([vec, heuristic_hint(infos.get(agent), self.n_actions)])
            out[agent] = {
                "observation": vec,
                "action_mask": np.asarray(o["action_mask"], dtype=np.float32),
            }
        return out

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        obs, infos = self.env.reset(seed=seed, options=options)
        self.agents = list(self.env.agents)
        return self._obs(obs, infos), {}

    def step(self, action_dict: dict[str, Any]) -> tuple[Any, Any, Any, Any, Any]:
        obs, rewards, terms, truncs, infos = self.env.step(
            {a: int(v) for a, v in action_dict.items()}
        )
        done = not self.env.agents
        terminated = {a: bool(v) for a, v in terms.items()}
        truncated = {a: bool(v) and not terminated.get(a, False) for a, v in truncs.items()}
        terminated["__all__"] = done and any(terminated.values())
        truncated["__all__"] = done and not terminated["__all__"]
        live = {a: o for a, o in obs.items() if not (terminated.get(a) or truncated.get(a))}
        if done:
            # RLlib wants the final observation of every agent that ended, and its env check
            # accepts only ids in `agents`: keep this step's agents until the next reset.
            live = dict(obs)
        else:
            self.agents = list(self.env.agents)
        return (
            self._obs(live, infos),
            {a: float(r) for a, r in rewards.items()},
            terminated,
            truncated,
            {},
        )

    def close(self) -> None:
        self.env.close()


def make_env(config: dict[str, Any]) -> SslPassMultiAgentEnv:
    """The env creator registered with ``ray.tune.register_env``."""
    return SslPassMultiAgentEnv(config)


class MaskedMLPModule(TorchRLModule, ValueFunctionAPI):  # type: ignore[misc]
    """Policy and value MLPs on ``obs["observation"]``; ``obs["action_mask"]`` masks the logits.

    ``model_config``: ``{"hidden": [64, 64], "activation": "tanh" | "relu"}``.
    Inputs ``obs["observation"]`` ``(B, d)`` and ``obs["action_mask"]`` ``(B, n)`` (1 = allowed);
    outputs ``ACTION_DIST_INPUTS`` ``(B, n)`` masked logits and values ``(B,)``.
    """

    def setup(self) -> None:
        from agents.learned import build_actor

        space = self.observation_space
        if not isinstance(space, spaces.Dict) or set(space.spaces) != {
            "observation",
            "action_mask",
        }:
            raise ValueError(
                f"MaskedMLPModule needs Dict(observation, action_mask) observations, got {space!r}"
            )
        d = int(space["observation"].shape[0])
        n = int(self.action_space.n)
        hidden = [int(h) for h in self.model_config.get("hidden", [64, 64])]
        activation = str(self.model_config.get("activation", "tanh"))
        self.pi = build_actor(d, n, hidden, activation)
        self.vf = build_actor(d, 1, hidden, activation)

    def _forward(self, batch: dict[str, Any], **kwargs: Any) -> dict[str, Any]:
        obs = batch[Columns.OBS]
        logits = self.pi(obs["observation"])
        masked = torch.where(
            obs["action_mask"] > 0.5, logits, torch.full_like(logits, MASKED_LOGIT)
        )
        return {Columns.ACTION_DIST_INPUTS: masked}

    def compute_values(self, batch: dict[str, Any], embeddings: Any = None) -> Any:
        return self.vf(batch[Columns.OBS]["observation"]).squeeze(-1)

    def actor_state_dict(self) -> dict[str, torch.Tensor]:
        """The policy MLP under :func:`agents.learned.build_actor` keys (``"0.weight"`` ...)."""
        return {k: v.detach().cpu().clone() for k, v in self.pi.state_dict().items()}
