"""Yellow's robots as PettingZoo agents (``opponents="agents"``, issue 14 §1): the env's glue.

Yellow is the :class:`~ssl_env.teams.TigersTeam` (tasks, assignment, skills as with
``opponents="heuristic"``) whose free robots' choices come from the agents ``yellow_0 ...``
instead of the TIGERs strategy. The agents see the same observation and action definitions as
blue's in yellow's attacking frame (:class:`~ssl_env.observations.ObservationLayout` with n and
m swapped, ``Discrete(K + 2)`` with masks), so one shared policy can play either side when
n = m (otherwise the observation widths differ: 6 (n - 1) + 5 m for blue, 6 (m - 1) + 5 n for
yellow).

Decision steps: a step ends when either team must decide (blue's events in
:meth:`~ssl_env.env.SslParallelEnv._run_frames` or :meth:`~ssl_env.teams.TigersTeam.
must_decide`; the ``max_step_time`` cap; in ``decision="fixed"`` mode every control period).
At every step end the pipeline runs for both teams and every live agent of both teams gets an
observation; the actions of robots that are not free (busy with a kick, a reception, the
keeper's goal) are ignored as blue's always were. An agent left out of the actions keeps its
task, as blue's always did (a carrier left out keeps holding and, its hold expired, ends every
step after one frame), so give every live agent of both teams an action. All the functions
here are no-ops in the other modes, so the default episodes are unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from numpy.typing import NDArray

from ssl_env.actions import Intent, SlotTable, decode_actions
from ssl_env.decision import agent_infos, agent_observations, numeric_agent_infos

if TYPE_CHECKING:
    from ssl_env.env import SslParallelEnv
    from ssl_env.teams import TigersTeam


def _agents_team(env: SslParallelEnv) -> TigersTeam | None:
    team = env.yellow_team
    return team if team is not None and team.external else None


def decode_both(
    env: SslParallelEnv, actions: Any, blue_slots: Sequence[SlotTable]
) -> tuple[dict[int, Intent], dict[int, Intent]]:
    """Validate and decode the actions of both teams (blue's, yellow's robot index → intent)
    before anything changes; ``ValueError`` for a non-mapping, an unknown agent or a malformed
    action (naming the accepted agents)."""
    n_actions = env.config.n_actions
    team = _agents_team(env)
    if team is None or not isinstance(actions, Mapping):
        return decode_actions(actions, env.possible_agents, n_actions, blue_slots), {}
    unknown = [a for a in actions if a not in env.possible_agents]
    if unknown:
        raise ValueError(f"unknown agent {unknown[0]!r}; accepted: {env.possible_agents}")
    yellow = set(team.names)
    blue_names = [a for a in env.possible_agents if a not in yellow]
    blue = decode_actions(
        {a: v for a, v in actions.items() if a not in yellow}, blue_names, n_actions, blue_slots
    )
    decision = team.decision
    if decision is None:  # pragma: no cover - decide_yellow runs at every reset and step
        raise ValueError("yellow has no decision; call reset() first")
    theirs = {a: v for a, v in actions.items() if a in yellow}
    return blue, decode_actions(theirs, list(team.names), n_actions, decision.slots)


def act_yellow(env: SslParallelEnv, intents: dict[int, Intent]) -> None:
    """Give yellow's decoded actions to its team (no-op unless ``opponents="agents"``)."""
    team = _agents_team(env)
    if team is not None:
        team.act(intents, env._sim_time, env._pipeline)


def yellow_must_decide(env: SslParallelEnv) -> bool:
    """Whether yellow's agents must choose now (ends an event-mode step)."""
    team = _agents_team(env)
    return team is not None and team.must_decide(env._sim_time)


def decide_yellow(env: SslParallelEnv) -> None:
    """Run the pipeline for yellow at a decision step (after blue's; no-op in other modes)."""
    team = _agents_team(env)
    if team is None:
        return
    sim, _ = env._require()
    _, world = env._worlds()
    ep = env._episode()
    t0 = env.clock()
    team.decide_for_agents(
        world, sim.possession, ep.ledger.control, env._pipeline, env._rng, env._sim_time
    )
    env.profile["pipeline"] += env.clock() - t0


def team_rewards(env: SslParallelEnv, agents: Sequence[str], reward: float) -> dict[str, float]:
    """Per agent: blue's team ``reward``; yellow's ``yellow_reward_scale`` times it."""
    team = _agents_team(env)
    if team is None:
        return dict.fromkeys(agents, reward)
    theirs = yellow_reward(env.config.yellow_reward_scale, reward)
    yellow = set(team.names)
    return {a: theirs if a in yellow else reward for a in agents}


def yellow_reward(scale: float, reward: float) -> float:
    """Yellow's reward from blue's team ``reward`` (the scenario's ``yellow_reward_scale``;
    -1: zero-sum). ``0.0`` rather than ``-0.0`` for a zero reward."""
    return float(scale * reward) + 0.0


def yellow_observations(env: SslParallelEnv) -> dict[str, dict[str, NDArray[Any]]]:
    """The observations of yellow's live agents (empty in other modes)."""
    team = _agents_team(env)
    if team is None or team.decision is None:
        return {}
    return agent_observations(team.decision, team.names, env.agents)


def yellow_infos(env: SslParallelEnv, common: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """The infos of yellow's live agents: blue's ``common`` entries (events, stats, passes are
    blue's view of the step) with ``reward_components`` scaled to yellow's reward, and
    yellow's own carrier, selected phase, shoot score, masks and TIGERs actions."""
    team = _agents_team(env)
    if team is None or team.decision is None:
        return {}
    scale = env.config.yellow_reward_scale
    weighted = {k: yellow_reward(scale, v) for k, v in common["reward_components"].items()}
    theirs = {**common, "reward_components": weighted}
    if env.infos_mode == "numeric":
        builder = env._numeric_infos
        return numeric_agent_infos(team.decision, builder, team.names, env.agents, theirs)
    return agent_infos(team.decision, team.names, env.agents, theirs)


__all__ = [
    "act_yellow",
    "decide_yellow",
    "decode_both",
    "team_rewards",
    "yellow_infos",
    "yellow_must_decide",
    "yellow_observations",
    "yellow_reward",
]
