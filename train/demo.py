"""The end-to-end demo: train briefly, evaluate learned / heuristic / random on identical seeds,
write the report.

Usage::

    python -m train.demo                      # default scenario, about 2 minutes on 2 cores
    python -m train.demo --timesteps 2000 --episodes 10 --out out/demo_quick

Steps (each is also a command of its own):

1. ``python -m train.ppo --scenario S --timesteps N --out OUT/run --init-from heuristic
   --heuristic-hint`` (behaviour cloning of the heuristic, then PPO);
2. ``python -m train.evaluate --agent OUT/run/policy.pt heuristic random --episodes E
   --seed 1000 --out OUT/eval.json`` (paired on identical seeds, disjoint from the training and
   the in-training evaluation seeds);
3. ``python -m train.report --results OUT/eval.json --runs OUT/run --out OUT/report``.

The last line printed is the path of the report.
"""

from __future__ import annotations

import shutil
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from train.args import parse_args


@dataclass(frozen=True)
class Args:
    """Train briefly, evaluate learned vs heuristic vs random on the same seeds, write a report."""

    scenario: str = "pass_3v2"
    """scenario preset name"""
    timesteps: int = 24_000
    """PPO training steps (robot decisions) after the behaviour-cloning warm start"""
    bc_steps: int = 4_096
    """robot decisions of heuristic play for behaviour cloning"""
    episodes: int = 50
    """evaluation episodes per agent"""
    seed: int = 0
    """training seed"""
    eval_seed: int = 1_000
    """first seed of the final evaluation"""
    n_envs: int = 2
    """env copies for training"""
    n_steps: int = 128
    """PPO rollout length per robot slot"""
    train_eval_episodes: int = 8
    """episodes of each evaluation during training (learned vs heuristic)"""
    bc_epochs: int = 30
    """behaviour-cloning epochs (enough to match the heuristic exactly with the hint)"""
    heuristic_hint: bool = True
    """the policy reads the heuristic's action as a feature, so it starts exactly at the
    heuristic and PPO learns when to deviate (--no-heuristic-hint: plain observation)"""
    learning_rate: float = 3e-4
    """PPO learning rate"""
    out: Path = Path("out/demo")
    """output directory (run/, eval.json, report/)"""
    overwrite: bool = True
    """delete an existing OUT/run before training"""
    progress: bool = True
    """show progress bars"""

    def validate(self) -> None:
        from ssl_env.scenarios import SCENARIOS

        if self.scenario not in SCENARIOS:
            raise ValueError(
                f"--scenario {self.scenario!r} is unknown; accepted: {sorted(SCENARIOS)}"
            )
        for name in (
            "timesteps",
            "episodes",
            "n_envs",
            "bc_steps",
            "bc_epochs",
            "n_steps",
            "train_eval_episodes",
        ):
            if getattr(self, name) < 1:
                raise ValueError(f"--{name.replace('_', '-')} must be >= 1")
        if not self.overwrite and (self.out / "run" / "checkpoints").exists():
            raise ValueError(f"{self.out / 'run'} exists; pass --overwrite or another --out")


def run_demo(args: Args) -> Path:
    """Run the three steps; returns the report path."""
    from train import evaluate, ppo, report

    run_dir = args.out / "run"
    if args.overwrite and run_dir.exists():
        shutil.rmtree(run_dir)
    t0 = time.time()
    print(f"[1/3] training on {args.scenario} ({args.timesteps} steps) -> {run_dir}", flush=True)
    probe = ppo.Args(scenario=args.scenario, n_envs=args.n_envs)
    slots = args.n_envs * probe.n_agents()
    train_args = ppo.Args(
        scenario=args.scenario,
        timesteps=args.timesteps,
        out=run_dir,
        seed=args.seed,
        n_envs=args.n_envs,
        n_steps=args.n_steps,
        batch_size=min(128, args.n_steps * slots),
        init_from="heuristic",
        bc_steps=args.bc_steps,
        bc_epochs=args.bc_epochs,
        heuristic_hint=args.heuristic_hint,
        learning_rate=args.learning_rate,
        eval_every=max(args.timesteps // 3, 1),
        checkpoint_every=max(args.timesteps // 3, 1),
        eval_episodes=args.train_eval_episodes,
        progress=args.progress,
    )
    train_args.validate()
    ppo.train(train_args)
    t1 = time.time()
    print(f"      done in {t1 - t0:.0f} s", flush=True)
    eval_path = args.out / "eval.json"
    print(f"[2/3] evaluating learned, heuristic, random on {args.episodes} seeds", flush=True)
    eval_args = evaluate.Args(
        agent=(str(run_dir / "policy.pt"), "heuristic", "random"),
        scenario=args.scenario,
        episodes=args.episodes,
        seed=args.eval_seed,
        out=eval_path,
        quiet=True,
    )
    eval_args.validate()
    result = evaluate.evaluate(eval_args)
    for line in evaluate.summary_lines(result):
        print("      " + line, flush=True)
    t2 = time.time()
    print(f"      done in {t2 - t1:.0f} s", flush=True)
    print("[3/3] writing the report", flush=True)
    path = report.write_report(
        report.Args(
            results=(eval_path,),
            runs=(run_dir,),
            out=args.out / "report",
            title=f"ssl-pass demo: {args.scenario}",
        )
    )
    print(f"total {time.time() - t0:.0f} s", flush=True)
    print(f"report: {path}", flush=True)
    return path


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(Args, argv, prog="python -m train.demo")
    run_demo(args)
    return 0


if __name__ == "__main__":
    sys.exit(main())
