"""An SB3 ``VecEnv`` over PettingZoo parallel envs: one slot per (env copy, agent).

Parameter sharing means one policy acts for every robot of our team, so SB3 should see each
robot as its own environment. :class:`ParallelVecEnv` runs ``E`` copies of a parallel env with
agents ``A = (blue_0, ..., blue_{n-1})`` and presents ``num_envs = E · n`` slots; slot
``j`` is agent ``A[j % n]`` of copy ``j // n``.

Why not SuperSuit's ``pettingzoo_env_to_vec_env_v1`` + ``concat_vec_envs_v1``: it rejects
``reset(seed=...)`` in current SB3 and drops ``TimeLimit.truncated``, so a time-out would be
learned as a real ending (no bootstrap of the value). Here:

* ``seed(s)`` makes the next ``reset`` seed copy ``i`` with ``s + i``; later auto-resets pass no
  seed and continue each copy's generator, so a seeded run is reproducible end to end.
* A slot's episode ends when its agent terminates or truncates. The info of that step carries
  ``"terminal_observation"`` and ``"TimeLimit.truncated" = truncated and not terminated``, which
  is what SB3's rollout collection uses to bootstrap time-outs.
* A copy is reset when all its agents are done. An agent that finishes before its teammates
  ("black death") sees zero observations and zero rewards until the copy resets, and its slot
  reports a second, terminating ``done`` then (info ``"padding": True``), so the padding is an
  episode of its own and never leaks into the next real one.
* Dict observations ``{"observation", "action_mask"}`` are split: SB3 sees the ``observation``
  Box; masks are served by :meth:`action_masks` (``env_method("action_masks")``, what
  ``sb3_contrib.MaskablePPO`` asks for). A padded slot allows every action.
* :attr:`last_infos` / :attr:`last_masks` hold the current per-slot infos and masks, so the
  heuristic (``info["heuristic_action"]``) can act on the vectorised env (behaviour cloning,
  evaluation during training).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvStepReturn

__all__ = ["GymAsParallel", "ParallelVecEnv"]


class ParallelVecEnv(VecEnv):
    """``E`` copies of a PettingZoo ``ParallelEnv`` flattened to ``E · n_agents`` SB3 slots.

    Args:
        env_fns: one constructor per copy; every copy must have the same agents and spaces.
        agents: the agent ids to control (default: ``possible_agents`` of the first copy).
        heuristic_hint: append the one-hot of ``info["heuristic_action"]`` (width
            ``n_actions``) to every observation (:func:`agents.learned.heuristic_hint`).
    """

    def __init__(
        self,
        env_fns: Sequence[Callable[[], Any]],
        agents: Sequence[str] | None = None,
        heuristic_hint: bool = False,
    ) -> None:
        if not env_fns:
            raise ValueError("env_fns must hold at least one environment constructor")
        self.envs = [fn() for fn in env_fns]
        first = self.envs[0]
        self.agent_ids: tuple[str, ...] = tuple(
            agents if agents is not None else first.possible_agents
        )
        if not self.agent_ids:
            raise ValueError("the environment has no agents")
        for env in self.envs:
            missing = set(self.agent_ids) - set(env.possible_agents)
            if missing:
                raise ValueError(f"agents {sorted(missing)} are not in the env's possible_agents")
        obs_space = first.observation_space(self.agent_ids[0])
        act_space = first.action_space(self.agent_ids[0])
        for agent in self.agent_ids[1:]:
            if (
                first.observation_space(agent) != obs_space
                or first.action_space(agent) != act_space
            ):
                raise ValueError(
                    "parameter sharing needs one observation and action space for all agents; "
                    f"{agent!r} differs from {self.agent_ids[0]!r}"
                )
        self.dict_observations = isinstance(obs_space, spaces.Dict)
        if self.dict_observations:
            if "observation" not in obs_space.spaces:
                raise ValueError("Dict observations need an 'observation' entry")
            flat_space = obs_space.spaces["observation"]
        else:
            flat_space = obs_space
        if not isinstance(act_space, spaces.Discrete):
            raise ValueError(f"only Discrete action spaces are supported, got {act_space!r}")
        self.n_copies = len(self.envs)
        self.n_agents = len(self.agent_ids)
        self.full_observation_space = obs_space
        self._n_actions = int(act_space.n)
        self.heuristic_hint = heuristic_hint
        if heuristic_hint:
            if len(flat_space.shape) != 1:
                raise ValueError("heuristic_hint needs 1-D observations")
            low = np.concatenate([flat_space.low, np.zeros(self._n_actions, np.float32)])
            high = np.concatenate([flat_space.high, np.ones(self._n_actions, np.float32)])
            flat_space = spaces.Box(
                low.astype(np.float32), high.astype(np.float32), dtype=np.float32
            )
        self._obs_shape = flat_space.shape
        self._obs_dtype = flat_space.dtype
        super().__init__(self.n_copies * self.n_agents, flat_space, act_space)
        self._env_seeds: list[int | None] = [None] * self.n_copies
        self._actions = np.zeros(self.num_envs, dtype=np.int64)
        self.last_infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        self.last_masks = np.ones((self.num_envs, self._n_actions), dtype=bool)
        self._alive = np.zeros(self.num_envs, dtype=bool)

    # ------------------------------------------------------------------ helpers
    def _slot(self, copy: int, k: int) -> int:
        return copy * self.n_agents + k

    def _split(self, obs: Any, info: Any) -> tuple[np.ndarray, np.ndarray]:
        if self.dict_observations:
            vec = np.asarray(obs["observation"], dtype=self._obs_dtype)
            mask = np.asarray(obs.get("action_mask", np.ones(self._n_actions)), dtype=bool)
        else:
            vec = np.asarray(obs, dtype=self._obs_dtype)
            mask = np.ones(self._n_actions, dtype=bool)
        if self.heuristic_hint:
            from agents.learned import heuristic_hint

            vec = np.concatenate([vec.reshape(-1), heuristic_hint(info, self._n_actions)])
        return vec, mask.reshape(-1)

    def _reset_copy(self, copy: int, out_obs: np.ndarray, seed: int | None, options: Any) -> None:
        kwargs: dict[str, Any] = {"seed": seed}
        if options:
            kwargs["options"] = options
        obs, infos = self.envs[copy].reset(**kwargs)
        for k, agent in enumerate(self.agent_ids):
            j = self._slot(copy, k)
            if agent in obs:
                out_obs[j], self.last_masks[j] = self._split(obs[agent], infos.get(agent, {}))
                self._alive[j] = True
            else:
                out_obs[j] = 0
                self.last_masks[j] = True
                self._alive[j] = False
            info = dict(infos.get(agent, {}))
            self.reset_infos[j] = info
            self.last_infos[j] = info

    # ------------------------------------------------------------------ VecEnv API
    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        """Seeds for the next :meth:`reset`: copy ``i`` gets ``seed + i``."""
        if seed is None:
            self._env_seeds = [None] * self.n_copies
        else:
            self._env_seeds = [int(seed) + i for i in range(self.n_copies)]
        return list(self._env_seeds)

    def reset(self) -> np.ndarray:
        obs = np.zeros((self.num_envs, *self._obs_shape), dtype=self._obs_dtype)
        for copy in range(self.n_copies):
            options = self._options[copy * self.n_agents] if self._options else None
            self._reset_copy(copy, obs, self._env_seeds[copy], options)
        self._env_seeds = [None] * self.n_copies
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.num_envs)

    def step_wait(self) -> VecEnvStepReturn:
        obs = np.zeros((self.num_envs, *self._obs_shape), dtype=self._obs_dtype)
        rewards = np.zeros(self.num_envs, dtype=np.float32)
        dones = np.zeros(self.num_envs, dtype=bool)
        infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        for copy, env in enumerate(self.envs):
            live = set(env.agents)
            actions = {
                agent: int(self._actions[self._slot(copy, k)])
                for k, agent in enumerate(self.agent_ids)
                if agent in live
            }
            o, r, term, trunc, info = env.step(actions)
            for k, agent in enumerate(self.agent_ids):
                j = self._slot(copy, k)
                if agent not in live:
                    continue  # already padded: zero obs, reward and info
                if agent in o:
                    obs[j], self.last_masks[j] = self._split(o[agent], info.get(agent, {}))
                rewards[j] = float(r.get(agent, 0.0))
                infos[j] = dict(info.get(agent, {}))
                terminated = bool(term.get(agent, False))
                truncated = bool(trunc.get(agent, False))
                if terminated or truncated:
                    dones[j] = True
                    infos[j]["terminal_observation"] = obs[j].copy()
                    infos[j]["TimeLimit.truncated"] = truncated and not terminated
                    obs[j] = 0
                    self.last_masks[j] = True
                    self._alive[j] = False
            if not env.agents:
                for k in range(self.n_agents):
                    j = self._slot(copy, k)
                    if not dones[j]:
                        # Padded since an earlier step: close its padding episode here.
                        dones[j] = True
                        infos[j]["terminal_observation"] = np.zeros_like(obs[j])
                        infos[j]["TimeLimit.truncated"] = False
                        infos[j]["padding"] = True
                for k in range(self.n_agents):
                    infos[self._slot(copy, k)]["episode_end"] = True
                self._reset_copy(copy, obs, None, None)
            else:
                for k in range(self.n_agents):
                    j = self._slot(copy, k)
                    self.last_infos[j] = infos[j]
        return obs, rewards, dones, infos

    @property
    def alive(self) -> np.ndarray:
        """(num_envs,) bool: slots whose agent is currently playing (not padding)."""
        return self._alive.copy()

    def action_masks(self) -> np.ndarray:
        """Current masks, shape ``(num_envs, n_actions)`` bool."""
        return self.last_masks.copy()

    def close(self) -> None:
        for env in self.envs:
            env.close()

    def _copies(self, indices: VecEnvIndices) -> list[int]:
        return [j // self.n_agents for j in self._get_indices(indices)]

    def has_attr(self, attr_name: str) -> bool:
        if attr_name == "action_masks":
            return True
        return hasattr(self.envs[0], attr_name)

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [getattr(self.envs[c], attr_name) for c in self._copies(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for c in sorted(set(self._copies(indices))):
            setattr(self.envs[c], attr_name, value)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        if method_name == "action_masks":
            return [self.last_masks[j].copy() for j in self._get_indices(indices)]
        return [
            getattr(self.envs[c], method_name)(*method_args, **method_kwargs)
            for c in self._copies(indices)
        ]

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [env.render() for env in self.envs]

    def _get_indices(self, indices: VecEnvIndices) -> Iterable[int]:
        if indices is None:
            return range(self.num_envs)
        if isinstance(indices, int):
            return [indices]
        return indices


class GymAsParallel:
    """A single-agent Gymnasium env (``ssl_env/PassSelect-v1``) seen as a one-agent parallel env.

    The agent id is ``agent_id`` (default ``"carrier"``). Observations, rewards and infos pass
    through unchanged; a Dict observation keeps its ``action_mask``. If the env exposes
    ``action_masks()`` and its observations are flat, the mask is put into the info as
    ``"action_mask"`` (where :func:`agents.base.action_mask_of` finds it).
    """

    metadata: dict[str, Any] = {"name": "gym_as_parallel"}  # noqa: RUF012

    def __init__(self, env: Any, agent_id: str = "carrier") -> None:
        self.env = env
        self.agent_id = agent_id
        self.possible_agents = [agent_id]
        self.agents: list[str] = []
        self.render_mode = getattr(env, "render_mode", None)

    @property
    def unwrapped(self) -> Any:
        return self.env.unwrapped

    def observation_space(self, agent: str) -> Any:
        return self.env.observation_space

    def action_space(self, agent: str) -> Any:
        return self.env.action_space

    def _info(self, info: dict[str, Any]) -> dict[str, Any]:
        info = dict(info)
        masks = getattr(self.env, "action_masks", None)
        if "action_mask" not in info and callable(masks):
            info["action_mask"] = np.asarray(masks(), dtype=bool)
        return info

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
        obs, info = self.env.reset(seed=seed, options=options)
        self.agents = [self.agent_id]
        return {self.agent_id: obs}, {self.agent_id: self._info(info)}

    def step(self, actions: dict[str, Any]) -> tuple[Any, Any, Any, Any, Any]:
        a = self.agent_id
        obs, reward, terminated, truncated, info = self.env.step(actions[a])
        if terminated or truncated:
            self.agents = []
        return (
            {a: obs},
            {a: float(reward)},
            {a: bool(terminated)},
            {a: bool(truncated)},
            {a: self._info(info)},
        )

    def render(self) -> Any:
        return self.env.render()

    def close(self) -> None:
        self.env.close()
