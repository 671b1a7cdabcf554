"""The environment's version: one constant; every id is derived from it.

Gymnasium / PettingZoo convention: a change of behaviour (anything that changes seeded
episodes: dynamics, rewards, observations, starts, episode ends) bumps :data:`ENV_VERSION`, and
the history in :mod:`ssl_env.env`'s docstring gets an entry. Old ids stay registered only if
they still behave as before.
"""

from __future__ import annotations

ENV_VERSION = 1
"""Version of the environment's behaviour."""
ENV_NAME = f"ssl_pass_v{ENV_VERSION}"
"""PettingZoo name (``metadata["name"]``)."""
GYM_ID = f"ssl_env/PassSelect-v{ENV_VERSION}"
"""Gymnasium id of the single-agent env (Dict observation with action mask)."""
GYM_FLAT_ID = f"ssl_env/PassSelectFlat-v{ENV_VERSION}"
"""Gymnasium id of the single-agent env with one flat Box observation."""

__all__ = ["ENV_NAME", "ENV_VERSION", "GYM_FLAT_ID", "GYM_ID"]
