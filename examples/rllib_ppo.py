"""Ray RLlib PPO (new API stack) on ``ssl_env.parallel_env``: one policy for all our robots.

The few-lines version of ``python -m train.rllib`` (which adds the behaviour-cloning warm start,
checkpoints, ``--resume``, ``--address`` and the ``policy.pt`` export). The env adapter and the
action-masking module come from :mod:`train.rllib_parts`:

* ``SslPassMultiAgentEnv``: the PettingZoo parallel env as an RLlib ``MultiAgentEnv`` with
  ``Dict(observation, action_mask)`` observations;
* ``MaskedMLPModule``: an RLModule that reads the Dict itself and gives masked actions a logit of
  -1e9, so they are never sampled.

    pip install -e ".[all,rllib]"
    python examples/rllib_ppo.py --iterations 1 --batch 128

Trains, then plays one greedy episode with the trained module and prints its return.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np
import ray
import torch
from ray.rllib.algorithms.ppo import PPOConfig
from ray.rllib.core.columns import Columns
from ray.rllib.core.rl_module.multi_rl_module import MultiRLModuleSpec
from ray.rllib.core.rl_module.rl_module import RLModuleSpec
from ray.tune.registry import register_env

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from train.rllib_parts import MaskedMLPModule, SslPassMultiAgentEnv, make_env  # noqa: E402


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="pass_3v2")
    p.add_argument("--iterations", type=int, default=2)
    p.add_argument("--batch", type=int, default=256, help="env steps per iteration")
    p.add_argument("--env-runners", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    opts = p.parse_args()

    # A quiet local Ray sized for a small machine; workers import this checkout.
    os.environ.setdefault("RAY_worker_niceness", "0")
    ray.init(
        num_cpus=max(opts.env_runners, 1),
        include_dashboard=False,
        object_store_memory=256 * 1024**2,
        logging_level="WARNING",
        runtime_env={"env_vars": {"PYTHONPATH": str(ROOT)}},
    )
    register_env("ssl_pass", make_env)
    env_config = {"scenario": opts.scenario}
    config = (
        PPOConfig()
        .environment("ssl_pass", env_config=env_config)
        .env_runners(num_env_runners=opts.env_runners)
        .multi_agent(
            policies={"shared"},  # parameter sharing: every robot maps to one module
            policy_mapping_fn=lambda agent_id, episode, **kw: "shared",
        )
        .rl_module(
            rl_module_spec=MultiRLModuleSpec(
                rl_module_specs={
                    "shared": RLModuleSpec(
                        module_class=MaskedMLPModule,
                        model_config={"hidden": [64, 64], "activation": "tanh"},
                    )
                }
            )
        )
        .training(train_batch_size_per_learner=opts.batch, minibatch_size=64, num_epochs=4)
        .debugging(seed=opts.seed)
    )
    algo = config.build_algo()
    for i in range(opts.iterations):
        result = algo.train()
        runners = result["env_runners"]
        steps = int(runners.get("num_env_steps_sampled_lifetime", 0))
        print(
            f"iteration {i + 1}: {steps} env steps, "
            f"episode return {runners.get('episode_return_mean')}"
        )
    module = algo.get_module("shared")
    algo.stop()
    ray.shutdown()

    # One greedy episode with the trained module, in this process.
    env = SslPassMultiAgentEnv(env_config)
    obs, _ = env.reset(seed=opts.seed + 1000)
    total, done = 0.0, False
    while not done:
        batch = {
            Columns.OBS: {
                k: torch.as_tensor(np.stack([obs[a][k] for a in obs])) for k in obs[next(iter(obs))]
            }
        }
        with torch.no_grad():
            logits = module.forward_inference(batch)[Columns.ACTION_DIST_INPUTS]
        actions = dict(zip(obs, logits.argmax(-1).tolist(), strict=True))
        obs, rewards, term, trunc, _ = env.step(actions)
        total += float(np.mean(list(rewards.values())))
        done = term["__all__"] or trunc["__all__"]
    print(f"greedy episode return: {total:.3f}")


if __name__ == "__main__":
    main()
