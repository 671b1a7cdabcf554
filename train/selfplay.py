"""Self-play training (issue 14 §1): one shared policy for both teams, and league-lite.

With ``--opponents agents`` the env's yellow robots are PettingZoo agents ``yellow_0 ...``
(:mod:`ssl_env.team_agents`) that see blue's observation and action definitions in their own
attacking frame; yellow's reward is ``yellow_reward_scale`` (default -1) times blue's team
reward. Two ways to train on that env:

* **Shared policy** (``train.ppo --opponents agents``): every agent of both teams is a slot of
  :class:`train.vec_env.ParallelVecEnv`, so the one policy acts, and is trained, on both sides.
  With ``n`` blue and ``m`` yellow robots a copy has ``n + m`` slots.
* **League-lite** (``--opponent-pool DIR|auto``): :class:`PoolOpponentEnv` hides yellow from
  the trainer and plays it with a frozen :class:`agents.LearnedAgent` drawn at every episode
  start: with probability ``--pool-latest-prob`` the current policy (its weights pushed at each
  rollout start, :meth:`PoolOpponentEnv.set_latest_policy`), otherwise a checkpoint of the pool
  directory, uniformly. The trainer saves its policy into the pool at every checkpoint
  (:func:`pool_path`). Only blue's samples are trained on: the opponent stays fixed for a whole
  episode, so the data is on-policy against a stationary opponent. Draws come from a generator
  seeded by the copy's reset seed, so a seeded run draws the same opponents; a resumed run keeps
  the pool directory (the files) and reseeds like the rest of the env.

Unequal team sizes (``attack_4v3``) are refused (:func:`check_selfplay`): blue's observation is
``6 (n - 1) + 5 m`` wide and yellow's ``6 (m - 1) + 5 n``, so one network cannot read both;
supporting them would need two policies, which is not self-play of one policy.

Evaluation during training stays comparable with the other modes: the learned policy plays blue
against the TIGERs team (:func:`evaluation_overrides` turns ``agents`` into ``heuristic``).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "POOL_SEED_SALT",
    "PoolOpponentEnv",
    "check_pool_flags",
    "check_selfplay",
    "evaluation_overrides",
    "is_selfplay",
    "pool_checkpoints",
    "pool_path",
    "resolve_pool",
]

SELFPLAY_MODE = "agents"
"""The ``opponent_mode`` whose yellow robots are agents."""

POOL_SEED_SALT = 0x5E1F_91A7
"""Mixed into a copy's reset seed for the pool's generator (kept apart from the env's draws)."""


def is_selfplay(overrides: Mapping[str, Any]) -> bool:
    """Whether the env overrides make yellow's robots agents (``opponent_mode="agents"``)."""
    return overrides.get("opponent_mode") == SELFPLAY_MODE


def check_selfplay(
    scenario: str, overrides: Mapping[str, Any], env: str = "parallel", flag: str = "--opponents"
) -> None:
    """Refuse self-play set-ups one shared policy cannot train on (before any work).

    ``ValueError`` naming the scenario and the team sizes when ``n != m`` (the two teams'
    observation widths differ), or naming ``--env`` when it is not ``"parallel"`` (the
    single-agent PassSelect env has no yellow agents). A no-op in the other modes.
    """
    if not is_selfplay(overrides):
        return
    if env != "parallel":
        raise ValueError(
            f"{flag} agents needs --env parallel (both teams' robots as agents), got --env {env}"
        )
    from ssl_env.scenarios import make_config

    cfg = make_config(scenario, **overrides)
    if cfg.n_blue != cfg.n_yellow:
        raise ValueError(
            f"{flag} agents: scenario {scenario!r} has {cfg.n_blue} blue and {cfg.n_yellow} "
            f"yellow robots; one shared policy needs equal team sizes (the observation widths "
            f"differ: {6 * (cfg.n_blue - 1) + 5 * cfg.n_yellow} vs "
            f"{6 * (cfg.n_yellow - 1) + 5 * cfg.n_blue} before the candidates). Use a scenario "
            f"with n = m (freekick_4v4, game_6v6, game_11v11) or --opponents heuristic"
        )


def check_pool_flags(opponents: str, pool: str | None, latest_prob: float) -> None:
    """``--opponent-pool`` needs ``--opponents agents``; ``--pool-latest-prob`` in ``[0, 1]``
    (``ValueError`` naming the flag)."""
    if pool is not None and opponents != SELFPLAY_MODE:
        raise ValueError(
            f"--opponent-pool needs --opponents agents (yellow's robots as agents for the "
            f"frozen copies to play), got --opponents {opponents}"
        )
    if pool is not None and pool == "":
        raise ValueError("--opponent-pool needs a directory or 'auto', got ''")
    if not 0.0 <= latest_prob <= 1.0:
        raise ValueError(f"--pool-latest-prob must be in [0, 1], got {latest_prob}")
    if pool is not None and pool != "auto" and Path(pool).exists() and not Path(pool).is_dir():
        raise ValueError(f"--opponent-pool {pool} is a file; give a directory or 'auto'")


def evaluation_overrides(overrides: Mapping[str, Any]) -> dict[str, Any]:
    """The env overrides of the evaluation during training: self-play (``agents``) is evaluated
    as blue against the TIGERs team (``heuristic``), so the figure compares with other runs."""
    out = dict(overrides)
    if is_selfplay(out):
        out["opponent_mode"] = "heuristic"
        out.pop("yellow_reward_scale", None)  # only meaningful with yellow agents
    return out


def resolve_pool(out: Path, spec: str | None) -> Path | None:
    """The pool directory of ``--opponent-pool`` (``auto``: ``OUT/pool``; ``None``: no pool)."""
    if spec is None or spec == "":
        return None
    return out / "pool" if spec == "auto" else Path(spec)


def pool_path(directory: Path, step: int) -> Path:
    """Where the trainer saves its policy at ``step`` (names sort by step)."""
    return directory / f"step_{int(step):012d}.pt"


def pool_checkpoints(directory: Path) -> list[Path]:
    """The policy files (``*.pt``) of a pool directory, sorted by name (empty if none)."""
    if not directory.is_dir():
        return []
    return sorted(p for p in directory.glob("*.pt") if p.is_file())


class PoolOpponentEnv:
    """A ``opponents="agents"`` parallel env whose yellow agents are played by frozen policies.

    The wrapper shows only blue's agents (``possible_agents``, observations, rewards, infos) and
    acts for yellow's own agents itself, each episode with one opponent drawn at reset:

    * with probability ``latest_prob`` the current policy (:meth:`set_latest_policy`; until it
      is set, yellow plays the TIGERs action of its info, ``info["heuristic_action"]``);
    * otherwise a uniformly drawn file of :func:`pool_checkpoints` (``pool_dir``) as a greedy
      :class:`agents.LearnedAgent`; with an empty pool, the current policy.

    Args:
        env: the parallel env, built with ``opponents="agents"``.
        pool_dir: the pool directory (it may not exist yet).
        latest_prob: probability in ``[0, 1]`` of playing the current policy.

    Raises:
        ValueError: the env has no yellow agents, or ``latest_prob`` is outside ``[0, 1]``.
        agents.learned.CheckpointError: a pool file does not load or its spaces do not fit
            yellow's (files present at construction are checked then).
    """

    metadata: dict[str, Any] = {"name": "pool_opponent"}  # noqa: RUF012

    def __init__(self, env: Any, pool_dir: Path, latest_prob: float = 0.5) -> None:
        team = getattr(env, "yellow_team", None)
        if team is None or not getattr(team, "external", False):
            raise ValueError("PoolOpponentEnv needs an env built with opponents='agents'")
        if not 0.0 <= float(latest_prob) <= 1.0:
            raise ValueError(f"latest_prob must be in [0, 1], got {latest_prob}")
        self.env = env
        self.pool_dir = Path(pool_dir)
        self.latest_prob = float(latest_prob)
        self.yellow: tuple[str, ...] = tuple(team.names)
        self.possible_agents = [a for a in env.possible_agents if a not in self.yellow]
        self.render_mode = getattr(env, "render_mode", None)
        self._latest: Any = None
        self._cache: dict[Path, tuple[tuple[int, int], Any]] = {}
        self._rng = np.random.default_rng([0, POOL_SEED_SALT])
        self._opponent: Any = None
        self.opponent = "none"
        """Label of this episode's yellow: ``latest``, ``heuristic`` or a pool file name."""
        self.draws: list[str] = []
        """The labels of every episode's yellow so far (for tests and diagnostics)."""
        self._yellow_obs: dict[str, Any] = {}
        self._yellow_infos: dict[str, Any] = {}
        for path in pool_checkpoints(self.pool_dir):
            self._load(path)

    # ------------------------------------------------------------------ the opponents
    @property
    def unwrapped(self) -> Any:
        return getattr(self.env, "unwrapped", self.env)

    @property
    def agents(self) -> list[str]:
        return [a for a in self.env.agents if a not in self.yellow]

    def set_latest_policy(self, state_dict: Mapping[str, Any], metadata: Mapping[str, Any]) -> None:
        """Use these actor weights (:func:`agents.learned.build_actor` keys) as the current
        policy from the next episode on (the running episode keeps its opponent)."""
        from agents.learned import LearnedAgent, build_actor

        n_actions = int(metadata["action_space"]["n"])
        width = int(metadata["observation_space"]["shape"][0])
        hint = bool(metadata.get("heuristic_hint", False))
        net = metadata["network"]
        actor = build_actor(
            width + (n_actions if hint else 0),
            n_actions,
            list(net["hidden"]),
            str(net["activation"]),
        )
        actor.load_state_dict(dict(state_dict))
        agent = LearnedAgent(actor, metadata)
        self._check(agent, "the current policy")
        self._latest = agent

    def _check(self, agent: Any, where: str) -> None:
        from agents.learned import CheckpointError

        name = self.yellow[0]
        try:
            agent.check_spaces(self.env.observation_space(name), self.env.action_space(name))
        except CheckpointError as exc:
            raise CheckpointError(f"opponent pool: {where} cannot play yellow: {exc}") from None

    def _load(self, path: Path) -> Any:
        from agents import LearnedAgent

        st = os.stat(path)
        key = (st.st_mtime_ns, st.st_size)
        cached = self._cache.get(path)
        if cached is not None and cached[0] == key:
            return cached[1]
        agent = LearnedAgent.load(path, deterministic=True)
        self._check(agent, f"{path}")
        self._cache[path] = (key, agent)
        return agent

    def _draw(self) -> None:
        files = pool_checkpoints(self.pool_dir)
        # Both numbers are drawn every episode so the sequence does not depend on the branch.
        u = float(self._rng.random())
        k = int(self._rng.integers(max(len(files), 1)))
        if files and u >= self.latest_prob:
            self._opponent, self.opponent = self._load(files[k]), files[k].name
        elif self._latest is not None:
            self._opponent, self.opponent = self._latest, "latest"
        else:
            self._opponent, self.opponent = None, "heuristic"
        self.draws.append(self.opponent)

    def _yellow_actions(self) -> dict[str, int]:
        live = set(self.env.agents)
        out = {}
        for a, obs in self._yellow_obs.items():
            if a not in live:
                continue
            info = self._yellow_infos.get(a, {})
            if self._opponent is None:
                out[a] = int(info["heuristic_action"])
            else:
                out[a] = int(self._opponent.act(obs, info))
        return out

    # ------------------------------------------------------------------ ParallelEnv API
    def observation_space(self, agent: str) -> Any:
        return self.env.observation_space(agent)

    def action_space(self, agent: str) -> Any:
        return self.env.action_space(agent)

    def _split(self, d: Mapping[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
        blue = {a: v for a, v in d.items() if a not in self.yellow}
        yellow = {a: v for a, v in d.items() if a in self.yellow}
        return blue, yellow

    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        if seed is not None:
            self._rng = np.random.default_rng([int(seed), POOL_SEED_SALT])
        self._draw()
        obs, infos = self.env.reset(seed=seed, options=options)
        blue_obs, self._yellow_obs = self._split(obs)
        blue_infos, self._yellow_infos = self._split(infos)
        return blue_obs, blue_infos

    def step(self, actions: Mapping[str, Any]) -> tuple[Any, Any, Any, Any, Any]:
        unknown = [a for a in actions if a not in self.possible_agents]
        if unknown:
            raise ValueError(f"unknown agent {unknown[0]!r}; accepted: {self.possible_agents}")
        obs, rewards, terms, truncs, infos = self.env.step({**actions, **self._yellow_actions()})
        blue_obs, self._yellow_obs = self._split(obs)
        blue_infos, self._yellow_infos = self._split(infos)
        return (
            blue_obs,
            self._split(rewards)[0],
            self._split(terms)[0],
            self._split(truncs)[0],
            blue_infos,
        )

    def render(self) -> Any:
        return self.env.render()

    def close(self) -> None:
        self.env.close()

    def __getattr__(self, name: str) -> Any:
        # config, layout, field ... of the wrapped env (HeuristicAgent.for_env, evaluation)
        if name == "env":
            raise AttributeError(name)
        return getattr(self.env, name)
