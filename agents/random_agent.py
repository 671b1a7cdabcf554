"""Uniformly random policy over the valid (unmasked) actions."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from agents.base import action_mask_of

__all__ = ["RandomAgent"]


class RandomAgent:
    """Draws an action uniformly from the actions the mask allows.

    Args:
        n_actions: size of the discrete action space; needed only when observations carry no
            mask (then every action is allowed).
        rng: the generator to draw from; ``seed`` makes one if ``rng`` is not given.
        seed: seed for a fresh ``numpy.random.default_rng``.

    An all-false mask has nothing valid to choose; the agent raises ``ValueError`` rather than
    inventing an action.
    """

    def __init__(
        self,
        n_actions: int | None = None,
        rng: np.random.Generator | None = None,
        seed: int | None = None,
    ) -> None:
        if n_actions is not None and n_actions < 1:
            raise ValueError(f"n_actions must be >= 1 or None, got {n_actions!r}")
        if rng is not None and seed is not None:
            raise ValueError("give rng or seed, not both")
        self.n_actions = n_actions
        self.rng = rng if rng is not None else np.random.default_rng(seed)

    def reseed(self, seed: int | None) -> None:
        """Restart the generator from ``seed`` (used for common random numbers in evaluation)."""
        self.rng = np.random.default_rng(seed)

    def act(self, observation: Any, info: Mapping[str, Any] | None = None) -> int:
        """A uniformly random valid action."""
        mask = action_mask_of(observation, info)
        if mask is None:
            if self.n_actions is None:
                raise ValueError(
                    "RandomAgent needs an action mask in the observation/info or n_actions"
                )
            return int(self.rng.integers(self.n_actions))
        valid = np.flatnonzero(mask)
        if valid.size == 0:
            raise ValueError("action mask allows no action")
        return int(valid[self.rng.integers(valid.size)])
