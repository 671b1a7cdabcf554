"""Training methods that start where the heuristic is and do not forget it (issue 16 §2).

Used by :mod:`train.ppo` (flags in brackets):

* **Guide penalty** (``--guide-coef``, ``--guide-decay``): after every rollout, before the PPO
  epochs, the policy takes one pass of minibatch steps on ``c · CE(π(·|s), h(s))`` over the
  rollout's live observations, where ``h(s)`` is the heuristic's action at ``s``
  (``info["heuristic_action"]``, recorded while the rollout was collected) and the distribution
  is the masked one. With a deterministic heuristic, the KL divergence from its one-hot action to
  ``π`` equals this cross-entropy. ``c`` halves every ``--guide-decay`` robot decisions
  (``c = guide_coef · 0.5^(t / guide_decay)``, ``t`` the timesteps so far; 0: constant). It is an
  auxiliary phase alternating with the PPO update (the same optimiser and learning rate), not a
  term inside SB3's PPO loss, which SB3 does not let one extend without rewriting ``train()``.
* **Value pre-training** (``--vf-pretrain-steps``): the value network alone (the policy network
  is untouched) is fitted to the discounted Monte-Carlo returns of heuristic play
  (:func:`train.bc.collect_heuristic`), so the first advantages are those of the heuristic's
  values and not of a random critic.
* **Validation selection** (``--val-seeds``, ``--val-every``, ``--val-seed``): every
  ``--val-every`` timesteps the greedy policy plays the validation block of seeds (kept apart
  from the evaluation seeds); the best mean return so far is written to ``OUT/best.pt`` (same
  format as ``policy.pt``), so the final policy can be chosen on seeds it is not evaluated on.

``--lr-after-bc`` and ``--ent-after-bc`` are plain PPO settings used instead of
``--learning-rate`` / ``--ent-coef`` when there is a behaviour-cloning warm start (behaviour
cloning has its own optimiser and ``--bc-lr``), see :mod:`train.ppo`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "GuideRecorder",
    "guide_coefficient",
    "guide_step",
    "heuristic_actions",
    "make_guided_callback",
    "make_validator",
    "pretrain_value",
]


def guide_coefficient(coef: float, half_life: int, timesteps: int) -> float:
    """``coef · 0.5^(timesteps / half_life)`` (``half_life`` 0: ``coef``, no decay)."""
    if half_life <= 0:
        return float(coef)
    return float(coef) * 0.5 ** (timesteps / half_life)


def heuristic_actions(venv: Any) -> np.ndarray:
    """The heuristic's action per slot for the venv's current observations, shape
    ``(num_envs,)`` int64; ``-1`` where the slot is not live or its info has none."""
    out = np.full(venv.num_envs, -1, dtype=np.int64)
    alive = venv.alive
    for j, info in enumerate(venv.last_infos):
        if alive[j] and "heuristic_action" in info:
            out[j] = int(info["heuristic_action"])
    return out


class GuideRecorder:
    """Heuristic actions of one rollout, aligned with SB3's rollout buffer ``(n_steps, n_envs)``.

    ``start()`` at the rollout start records the actions for the first observations;
    ``after_step()`` after each env step records them for the next ones; the first ``n_steps``
    rows belong to the buffer (the last row belongs to the next rollout's first observations).
    """

    def __init__(self, venv: Any) -> None:
        self.venv = venv
        self.rows: list[np.ndarray] = []

    def start(self) -> None:
        self.rows = [heuristic_actions(self.venv)]

    def after_step(self) -> None:
        self.rows.append(heuristic_actions(self.venv))

    def actions(self, n_steps: int) -> np.ndarray:
        """``(n_steps, n_envs)`` int64 (``-1``: no target)."""
        if len(self.rows) < n_steps:
            raise ValueError(f"recorded {len(self.rows)} rows, the rollout has {n_steps} steps")
        return np.stack(self.rows[:n_steps])


def guide_step(
    model: Any, targets: np.ndarray, coef: float, batch_size: int, seed: int
) -> dict[str, float]:
    """One pass of minibatch steps on ``coef · CE`` to ``targets`` over the model's full rollout
    buffer (``targets`` shape ``(n_steps, n_envs)``, ``-1`` skipped). Returns the mean
    cross-entropy before the pass and the share of live samples the greedy policy matches."""
    import torch
    from sb3_contrib.common.maskable.policies import MaskableActorCriticPolicy

    buf = model.rollout_buffer
    obs = np.asarray(buf.observations).reshape(-1, *buf.obs_shape)
    flat = targets.reshape(-1)
    keep = flat >= 0
    if coef <= 0.0 or not keep.any():
        return {"guide_coef": float(coef), "guide_ce": math.nan, "guide_agreement": math.nan}
    policy = model.policy
    maskable = isinstance(policy, MaskableActorCriticPolicy)
    masks = None
    if maskable:
        masks = np.asarray(buf.action_masks).reshape(len(flat), -1)[keep]
    x = torch.as_tensor(obs[keep], dtype=torch.float32)
    y = torch.as_tensor(flat[keep], dtype=torch.int64)
    policy.set_training_mode(True)
    order = np.random.default_rng(seed).permutation(len(y))
    first_ce = math.nan
    for start in range(0, len(y), batch_size):
        idx = order[start : start + batch_size]
        kwargs = {"action_masks": masks[idx]} if masks is not None else {}
        _, log_prob, _ = policy.evaluate_actions(x[idx], y[idx], **kwargs)
        ce = -log_prob.mean()
        if math.isnan(first_ce):
            first_ce = float(ce.detach())
        policy.optimizer.zero_grad()
        (coef * ce).backward()
        torch.nn.utils.clip_grad_norm_(policy.parameters(), model.max_grad_norm)
        policy.optimizer.step()
    policy.set_training_mode(False)
    with torch.no_grad():
        kwargs = {"action_masks": masks} if masks is not None else {}
        logits = policy.get_distribution(x, **kwargs).distribution.logits.numpy()
    agreement = float(np.mean(np.argmax(logits, axis=1) == flat[keep]))
    return {"guide_coef": float(coef), "guide_ce": first_ce, "guide_agreement": agreement}


def pretrain_value(
    model: Any,
    venv: Any,
    steps: int,
    epochs: int = 30,
    lr: float = 1e-3,
    batch_size: int = 256,
    seed: int = 0,
) -> dict[str, float]:
    """Fit the value network only (``mlp_extractor.value_net`` + ``value_net``) to the
    discounted returns of ``steps`` robot decisions of heuristic play; the MSE before and after."""
    import torch

    from train.bc import collect_heuristic

    data = collect_heuristic(venv, steps, seed=seed)
    policy = model.policy
    params = [*policy.mlp_extractor.value_net.parameters(), *policy.value_net.parameters()]
    x = torch.as_tensor(data["obs"], dtype=torch.float32)
    y = torch.as_tensor(data["returns"], dtype=torch.float32)

    def mse() -> float:
        with torch.no_grad():
            return float(torch.nn.functional.mse_loss(policy.predict_values(x).flatten(), y))

    before = mse()
    optimiser = torch.optim.Adam(params, lr=lr)
    gen = np.random.default_rng(seed)
    policy.set_training_mode(True)
    for _ in range(epochs):
        order = gen.permutation(len(y))
        for start in range(0, len(y), batch_size):
            idx = order[start : start + batch_size]
            loss = torch.nn.functional.mse_loss(policy.predict_values(x[idx]).flatten(), y[idx])
            optimiser.zero_grad()
            loss.backward()
            torch.nn.utils.clip_grad_norm_(params, 0.5)
            optimiser.step()
    policy.set_training_mode(False)
    return {"samples": float(len(y)), "value_mse_before": before, "value_mse_after": mse()}


def make_validator(env: Any, seeds: list[int]) -> Callable[[Any], dict[str, Any]]:
    """``validate(agent)``: the agent's metrics (:func:`train.evaluate.aggregate`, as JSON) on
    ``seeds`` of ``env``."""
    from train.evaluate import aggregate, run_agent

    def validate(agent: Any) -> dict[str, Any]:
        records = run_agent(env, agent, seeds)
        return {k: v.to_json() for k, v in aggregate(records).items()}

    return validate


def make_guided_callback(
    args: Any,
    venv: Any,
    writer: Any,
    validate: Callable[[Any], dict[str, Any]] | None,
    export: Callable[[], Any],
    save_best: Callable[[Path], None],
    state: dict[str, Any],
) -> Any:
    """SB3 callback for the guide penalty and the validation selection.

    ``validate(agent)``: the validation entry (``{"return": {"mean", ...}, ...}``) of a greedy
    agent; ``export()``: the current policy as an agent; ``save_best(path)``: writes the current
    policy to ``path``. ``state`` (``best_return``, ``best_step``, ``next_val``, ``validation``)
    is updated in place and saved with the checkpoints, so a resumed run keeps its best.
    """
    from stable_baselines3.common.callbacks import BaseCallback

    recorder = GuideRecorder(venv)

    class GuidedCallback(BaseCallback):  # type: ignore[misc]
        def _on_training_start(self) -> None:
            # the warm-started policy (often the heuristic's clone) is a candidate too
            if validate is not None and state.get("next_val") is None:
                step = int(self.model.num_timesteps)
                self._validate(step)
                state["next_val"] = step + args.val_every

        def _on_rollout_start(self) -> None:
            if args.guide_coef > 0:
                recorder.start()
            step = int(self.model.num_timesteps)
            due = state.get("next_val")
            if validate is not None and due is not None and step >= due:
                self._validate(step)
                state["next_val"] = step + args.val_every

        def _on_step(self) -> bool:
            if args.guide_coef > 0:
                recorder.after_step()
            return True

        def _on_rollout_end(self) -> None:
            if args.guide_coef <= 0:
                return
            step = int(self.model.num_timesteps)
            coef = guide_coefficient(args.guide_coef, args.guide_decay, step)
            targets = recorder.actions(self.model.n_steps)
            report = guide_step(self.model, targets, coef, args.batch_size, args.seed + step)
            for name, value in report.items():
                if math.isfinite(value):
                    writer.add_scalar(f"losses/{name}", value, step)

        def _on_training_end(self) -> None:
            if validate is not None:
                self._validate(int(self.model.num_timesteps))

        def _validate(self, step: int) -> None:
            entry = validate(export())
            value = float(entry["return"]["mean"])
            state.setdefault("validation", []).append({"step": step, "return": value})
            writer.add_scalar("eval/validation_return", value, step)
            best = state.get("best_return")
            if best is None or value > best:
                state["best_return"], state["best_step"] = value, step
                save_best(args.out / "best.pt")

    return GuidedCallback()
