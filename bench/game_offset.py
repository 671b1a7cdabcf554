"""Does dynamic interception scoring act within one game? (issue 13 §3)

The global offset of paper §3.3 needs more than ``min_passes`` (10) tracked passes. Statistics
are reset every episode by default, so in the 20–25 s scenarios it practically never acts; this
script plays whole 120 s games with the heuristic team (statistics of the episode only, as by
default) and records, pass by pass, the game time, the success ratio and the scoring-factor
offset the interception rater uses. Writes ``game_offset.json`` and ``game_offset.png`` (offset
over game time, one line per game) to ``--out``.

    python bench/game_offset.py --scenario game_6v6 --games 6 --seed 9000 --out DIR [--persist]

``--persist`` keeps the statistics across the games (``persist_statistics=True``), as a team
keeps them through a match.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import ssl_env
from heuristics.rating.dynamic import DynamicInterceptionConfig, scoring_factor_offset


def play(env: Any, seed: int, time_offset: float = 0.0) -> dict[str, Any]:
    """One game of the heuristic team on ``env``; per tracked pass: time [s] (plus
    ``time_offset``), success ratio and offset of the statistics the rater reads."""
    cfg = DynamicInterceptionConfig()
    _, infos = env.reset(seed=seed)
    times: list[float] = []
    ratios: list[float] = []
    offsets: list[float] = []
    seen = env.pass_statistics.n_passes  # > 0 when the statistics persist across games
    while env.agents:
        actions = {a: infos[a]["heuristic_action"] for a in env.agents}
        _, _, _, _, infos = env.step(actions)
        stats = env.pass_statistics
        while seen < stats.n_passes:
            seen += 1
            times.append(time_offset + float(env.snapshot()["time"]))
            ratios.append(stats.n_successful / stats.n_passes)
            offsets.append(scoring_factor_offset(stats.n_passes, stats.n_successful, cfg))
    duration = float(env.snapshot()["time"])
    return {
        "seed": seed,
        "times": times,
        "ratios": ratios,
        "offsets": offsets,
        "duration": duration,
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scenario", default="game_6v6")
    parser.add_argument("--games", type=int, default=6)
    parser.add_argument("--seed", type=int, default=9000)
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument(
        "--persist",
        action="store_true",
        help="keep the pass statistics across the games (persist_statistics=True): one match "
        "of --games games, times counted from the first",
    )
    args = parser.parse_args(argv)
    if args.games < 1:
        parser.error(f"--games must be >= 1, got {args.games}")
    args.out.mkdir(parents=True, exist_ok=True)  # before the long work
    env = ssl_env.parallel_env(scenario=args.scenario, persist_statistics=args.persist)
    games = []
    clock = 0.0
    for k in range(args.games):
        g = play(env, args.seed + k, clock if args.persist else 0.0)
        clock += g["duration"]
        games.append(g)
        acting = [t for t, o in zip(g["times"], g["offsets"], strict=True) if o != 0.0]
        n = len(g["times"])
        if acting:
            print(
                f"game seed {g['seed']}: {n} tracked passes, final ratio {g['ratios'][-1]:.3f},"
                f" final offset {g['offsets'][-1]:+.3f}, offset acting from {acting[0]:.1f} s",
                flush=True,
            )
        else:
            print(f"game seed {g['seed']}: {n} tracked passes, offset never acts", flush=True)
    env.close()
    (args.out / "game_offset.json").write_text(
        json.dumps({"scenario": args.scenario, "persist": args.persist, "games": games}, indent=1)
    )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4), layout="constrained")
    if args.persist:
        # one match: a single series, the game boundaries dotted
        times = [t for g in games for t in g["times"]]
        axes[0].step(times, [o for g in games for o in g["offsets"]], where="post", marker=".")
        axes[1].plot(times, [r for g in games for r in g["ratios"]], ".-", ms=3)
        end = 0.0
        for g in games:
            end += g["duration"]
            for ax in axes:
                ax.axvline(end, color="0.8", lw=0.6, ls=":")
    else:
        for g in games:
            axes[0].step(g["times"], g["offsets"], where="post", label=f"seed {g['seed']}")
            axes[1].plot(g["times"], g["ratios"], ".-", ms=3)
        axes[0].legend(fontsize=7)
    axes[0].axhline(0.0, color="0.5", lw=0.8)
    axes[0].set(
        xlabel="game time [s]",
        ylabel="scoring-factor offset",
        title=f"{args.scenario}: interception offset"
        + (" (statistics kept across games)" if args.persist else " within each game"),
    )
    axes[1].axhline(DynamicInterceptionConfig().target_ratio, color="0.5", lw=0.8, ls="--")
    axes[1].set(xlabel="game time [s]", ylabel="pass success ratio so far", ylim=(0, 1.05))
    fig.savefig(args.out / "game_offset.png", dpi=110)
    print(args.out / "game_offset.png")


if __name__ == "__main__":
    main()
