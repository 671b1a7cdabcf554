"""Environment speed: decision steps per second and where the time goes (one core).

Usage::

    python bench/env.py                       # pass_3v2, fixed 0.1 s steps, 600 steps
    python bench/env.py --scenario game_6v6 --decision event --steps 200
    python bench/env.py --cpu --set opponent_markers=none   # stage CPU times; an override

Plays the heuristic team (``info["heuristic_action"]``), resetting when an episode ends, and
prints decision steps/s (per second of this process's CPU time, the one-core figure that other
jobs on a shared machine do not inflate, and of wall time), physics frames/s and the per-stage
split: physics (pymunk frames and rules), opponents (scripted profiles), behaviour (our robots'
skills and the per-frame world snapshots), tracking (the pass tracker on the observed world,
every frame), pipeline (one pass-pipeline run per decision step), observation (slots, features,
masks, heuristic action), other (the env's bookkeeping, resets). Stage times are wall clock
(``env.profile``); with ``--cpu`` they are CPU time of the process instead. The quality bar is
>= 300 decision steps/s for pass_3v2 in fixed mode with the pipeline features.
"""

from __future__ import annotations

import argparse
import ast
import json
import time
from typing import Any

import ssl_env
from ssl_env.env import STAGES


def run(
    scenario: str,
    decision: str,
    steps: int,
    seed: int,
    cpu: bool = False,
    overrides: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Play ``steps`` decision steps; returns the figures (rates, seconds per stage; with
    ``cpu`` the stages are timed with the process CPU clock). ``overrides`` go to
    ``ssl_env.parallel_env``."""
    env = ssl_env.parallel_env(scenario, decision=decision, **(overrides or {}))
    if cpu:
        env.clock = time.process_time
    _, infos = env.reset(seed=seed)
    env.profile = dict.fromkeys(STAGES, 0.0)
    frames0 = env.physics_frames
    episodes = 0
    start, start_cpu = time.perf_counter(), time.process_time()
    frames = 0
    for _ in range(steps):
        actions = {a: infos[a]["heuristic_action"] for a in env.agents}
        _, _, _, _, infos = env.step(actions)
        if not env.agents:
            frames += env.physics_frames - frames0
            episodes += 1
            _, infos = env.reset()
            frames0 = env.physics_frames
    wall = time.perf_counter() - start
    cpu_s = time.process_time() - start_cpu
    frames += env.physics_frames - frames0
    split = {k: v for k, v in env.profile.items() if k != "decide"}
    split["other"] = max((cpu_s if cpu else wall) - sum(split.values()), 0.0)
    return {
        "scenario": scenario,
        "decision": decision,
        "overrides": dict(overrides or {}),
        "steps": steps,
        "episodes_finished": episodes,
        "wall_s": wall,
        "cpu_s": cpu_s,
        "stage_clock": "cpu" if cpu else "wall",
        "steps_per_s": steps / wall,
        "steps_per_cpu_s": steps / cpu_s,
        "frames_per_s": frames / wall,
        "frames_per_step": frames / steps,
        "split_s": split,
    }


def main(argv: list[str] | None = None) -> None:
    """Command line entry point (see the module docstring)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="pass_3v2", choices=sorted(ssl_env.SCENARIOS))
    parser.add_argument("--decision", default="fixed", choices=["event", "fixed"])
    parser.add_argument("--steps", type=int, default=600)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cpu", action="store_true", help="time the stages in CPU time")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="scenario override (VALUE a Python literal, else a string); repeatable",
    )
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    overrides: dict[str, Any] = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            parser.error(f"--set needs KEY=VALUE, got {item!r}")
        try:
            overrides[key] = ast.literal_eval(value)
        except (ValueError, SyntaxError):
            overrides[key] = value
    result = run(
        args.scenario, args.decision, args.steps, args.seed, cpu=args.cpu, overrides=overrides
    )
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(
        f"{result['scenario']} ({result['decision']}): {result['steps_per_cpu_s']:.0f} decision "
        f"steps/s of CPU time ({result['steps_per_s']:.0f} wall clock), "
        f"{result['frames_per_s']:.0f} physics frames/s wall "
        f"({result['frames_per_step']:.1f} frames/step, {result['episodes_finished']} episodes)"
    )
    total = result["cpu_s"] if args.cpu else result["wall_s"]
    print(f"  per-stage split ({result['stage_clock']} time):")
    for stage, seconds in sorted(result["split_s"].items(), key=lambda kv: -kv[1]):
        print(
            f"  {stage:<12} {100 * seconds / total:5.1f} %  "
            f"{1e3 * seconds / result['steps']:7.3f} ms/step"
        )


if __name__ == "__main__":
    main()
