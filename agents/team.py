"""Running a whole team of agents on a PettingZoo ``ParallelEnv``.

A :class:`Team` maps agent ids to policies (one shared policy, or one per id); :func:`run_episode`
plays one episode and returns the per-agent returns and every step's infos, which the evaluation
script turns into metrics.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from agents.base import Agent

__all__ = ["EpisodeResult", "Team", "run_episode"]


class Team:
    """Policies for the agents of a parallel env.

    Args:
        policies: one :class:`~agents.base.Agent` shared by every agent id (parameter sharing),
            or a mapping agent id → agent. With a mapping, an id without an entry falls back to
            ``default`` (an error if ``default`` is ``None``).
        default: policy for ids missing from ``policies``.
    """

    def __init__(self, policies: Agent | Mapping[str, Agent], default: Agent | None = None) -> None:
        if isinstance(policies, Mapping):
            self._by_id: dict[str, Agent] = dict(policies)
            self._default = default
        else:
            self._by_id = {}
            self._default = policies

    def policy(self, agent_id: str) -> Agent:
        """The policy that acts for ``agent_id``."""
        if agent_id in self._by_id:
            return self._by_id[agent_id]
        if self._default is None:
            raise KeyError(f"no policy for agent {agent_id!r}; have {sorted(self._by_id)}")
        return self._default

    def act(
        self,
        observations: Mapping[str, Any],
        infos: Mapping[str, Mapping[str, Any]] | None = None,
    ) -> dict[str, int]:
        """Actions for every agent that has an observation."""
        infos = infos or {}
        return {
            agent: self.policy(agent).act(obs, infos.get(agent, {}))
            for agent, obs in observations.items()
        }


@dataclass
class EpisodeResult:
    """One finished episode.

    Attributes:
        returns: undiscounted return per agent id.
        steps: number of ``env.step`` calls.
        terminated, truncated: whether any agent's episode ended by termination / truncation (a
            time-out ends with ``truncated`` only).
        infos: the per-agent info dicts of every step (``reset`` first), for event counting.
    """

    returns: dict[str, float] = field(default_factory=dict)
    steps: int = 0
    terminated: bool = False
    truncated: bool = False
    infos: list[dict[str, dict[str, Any]]] = field(default_factory=list)


def run_episode(
    env: Any,
    team: Team | Agent,
    seed: int | None = None,
    options: dict[str, Any] | None = None,
    max_steps: int = 100_000,
    on_step: Callable[[dict[str, Any], dict[str, int]], None] | None = None,
) -> EpisodeResult:
    """Play one episode of the parallel ``env`` with ``team``; ``seed`` goes to ``env.reset``.

    ``max_steps`` guards against an env that never ends (raises ``RuntimeError``); ``on_step``
    is called with the observations and the chosen actions (e.g. to render or record).
    """
    if not isinstance(team, Team):
        team = Team(team)
    observations, infos = env.reset(seed=seed, options=options)
    result = EpisodeResult(returns={a: 0.0 for a in env.agents}, infos=[dict(infos)])
    while env.agents:
        if result.steps >= max_steps:
            raise RuntimeError(f"episode did not end within max_steps={max_steps} steps")
        actions = team.act(observations, infos)
        if on_step is not None:
            on_step(observations, actions)
        observations, rewards, terminations, truncations, infos = env.step(actions)
        result.steps += 1
        for agent, reward in rewards.items():
            result.returns[agent] = result.returns.get(agent, 0.0) + float(reward)
        result.terminated |= any(bool(v) for v in terminations.values())
        result.truncated |= any(bool(v) for v in truncations.values())
        result.infos.append(dict(infos))
        done = {a for a in terminations if terminations[a] or truncations.get(a, False)}
        observations = {a: o for a, o in observations.items() if a not in done}
    return result
