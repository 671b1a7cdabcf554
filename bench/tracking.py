"""Pass tracker accuracy against the simulator's ground truth (issue 6).

Usage::

    python bench/tracking.py                        # pass_3v2 and attack_4v3, >= 1000 passes
    python bench/tracking.py --passes 200 --scenario pass_3v2

Plays the heuristic team (``info["heuristic_action"]``) and collects, per step, the env's
ground-truth pass records (``info[agent]["pass_events"]``: what the simulator saw) and the
tracker's records (``info[agent]["tracked_passes"]``: :class:`heuristics.tracking.PassTracker`
on the observed ball alone). A tracked record is paired with the ground-truth pass whose kick
time is closest (within ``--max-dt`` seconds). Printed per kick type (straight / chip, by the
ground truth):

* detected: fraction of ground-truth passes with a tracked record;
* matched-plan accuracy: paired records whose plan has the ground truth's receiver, kick type
  and target (within 1 cm);
* success-label accuracy: paired records whose success/failure equals the ground truth's;
* confusion matrix: ground truth success / failure × tracked success / failure / not detected.
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

import ssl_env


def collect(
    scenario: str, passes: int, seed: int
) -> list[tuple[dict[str, Any], dict[str, Any] | None]]:
    """Play until ``passes`` ground-truth passes; returns (ground truth, paired tracked or None)."""
    env = ssl_env.parallel_env(scenario)
    pairs: list[tuple[dict[str, Any], dict[str, Any] | None]] = []
    episode = 0
    while len(pairs) < passes:
        _, infos = env.reset(seed=seed + episode)
        episode += 1
        truth: list[dict[str, Any]] = []
        tracked: list[dict[str, Any]] = []
        while env.agents:
            actions = {a: infos[a]["heuristic_action"] for a in env.agents}
            _, _, _, _, infos = env.step(actions)
            info = next(iter(infos.values()))
            truth += info["pass_events"]
            tracked += info["tracked_passes"]
        pairs += pair(truth, tracked)
    return pairs


def pair(
    truth: list[dict[str, Any]], tracked: list[dict[str, Any]], max_dt: float = 0.1
) -> list[tuple[dict[str, Any], dict[str, Any] | None]]:
    """Pair each ground-truth pass with the unused tracked record closest in kick time."""
    used: set[int] = set()
    out: list[tuple[dict[str, Any], dict[str, Any] | None]] = []
    times = np.array([t["kick_time"] for t in tracked]) if tracked else np.zeros(0)
    for g in truth:
        best = None
        if times.size:
            dt = np.abs(times - g["kick_time"])
            dt[list(used)] = np.inf
            k = int(np.argmin(dt))
            if dt[k] <= max_dt:
                best = k
                used.add(k)
        out.append((g, None if best is None else tracked[best]))
    return out


def _same_plan(g: dict[str, Any], t: dict[str, Any]) -> bool:
    p = g["pass"]
    if p is None:
        return t["receiver"] == g["receiver"] and t["kick"] == g["kick"]
    return bool(
        t["receiver"] == p.receiver
        and t["kick"] == p.kick.name
        and np.hypot(t["target"][0] - p.target[0], t["target"][1] - p.target[1]) < 0.01
    )


def table(pairs: list[tuple[dict[str, Any], dict[str, Any] | None]]) -> dict[str, Any]:
    """Accuracy figures per kick type (see the module docstring)."""
    out: dict[str, Any] = {}
    for kick in ("STRAIGHT", "CHIP"):
        sel = [(g, t) for g, t in pairs if g["kick"] == kick]
        found = [(g, t) for g, t in sel if t is not None]
        confusion = {
            f"gt_{a}": {"tracked_success": 0, "tracked_failure": 0, "not_detected": 0}
            for a in ("success", "failure")
        }
        for g, t in sel:
            row = confusion["gt_success" if g["outcome"] == "success" else "gt_failure"]
            if t is None:
                row["not_detected"] += 1
            else:
                row["tracked_success" if t["outcome"] == "success" else "tracked_failure"] += 1
        n = max(len(found), 1)
        out[kick.lower()] = {
            "passes": len(sel),
            "detected": len(found) / max(len(sel), 1),
            "matched_plan_accuracy": sum(_same_plan(g, t) for g, t in found) / n,
            "success_label_accuracy": sum(
                (g["outcome"] == "success") == (t["outcome"] == "success") for g, t in found
            )
            / n,
            "confusion": confusion,
        }
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", action="append", help="default: pass_3v2 and attack_4v3")
    parser.add_argument("--passes", type=int, default=1000, help="passes per scenario")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    for scenario in args.scenario or ["pass_3v2", "attack_4v3"]:
        result = table(collect(scenario, args.passes, args.seed))
        print(json.dumps({"scenario": scenario, **result}, indent=1))


if __name__ == "__main__":
    main()
