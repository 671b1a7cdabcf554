"""Dynamic interception scoring on and off against strong and weak opponents (issues 6, 14 §3).

The paper's claim (§3.3) in both directions: against opponents that intercept more than the
30 % the target ratio allows, dynamic scoring should make the phase selector's passes safer
(success up towards 70 %); against opponents that intercept nothing, riskier (success down
towards 70 %, more goals or territory).

For every opponent arm (``--opponents``: a preset of ``ssl_env.scenarios.OPPONENT_PRESETS``
such as ``strong``, or a profile name such as ``passive`` that every non-keeper opponent
plays) the heuristic team (the TIGERs phase selector, ``info["heuristic_action"]``) plays two
envs side by side, one with dynamic scoring and one without, episode ``k`` of both on seed
``SEED + k`` (paired seeds), the pass statistics persisting across the episodes of each env
(``persist_statistics=True``, one long "game" per env). Episodes are played until both envs
have tracked at least ``--min-passes`` passes (or ``--max-episodes``).

Printed and written (``adaptation_<arm>.json`` after every ``--save-every`` episodes, so a run
cut short still leaves its data; ``adaptation_<arm>.png``: success ratio of both envs and the
dynamic env's global offset over passes played): per env the pass success ratio (Wilson 95 %
interval), goals per episode (t interval) and the final offset; per arm the paired differences
(dynamic − static) of the per-episode success ratio (paired bootstrap of the ratio of sums over
episodes) and of goals per episode (paired t).

Run: ``python bench/adaptation.py --scenario attack_4v3 --opponents strong passive
--min-passes 300 --out docs/img/adaptation_4v3``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path
from typing import Any

os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # `train` runs from the checkout

import numpy as np

import ssl_env
from heuristics.rating.dynamic import DynamicInterceptionConfig, scoring_factor_offset
from ssl_env.scenarios import OPPONENT_PRESETS
from train.evaluate import env_overrides
from train.stats import paired_difference, paired_ratio_difference, t_interval, wilson_interval


def arm_overrides(scenario: str, opponent: str, dynamic: bool, speed: float | None) -> Any:
    """Env overrides for one env of an arm: ``opponent`` is a preset name or a profile name."""
    extra: dict[str, Any] = {} if speed is None else {"opponent_speed": speed}
    preset = opponent if opponent in OPPONENT_PRESETS else None
    return env_overrides(
        scenario,
        opponent_profile=None if preset else opponent,
        dynamic_scoring=dynamic,
        persist_statistics=True,
        extra=extra,
        opponent_preset=preset,
    )


class _Run:
    """One env of an arm and the series it records."""

    def __init__(self, scenario: str, opponent: str, dynamic: bool, speed: float | None) -> None:
        self.dynamic = dynamic
        self.env = ssl_env.parallel_env(
            scenario=scenario, **arm_overrides(scenario, opponent, dynamic, speed)
        )
        self.cfg = DynamicInterceptionConfig()
        self.ratio_series: list[float] = []
        self.offset_series: list[float] = []
        self.goals: list[float] = []
        self.passes: list[int] = []
        self.successes: list[int] = []

    def play(self, seed: int) -> None:
        env = self.env
        _, infos = env.reset(seed=seed)
        before = (env.pass_statistics.n_passes, env.pass_statistics.n_successful)
        episode_goals = 0.0
        seen = before[0]
        while env.agents:
            actions = {a: infos[a]["heuristic_action"] for a in env.agents}
            _, _, _, _, infos = env.step(actions)
            for info in infos.values():
                episode_goals = float(info.get("stats", {}).get("goals", episode_goals))
                break
            stats = env.pass_statistics
            while seen < stats.n_passes:
                seen += 1
                self.ratio_series.append(stats.n_successful / stats.n_passes)
                self.offset_series.append(
                    scoring_factor_offset(stats.n_passes, stats.n_successful, self.cfg)
                    if self.dynamic
                    else 0.0
                )
        stats = env.pass_statistics
        self.goals.append(episode_goals)
        self.passes.append(stats.n_passes - before[0])
        self.successes.append(stats.n_successful - before[1])

    def result(self) -> dict[str, Any]:
        stats = self.env.pass_statistics
        return {
            "dynamic_scoring": self.dynamic,
            "episodes": len(self.goals),
            "n_passes": stats.n_passes,
            "n_successful": stats.n_successful,
            "ratio_series": self.ratio_series,
            "offset_series": self.offset_series,
            "goals": self.goals,
            "passes_per_episode": self.passes,
            "successes_per_episode": self.successes,
            "zone_total": stats.zone_total.tolist(),
            "zone_successful": stats.zone_successful.tolist(),
            "outcomes": dict(stats.outcomes),
        }


def summarise(run: dict[str, Any]) -> dict[str, Any]:
    """Success ratio with its Wilson interval, goals per episode with a t interval."""
    w = wilson_interval(run["n_successful"], run["n_passes"])
    t = t_interval(np.array(run["goals"], dtype=float))
    return {
        "dynamic_scoring": run["dynamic_scoring"],
        "episodes": run["episodes"],
        "passes": run["n_passes"],
        "success_ratio": run["n_successful"] / max(run["n_passes"], 1),
        "success_ci": (w.ci_low, w.ci_high),
        "goals_per_episode": (t.mean, t.ci_low, t.ci_high),
        "final_offset": run["offset_series"][-1] if run["offset_series"] else 0.0,
    }


def compare(dyn: dict[str, Any], static: dict[str, Any], seed: int = 0) -> dict[str, Any]:
    """Paired (same seeds) differences dynamic − static: success ratio and goals per episode."""
    n = min(len(dyn["goals"]), len(static["goals"]))
    success = paired_ratio_difference(
        np.array(dyn["successes_per_episode"][:n], dtype=float),
        np.array(dyn["passes_per_episode"][:n], dtype=float),
        np.array(static["successes_per_episode"][:n], dtype=float),
        np.array(static["passes_per_episode"][:n], dtype=float),
        np.random.default_rng(seed),
        metric="pass_success_ratio",
        a="dynamic",
        b="static",
    )
    goals = paired_difference(
        np.array(dyn["goals"][:n], dtype=float),
        np.array(static["goals"][:n], dtype=float),
        metric="goals_per_episode",
        a="dynamic",
        b="static",
    )
    return {
        "episodes": n,
        "success_difference": (
            success.difference.mean,
            success.difference.ci_low,
            success.difference.ci_high,
        ),
        "success_verdict": success.verdict,
        "goals_difference": (
            goals.difference.mean,
            goals.difference.ci_low,
            goals.difference.ci_high,
        ),
        "goals_verdict": goals.verdict,
    }


def plot(arm: dict[str, Any], out: Path) -> Path:
    """Success ratio (both envs) and the dynamic env's global offset over passes played."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for r in arm["runs"]:
        on = r["dynamic_scoring"]
        label = f"dynamic scoring {'on' if on else 'off'} ({r['n_passes']} passes)"
        x = np.arange(1, len(r["ratio_series"]) + 1)
        axes[0].plot(x, r["ratio_series"], "-" if on else "--", label=label)
        if on:
            axes[1].plot(x, r["offset_series"], "-", label=label)
    axes[0].axhline(0.7, color="grey", lw=0.8)
    axes[0].set(xlabel="passes played", ylabel="success ratio (cumulative)", ylim=(0, 1.03))
    axes[0].set_title(f"{arm['scenario']} vs {arm['opponent']}: pass success (target 0.7, grey)")
    axes[0].legend(fontsize=8)
    axes[1].axhline(0.0, color="grey", lw=0.8)
    axes[1].set(xlabel="passes played", ylabel="scoring-factor offset", ylim=(-0.32, 0.32))
    axes[1].set_title("global interception offset (spec §9.4)")
    if any(r["dynamic_scoring"] for r in arm["runs"]):
        axes[1].legend(fontsize=8)
    fig.tight_layout()
    path = out / f"adaptation_{arm['opponent']}.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def run_arm(
    scenario: str,
    opponent: str,
    seed: int,
    min_passes: int,
    max_episodes: int,
    out: Path,
    save_every: int = 25,
    speed: float | None = None,
    dynamic: tuple[bool, ...] = (True, False),
) -> dict[str, Any]:
    """Play the dynamic and the static env of one arm on paired seeds (or only those of
    ``dynamic``); write JSON and PNG."""
    if not dynamic:
        raise ValueError("dynamic must name at least one of True (on) and False (off)")
    runs = [_Run(scenario, opponent, d, speed) for d in dynamic]
    arm: dict[str, Any] = {"scenario": scenario, "opponent": opponent, "seed": seed}
    if speed is not None:
        arm["opponent_speed"] = speed
    path = out / f"adaptation_{opponent}.json"
    k = 0
    while k < max_episodes and min(r.env.pass_statistics.n_passes for r in runs) < min_passes:
        for r in runs:
            r.play(seed + k)
        k += 1
        if k % save_every == 0:
            arm["runs"] = [r.result() for r in runs]
            path.write_text(json.dumps(arm))
            n = {r.dynamic: r.env.pass_statistics.n_passes for r in runs}
            print(f"{opponent}: {k} episodes, passes (dynamic on: count) {n}", flush=True)
    arm["runs"] = [r.result() for r in runs]
    for r in runs:
        r.env.close()
    arm["summary"] = [summarise(r) for r in arm["runs"]]
    if len(runs) == 2:
        arm["comparison"] = compare(arm["runs"][0], arm["runs"][1])
    path.write_text(json.dumps(arm))
    plot(arm, out)
    return arm


def merge(paths: list[Path], out: Path) -> dict[str, Any]:
    """One arm from single-env runs of it played in separate processes (``--dynamic on`` and
    ``--dynamic off``: same scenario, opponent and seed, so episode ``k`` of both is seed
    ``SEED + k``, as in a paired run). Each env is summarised over all its episodes; the paired
    comparison uses the episodes both played. Writes ``adaptation_<arm>.json`` and ``.png``."""
    parts = [json.loads(Path(p).read_text()) for p in paths]
    keys = {(a["scenario"], a["opponent"], a["seed"], a.get("opponent_speed")) for a in parts}
    if len(keys) != 1:
        raise ValueError(f"--merge needs runs of one arm (scenario, opponent, seed), got {keys}")
    runs = sorted((r for a in parts for r in a["runs"]), key=lambda r: not r["dynamic_scoring"])
    if [r["dynamic_scoring"] for r in runs] != [True, False]:
        raise ValueError("--merge needs exactly one dynamic-on and one dynamic-off run")
    arm = {k: v for k, v in parts[0].items() if k not in ("runs", "summary", "comparison")}
    arm["runs"] = runs
    arm["summary"] = [summarise(r) for r in runs]
    arm["comparison"] = compare(runs[0], runs[1])
    out.mkdir(parents=True, exist_ok=True)
    (out / f"adaptation_{arm['opponent']}.json").write_text(json.dumps(arm))
    plot(arm, out)
    return arm


def report(arm: dict[str, Any]) -> None:
    """Print one arm's summary lines."""
    for s in arm["summary"]:
        lo, hi = s["success_ci"]
        g = s["goals_per_episode"]
        print(
            f"{arm['opponent']:12s} dynamic {'on ' if s['dynamic_scoring'] else 'off'}: "
            f"{s['episodes']} episodes, {s['passes']:5d} passes, success {s['success_ratio']:.3f} "
            f"[{lo:.3f}, {hi:.3f}], goals/episode {g[0]:.3f} [{g[1]:.3f}, {g[2]:.3f}], "
            f"final offset {s['final_offset']:+.3f}",
            flush=True,
        )
    if "comparison" not in arm:
        return
    c = arm["comparison"]
    sd, gd = c["success_difference"], c["goals_difference"]
    print(
        f"{arm['opponent']:12s} dynamic - static ({c['episodes']} paired episodes): success "
        f"{sd[0]:+.3f} [{sd[1]:+.3f}, {sd[2]:+.3f}] ({c['success_verdict']}), goals/episode "
        f"{gd[0]:+.3f} [{gd[1]:+.3f}, {gd[2]:+.3f}] ({c['goals_verdict']})",
        flush=True,
    )


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--scenario", default="attack_4v3")
    parser.add_argument(
        "--opponents",
        "--profiles",
        nargs="+",
        default=["strong", "passive"],
        help="arms: opponent presets (e.g. strong) or profiles every non-keeper plays",
    )
    parser.add_argument("--min-passes", type=int, default=300)
    parser.add_argument(
        "--dynamic",
        nargs="+",
        choices=("on", "off"),
        default=["on", "off"],
        help="which envs an arm plays: dynamic scoring on, off or both (paired)",
    )
    parser.add_argument("--max-episodes", type=int, default=5000)
    parser.add_argument(
        "--episodes",
        type=int,
        default=None,
        help="play exactly this many episodes per env instead (no --min-passes rule)",
    )
    parser.add_argument("--seed", type=int, default=7000)
    parser.add_argument("--save-every", type=int, default=25)
    parser.add_argument("--out", default="out/adaptation")
    parser.add_argument(
        "--opponent-speed",
        type=float,
        default=None,
        help="scale of the opponents' speed and acceleration limits (default: the arm's own)",
    )
    parser.add_argument(
        "--merge",
        nargs=2,
        metavar="JSON",
        help="instead of playing: merge a dynamic-on and a dynamic-off run of one arm into --out",
    )
    args = parser.parse_args(argv)
    if args.merge:
        report(merge([Path(p) for p in args.merge], Path(args.out)))
        return
    if args.episodes is not None:
        if args.episodes < 1:
            parser.error("--episodes must be >= 1")
        args.max_episodes, args.min_passes = args.episodes, sys.maxsize
    if args.min_passes < 1 or args.max_episodes < 1 or args.save_every < 1:
        parser.error("--min-passes, --max-episodes and --save-every must be >= 1")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for opponent in args.opponents:
        arm = run_arm(
            args.scenario,
            opponent,
            args.seed,
            args.min_passes,
            args.max_episodes,
            out,
            args.save_every,
            args.opponent_speed,
            tuple(d == "on" for d in dict.fromkeys(args.dynamic)),
        )
        report(arm)
    print(f"wrote {out}/adaptation_<arm>.json and .png")


if __name__ == "__main__":
    main()
