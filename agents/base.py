"""What every agent shares: the ``act`` protocol and reading the action mask.

Observations follow the ``ssl_env`` convention: a dict ``{"observation": (d,) float32,
"action_mask": (n_actions,) int8}``, one per agent. Actions are integers in ``[0, n_actions)``.
Masks are also accepted from ``info["action_mask"]`` (a flattened observation has no mask).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

__all__ = ["Agent", "action_mask_of", "features_of"]


@runtime_checkable
class Agent(Protocol):
    """A policy for one robot: ``act(observation, info) -> action``."""

    def act(self, observation: Any, info: Mapping[str, Any] | None = None) -> int:
        """The action for ``observation`` (``info`` is the env's per-agent info dict)."""
        ...


def action_mask_of(
    observation: Any, info: Mapping[str, Any] | None = None
) -> NDArray[np.bool_] | None:
    """The boolean action mask, shape ``(n_actions,)``, or ``None`` if neither input carries one."""
    mask: Any = None
    if isinstance(observation, Mapping) and "action_mask" in observation:
        mask = observation["action_mask"]
    elif info is not None and "action_mask" in info:
        mask = info["action_mask"]
    if mask is None:
        return None
    arr = np.asarray(mask).astype(bool).reshape(-1)
    return arr


def features_of(observation: Any) -> NDArray[np.float32]:
    """The flat feature vector, shape ``(d,)``, of a Dict or an already flat observation."""
    if isinstance(observation, Mapping):
        if "observation" not in observation:
            raise ValueError(
                f"observation dict must have an 'observation' key, got keys {sorted(observation)}"
            )
        observation = observation["observation"]
    return np.asarray(observation, dtype=np.float32).reshape(-1)
