"""Oracle distillation: fit a carrier policy to the fair one-step lookahead oracle's values.

``bench/oracle.py --fair --dump-choices D.npz`` records, at every decision step of its episodes,
the deciding robot's observation ``obs`` (d,), ``mask`` (n,), the heuristic's action and, where
the robot was a ball carrier with a choice, the oracle's mean rollout return per legal action
``values`` (n,) (NaN elsewhere). This script trains the network of an
:class:`agents.LearnedAgent` (observation + the one-hot heuristic action, as ``--heuristic-hint``
policies read it) on those rows:

* a carrier choice: cross-entropy towards ``softmax((values - values[heuristic]) / T)`` over the
  evaluated actions (``--temperature`` T [return units]); soft targets, because each value is
  a mean of a few noisy rollouts and the argmax of noisy means over-fits their noise;
* any other step: cross-entropy towards the heuristic's action (the policy keeps the
  heuristic where the oracle said nothing).

Episodes (seeds) are split into training and validation. Validation scores each epoch by the
**estimated gain per choice**: the mean over held-out carrier choices of
``values[policy's greedy action] - values[heuristic]``, an unbiased estimate (the values of held-out
rows were not trained on) of how much return per choice the policy adds over the heuristic; the
epoch with the best gain is kept. The oracle's own gain on the same rows is printed beside it
(biased upwards: it picks the maximum of noisy means).

Usage (from the repository root)::

    python -m train.distill runs/collect_a.npz runs/collect_b.npz --scenario attack_4v3 \\
        --opponent-preset strong --out results/policies/attack_4v3_strong.pt

The checkpoint is loadable by :meth:`agents.LearnedAgent.load` and evaluated like any other:
``python -m train.evaluate --agent P.pt heuristic --env pass_select --scenario attack_4v3
--opponent-preset strong --episodes 200 --seed 50000``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

KEYS = ("obs", "mask", "heuristic", "values", "seed")


def load_rows(paths: Sequence[Path]) -> dict[str, np.ndarray]:
    """The rows of every file stacked, and ``env_version`` (the env version the data was
    collected on, -1 if a file does not say); ``ValueError`` naming the file if one is
    unusable, or if the files come from different env versions."""
    parts: list[dict[str, np.ndarray]] = []
    versions: set[int] = set()
    for path in paths:
        if not Path(path).is_file():
            raise ValueError(f"data file {str(path)!r} does not exist")
        with np.load(path) as data:
            missing = [k for k in KEYS if k not in data]
            if missing:
                raise ValueError(
                    f"data file {str(path)!r} lacks {missing}: write it with "
                    "bench/oracle.py --fair --dump-choices"
                )
            parts.append({k: np.asarray(data[k]) for k in KEYS})
            # files written before the dump recorded it: -1 (unknown)
            versions.add(int(data["env_version"]) if "env_version" in data else -1)
    dims = {p["obs"].shape[1:] for p in parts}
    widths = {p["mask"].shape[1] for p in parts}
    if len(dims) != 1 or len(widths) != 1:
        raise ValueError(f"the data files disagree on observation {dims} or action {widths} width")
    out = {k: np.concatenate([p[k] for p in parts]) for k in KEYS}
    if len(out["seed"]) == 0:
        raise ValueError("no rows in the data files")
    if len(versions) != 1:
        raise ValueError(f"the data files come from different env versions {sorted(versions)}")
    out["env_version"] = np.array(versions.pop())
    return out


def soft_targets(
    values: np.ndarray, heuristic: np.ndarray, mask: np.ndarray, temperature: float
) -> np.ndarray:
    """Target distributions ``(rows, n)``: softmax of the advantage over the heuristic's action
    on rows with values, the heuristic's one-hot elsewhere; zero on illegal actions."""
    rows, n = values.shape
    out = np.zeros((rows, n))
    evaluated = ~np.isnan(values) & mask
    has = evaluated.any(axis=1)
    out[np.arange(rows)[~has], heuristic[~has]] = 1.0
    if has.any():
        v = values[has]
        base = v[np.arange(len(v)), heuristic[has]]
        adv = np.where(evaluated[has], (v - base[:, None]) / temperature, -np.inf)
        adv -= adv.max(axis=1, keepdims=True)
        e = np.exp(adv)
        out[has] = e / e.sum(axis=1, keepdims=True)
    return out


def gain_per_choice(
    logits: np.ndarray, values: np.ndarray, heuristic: np.ndarray, mask: np.ndarray
) -> tuple[float, float, float, int]:
    """``(policy gain, oracle gain, share of choices changed, choices)`` over the rows with
    values: mean of ``values[greedy] - values[heuristic]`` (and the same for the argmax of the
    values), in return units per choice."""
    evaluated = ~np.isnan(values) & mask
    has = np.flatnonzero(evaluated.any(axis=1))
    if has.size == 0:
        return 0.0, 0.0, 0.0, 0
    greedy = np.argmax(np.where(evaluated[has], logits[has], -np.inf), axis=1)
    v = values[has]
    base = v[np.arange(len(has)), heuristic[has]]
    chosen = v[np.arange(len(has)), greedy]
    best = np.nanmax(np.where(evaluated[has], v, np.nan), axis=1)
    changed = float(np.mean(greedy != heuristic[has]))
    return float(np.mean(chosen - base)), float(np.mean(best - base)), changed, int(has.size)


def parse(argv: Sequence[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument(
        "data", nargs="+", type=Path, help=".npz files of bench/oracle.py --dump-choices"
    )
    p.add_argument("--scenario", required=True, help="scenario the data was collected on")
    p.add_argument(
        "--opponent-preset", default=None, help="the data's opponent preset, e.g. strong"
    )
    p.add_argument("--out", type=Path, required=True, help="checkpoint path (.pt)")
    p.add_argument("--temperature", type=float, default=0.2, help="soft-target temperature")
    p.add_argument("--hidden", type=int, nargs="+", default=[64, 64], help="hidden layer widths")
    p.add_argument("--activation", choices=("tanh", "relu"), default="tanh")
    p.add_argument("--epochs", type=int, default=150, help="passes over the training rows")
    p.add_argument("--lr", type=float, default=1e-3, help="Adam learning rate")
    p.add_argument("--weight-decay", type=float, default=1e-4, help="Adam weight decay")
    p.add_argument("--val-fraction", type=float, default=0.25, help="share of episodes held out")
    p.add_argument("--seed", type=int, default=0, help="seed of the split and the initialisation")
    args = p.parse_args(argv)
    if args.out.suffix != ".pt":
        p.error(f"--out must end in .pt, got {args.out}")
    if not (np.isfinite(args.temperature) and args.temperature > 0):
        p.error(f"--temperature must be > 0, got {args.temperature}")
    if not 0.0 < args.val_fraction < 1.0:
        p.error(f"--val-fraction must be in (0, 1), got {args.val_fraction}")
    if args.epochs < 1:
        p.error(f"--epochs must be >= 1, got {args.epochs}")
    from train.evaluate import check_output_path

    try:
        check_output_path(args.out, "--out")
    except ValueError as exc:
        p.error(str(exc))
    return args


def train(args: argparse.Namespace) -> dict[str, Any]:
    """Fit, keep the best validation epoch, write the checkpoint; returns the report."""
    import torch

    from agents.learned import build_actor, describe_space, save_checkpoint
    from ssl_env.version import ENV_VERSION
    from train.evaluate import env_overrides, make_env, versions

    data = load_rows(args.data)
    overrides = env_overrides(args.scenario, opponent_preset=args.opponent_preset)
    env = make_env(args.scenario, "pass_select", **overrides)
    obs_space = env.observation_space(env.possible_agents[0])
    act_space = env.action_space(env.possible_agents[0])
    d, n = int(describe_space(obs_space)["shape"][0]), int(act_space.n)
    if data["obs"].shape[1] != d or data["mask"].shape[1] != n:
        raise ValueError(
            f"the data has observations of width {data['obs'].shape[1]} and {data['mask'].shape[1]}"
            f" actions; scenario {args.scenario!r} has {d} and {n}: collected on another scenario "
            "or env version?"
        )
    gen = np.random.default_rng(args.seed)
    seeds = np.unique(data["seed"])
    held = set(gen.permutation(seeds)[: max(1, round(args.val_fraction * len(seeds)))].tolist())
    val = np.array([s in held for s in data["seed"]])
    hint = np.eye(n, dtype=np.float32)[data["heuristic"]]
    x = np.concatenate([data["obs"].astype(np.float32), hint], axis=1)
    target = soft_targets(data["values"], data["heuristic"], data["mask"], args.temperature)
    torch.manual_seed(args.seed)
    actor = build_actor(d + n, n, list(args.hidden), args.activation)
    opt = torch.optim.Adam(actor.parameters(), lr=args.lr, weight_decay=args.weight_decay)
    xt = torch.as_tensor(x[~val])
    tt = torch.as_tensor(target[~val], dtype=torch.float32)
    mt = torch.as_tensor(data["mask"][~val])
    xv = torch.as_tensor(x[val])
    best: tuple[float, int, dict[str, Any]] = (-np.inf, -1, {})
    history = []
    for epoch in range(args.epochs):
        actor.train()
        order = torch.as_tensor(gen.permutation(len(xt)))
        for start in range(0, len(xt), 256):
            idx = order[start : start + 256]
            logits = actor(xt[idx]).masked_fill(~mt[idx], -1e9)
            loss = -(tt[idx] * torch.log_softmax(logits, dim=1)).sum(dim=1).mean()
            opt.zero_grad()
            loss.backward()
            opt.step()
        actor.eval()
        with torch.no_grad():
            lv = actor(xv).numpy()
        gain, oracle_gain, changed, choices = gain_per_choice(
            lv, data["values"][val], data["heuristic"][val], data["mask"][val]
        )
        history.append(
            {"epoch": epoch, "loss": float(loss.detach()), "val_gain": gain, "changed": changed}
        )
        if gain > best[0] + 1e-12:
            best = (gain, epoch, {k: v.clone() for k, v in actor.state_dict().items()})
    # the oracle's gain and the choice count do not depend on the logits: the last epoch's hold
    gain, epoch, state = best
    report = {
        "rows": len(x),
        "choices": int((~np.isnan(data["values"])).any(axis=1).sum()),
        "episodes": len(seeds),
        "val_episodes": len(held),
        "val_choices": choices,
        "best_epoch": epoch,
        "val_gain_per_choice": gain,
        "oracle_val_gain_per_choice": oracle_gain,
        "val_changed": history[epoch]["changed"],
    }
    meta = {
        "observation_space": describe_space(obs_space),
        "heuristic_hint": True,
        "action_space": describe_space(act_space),
        "network": {"hidden": list(args.hidden), "activation": args.activation},
        "scenario": args.scenario,
        "env": "pass_select",
        "env_overrides": overrides,
        # the version the oracle's rollouts ran on, which is what the policy learned from
        "env_version": int(data["env_version"]) if int(data["env_version"]) >= 0 else ENV_VERSION,
        "config": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()},
        "versions": versions(),
        "timesteps": report["rows"],
        "algorithm": "oracle distillation (train.distill)",
        "metrics": report,
    }
    meta["config"]["data"] = [str(p) for p in args.data]
    save_checkpoint(args.out, state, meta)
    return report


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(argv)
    try:
        report = train(args)
    except ValueError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    print(
        f"{report['rows']} rows ({report['choices']} carrier choices, {report['episodes']} "
        f"episodes); validation on {report['val_choices']} choices of {report['val_episodes']} "
        f"episodes: gain per choice {report['val_gain_per_choice']:+.4f} at epoch "
        f"{report['best_epoch']} (the oracle's own, biased up: "
        f"{report['oracle_val_gain_per_choice']:+.4f}); changed {report['val_changed']:.2f}; "
        f"policy: {args.out}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
