"""Benchmark: one pass-pipeline decision (issue 3, "Speed").

Median wall time of :meth:`PassPipeline.run` over random mid-game worlds (seeded,
:func:`heuristics.scenes.random_world`, ball speed uniform in [0, 2] m/s) on one core, for three
set-ups:

* 6v6 on a Division B field, default config (target <= 2 ms),
* 11v11 on a Division A field, default config (target <= 5 ms),
* 11v11 Division A with a dense config rating >= 1,000 passes (target <= 25 ms).

Each world is run ``--repeats`` times (default 3, same seed) and its fastest run counts (the
machine is shared). Each line prints the median (and 90th percentile) wall time over worlds, the
median CPU time of the process (``time.process_time``: robust against time stolen by other
processes on a loaded machine, which the wall time is not), the median number of rated passes,
and the median wall time per stage (generation, filters, creation, rating, selection) as
measured inside the pipeline, then the median time of each rater on the rated passes. Run:
``python bench/pipeline.py [--worlds 200] [--seed 0] [--repeats 3] [--cpu-stages] [--check]
[--profile NAME]``; ``--cpu-stages`` measures the stage columns with the process CPU clock
(best of the repeats per stage; robust on a loaded machine);
``--check`` exits with status 1 when a (wall-time) median misses its target; ``--profile``
prints the top functions of a cProfile run of that set-up instead.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import cProfile
import dataclasses
import pstats
import time
from collections.abc import Callable

import numpy as np

from heuristics.geometry import Field
from heuristics.pipeline import STAGES, PassPipeline, PipelineConfig
from heuristics.rating import RATERS, PassRating, RatingContext
from heuristics.scenes import random_world
from heuristics.world import WorldState


def dense_config() -> PipelineConfig:
    """Many more candidate targets per receiver (>= 1,000 rated passes in 11v11)."""
    base = PipelineConfig()
    generation = dataclasses.replace(
        base.generation,
        max_new_targets_per_bot=110,
        max_random_draws=130,
        min_distance_between_targets=0.02,
    )
    return dataclasses.replace(base, generation=generation)


SETUPS: dict[str, tuple[Callable[[], Field], int, int, Callable[[], PipelineConfig], float]] = {
    "6v6 div B default": (Field.div_b, 6, 6, PipelineConfig, 2e-3),
    "11v11 div A default": (Field.div_a, 11, 11, PipelineConfig, 5e-3),
    "11v11 div A dense": (Field.div_a, 11, 11, dense_config, 25e-3),
}
"""name -> (field, n_ours, n_theirs, config, target median time [s])."""


MAX_BALL_SPEED = 2.0
"""Ball speeds are drawn from [0, 2] m/s: mostly a rolling ball running to the ball handler."""


def worlds(name: str, n: int, seed: int) -> list[WorldState]:
    """``n`` random worlds of a set-up (seeded)."""
    field, n_ours, n_theirs, _, _ = SETUPS[name]
    rng = np.random.default_rng(seed)
    return [
        random_world(rng, field(), n_ours, n_theirs, max_ball_speed=MAX_BALL_SPEED)
        for _ in range(n)
    ]


def run_setup(
    name: str, n: int, seed: int, repeats: int = 3, cpu_stages: bool = False
) -> dict[str, float]:
    """Time one set-up; returns medians over worlds of the best of ``repeats`` runs (stage
    times by the process CPU clock with ``cpu_stages``, else wall time)."""
    _, _, _, config, target = SETUPS[name]
    pipeline = PassPipeline(config(), clock=time.process_time if cpu_stages else None)
    scenes = worlds(name, n, seed)
    for world in scenes[:5]:  # warm-up (imports, caches)
        pipeline.run(world, rng=np.random.default_rng(0))
    totals, cpu_totals, counts = [], [], []
    stages: dict[str, list[float]] = {s: [] for s in STAGES}
    for i, world in enumerate(scenes):
        # Best of ``repeats`` identical runs per world: the machine is shared, and the minimum
        # filters out time stolen by other processes (same seed, so the same work each time).
        best, best_cpu, best_out = np.inf, np.inf, None
        outs = []
        for _ in range(repeats):
            rng = np.random.default_rng(seed + i)
            c0, t0 = time.process_time(), time.perf_counter()
            out = pipeline.run(world, rng=rng)
            outs.append(out)
            elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
            best_cpu = min(best_cpu, cpu)
            if elapsed < best:
                best, best_out = elapsed, out
        assert best_out is not None
        totals.append(best)
        cpu_totals.append(best_cpu)
        counts.append(len(best_out.batch))
        for s in STAGES:
            stages[s].append(best_out.timings.get(s, 0.0))
            if cpu_stages:  # the best of the repeats per stage (CPU time is additive)
                stages[s][-1] = min(o.timings.get(s, 0.0) for o in outs)
    result = {
        "median": float(np.median(totals)),
        "p90": float(np.percentile(totals, 90)),
        "cpu": float(np.median(cpu_totals)),
        "passes": float(np.median(counts)),
        "target": target,
    }
    result.update({s: float(np.median(v)) for s, v in stages.items()})
    return result


def rater_split(name: str, n: int, seed: int) -> dict[str, float]:
    """Median time [s] of building the rating context and of each rater, on the rated passes."""
    _, _, _, config, _ = SETUPS[name]
    cfg = config()
    pipeline = PassPipeline(cfg)
    times: dict[str, list[float]] = {"context": [], **{r.value: [] for r in PassRating}}
    for i, world in enumerate(worlds(name, n, seed)):
        out = pipeline.run(world, rng=np.random.default_rng(seed + i))
        t0 = time.perf_counter()
        ctx = RatingContext.build(world, cfg.rating, None, ball=cfg.ball)
        times["context"].append(time.perf_counter() - t0)
        for rating in PassRating:
            t0 = time.perf_counter()
            RATERS[rating].rate(out.batch, ctx)
            times[rating.value].append(time.perf_counter() - t0)
    return {k: float(np.median(v)) for k, v in times.items()}


def profile(name: str, n: int, seed: int, top: int = 25) -> None:
    """Print the ``top`` functions by cumulative time for one set-up."""
    _, _, _, config, _ = SETUPS[name]
    pipeline = PassPipeline(config())
    scenes = worlds(name, n, seed)
    pipeline.run(scenes[0], rng=np.random.default_rng(0))
    prof = cProfile.Profile()
    prof.enable()
    for i, world in enumerate(scenes):
        pipeline.run(world, rng=np.random.default_rng(seed + i))
    prof.disable()
    pstats.Stats(prof).sort_stats("cumulative").print_stats(top)
    pstats.Stats(prof).sort_stats("tottime").print_stats(top)


def main() -> None:
    parser = argparse.ArgumentParser(description="pass pipeline benchmark")
    parser.add_argument("--worlds", type=int, default=200, help="random worlds per set-up")
    parser.add_argument("--seed", type=int, default=0, help="seed of the worlds")
    parser.add_argument("--profile", choices=list(SETUPS), help="cProfile one set-up instead")
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    parser.add_argument("--repeats", type=int, default=3, help="runs per world (best counts)")
    parser.add_argument(
        "--cpu-stages", action="store_true", help="stage columns in process CPU time, not wall"
    )
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})  # one core
    if args.profile:
        profile(args.profile, args.worlds, args.seed)
        return
    header = " | ".join(f"{s} [ms]" for s in STAGES)
    print(
        f"| set-up | median [ms] | p90 [ms] | median CPU [ms] | target [ms] | rated passes "
        f"| {header} |"
    )
    print("|---" * (6 + len(STAGES)) + "|")
    missed = []
    for name in SETUPS:
        r = run_setup(name, args.worlds, args.seed, args.repeats, args.cpu_stages)
        stages = " | ".join(f"{1e3 * r[s]:.2f}" for s in STAGES)
        print(
            f"| {name} | {1e3 * r['median']:.2f} | {1e3 * r['p90']:.2f} | {1e3 * r['cpu']:.2f} | "
            f"{1e3 * r['target']:.0f} | {r['passes']:.0f} | {stages} |",
            flush=True,
        )
        if r["median"] > r["target"]:
            missed.append(name)
    names = ["context", *(r.value for r in PassRating)]
    print(f"\n| set-up (rating split) | {' | '.join(f'{n} [ms]' for n in names)} |")
    print("|---" * (1 + len(names)) + "|")
    for name in SETUPS:
        split = rater_split(name, min(args.worlds, 60), args.seed)
        print(f"| {name} | {' | '.join(f'{1e3 * split[n]:.2f}' for n in names)} |", flush=True)
    if args.check and missed:
        print(f"targets missed: {missed}")
        raise SystemExit(1)


if __name__ == "__main__":
    main()
