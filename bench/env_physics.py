"""Raw simulation speed: physics frames per second with random commands (issue 4).

Usage::

    python bench/env_physics.py               # 11v11 Division A and 6v6 Division B, 3000 frames
    python bench/env_physics.py --frames 6000 --check

Each frame every robot gets a new random command with probability 1/30 (a random target on the
field, a third of them at the ball; dribbler and an armed straight or chip kick at random), then
:meth:`ssl_env.physics.Simulation.step` advances one 60 Hz frame with its substeps (default 8,
480 Hz). The time covers command setting and stepping, on one core; the rate is per second of
this process's CPU time (on a shared machine wall time also counts waiting for a core; it is
printed too), after a few untimed warm-up frames (loading the compiled kernels). Targets:
>= 3,000 frames/s for 11v11 Division A and >= 5,000 frames/s for 6v6 Division B; ``--check``
exits with status 1 when one is missed.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from heuristics.geometry import Field
from heuristics.passes import KickType
from ssl_env.physics import TEAMS, KickCommand, RobotCommand, Simulation

CASES = (
    ("11v11 Division A", Field.div_a(), 11, 3000.0),
    ("6v6 Division B", Field.div_b(), 6, 5000.0),
)
"""(label, field, robots per team, target frames/s)."""
WARM_UP_FRAMES = 5
"""Untimed frames first: the compiled kernels load from numba's disk cache on first use."""


def random_command(sim: Simulation, field: Field, gen: np.random.Generator) -> RobotCommand:
    """A random target (a third of the time at the ball), random dribbler and kick."""
    if gen.random() < 1 / 3:
        target = sim.ball_pos + gen.normal(0.0, 0.1, 2)
    else:
        target = gen.uniform(-1.0, 1.0, 2) * (field.half_length, field.half_width)
    kick = None
    if gen.random() < 0.5:
        kick = KickCommand(KickType(int(gen.integers(2))), float(gen.uniform(1.0, 6.5)))
    return RobotCommand(
        (float(target[0]), float(target[1])),
        float(gen.uniform(-np.pi, np.pi)),
        dribble=bool(gen.random() < 0.5),
        kick=kick,
    )


def frames_per_second(field: Field, n: int, frames: int, seed: int) -> tuple[float, float]:
    """Run ``frames`` frames of ``n`` v ``n`` on ``field``; returns frames per second of CPU
    time of this process (the one-core figure, fair on a shared machine) and of wall time."""
    gen = np.random.default_rng(seed)
    sim = Simulation(field, n, n)
    for _ in range(WARM_UP_FRAMES):
        sim.step(gen)
    cpu, wall = time.process_time(), time.perf_counter()
    for _ in range(frames):
        for team in TEAMS:
            for i in np.flatnonzero(gen.random(n) < 1 / 30):
                sim.set_command(team, int(i), random_command(sim, field, gen))
        sim.step(gen)
    return frames / (time.process_time() - cpu), frames / (time.perf_counter() - wall)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--frames", type=int, default=3000, help="frames per case")
    parser.add_argument("--seed", type=int, default=0, help="random seed")
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args(argv)
    if args.frames <= 0:
        parser.error("--frames must be positive")
    missed = False
    for label, field, n, target in CASES:
        fps, wall = frames_per_second(field, n, args.frames, args.seed)
        ok = fps >= target
        missed |= not ok
        print(
            f"{label}: {fps:,.0f} frames/s of CPU time (wall clock {wall:,.0f}; "
            f"target >= {target:,.0f}) {'ok' if ok else 'MISSED'}"
        )
    return 1 if (args.check and missed) else 0


if __name__ == "__main__":
    sys.exit(main())
