"""Policies for ssl-pass: the TIGERs heuristic, a random baseline and trained networks.

Every agent has ``act(observation, info) -> action`` (observation: the env's per-agent dict
``{"observation", "action_mask"}`` or a flat vector; action: an ``int`` in ``Discrete(K + 2)``).
:class:`Team` and :func:`run_episode` run a team of them on a PettingZoo parallel env.

``import agents`` does not import torch: :class:`LearnedAgent` imports it when a checkpoint is
loaded.
"""

from agents.base import Agent, action_mask_of, features_of
from agents.heuristic import HeuristicAgent
from agents.learned import CheckpointError, LearnedAgent
from agents.random_agent import RandomAgent
from agents.team import EpisodeResult, Team, run_episode

__all__ = [
    "Agent",
    "CheckpointError",
    "EpisodeResult",
    "HeuristicAgent",
    "LearnedAgent",
    "RandomAgent",
    "Team",
    "action_mask_of",
    "features_of",
    "run_episode",
]
