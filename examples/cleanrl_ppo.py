"""CleanRL-style single-file PPO with action masking on ``ssl_env/PassSelectFlat-v3``.

Everything in one file (no RL library): a Gymnasium vector env, an actor-critic MLP in torch,
GAE, the clipped PPO loss. The flat observation ends with the action mask (``K + 2`` entries
in {0, 1}); invalid actions get logit -1e8, so they are never sampled.

    python examples/cleanrl_ppo.py --total-timesteps 512 --num-envs 2 --num-steps 64

Prints one line per update (mean episode return of the episodes that ended in it, losses).
The default budget is a smoke run of a few hundred decisions; learning needs ~10^5.
"""

from __future__ import annotations

import argparse
import time

import gymnasium as gym
import numpy as np
import torch
from torch import nn
from torch.distributions import Categorical

import ssl_env  # registers the ids


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="pass_3v2")
    p.add_argument("--total-timesteps", type=int, default=512, help="decisions in all")
    p.add_argument("--num-envs", type=int, default=2)
    p.add_argument("--num-steps", type=int, default=64, help="steps per env per update")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--epochs", type=int, default=4)
    p.add_argument("--minibatches", type=int, default=4)
    p.add_argument("--clip", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.01)
    p.add_argument("--vf-coef", type=float, default=0.5)
    args = p.parse_args()
    if args.total_timesteps < args.num_envs * args.num_steps:
        p.error("--total-timesteps must be at least --num-envs * --num-steps (one update)")
    return args


class Agent(nn.Module):
    """Actor-critic MLP; the last ``n_actions`` inputs are the action mask."""

    def __init__(self, obs_dim: int, n_actions: int) -> None:
        super().__init__()
        self.n_actions = n_actions
        self.critic = nn.Sequential(
            nn.Linear(obs_dim, 128), nn.Tanh(), nn.Linear(128, 128), nn.Tanh(), nn.Linear(128, 1)
        )
        self.actor = nn.Sequential(
            nn.Linear(obs_dim, 128),
            nn.Tanh(),
            nn.Linear(128, 128),
            nn.Tanh(),
            nn.Linear(128, n_actions),
        )

    def value(self, obs: torch.Tensor) -> torch.Tensor:
        return self.critic(obs).squeeze(-1)

    def act(
        self, obs: torch.Tensor, action: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor, torch.Tensor]:
        """(action, log-prob, entropy, value); masked actions have probability 0."""
        mask = obs[:, -self.n_actions :] > 0.5
        logits = torch.where(mask, self.actor(obs), torch.full_like(mask, -1e8, dtype=obs.dtype))
        dist = Categorical(logits=logits)
        if action is None:
            action = dist.sample()
        return action, dist.log_prob(action), dist.entropy(), self.value(obs)


def main() -> None:
    args = parse_args()
    rng = np.random.default_rng(args.seed)
    torch.manual_seed(args.seed)
    envs = gym.vector.SyncVectorEnv(
        [
            lambda: gym.wrappers.RecordEpisodeStatistics(
                gym.make(ssl_env.GYM_FLAT_ID, scenario=args.scenario)
            )
            for _ in range(args.num_envs)
        ]
    )
    obs_space, act_space = envs.single_observation_space, envs.single_action_space
    assert obs_space.shape is not None and isinstance(act_space, gym.spaces.Discrete)
    agent = Agent(int(np.prod(obs_space.shape)), int(act_space.n))
    optim = torch.optim.Adam(agent.parameters(), lr=args.lr, eps=1e-5)

    n, e = args.num_steps, args.num_envs
    obs_buf = torch.zeros((n, e, *obs_space.shape))
    act_buf = torch.zeros((n, e), dtype=torch.long)
    logp_buf, rew_buf, done_buf, val_buf = (torch.zeros((n, e)) for _ in range(4))

    seeds = [int(s) for s in rng.integers(0, 2**31 - 1, size=e)]
    obs_np, _ = envs.reset(seed=seeds)
    obs = torch.as_tensor(obs_np, dtype=torch.float32)
    done = torch.zeros(e)
    updates = args.total_timesteps // (n * e)
    start, decisions = time.perf_counter(), 0
    for update in range(1, updates + 1):
        returns_seen: list[float] = []
        for t in range(n):
            obs_buf[t], done_buf[t] = obs, done
            with torch.no_grad():
                action, logp, _, value = agent.act(obs)
            act_buf[t], logp_buf[t], val_buf[t] = action, logp, value
            # gymnasium >= 1.0 vector envs reset a finished env on the next step ("next-step"
            # autoreset): that step's action is ignored, so it is masked out of the loss below
            obs_np, reward, terminated, truncated, info = envs.step(action.numpy())
            rew_buf[t] = torch.as_tensor(reward, dtype=torch.float32)
            obs = torch.as_tensor(obs_np, dtype=torch.float32)
            done = torch.as_tensor(np.logical_or(terminated, truncated), dtype=torch.float32)
            decisions += e
            if "episode" in info:
                returns_seen += [float(r) for r in info["episode"]["r"][info["_episode"]]]

        # GAE; a step right after a done is the autoreset step (no transition): weight 0
        with torch.no_grad():
            next_value = agent.value(obs)
        valid = 1.0 - done_buf
        adv = torch.zeros((n, e))
        last = torch.zeros(e)
        for t in reversed(range(n)):
            nonterminal = 1.0 - (done_buf[t + 1] if t + 1 < n else done)
            nxt = val_buf[t + 1] if t + 1 < n else next_value
            delta = rew_buf[t] + args.gamma * nxt * nonterminal - val_buf[t]
            last = delta + args.gamma * args.gae_lambda * nonterminal * last
            adv[t] = last
        ret = adv + val_buf

        b_obs, b_act = obs_buf.reshape(-1, *obs_space.shape), act_buf.reshape(-1)
        b_logp, b_adv, b_ret = logp_buf.reshape(-1), adv.reshape(-1), ret.reshape(-1)
        b_valid = valid.reshape(-1)
        idx = np.arange(n * e)
        loss = torch.zeros(())
        size = max(1, (n * e) // args.minibatches)
        for _ in range(args.epochs):
            rng.shuffle(idx)
            for lo in range(0, n * e, size):
                mb = torch.as_tensor(idx[lo : lo + size])
                w = b_valid[mb]
                if w.sum() == 0:
                    continue
                _, logp, entropy, value = agent.act(b_obs[mb], b_act[mb])
                ratio = (logp - b_logp[mb]).exp()
                a = b_adv[mb]
                a = (a - a.mean()) / (a.std() + 1e-8) if len(a) > 1 else a
                pg = torch.max(-a * ratio, -a * ratio.clamp(1 - args.clip, 1 + args.clip))
                v_loss = 0.5 * (value - b_ret[mb]) ** 2
                loss = (w * (pg + args.vf_coef * v_loss - args.ent_coef * entropy)).sum() / w.sum()
                optim.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), 0.5)
                optim.step()
        mean_ret = f"{np.mean(returns_seen):+.3f}" if returns_seen else "n/a"
        print(
            f"update {update}/{updates}  decisions {decisions}  episodes {len(returns_seen)}  "
            f"mean return {mean_ret}  loss {loss.item():.4f}  "
            f"{decisions / (time.perf_counter() - start):.0f} decisions/s",
            flush=True,
        )
    envs.close()
    print(f"done: {decisions} decisions")


if __name__ == "__main__":
    main()
