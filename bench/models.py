"""Benchmark: vectorised model evaluation (foundation issue).

Evaluates 1,000,000 (trajectory, time) pairs of flat-ball positions and of BangBang2D positions
(1,000 trajectories x 1,000 times each) on one core and prints the wall time of each.
Targets: each under 1 s. Run: ``python bench/models.py``.
"""

from __future__ import annotations

import os
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.bang_bang import BangBang2DBatch


def best_of(fn: object, repeat: int = 5) -> float:
    """Minimum wall time of ``repeat`` calls [s]."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()  # type: ignore[operator]
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    rng = np.random.default_rng(0)
    n, m = 1000, 1000
    params = BallParams()
    pos = rng.uniform(-4, 4, (n, 1, 2))
    vel = rng.uniform(-5, 5, (n, 1, 2))
    t = rng.uniform(0, 5, (n, m))

    def flat() -> None:
        FlatBallTrajectory.from_kick(pos, vel, params).pos_at(t)

    vel3 = np.concatenate([vel, rng.uniform(0.5, 3, (n, 1, 1))], axis=-1)

    def chip() -> None:
        ChipBallTrajectory.from_kick(pos, vel3, params).pos_at(t)

    s0 = rng.uniform(-4, 4, (n, 2))
    s1 = rng.uniform(-4, 4, (n, 2))
    v0 = rng.uniform(-2, 2, (n, 2))
    t_bb = rng.uniform(0, 4, (n, m))

    def bang_bang() -> None:
        BangBang2DBatch(s0, s1, v0, 3.0, 3.0).position(t_bb)

    print(f"flat ball positions, {n * m:,} (trajectory, time) pairs: {best_of(flat):.3f} s")
    print(f"chip ball positions, {n * m:,} (trajectory, time) pairs: {best_of(chip):.3f} s")
    print(f"BangBang2D positions, {n * m:,} (trajectory, time) pairs: {best_of(bang_bang):.3f} s")


if __name__ == "__main__":
    main()
