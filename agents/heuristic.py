"""The TIGERs behaviour as an agent (the baseline every learned policy is measured against).

Decision rule, per robot and decision step:

* **Ball carrier** (``has ball`` set in its observation):
  1. *shoot* if the shoot action is available and the direct goal-kick score from its position
     (the observation's ``shoot`` block, the pipeline's AngleRange rating of their goal) is at
     least ``shoot_threshold`` (the scenario's ``shoot_threshold``, default 0.5);
  2. else play the pass the phase selector chose (the slot flagged ``selected``);
  3. else *hold* (keep the ball; the selector found nothing worth playing).
* **Every other robot**: the receiver of the chosen pass moves to that pass's target (the slot
  whose reception spot carries the selected pass; the env's move skill times the run to the
  pass). The rest:
  - ``positioning="env"`` (default): *hold*, which in ``ssl_env`` means the shared heuristic
    support positioning of :mod:`ssl_env.behaviours`, exactly what the env's scripted teammates
    do and what it reports as ``info["heuristic_action"]``;
  - ``positioning="spots"``: their best-rated reception spot (slot 0: spots are sorted by the
    INTERCEPTION score of the best pass rated to them); with no spot, *hold*.

With ``positioning="env"`` and ``info["heuristic_action"]`` present (the env computes the rule
from the full world state with ``ssl_env``'s shared code) the agent returns that, so agent and
env never disagree; reading the rule from the observation vector (``layout`` needed) is the
fallback, and the tests check that both agree.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from agents.base import action_mask_of, features_of
from ssl_env.observations import SelfColumn, ShootColumn, SlotColumn

__all__ = ["HeuristicAgent"]


class HeuristicAgent:
    """TIGERs pass selection: shoot, else the phase selector's pass, else hold (module docs).

    Args:
        layout: the env's ``ObservationLayout``, needed only to decide from the observation
            vector when ``info`` has no ``"heuristic_action"``.
        shoot_threshold: minimum direct goal-kick score [0, 1] for the carrier to shoot.
        prefer_info: use ``info["heuristic_action"]`` when present (default; only with
            ``positioning="env"``, the env's own variant).
        positioning: ``"env"`` or ``"spots"`` for the robots without the ball (module docs).
    """

    def __init__(
        self,
        layout: Any | None = None,
        shoot_threshold: float = 0.5,
        prefer_info: bool = True,
        positioning: str = "env",
    ) -> None:
        if not 0.0 <= shoot_threshold <= 1.0:
            raise ValueError(f"shoot_threshold must be in [0, 1], got {shoot_threshold!r}")
        if positioning not in ("env", "spots"):
            raise ValueError(f"positioning must be 'env' or 'spots', got {positioning!r}")
        self.positioning = positioning
        self.layout = layout
        self.shoot_threshold = float(shoot_threshold)
        self.prefer_info = prefer_info

    @classmethod
    def for_env(cls, env: Any, **kwargs: Any) -> HeuristicAgent:
        """An agent reading ``env``'s observation layout and shoot threshold (when it has them)."""
        base = getattr(env, "unwrapped", env)
        layout = getattr(base, "layout", None)
        config = getattr(base, "config", None)
        threshold = getattr(config, "shoot_threshold", 0.5)
        kwargs.setdefault("shoot_threshold", threshold)
        return cls(layout=layout, **kwargs)

    def act(self, observation: Any, info: Mapping[str, Any] | None = None) -> int:
        """The heuristic action (``info["heuristic_action"]`` if given, else the rule)."""
        use_info = self.prefer_info and self.positioning == "env"
        if use_info and info is not None and "heuristic_action" in info:
            return int(info["heuristic_action"])
        return self.decide(observation, info)

    def decide(self, observation: Any, info: Mapping[str, Any] | None = None) -> int:
        """Apply the decision rule of the module docstring to the observation vector."""
        if self.layout is None:
            raise ValueError(
                "HeuristicAgent needs info['heuristic_action'] or an observation layout "
                "(HeuristicAgent(layout=env.layout) or HeuristicAgent.for_env(env))"
            )
        vec = features_of(observation)
        layout = self.layout
        if vec.shape[0] != layout.size:
            raise ValueError(
                f"observation has {vec.shape[0]} features, the layout expects {layout.size}"
            )
        k = int(layout.k)
        offsets = layout.offsets
        slots = layout.slot_view(vec)
        valid = slots[:, SlotColumn.VALID] > 0.5
        mask = action_mask_of(observation, info)
        if mask is not None:
            valid &= mask[:k]
        selected = np.flatnonzero(valid & (slots[:, SlotColumn.SELECTED] > 0.5))
        shoot_idx, hold_idx = k, k + 1
        carrier = vec[offsets["self"]][SelfColumn.HAS_BALL] > 0.5
        if carrier:
            shoot = vec[offsets["shoot"]]
            available = shoot[ShootColumn.AVAILABLE] > 0.5
            shoot_ok = available and (mask is None or bool(mask[shoot_idx]))
            if shoot_ok and shoot[ShootColumn.SCORE] >= self.shoot_threshold:
                return shoot_idx
            return int(selected[0]) if selected.size else hold_idx
        if selected.size:
            return int(selected[0])
        if self.positioning == "env":
            return hold_idx
        return 0 if valid[0] else hold_idx
