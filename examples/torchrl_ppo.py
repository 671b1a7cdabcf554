"""TorchRL: a multi-agent rollout through ``PettingZooWrapper`` and PPO on ``PassSelectFlat-v3``.

Needs the ``ecosystem`` extra (``pip install -e ".[all,ecosystem]"``). Both envs use
``infos="numeric"`` (TorchRL stacks infos into tensors: fixed-shape numbers only).

1. ``PettingZooWrapper(ssl_env.parallel_env(..., infos="numeric"), categorical_actions=True)``:
   all our robots in one group ``"blue"``, the action mask at ``("blue", "action_mask")``;
   ``rollout`` without a policy samples from the masked action spec.
2. PPO (``ClipPPOLoss`` + ``GAE``, ``Collector``) on the single-agent flat env, with a
   ``MaskedCategorical`` policy whose mask is the tail of the flat observation.

    python examples/torchrl_ppo.py --frames 256 --frames-per-batch 64
"""

from __future__ import annotations

import argparse
import warnings

import torch
from tensordict.nn import TensorDictModule
from torch import nn
from torchrl.collectors import Collector
from torchrl.envs import GymEnv, PettingZooWrapper
from torchrl.envs.utils import check_env_specs
from torchrl.modules import MaskedCategorical, ProbabilisticActor, ValueOperator
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE

import ssl_env


def multi_agent_rollout(scenario: str, steps: int, seed: int) -> None:
    with warnings.catch_warnings():
        # TorchRL names the pettingzoo version it was tested with; ours may be newer
        warnings.filterwarnings("ignore", message="PettingZoo in TorchRL is tested")
        env = PettingZooWrapper(
            ssl_env.parallel_env(scenario, infos="numeric"),
            categorical_actions=True,
            seed=seed,
        )
    check_env_specs(env)
    td = env.rollout(steps, break_when_any_done=False)
    done = td["next", "done"].any(-2).sum().item()
    print(
        f"PettingZooWrapper rollout: {td.batch_size[0]} steps, group 'blue' of "
        f"{td['blue', 'observation', 'observation'].shape[1]} agents, {done} episodes ended, "
        f"mean team reward {td['next', 'blue', 'reward'].mean().item():+.4f}"
    )
    env.close()


class MaskedLogits(nn.Module):
    """Flat observation (..., d + n) → (logits (..., n), mask (..., n) bool)."""

    def __init__(self, obs_dim: int, n_actions: int) -> None:
        super().__init__()
        self.n = n_actions
        self.net = nn.Sequential(
            nn.Linear(obs_dim, 128),
            nn.Tanh(),
            nn.Linear(128, 128),
            nn.Tanh(),
            nn.Linear(128, n_actions),
        )

    def forward(self, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        return self.net(obs), obs[..., -self.n :] > 0.5


def ppo(scenario: str, frames: int, frames_per_batch: int, seed: int) -> None:
    env = GymEnv(
        ssl_env.GYM_FLAT_ID,
        scenario=scenario,
        infos="numeric",
        categorical_action_encoding=True,
    )
    env.set_seed(seed)
    torch.manual_seed(seed)
    obs_dim = env.observation_spec["observation"].shape[-1]
    n_actions = int(env.action_spec.space.n)
    actor = ProbabilisticActor(
        TensorDictModule(
            MaskedLogits(obs_dim, n_actions), in_keys=["observation"], out_keys=["logits", "mask"]
        ),
        in_keys=["logits", "mask"],
        out_keys=["action"],
        distribution_class=MaskedCategorical,
        return_log_prob=True,
        spec=env.action_spec,
    )
    critic = ValueOperator(
        nn.Sequential(nn.Linear(obs_dim, 128), nn.Tanh(), nn.Linear(128, 1)),
        in_keys=["observation"],
    )
    collector = Collector(
        env,
        actor,
        frames_per_batch=frames_per_batch,
        total_frames=frames,
        split_trajs=False,
        auto_register_policy_transforms=False,  # a feed-forward policy needs none
    )
    advantage = GAE(gamma=0.99, lmbda=0.95, value_network=critic)
    loss_fn = ClipPPOLoss(actor, critic, clip_epsilon=0.2, entropy_coeff=0.01)
    optim = torch.optim.Adam(loss_fn.parameters(), lr=3e-4)
    seen = 0
    for i, batch in enumerate(collector):
        with torch.no_grad():
            advantage(batch)
        flat = batch.reshape(-1)
        for _ in range(4):
            for mb in flat.split(max(1, len(flat) // 4)):
                losses = loss_fn(mb)
                loss = losses["loss_objective"] + losses["loss_critic"] + losses["loss_entropy"]
                optim.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(loss_fn.parameters(), 0.5)
                optim.step()
        seen += batch.numel()
        ended = int(batch["next", "done"].sum().item())
        print(
            f"PPO batch {i + 1}: {seen}/{frames} decisions, {ended} episodes ended, "
            f"mean reward {batch['next', 'reward'].mean().item():+.4f}, loss {loss.item():.4f}"
        )
    collector.shutdown()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="pass_3v2")
    p.add_argument("--rollout-steps", type=int, default=64)
    p.add_argument("--frames", type=int, default=256, help="PPO decisions in all")
    p.add_argument("--frames-per-batch", type=int, default=64)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    multi_agent_rollout(args.scenario, args.rollout_steps, args.seed)
    ppo(args.scenario, args.frames, args.frames_per_batch, args.seed)


if __name__ == "__main__":
    main()
