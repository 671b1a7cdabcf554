"""Behaviour cloning of the heuristic into an SB3 (Maskable)PPO policy: the PPO warm start.

1. :func:`collect_heuristic` plays the :class:`agents.HeuristicAgent` on the training
   :class:`~train.vec_env.ParallelVecEnv` (every robot, same seeds as PPO would see) and records
   ``(observation, heuristic action, action mask, reward, done)`` for every live slot.
2. :func:`behaviour_clone` fits the policy's action distribution to the heuristic actions by
   cross-entropy of the *masked* distribution, and the value head to the discounted Monte-Carlo
   returns of the same play (``vf_weight`` · MSE). Warming up the value as well matters: with a
   random critic, the first PPO updates follow noise advantages and walk away from the cloned
   policy before the critic has caught up.

Returns after a time-out are cut there (no bootstrap), a small bias for the value warm-up only.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["behaviour_clone", "collect_heuristic", "discounted_returns"]


def discounted_returns(rewards: np.ndarray, dones: np.ndarray, gamma: float) -> np.ndarray:
    """Per-slot discounted returns, shapes ``(T, N)``; ``dones[t]`` ends the episode after ``t``.

    The last, unfinished segment of every slot is summed as if it ended there.
    """
    out = np.zeros_like(rewards, dtype=np.float64)
    acc = np.zeros(rewards.shape[1])
    for t in range(rewards.shape[0] - 1, -1, -1):
        acc = rewards[t] + gamma * acc * (1.0 - dones[t])
        out[t] = acc
    return out


def collect_heuristic(venv: Any, steps: int, seed: int | None = None) -> dict[str, np.ndarray]:
    """Play the heuristic for at least ``steps`` live slot decisions.

    Returns arrays: ``obs (M, d)``, ``actions (M,)``, ``masks (M, n)``, ``returns (M,)``,
    ``carrier (M,)`` (the env's ``info["is_carrier"]``, False if absent) over the ``M`` live
    samples (padding slots are dropped).
    """
    from agents import HeuristicAgent

    heuristic = HeuristicAgent.for_env(venv.template_env)
    if seed is not None:
        venv.seed(seed)
    obs = venv.reset()
    n = venv.num_envs
    rounds = max(1, int(np.ceil(steps / n)))
    all_obs, all_act, all_mask, all_rew, all_done, all_live = [], [], [], [], [], []
    all_carrier = []
    for _ in range(rounds):
        masks = venv.action_masks()
        live = venv.alive
        actions = np.zeros(n, dtype=np.int64)
        for j in range(n):
            if not live[j]:
                actions[j] = int(np.flatnonzero(masks[j])[-1])
                continue
            actions[j] = heuristic.act(
                {"observation": obs[j], "action_mask": masks[j]}, venv.last_infos[j]
            )
        all_obs.append(obs.copy())
        all_act.append(actions)
        all_mask.append(masks)
        all_live.append(live)
        all_carrier.append([bool(info.get("is_carrier", False)) for info in venv.last_infos])
        obs, rewards, dones, _ = venv.step(actions)
        all_rew.append(rewards.astype(np.float64))
        all_done.append(dones.astype(np.float64))
    live_arr = np.stack(all_live)
    gamma = 0.99
    returns = discounted_returns(np.stack(all_rew), np.stack(all_done), gamma)
    return {
        "obs": np.stack(all_obs)[live_arr],
        "actions": np.stack(all_act)[live_arr],
        "masks": np.stack(all_mask)[live_arr],
        "returns": returns[live_arr],
        "carrier": np.array(all_carrier, dtype=bool)[live_arr],
    }


def behaviour_clone(
    model: Any,
    venv: Any,
    steps: int = 4096,
    epochs: int = 30,
    lr: float = 1e-3,
    batch_size: int = 256,
    vf_weight: float = 0.5,
    seed: int = 0,
) -> dict[str, float]:
    """Fit ``model.policy`` to heuristic play; returns the final losses and greedy accuracy."""
    import torch
    from sb3_contrib.common.maskable.policies import MaskableActorCriticPolicy

    data = collect_heuristic(venv, steps, seed=seed)
    policy = model.policy
    maskable = isinstance(policy, MaskableActorCriticPolicy)
    obs = torch.as_tensor(data["obs"], dtype=torch.float32)
    actions = torch.as_tensor(data["actions"], dtype=torch.int64)
    masks = data["masks"]
    returns = torch.as_tensor(data["returns"], dtype=torch.float32)
    m = obs.shape[0]
    optimiser = torch.optim.Adam(policy.parameters(), lr=lr)
    gen = np.random.default_rng(seed)
    policy.set_training_mode(True)
    ce_value = vf_value = 0.0
    for _ in range(epochs):
        order = gen.permutation(m)
        for start in range(0, m, batch_size):
            idx = order[start : start + batch_size]
            kwargs = {"action_masks": masks[idx]} if maskable else {}
            values, log_prob, _ = policy.evaluate_actions(obs[idx], actions[idx], **kwargs)
            ce = -log_prob.mean()
            vf = torch.nn.functional.mse_loss(values.flatten(), returns[idx])
            loss = ce + vf_weight * vf
            optimiser.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(policy.parameters(), 0.5)
            optimiser.step()
            ce_value, vf_value = float(ce.detach()), float(vf.detach())
    policy.set_training_mode(False)
    with torch.no_grad():
        dist_kwargs = {"action_masks": masks} if maskable else {}
        dist = policy.get_distribution(obs, **dist_kwargs)
        logits = dist.distribution.logits.numpy()
    if not maskable:
        logits = np.where(masks, logits, -np.inf)
    accuracy = float(np.mean(np.argmax(logits, axis=1) == data["actions"]))
    return {
        "samples": float(m),
        "accuracy": accuracy,
        "cross_entropy_loss": ce_value,
        "value_loss": vf_value,
    }
