"""Adaptive solver vs the full solver in every frame: the same passes in heuristic episodes
(issue 12).

Usage::

    python bench/physics_adaptive.py                  # pass_3v2, event mode, 200 episodes
    python bench/physics_adaptive.py --scenario game_6v6 --episodes 20 --decision fixed

Plays the heuristic team for ``--episodes`` episodes (seeds 0, 1, ...) twice, once with the
default :class:`ssl_env.physics.PhysicsConfig` (``adaptive_solver=True``: frames in which no
contact can occur solve with one iteration) and once with ``adaptive_solver=False`` (all
solver iterations every frame), and compares per episode the physics and rule events (kicks,
captures, received passes, interceptions, touches, outs, goals, fouls: kind, team, robot and
frame), the episode length and the end reason. Prints how many episodes agree, the frames the
adaptive solver ran quiet, and for every episode that differs the first differing event and
the largest difference of the ball and robot positions up to it (rounding level: a
decision of the heuristic flipped on it; more: the physics differ).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from typing import Any

import numpy as np

import ssl_env
import ssl_env.physics
from ssl_env.scenarios import ScenarioConfig

_EventKey = tuple[Any, ...]


def play(
    scenario: str, decision: str, seed: int, adaptive: bool
) -> tuple[list[_EventKey], list[Any], int, int]:
    """One episode: (events (kind, team, robot, frame, kick type), the state per frame (ball
    frame, position (3,) and robot centres, flat), episode steps, quiet frames)."""
    original = ScenarioConfig.physics_config
    assert isinstance(original, property) and original.fget is not None
    fget = original.fget

    def patched(self: ScenarioConfig) -> ssl_env.physics.PhysicsConfig:
        return dataclasses.replace(fget(self), adaptive_solver=adaptive)

    ScenarioConfig.physics_config = property(patched)  # type: ignore[method-assign,assignment]
    try:
        env = ssl_env.parallel_env(scenario, decision=decision)
        _, infos = env.reset(seed=seed)
    finally:
        ScenarioConfig.physics_config = original  # type: ignore[method-assign]
    sim = env._sim
    events: list[_EventKey] = []
    balls: list[Any] = []
    quiet = 0
    step = sim.step

    def watched(rng: np.random.Generator) -> list[ssl_env.physics.Event]:
        nonlocal quiet
        out = step(rng)
        quiet += sim._iterations == 1
        events.extend((e.kind, e.team, e.robot, sim.frame, str(e.details.get("kick"))) for e in out)
        balls.append(
            np.concatenate([[sim.frame], sim.ball_pos3, sim.robot_positions().reshape(-1)])
        )
        return out

    sim.step = watched  # type: ignore[method-assign]
    steps = 0
    end = None
    while env.agents:
        actions = {a: infos[a]["heuristic_action"] for a in env.agents}
        _, _, _, _, infos = env.step(actions)
        steps += 1
        if not env.agents:
            end = next(iter(infos.values()), {}).get("end_reason")
    events.append(("end", str(end), None, sim.frame, str(steps)))
    return events, balls, steps, quiet


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--scenario", default="pass_3v2")
    parser.add_argument("--decision", default="event")
    parser.add_argument("--episodes", type=int, default=200)
    parser.add_argument("--first-seed", type=int, default=0, help="seeds first .. first + n - 1")
    args = parser.parse_args(argv)
    same = frames = quiet_frames = 0
    for seed in range(args.first_seed, args.first_seed + args.episodes):
        ev_a, ball_a, _, quiet = play(args.scenario, args.decision, seed, True)
        ev_f, ball_f, _, _ = play(args.scenario, args.decision, seed, False)
        frames += len(ball_a)
        quiet_frames += quiet
        if (seed - args.first_seed) % 10 == 9:
            print(
                f"{seed - args.first_seed + 1} episodes: {same + (ev_a == ev_f)} identical so far",
                flush=True,
            )
        if ev_a == ev_f:
            same += 1
            continue
        k = next((i for i, (a, b) in enumerate(zip(ev_a, ev_f, strict=False)) if a != b), None)
        k = min(len(ev_a), len(ev_f)) if k is None else k
        before = min(ev[k][3] for ev in (ev_a, ev_f) if k < len(ev))
        diff = max(
            (
                float(np.max(np.abs(a[1:] - b[1:])))
                for a, b in zip(ball_a, ball_f, strict=False)
                if a[0] < before
            ),
            default=0.0,
        )
        print(
            f"seed {seed}: differs at event {k}: adaptive "
            f"{ev_a[k] if k < len(ev_a) else None} vs full {ev_f[k] if k < len(ev_f) else None}; "
            f"largest state difference (ball, robots) before it {diff * 1000:.2g} mm",
            flush=True,
        )
    print(
        f"{args.scenario} {args.decision}: {same}/{args.episodes} episodes with identical events "
        f"and end; {quiet_frames}/{frames} frames quiet ({quiet_frames / max(frames, 1):.0%})"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
