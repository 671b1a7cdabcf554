"""stable-baselines3 / sb3-contrib ``MaskablePPO`` on ``ssl_env/PassSelectFlat-v3``.

The flat env exposes ``action_masks()``, which ``MaskablePPO`` calls through the vector env, so
no wrapper is needed. (``python -m train.ppo`` is the full trainer: every robot a learner,
behaviour-cloning warm start, checkpoints; this is the few-lines version.)

    python examples/sb3_maskable_ppo.py --timesteps 256 --out /tmp/sb3_example

Trains, saves ``OUT/model.zip``, reloads it and plays one masked episode greedily.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
from sb3_contrib import MaskablePPO
from sb3_contrib.common.maskable.utils import get_action_masks
from stable_baselines3.common.env_util import make_vec_env

import ssl_env  # registers the ids


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="pass_3v2")
    p.add_argument("--timesteps", type=int, default=256, help="decisions to train")
    p.add_argument("--n-envs", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--out", type=Path, default=Path("runs/sb3_example"))
    args = p.parse_args()

    venv = make_vec_env(
        ssl_env.GYM_FLAT_ID,
        n_envs=args.n_envs,
        seed=args.seed,
        env_kwargs={"scenario": args.scenario},
    )
    n_steps = max(16, min(512, args.timesteps // args.n_envs))
    model = MaskablePPO(
        "MlpPolicy", venv, n_steps=n_steps, batch_size=min(64, n_steps), seed=args.seed, verbose=0
    )
    model.learn(total_timesteps=args.timesteps)
    args.out.mkdir(parents=True, exist_ok=True)
    model.save(args.out / "model.zip")
    print(f"trained {model.num_timesteps} decisions; saved {args.out / 'model.zip'}")

    model = MaskablePPO.load(args.out / "model.zip")
    env = gym.make(ssl_env.GYM_FLAT_ID, scenario=args.scenario)
    obs, _ = env.reset(seed=args.seed)
    episode_return, steps, done = 0.0, 0, False
    while not done:
        action, _ = model.predict(obs, action_masks=get_action_masks(env), deterministic=True)
        obs, reward, terminated, truncated, _ = env.step(int(action))
        episode_return += float(reward)
        steps += 1
        done = terminated or truncated
    print(f"greedy episode: {steps} decisions, return {episode_return:+.3f}")
    env.close()


if __name__ == "__main__":
    main()
