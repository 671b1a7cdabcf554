"""Single-agent Gymnasium views of the parallel env.

* :class:`PassSelectEnv` (``ssl_env/PassSelect-v3``): one agent, whichever of our robots must
  decide (:meth:`SslParallelEnv.active_agent`: the ball carrier, else the robot fetching the
  ball); every other robot plays ``info["heuristic_action"]`` (with ``opponents="agents"``
  yellow's agents too: the TIGERs team through the agents' interface). Observation: the Dict
  ``{"observation", "action_mask"}`` of that robot; reward: the team reward.
* :class:`PassSelectFlatEnv` (``ssl_env/PassSelectFlat-v3``): the Dict flattened into one
  float32 Box ``[observation, action_mask]`` for stable-baselines3; ``action_masks()`` serves
  sb3-contrib's ``MaskablePPO``. :class:`FlatMaskObservation` does the same as a wrapper.
"""

from __future__ import annotations

from typing import Any, SupportsFloat, cast

import gymnasium
import numpy as np
from gymnasium import spaces
from numpy.typing import NDArray

from ssl_env.env import SslParallelEnv
from ssl_env.scenarios import ScenarioConfig

ObsDict = dict[str, NDArray[Any]]


class PassSelectEnv(gymnasium.Env[ObsDict, int]):
    """One learning robot (the one that must decide), heuristic teammates (module docstring).

    Args:
        scenario: scenario name or config; ``render_mode``; ``**overrides`` as for
            :func:`ssl_env.parallel_env` (including ``infos="numeric"``).

    The info is the deciding robot's env info plus ``"agent"``: its id (with
    ``infos="numeric"``: its index in ``possible_agents``, an ``int``).
    """

    # class level, so gymnasium.make sees the modes before building (and wraps for
    # "rgb_array_list" with its RenderCollection)
    metadata: dict[str, Any] = dict(SslParallelEnv.metadata)  # noqa: RUF012 (gymnasium.Env types it so)

    def __init__(
        self,
        scenario: str | ScenarioConfig = "pass_3v2",
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        self.parallel = SslParallelEnv(scenario, render_mode=render_mode, **overrides)
        self.render_mode = render_mode
        self._numeric = self.parallel.infos_mode == "numeric"
        first = self.parallel.possible_agents[0]
        self.observation_space = self.parallel.observation_space(first)
        self.action_space = self.parallel.action_space(first)
        self._agent: str | None = None
        self._infos: dict[str, dict[str, Any]] = {}
        self._mask: NDArray[np.int8] | None = None

    @property
    def config(self) -> ScenarioConfig:
        """The scenario config."""
        return self.parallel.config

    @property
    def layout(self) -> Any:
        """The observation layout."""
        return self.parallel.layout

    @property
    def agent(self) -> str | None:
        """The agent that the next ``step`` action controls."""
        return self._agent

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[ObsDict, dict[str, Any]]:
        """Reset; the observation is the deciding robot's."""
        super().reset(seed=seed)
        observations, infos = self.parallel.reset(seed=seed, options=options)
        self._infos = infos
        self._agent = self.parallel.active_agent()
        assert self._agent is not None
        self._mask = observations[self._agent]["action_mask"]
        return observations[self._agent], self._info(infos, self._agent)

    def step(self, action: Any) -> tuple[ObsDict, SupportsFloat, bool, bool, dict[str, Any]]:
        """Our action for the deciding robot, the heuristic for the others."""
        if self._agent is None:
            raise ValueError("the episode is over (or reset() was not called); call reset() first")
        actions: dict[str, Any] = {
            a: self._infos[a]["heuristic_action"] for a in self.parallel.agents
        }
        actions[self._agent] = action
        observations, rewards, terms, truncs, infos = self.parallel.step(actions)
        agent = self._agent
        next_agent = self.parallel.active_agent()
        if next_agent is not None:
            agent = next_agent
        self._infos = infos
        self._agent = next_agent
        self._mask = observations[agent]["action_mask"]
        return (
            observations[agent],
            rewards[agent],
            terms[agent],
            truncs[agent],
            self._info(infos, agent),
        )

    def _info(self, infos: dict[str, dict[str, Any]], agent: str) -> dict[str, Any]:
        who: str | int = self.parallel.possible_agents.index(agent) if self._numeric else agent
        return {**infos[agent], "agent": who}

    def render(self) -> NDArray[np.uint8] | None:
        """See :meth:`SslParallelEnv.render`."""
        return self.parallel.render()

    def close(self) -> None:
        """Close the renderer."""
        self.parallel.close()

    def action_masks(self) -> NDArray[np.bool_]:
        """The current action mask as bools (for sb3-contrib ``MaskablePPO``)."""
        if self._agent is None or self._mask is None:
            return np.ones(self.config.n_actions, dtype=np.bool_)
        mask: NDArray[np.bool_] = np.asarray(self._mask, dtype=bool)
        return mask


class FlatMaskObservation(gymnasium.ObservationWrapper[NDArray[np.float32], int, ObsDict]):
    """Flatten ``{"observation", "action_mask"}`` into one float32 Box (mask last)."""

    def __init__(self, env: gymnasium.Env[ObsDict, int]) -> None:
        super().__init__(env)
        self.observation_space = flat_space(env.observation_space)

    def observation(self, observation: ObsDict) -> NDArray[np.float32]:
        """``concat(observation, float(action_mask))``."""
        return flatten_observation(observation)

    def action_masks(self) -> NDArray[np.bool_]:
        """Forwarded to :meth:`PassSelectEnv.action_masks`."""
        inner = self.env.unwrapped
        assert isinstance(inner, PassSelectEnv)
        return inner.action_masks()


def flat_space(space: spaces.Space[Any]) -> spaces.Space[NDArray[np.float32]]:
    """The Box of :func:`flatten_observation` for the Dict ``space``."""
    assert isinstance(space, spaces.Dict)
    obs_space = space["observation"]
    mask_space = space["action_mask"]
    assert isinstance(obs_space, spaces.Box) and isinstance(mask_space, spaces.Box)
    low = np.concatenate([obs_space.low, np.zeros(mask_space.shape, dtype=np.float32)])
    high = np.concatenate([obs_space.high, np.ones(mask_space.shape, dtype=np.float32)])
    box: spaces.Space[NDArray[np.float32]] = cast(
        "spaces.Space[NDArray[np.float32]]", spaces.Box(low=low, high=high, dtype=np.float32)
    )
    return box


def flatten_observation(observation: ObsDict) -> NDArray[np.float32]:
    """``concat(observation, float(action_mask))`` as float32."""
    out: NDArray[np.float32] = np.concatenate(
        [observation["observation"], observation["action_mask"].astype(np.float32)]
    ).astype(np.float32)
    return out


class PassSelectFlatEnv(gymnasium.Env[NDArray[np.float32], int]):
    """``ssl_env/PassSelectFlat-v3``: :class:`PassSelectEnv` with one flat float32 Box
    observation ``[observation, action_mask]`` (a plain env, not a wrapper, so the checkers and
    SB3 see it unwrapped)."""

    metadata: dict[str, Any] = dict(SslParallelEnv.metadata)  # noqa: RUF012 (gymnasium.Env types it so)

    def __init__(
        self,
        scenario: str | ScenarioConfig = "pass_3v2",
        render_mode: str | None = None,
        **overrides: Any,
    ) -> None:
        self.inner = PassSelectEnv(scenario, render_mode=render_mode, **overrides)
        self.render_mode = render_mode
        self.action_space = self.inner.action_space
        self.observation_space = flat_space(self.inner.observation_space)

    @property
    def parallel(self) -> SslParallelEnv:
        """The underlying parallel env."""
        return self.inner.parallel

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[NDArray[np.float32], dict[str, Any]]:
        """See :meth:`PassSelectEnv.reset`."""
        super().reset(seed=seed)
        obs, info = self.inner.reset(seed=seed, options=options)
        return flatten_observation(obs), info

    def step(
        self, action: Any
    ) -> tuple[NDArray[np.float32], SupportsFloat, bool, bool, dict[str, Any]]:
        """See :meth:`PassSelectEnv.step`."""
        obs, reward, terminated, truncated, info = self.inner.step(action)
        return flatten_observation(obs), reward, terminated, truncated, info

    def render(self) -> NDArray[np.uint8] | None:
        """See :meth:`SslParallelEnv.render`."""
        return self.inner.render()

    def close(self) -> None:
        """Close the renderer."""
        self.inner.close()

    def action_masks(self) -> NDArray[np.bool_]:
        """The current action mask as bools (sb3-contrib ``MaskablePPO``)."""
        return self.inner.action_masks()


__all__ = ["FlatMaskObservation", "PassSelectEnv", "PassSelectFlatEnv", "flatten_observation"]
