"""Goal difference of the TIGERs team (blue) per opponents mode over paired seeds (issue 14).

Every agent of both teams plays its ``heuristic_action`` (with ``--opponents agents`` the
yellow agents too), so ``heuristic`` and ``agents`` are the TIGERs team against itself through
the two code paths. Kick-offs alternate by seed parity (even seed: blue kicks off).

    PYTHONPATH=$PWD python bench/game_modes.py --scenario game_6v6 --opponents scripted \
        heuristic agents --episodes 40 --time 60 --out out/game_modes.json

Prints per mode: blue goals, conceded and goal difference per episode (95 % t intervals),
blue pass success (Wilson), the goal difference for blue's and yellow's kick-offs, CPU s.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import ssl_env
from train.stats import t_interval, wilson_interval


def play(scenario: str, mode: str, seed: int, length: float) -> dict[str, Any]:
    """One episode; blue's final stats."""
    env = ssl_env.parallel_env(
        scenario, opponents=mode, kickoff_team="alternate", max_episode_time=length
    )
    _, infos = env.reset(seed=seed)
    stats: dict[str, float] = {}
    while env.agents:
        actions = {a: infos[a]["heuristic_action"] for a in env.agents}
        _, _, _, _, infos = env.step(actions)
        stats = dict(infos["blue_0"]["stats"])
    return {"seed": seed, **stats}


def _fmt(values: Sequence[float]) -> str:
    s = t_interval(np.asarray(values, dtype=np.float64))
    return f"{s.mean:+.2f} [{s.ci_low:+.2f}, {s.ci_high:+.2f}]"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="game_6v6")
    parser.add_argument("--opponents", nargs="+", default=["scripted", "heuristic", "agents"])
    parser.add_argument("--seeds", type=int, default=0, help="first seed")
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--time", type=float, default=60.0, help="episode length [s]")
    parser.add_argument("--out", type=Path, default=None)
    parser.add_argument("--log", type=Path, default=None, help="JSON lines, one per episode")
    args = parser.parse_args(argv)
    results: dict[str, Any] = {}
    for mode in args.opponents:
        t0 = time.process_time()
        eps = []
        for seed in range(args.seeds, args.seeds + args.episodes):
            eps.append(play(args.scenario, mode, seed, args.time))
            if args.log is not None:  # one line per episode: partial runs stay usable
                with args.log.open("a") as log:
                    log.write(json.dumps({"mode": mode, **eps[-1]}) + "\n")
        cpu = time.process_time() - t0
        goals = [e["goals"] for e in eps]
        conceded = [e["conceded"] for e in eps]
        diff = [g - c for g, c in zip(goals, conceded, strict=True)]
        att = int(sum(e["passes_attempted"] for e in eps))
        done = int(sum(e["passes_completed"] for e in eps))
        ps = wilson_interval(done, att)
        blue_ko = [d for d, e in zip(diff, eps, strict=True) if e["seed"] % 2 == 0]
        yellow_ko = [d for d, e in zip(diff, eps, strict=True) if e["seed"] % 2 == 1]
        print(
            f"| `{mode}` | {len(eps)} | {_fmt(goals)} | {_fmt(conceded)} | **{_fmt(diff)}** | "
            f"{ps.mean:.3f} [{ps.ci_low:.3f}, {ps.ci_high:.3f}] ({done} / {att}) | "
            f"{np.mean(blue_ko):+.2f} / {np.mean(yellow_ko):+.2f} | {cpu:.0f} |",
            flush=True,
        )
        results[mode] = {"episodes": eps, "cpu_s": cpu}
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(results, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
