"""The cost of the two-team modes: ``opponents="scripted"`` vs ``"heuristic"`` vs ``"agents"``.

Usage::

    python bench/teams_speed.py                      # game_6v6, 3 rounds of 4 episodes
    python bench/teams_speed.py --scenario game_11v11 --rounds 2 --episodes 2 --time 20

Every agent plays its ``info[agent]["heuristic_action"]`` (with ``"agents"`` also yellow's:
the TIGERs team on both sides, chosen through the agents' interface). The modes run in one
process, interleaved per round (order rotating), on the same seeds, and the figures are per
second of CPU time (``time.process_time``), so the machine's load hits all alike. Printed per
mode (medians over the rounds): decision steps per CPU second, simulated seconds per CPU
second, decision steps per simulated second, pipeline runs per decision step (blue's plus
yellow's) and the CPU time ratio to ``scripted`` for the same simulated time.
"""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import ssl_env

MODES = ("scripted", "heuristic", "agents")


def run(scenario: str, mode: str, seeds: list[int], episode_time: float) -> dict[str, float]:
    """Play one episode per seed; CPU seconds, decision steps, simulated seconds, pipeline runs."""
    env = ssl_env.parallel_env(scenario, opponents=mode, max_episode_time=episode_time)
    steps = 0
    sim_time = 0.0
    cpu = 0.0
    for seed in seeds:
        t0 = time.process_time()
        _, infos = env.reset(seed=seed)
        info: dict[str, Any] = {}
        while env.agents:
            _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
            steps += 1
            info = infos["blue_0"]
        cpu += time.process_time() - t0
        sim_time += float(info["time"])
    team = env.yellow_team
    runs = env.decision_count + (0 if team is None else team.decisions)
    return {"cpu": cpu, "steps": steps, "sim": sim_time, "pipeline_runs": runs}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="game_6v6")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--episodes", type=int, default=4)
    parser.add_argument("--time", type=float, default=30.0, help="max_episode_time [s]")
    args = parser.parse_args()
    seeds = list(range(args.episodes))
    run(args.scenario, "agents", [99], 3.0)  # warm-up: numba caches, imports
    results: dict[str, list[dict[str, float]]] = {m: [] for m in MODES}
    for r in range(args.rounds):
        order = MODES[r % 3 :] + MODES[: r % 3]
        for mode in order:
            results[mode].append(run(args.scenario, mode, seeds, args.time))
    print(f"{args.scenario}, {args.rounds} rounds x {args.episodes} episodes of {args.time} s")
    print(
        f"{'mode':10s} {'steps/cpu s':>12s} {'sim s/cpu s':>12s} {'steps/sim s':>12s} "
        f"{'pipe/step':>10s} {'cpu vs scripted':>16s}"
    )
    base = statistics.median(x["cpu"] / x["sim"] for x in results["scripted"])
    for mode in MODES:
        rs = results[mode]
        sps = statistics.median(x["steps"] / x["cpu"] for x in rs)
        sim = statistics.median(x["sim"] / x["cpu"] for x in rs)
        per_sim = statistics.median(x["steps"] / x["sim"] for x in rs)
        pipe = statistics.median(x["pipeline_runs"] / x["steps"] for x in rs)
        ratio = statistics.median(x["cpu"] / x["sim"] for x in rs) / base
        print(f"{mode:10s} {sps:12.1f} {sim:12.3f} {per_sim:12.2f} {pipe:10.2f} {ratio:16.2f}")


if __name__ == "__main__":
    main()
