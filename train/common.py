"""What the two PPO trainers (:mod:`train.ppo`, SB3; :mod:`train.rllib`, RLlib) share.

:class:`TrainArgs` holds the arguments that mean the same in both scripts (scenario, the
behaviour-cloning warm start, the PPO loss and network, the env overrides and who plays
yellow) with their checks, so a range or a message is written once. Each script's ``Args``
derives from it and adds its own (budget, rollout shape, parallelism, checkpoints).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

__all__ = ["OpponentMode", "TrainArgs"]

OpponentMode = Literal["scripted", "heuristic", "heuristic_attack", "agents"]
"""The values of ``--opponents`` (``ssl_env.scenarios.OPPONENT_MODES``)."""


@dataclass(frozen=True)
class TrainArgs:
    """Arguments shared by the PPO trainers (see the module docstring)."""

    scenario: str = "pass_3v2"
    """scenario preset name (ssl_env.scenarios.SCENARIOS)"""
    init_from: Literal["none", "heuristic"] = "none"
    """warm start: 'heuristic' clones the HeuristicAgent before PPO"""
    bc_steps: int = 4096
    """robot decisions of heuristic play collected for behaviour cloning"""
    bc_epochs: int = 30
    """passes over the behaviour-cloning data"""
    bc_lr: float = 1e-3
    """behaviour-cloning learning rate"""
    gamma: float = 0.99
    """discount per decision step"""
    gae_lambda: float = 0.95
    """GAE lambda"""
    clip_range: float = 0.2
    """PPO clip range"""
    ent_coef: float = 0.01
    """entropy bonus"""
    vf_coef: float = 0.5
    """value-loss weight"""
    hidden: tuple[int, ...] = (64, 64)
    """hidden layer widths of the policy and value MLPs"""
    activation: Literal["tanh", "relu"] = "tanh"
    """hidden activation"""
    env_override: tuple[str, ...] = ()
    """scenario overrides as KEY=VALUE (VALUE parsed as JSON)"""
    opponents: OpponentMode = "scripted"
    """who plays yellow while training: the scripted profiles, 'heuristic' = the TIGERs team
    (attack and defence), 'heuristic_attack' = TIGERs with the ball only, 'agents' = self-play
    (yellow's robots are agents of the one shared policy, in their own frame; equal team sizes
    only)"""

    def overrides(self) -> dict[str, Any]:
        """The env overrides: ``--env-override`` and ``--opponents`` (as ``opponent_mode``)."""
        from train.evaluate import parse_overrides

        out = parse_overrides(self.env_override)
        if self.opponents != "scripted":
            out["opponent_mode"] = self.opponents
        return out

    def validate_shared(self, env: str = "parallel", resume: bool = False) -> None:
        """Check the shared arguments (``ValueError`` naming the flag), before any work:
        the scenario and its overrides, self-play's team sizes, the loss and network."""
        from ssl_env.scenarios import SCENARIOS, make_config
        from train.selfplay import check_selfplay

        if self.scenario not in SCENARIOS:
            raise ValueError(
                f"--scenario {self.scenario!r} is unknown; accepted: {sorted(SCENARIOS)}"
            )
        make_config(self.scenario, **self.overrides())
        check_selfplay(self.scenario, self.overrides(), env)
        for name in ("bc_steps", "bc_epochs"):
            if getattr(self, name) < 0:
                raise ValueError(
                    f"--{name.replace('_', '-')} must be >= 0, got {getattr(self, name)}"
                )
        for name in ("learning_rate", "bc_lr", "clip_range"):
            if not getattr(self, name) > 0:
                raise ValueError(
                    f"--{name.replace('_', '-')} must be > 0, got {getattr(self, name)}"
                )
        if not 0 < self.gamma <= 1 or not 0 < self.gae_lambda <= 1:
            raise ValueError("--gamma and --gae-lambda must be in (0, 1]")
        if self.ent_coef < 0 or self.vf_coef < 0:
            raise ValueError("--ent-coef and --vf-coef must be >= 0")
        if not self.hidden or any(h < 1 for h in self.hidden):
            raise ValueError(f"--hidden must list positive widths, got {self.hidden}")
        if self.init_from == "heuristic" and self.bc_steps < 1 and not resume:
            raise ValueError("--init-from heuristic needs --bc-steps >= 1")
