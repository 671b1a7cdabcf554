"""Dynamic interception scoring on and off against two opponent profiles (issue 6 proof).

The heuristic team (the TIGERs phase selector, ``info["heuristic_action"]``) plays ``--episodes``
episodes per configuration on the same seeds, with the pass statistics persisting across episodes
(``persist_statistics=True``), against every non-keeper opponent playing ``interceptor`` or
``passive``, once with dynamic scoring and once without. It prints, per configuration, the pass
success ratio (Wilson 95 % interval), goals per episode (t interval) and the final scoring-factor
offset, and writes ``adaptation.json``, ``adaptation.png`` (success ratio and offset over passes
played) and ``zones.png`` (origin zone x target zone success rates).

Run: ``python bench/adaptation.py --episodes 150 --out docs/img``.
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
from heuristics.zones import OffensiveZone
from train.evaluate import env_overrides
from train.stats import t_interval, wilson_interval


def run(
    scenario: str,
    profile: str,
    dynamic: bool,
    episodes: int,
    seed: int,
    opponent_speed: float = 1.0,
) -> dict[str, Any]:
    """Play the heuristic team; return per-pass series and totals."""
    overrides = env_overrides(
        scenario,
        opponent_profile=profile,
        dynamic_scoring=dynamic,
        persist_statistics=True,
        extra={"opponent_speed": opponent_speed},
    )
    env = ssl_env.parallel_env(scenario=scenario, **overrides)
    cfg = DynamicInterceptionConfig()
    ratio_series: list[float] = []
    offset_series: list[float] = []
    goals: list[float] = []
    seen = 0
    for k in range(episodes):
        _, infos = env.reset(seed=seed + k)
        episode_goals = 0.0
        while env.agents:
            actions = {a: infos[a]["heuristic_action"] for a in env.agents}
            _, _, _, _, infos = env.step(actions)
            for info in infos.values():
                episode_goals = float(info.get("stats", {}).get("goals", episode_goals))
                break
            stats = env.pass_statistics
            while seen < stats.n_passes:
                seen += 1
                ratio_series.append(stats.n_successful / stats.n_passes)
                offset_series.append(
                    scoring_factor_offset(stats.n_passes, stats.n_successful, cfg)
                    if dynamic
                    else 0.0
                )
        goals.append(episode_goals)
    stats = env.pass_statistics
    env.close()
    return {
        "scenario": scenario,
        "profile": profile,
        "dynamic_scoring": dynamic,
        "episodes": episodes,
        "seed": seed,
        "n_passes": stats.n_passes,
        "n_successful": stats.n_successful,
        "ratio_series": ratio_series,
        "offset_series": offset_series,
        "goals": goals,
        "zone_total": stats.zone_total.tolist(),
        "zone_successful": stats.zone_successful.tolist(),
        "outcomes": dict(stats.outcomes),
    }


def summarise(result: dict[str, Any]) -> dict[str, Any]:
    """Success ratio with its Wilson interval, goals per episode with a t interval."""
    w = wilson_interval(result["n_successful"], result["n_passes"])
    t = t_interval(np.array(result["goals"], dtype=float))
    lo, hi = w.ci_low, w.ci_high
    g = (t.mean, t.ci_low, t.ci_high)
    return {
        "profile": result["profile"],
        "dynamic_scoring": result["dynamic_scoring"],
        "passes": result["n_passes"],
        "success_ratio": result["n_successful"] / max(result["n_passes"], 1),
        "success_ci": (lo, hi),
        "goals_per_episode": g,
        "final_offset": result["offset_series"][-1] if result["offset_series"] else 0.0,
    }


def plot(results: list[dict[str, Any]], out: Path) -> None:
    """Success ratio and offset over passes played; zone heat maps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for r in results:
        style = "-" if r["dynamic_scoring"] else "--"
        label = f"{r['profile']}, dynamic {'on' if r['dynamic_scoring'] else 'off'}"
        x = np.arange(1, len(r["ratio_series"]) + 1)
        axes[0].plot(x, r["ratio_series"], style, label=label)
        if r["dynamic_scoring"]:
            axes[1].plot(x, r["offset_series"], style, label=label)
    axes[0].axhline(0.7, color="grey", lw=0.8)
    axes[0].set(xlabel="passes played", ylabel="success ratio (cumulative)", ylim=(0, 1))
    axes[0].set_title("pass success ratio (target 0.7, grey)")
    axes[0].legend(fontsize=8)
    axes[1].set(xlabel="passes played", ylabel="scoring-factor offset", ylim=(-0.32, 0.32))
    axes[1].set_title("dynamic interception offset (spec §9.4)")
    axes[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "adaptation.png", dpi=110)
    plt.close(fig)

    dyn = [r for r in results if r["dynamic_scoring"]]
    fig, axes = plt.subplots(1, len(dyn), figsize=(6.5 * len(dyn), 5.5), squeeze=False)
    names = [z.name.lower().replace("_", " ") for z in OffensiveZone]
    for ax, r in zip(axes[0], dyn, strict=True):
        total = np.array(r["zone_total"], dtype=float)
        succ = np.array(r["zone_successful"], dtype=float)
        rate = np.where(total > 0, succ / np.maximum(total, 1), np.nan)
        im = ax.imshow(rate, vmin=0, vmax=1, cmap="RdYlGn")
        for i in range(total.shape[0]):
            for j in range(total.shape[1]):
                if total[i, j] > 0:
                    ax.text(
                        j,
                        i,
                        f"{int(succ[i, j])}/{int(total[i, j])}",
                        ha="center",
                        va="center",
                        fontsize=6,
                    )
        ax.set_xticks(range(len(names)), names, rotation=70, fontsize=7)
        ax.set_yticks(range(len(names)), names, fontsize=7)
        ax.set(xlabel="target zone", ylabel="origin zone")
        ax.set_title(f"pass success by zone pair vs {r['profile']} ({r['n_passes']} passes)")
        fig.colorbar(im, ax=ax, fraction=0.046)
    fig.tight_layout()
    fig.savefig(out / "zones.png", dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--scenario", default="keepaway_3v2")
    parser.add_argument("--profiles", nargs="+", default=["interceptor", "passive"])
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--seed", type=int, default=7000)
    parser.add_argument("--out", default="out/adaptation")
    parser.add_argument(
        "--opponent-speed",
        type=float,
        default=1.0,
        help="scale of the opponents' speed and acceleration limits (stronger interceptors > 1)",
    )
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error("--episodes must be >= 1")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = []
    for profile in args.profiles:
        for dynamic in (True, False):
            r = run(args.scenario, profile, dynamic, args.episodes, args.seed, args.opponent_speed)
            results.append(r)
            s = summarise(r)
            lo, hi = s["success_ci"]
            g = s["goals_per_episode"]
            print(
                f"{profile:12s} dynamic {'on ' if dynamic else 'off'}: {s['passes']:5d} passes, "
                f"success {s['success_ratio']:.3f} [{lo:.3f}, {hi:.3f}], goals/episode "
                f"{g[0]:.3f} [{g[1]:.3f}, {g[2]:.3f}], final offset {s['final_offset']:+.3f}",
                flush=True,
            )
    (out / "adaptation.json").write_text(json.dumps(results))
    plot(results, out)
    print(f"wrote {out / 'adaptation.json'}, {out / 'adaptation.png'}, {out / 'zones.png'}")


if __name__ == "__main__":
    main()
