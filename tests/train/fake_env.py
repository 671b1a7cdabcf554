"""A tiny PettingZoo ParallelEnv for testing the training stack without the simulator.

Two agents see a 4-vector; the rewarded action is ``argmax(obs[:3])`` (always unmasked; one other
action is masked at random). Every step ends the episode for all agents with probability
``p_terminate``; otherwise it is truncated after ``max_steps``. With ``staggered=True`` agent
``a_1`` terminates after its first step while ``a_0`` plays on (tests the padding).
``info[agent]["heuristic_action"]`` is the rewarded action, so behaviour cloning can be tested.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv


class FakeParallelEnv(ParallelEnv):  # type: ignore[misc]
    metadata: ClassVar[dict[str, Any]] = {"name": "fake_v0", "render_modes": []}

    def __init__(
        self, max_steps: int = 5, p_terminate: float = 0.0, staggered: bool = False
    ) -> None:
        self.possible_agents = ["a_0", "a_1"]
        self.agents: list[str] = []
        self.render_mode = None
        self.max_steps = max_steps
        self.p_terminate = p_terminate
        self.staggered = staggered
        self._obs_space = spaces.Dict(
            {
                "observation": spaces.Box(-1.0, 1.0, (4,), np.float32),
                "action_mask": spaces.Box(0, 1, (3,), np.int8),
            }
        )
        self._act_space = spaces.Discrete(3)
        self.rng = np.random.default_rng()
        self.t = 0
        self.resets: list[int | None] = []

    def observation_space(self, agent: str) -> spaces.Space[Any]:
        return self._obs_space

    def action_space(self, agent: str) -> spaces.Space[Any]:
        return self._act_space

    def _observe(self) -> None:
        self._obs = {}
        self._best = {}
        for agent in self.agents:
            x = self.rng.uniform(-1, 1, size=4).astype(np.float32)
            best = int(np.argmax(x[:3]))
            mask = np.ones(3, dtype=np.int8)
            other = (best + 1 + int(self.rng.integers(2))) % 3
            mask[other] = 0
            self._obs[agent] = {"observation": x, "action_mask": mask}
            self._best[agent] = best

    def _infos(self) -> dict[str, dict[str, Any]]:
        return {a: {"heuristic_action": self._best[a], "t": self.t} for a in self.agents}

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        self.resets.append(seed)
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.agents = list(self.possible_agents)
        self.t = 0
        self._observe()
        return dict(self._obs), self._infos()

    def step(self, actions: dict[str, int]) -> tuple[Any, Any, Any, Any, Any]:
        assert set(actions) == set(self.agents), (actions, self.agents)
        rewards = {a: float(actions[a] == self._best[a]) for a in self.agents}
        self.t += 1
        end = bool(self.rng.random() < self.p_terminate)
        trunc_all = self.t >= self.max_steps and not end
        term = {a: end for a in self.agents}
        trunc = {a: trunc_all for a in self.agents}
        if self.staggered and self.t == 1 and "a_1" in self.agents:
            term["a_1"] = True
        self._observe()
        obs, infos = dict(self._obs), self._infos()
        self.agents = [a for a in self.agents if not (term[a] or trunc[a])]
        return obs, rewards, term, trunc, infos
