"""What re-planning the prepared pass (``replan_hz``, issue 13 §2) does to the heuristic team.

Usage::

    python bench/replan.py --episodes 200 --seed 0 --out out/replan.json

For each case (pass_3v2, attack_4v3, attack_4v3 with ``opponent_preset="strong"``) the
heuristic team plays the same seeds with ``replan_hz`` 0 and 20 (episode k: seed SEED + k, the
two settings interleaved episode by episode so machine load hits both alike). Reported per
setting: pass success rate (Wilson interval), goals per episode (t interval), passes kicked
and aborted per episode, decision steps per episode, and the CPU time (``time.process_time``)
per episode and per decision step; per case the paired differences 20 − 0 of
``train.evaluate.compare`` (paired t / paired bootstrap). Raw records go to ``--out``.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np

import ssl_env
from agents import HeuristicAgent
from agents.team import Team, run_episode
from train import stats
from train.evaluate import aggregate, compare, episode_record

CASES: dict[str, tuple[str, dict[str, Any]]] = {
    "pass_3v2": ("pass_3v2", {}),
    "attack_4v3": ("attack_4v3", {}),
    "attack_4v3_strong": ("attack_4v3", {"opponent_preset": "strong"}),
}
SETTINGS = (0.0, 20.0)


def play(env: Any, seed: int) -> dict[str, Any]:
    """One heuristic episode: its ``train.evaluate`` record plus aborts and CPU time [s]."""
    t0 = time.process_time()
    result = run_episode(env, Team(HeuristicAgent.for_env(env)), seed=seed)
    cpu = time.process_time() - t0
    record = episode_record(result, seed)
    record["aborted"] = sum(
        next(iter(infos.values()))["events"].count("pass_aborted")
        for infos in result.infos
        if infos
    )
    record["cpu"] = cpu  # CPU time of the whole episode (env, agent, team loop) [s]
    return record


def run_case(scenario: str, overrides: dict[str, Any], seeds: list[int]) -> dict[str, Any]:
    envs = {hz: ssl_env.parallel_env(scenario, replan_hz=hz, **overrides) for hz in SETTINGS}
    records: dict[float, list[dict[str, Any]]] = {hz: [] for hz in SETTINGS}
    for hz in SETTINGS:  # warm-up (compiled kernels, caches), not counted
        play(envs[hz], seeds[0] + 10_000)
    for seed in seeds:
        for hz in SETTINGS:
            records[hz].append(play(envs[hz], seed))
    out: dict[str, Any] = {"settings": {}}
    for hz in SETTINGS:
        recs = records[hz]
        metrics = {k: v.to_json() for k, v in aggregate(recs).items()}
        cpu = sum(r["cpu"] for r in recs)
        steps = sum(r["steps"] for r in recs)
        simulated = sum(r["duration"] for r in recs)
        out["settings"][str(hz)] = {
            "metrics": metrics,
            "aborted_per_episode": stats.t_interval([float(r["aborted"]) for r in recs]).to_json(),
            "aborted_per_pass": sum(r["aborted"] for r in recs)
            / max(1, sum(r["pass_attempts"] + r["aborted"] for r in recs)),
            "cpu_per_episode": cpu / len(recs),
            "steps_per_episode": steps / len(recs),
            "decision_steps_per_cpu_second": steps / cpu,
            "simulated_seconds_per_cpu_second": simulated / cpu,
            "episodes": recs,
        }
    rng = np.random.default_rng(0)
    out["comparisons"] = compare("replan_20", records[20.0], "replan_0", records[0.0], rng)
    return out


def table(results: dict[str, Any]) -> list[str]:
    lines = [
        "| case | replan_hz | pass success | goals / ep | passes / ep | aborted / ep "
        "| steps / ep | CPU s / ep | steps / CPU s | sim s / CPU s |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for case, res in results.items():
        for hz, s in res["settings"].items():
            m = s["metrics"]
            ps, g, pa = (
                m["pass_success_rate"],
                m["goals_per_episode"],
                m["pass_attempts_per_episode"],
            )
            ab = s["aborted_per_episode"]
            lines.append(
                f"| {case} | {float(hz):g} | {ps['mean']:.3f} [{ps['ci_low']:.3f}, "
                f"{ps['ci_high']:.3f}] | {g['mean']:.3f} [{g['ci_low']:.3f}, {g['ci_high']:.3f}] "
                f"| {pa['mean']:.2f} | {ab['mean']:.2f} | {s['steps_per_episode']:.1f} "
                f"| {s['cpu_per_episode']:.2f} | {s['decision_steps_per_cpu_second']:.1f} "
                f"| {s['simulated_seconds_per_cpu_second']:.1f} |"
            )
    lines.append("")
    lines.append("| case | metric | 20 − 0 | 95 % interval | verdict |")
    lines.append("|---|---|---|---|---|")
    for case, res in results.items():
        for c in res["comparisons"]:
            if c["metric"] not in ("pass_success_rate", "goals_per_episode", "return"):
                continue
            d = c["difference"]
            lines.append(
                f"| {case} | {c['metric']} | {d['mean']:+.3f} | [{d['ci_low']:+.3f}, "
                f"{d['ci_high']:+.3f}] | {c['verdict'] or 'no difference shown'} |"
            )
    return lines


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cases", nargs="+", default=list(CASES), choices=list(CASES))
    parser.add_argument("--out", type=Path, default=Path("out/replan.json"))
    args = parser.parse_args(argv)
    seeds = [args.seed + k for k in range(args.episodes)]
    results = {}
    for case in args.cases:
        scenario, overrides = CASES[case]
        results[case] = run_case(scenario, overrides, seeds)
        print(f"{case} done", flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(results, indent=1, default=str) + "\n")
    print("\n".join(table(results)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
