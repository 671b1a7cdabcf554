"""Tianshou (2.x): masked DQN on ``ssl_env/PassSelect-v3`` with ``DummyVectorEnv``.

Needs the ``ecosystem`` extra (``pip install -e ".[all,ecosystem]"``). Tianshou stacks infos into
its buffers, so the envs use ``infos="numeric"``; its Q-learning policies mask actions from
``obs.mask``, so a small wrapper renames the Dict observation ``{"observation", "action_mask"}``
to ``{"obs", "mask"}``.

    python examples/tianshou_dqn.py --steps 256
"""

from __future__ import annotations

import argparse
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from tianshou.algorithm import DQN
from tianshou.algorithm.modelfree.dqn import DiscreteQLearningPolicy
from tianshou.algorithm.optim import AdamOptimizerFactory
from tianshou.data import Collector, CollectStats, VectorReplayBuffer
from tianshou.env import DummyVectorEnv
from tianshou.trainer import OffPolicyTrainerParams
from tianshou.utils.net.common import Net

import ssl_env  # registers the ids


class ObsMask(gym.ObservationWrapper[dict[str, Any], int, dict[str, Any]]):
    """``{"observation", "action_mask"}`` → ``{"obs", "mask"}`` (Tianshou's names; mask bool)."""

    def __init__(self, env: gym.Env[dict[str, Any], int]) -> None:
        super().__init__(env)
        space = env.observation_space
        assert isinstance(space, gym.spaces.Dict)
        n = space["action_mask"].shape
        self.observation_space = gym.spaces.Dict(
            {"obs": space["observation"], "mask": gym.spaces.MultiBinary(n)}
        )

    def observation(self, observation: dict[str, Any]) -> dict[str, Any]:
        return {"obs": observation["observation"], "mask": observation["action_mask"].astype(bool)}


def make_env(scenario: str) -> gym.Env[dict[str, Any], int]:
    return ObsMask(gym.make(ssl_env.GYM_ID, scenario=scenario, infos="numeric"))


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="pass_3v2")
    p.add_argument("--steps", type=int, default=256, help="decisions to train")
    p.add_argument("--n-envs", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    # Tianshou's epsilon-greedy draws from the global numpy generator
    np.random.seed(args.seed)  # noqa: NPY002
    torch.manual_seed(args.seed)

    train_envs = DummyVectorEnv([lambda: make_env(args.scenario) for _ in range(args.n_envs)])
    test_envs = DummyVectorEnv([lambda: make_env(args.scenario)])
    train_envs.seed([args.seed + i for i in range(args.n_envs)])
    test_envs.seed(args.seed + 1000)

    probe = make_env(args.scenario)
    obs_space = probe.observation_space
    assert isinstance(obs_space, gym.spaces.Dict) and isinstance(
        probe.action_space, gym.spaces.Discrete
    )
    obs_dim = int(np.prod(obs_space["obs"].shape))
    n_actions = int(probe.action_space.n)
    probe.close()

    net = Net(state_shape=obs_dim, action_shape=n_actions, hidden_sizes=[128, 128])
    policy = DiscreteQLearningPolicy(
        model=net, action_space=probe.action_space, eps_training=0.2, eps_inference=0.0
    )
    algorithm = DQN(
        policy=policy,
        optim=AdamOptimizerFactory(lr=1e-3),
        gamma=0.99,
        n_step_return_horizon=1,
        target_update_freq=50,
    )
    buffer = VectorReplayBuffer(max(1000, 4 * args.steps), args.n_envs)
    train_collector = Collector[CollectStats](algorithm, train_envs, buffer, exploration_noise=True)
    test_collector = Collector[CollectStats](algorithm, test_envs)
    train_collector.reset()
    train_collector.collect(n_step=64)  # warm-up transitions before the first update

    per_epoch = max(64, args.steps // 2)
    result = algorithm.run_training(
        OffPolicyTrainerParams(
            training_collector=train_collector,
            test_collector=test_collector,
            max_epochs=max(1, args.steps // per_epoch),
            epoch_num_steps=per_epoch,
            collection_step_num_env_steps=16,
            update_step_num_gradient_steps_per_sample=0.25,
            test_step_num_episodes=1,
            batch_size=32,
            verbose=False,
            show_progress=False,
        )
    )
    print(
        f"trained: {result.train_step} decisions collected in {result.train_episode} episodes, "
        f"{result.update_step} gradient steps, {result.timing.total_time:.1f} s; "
        f"best test return {result.best_reward:+.3f}"
    )
    print(f"buffer: {len(buffer)} transitions, info keys e.g. {sorted(buffer.info.keys())[:4]}")
    train_envs.close()
    test_envs.close()


if __name__ == "__main__":
    main()
