"""Training throughput: robot decisions/s of train.ppo (1 and 2 processes) and train.rllib (1 and 2
env runners) on the same scenario, measured in one run, interleaved.

Usage::

    python bench/train_throughput.py                          # pass_3v2, 3 rounds
    python bench/train_throughput.py --rounds 5 --ppo-steps 2048 --rllib-batch 512 --json out.json

What is timed (wall clock, the figure a user waits for), per round and configuration:

* ``ppo_1proc``: ``train.ppo``'s MaskablePPO on 2 env copies stepped in this process
  (``--vec dummy``), ``--ppo-steps`` robot decisions of ``model.learn`` (rollouts + updates).
* ``ppo_2proc``: the same with ``--vec subproc`` (one worker process per copy).
* ``rllib_1runner`` / ``rllib_2runners``: one ``algo.train()`` iteration of ``train.rllib``'s PPO
  with 1 / 2 env runners (``--rllib-batch`` env steps, same PPO epochs and minibatch), plus RLlib's
  own split into sampling and learner-update time.

Besides wall clock, the user + system CPU seconds of the processes doing the work (this process
and the env-copy workers or env runners; Ray's own daemons are left out) are read from
``/proc`` and reported as CPU ms per robot decision: the cost that does not depend on how busy
the machine is, from which the estimate for a large cluster in docs/benchmarks.md is made.

All four are built once (after one warm-up update each, so numba and torch are warm) and then
timed in turn every round, so a change of the machine's load hits all of them alike; the medians
over rounds and the per-round ratios (2 vs 1) are printed. On a machine shared with other jobs
the absolute rates are low and noisy; the ratios within a round are the figures to compare.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))


_TICK = os.sysconf("SC_CLK_TCK")


def _cpu_seconds(pids: list[int]) -> float:
    """User + system CPU seconds of these processes so far (Linux ``/proc``; NaN elsewhere)."""
    total = 0.0
    for pid in pids:
        try:
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            return float("nan")
        total += (int(fields[11]) + int(fields[12])) / _TICK  # utime, stime
    return total


def _ppo(vec: str, scenario: str, out: Path) -> Any:
    from train import ppo

    args = ppo.Args(
        scenario=scenario,
        out=out,
        n_envs=2,
        vec=vec,  # type: ignore[arg-type]
        n_steps=128,
        batch_size=128,
        n_epochs=4,
        progress=False,
    )
    venv = ppo.make_vec_env(args)
    model = ppo.make_model(args, venv)
    model.learn(total_timesteps=venv.num_envs * args.n_steps, reset_num_timesteps=False)
    return model, venv


def _time_ppo(model: Any, steps: int) -> dict[str, float]:
    workers = list(getattr(model.get_env(), "worker_pids", []))
    n0 = model.num_timesteps
    c0, w0 = _cpu_seconds([os.getpid()]), _cpu_seconds(workers)
    t0 = time.perf_counter()
    model.learn(total_timesteps=steps, reset_num_timesteps=False)
    dt = time.perf_counter() - t0
    main_cpu = _cpu_seconds([os.getpid()]) - c0
    worker_cpu = _cpu_seconds(workers) - w0
    return {
        "decisions": float(model.num_timesteps - n0),
        "seconds": dt,
        "cpu_s": main_cpu + worker_cpu,
        "main_cpu_s": main_cpu,
        "worker_cpu_s": worker_cpu,
    }


def _rllib(runners: int, scenario: str, batch: int, out: Path) -> Any:
    from train import rllib

    args = rllib.Args(
        scenario=scenario,
        out=out,
        num_env_runners=runners,
        train_batch=batch,
        minibatch_size=128,
        num_epochs=4,
    )
    algo = rllib.build_config(args).build_algo()
    algo.train()  # warm-up: numba in the runners, torch in the learner
    return algo


def _time_rllib(algo: Any) -> dict[str, float]:
    from train.rllib import _count

    def steps(result: dict[str, Any]) -> int:
        return _count(result["env_runners"].get("num_agent_steps_sampled_lifetime"))

    before = getattr(algo, "_bench_steps", None)
    runner_pids = algo.env_runner_group.foreach_env_runner(
        lambda w: os.getpid(), local_env_runner=False
    )
    c0, w0 = _cpu_seconds([os.getpid()]), _cpu_seconds(runner_pids)
    t0 = time.perf_counter()
    result = algo.train()
    dt = time.perf_counter() - t0
    main_cpu = _cpu_seconds([os.getpid()]) - c0
    worker_cpu = _cpu_seconds(runner_pids) - w0
    after = steps(result)
    decisions = (
        after - before
        if before is not None
        else _count(result["env_runners"].get("num_agent_steps_sampled"))
    )
    algo._bench_steps = after
    timers = result.get("timers", {})
    return {
        "decisions": float(decisions),
        "seconds": dt,
        "cpu_s": main_cpu + worker_cpu,
        "main_cpu_s": main_cpu,
        "worker_cpu_s": worker_cpu,
        "sample_s": float(timers.get("env_runner_sampling_timer", float("nan"))),
        "learn_s": float(timers.get("learner_update_timer", float("nan"))),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default="pass_3v2")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--ppo-steps", type=int, default=1536, help="robot decisions per timing")
    parser.add_argument("--rllib-batch", type=int, default=512, help="env steps per iteration")
    parser.add_argument("--json", type=Path, default=None, help="also write the figures here")
    opts = parser.parse_args()

    import ray
    import torch

    torch.set_num_threads(1)
    tmp = Path(tempfile.mkdtemp(prefix="bench_train_"))
    # Logical CPUs for both RLlib algorithms at once (1 + 2 runners); they run in turn, never
    # together, so this does not oversubscribe the cores.
    from train import rllib

    # train.rllib's local Ray (niceness 0 like the train.ppo workers), with logical CPUs for
    # both RLlib algorithms at once (1 + 2 runners); they are timed in turn, never together.
    rllib.init_ray(rllib.Args(num_cpus=3))
    print("building (with one warm-up update each) ...", file=sys.stderr)
    ppo1, venv1 = _ppo("dummy", opts.scenario, tmp / "p1")
    ppo2, venv2 = _ppo("subproc", opts.scenario, tmp / "p2")
    rl1 = _rllib(1, opts.scenario, opts.rllib_batch, tmp / "r1")
    rl2 = _rllib(2, opts.scenario, opts.rllib_batch, tmp / "r2")
    for algo in (rl1, rl2):
        _time_rllib(algo)  # sets the step baseline
    runs: dict[str, list[dict[str, float]]] = {
        k: [] for k in ("ppo_1proc", "ppo_2proc", "rllib_1runner", "rllib_2runners")
    }
    for r in range(opts.rounds):
        load = os.getloadavg()[0]
        runs["ppo_1proc"].append({**_time_ppo(ppo1, opts.ppo_steps), "load": load})
        runs["ppo_2proc"].append({**_time_ppo(ppo2, opts.ppo_steps), "load": load})
        runs["rllib_1runner"].append({**_time_rllib(rl1), "load": load})
        runs["rllib_2runners"].append({**_time_rllib(rl2), "load": load})
        line = ", ".join(
            f"{k} {v[-1]['decisions'] / v[-1]['seconds']:.0f}/s" for k, v in runs.items()
        )
        print(f"round {r + 1}/{opts.rounds} (load {load:.1f}): {line}", file=sys.stderr)
    venv1.close()
    venv2.close()
    for algo in (rl1, rl2):
        algo.stop()
    ray.shutdown()

    summary: dict[str, Any] = {"scenario": opts.scenario, "rounds": opts.rounds, "configs": {}}
    for name, rows in runs.items():
        rates = [x["decisions"] / x["seconds"] for x in rows]
        entry: dict[str, Any] = {
            "main_cpu_ms_per_decision": statistics.median(
                1000 * x["main_cpu_s"] / x["decisions"] for x in rows
            ),
            "worker_cpu_ms_per_decision": statistics.median(
                1000 * x["worker_cpu_s"] / x["decisions"] for x in rows
            ),
            "cpu_ms_per_decision": statistics.median(
                1000 * x["cpu_s"] / x["decisions"] for x in rows
            ),
            "rates": rates,
            "median_rate": statistics.median(rates),
            "load": [x["load"] for x in rows],
        }
        if "sample_s" in rows[0]:
            entry["sample_rate"] = statistics.median(x["decisions"] / x["sample_s"] for x in rows)
            entry["learn_s_per_decision"] = statistics.median(
                x["learn_s"] / x["decisions"] for x in rows
            )
        summary["configs"][name] = entry
    ratios = {}
    for two, one in (("ppo_2proc", "ppo_1proc"), ("rllib_2runners", "rllib_1runner")):
        per_round = [
            summary["configs"][two]["rates"][i] / summary["configs"][one]["rates"][i]
            for i in range(opts.rounds)
        ]
        ratios[f"{two}/{one}"] = {
            "per_round": per_round,
            "median": statistics.median(per_round),
            "efficiency": statistics.median(per_round) / 2,
        }
    ratios["rllib_1runner/ppo_1proc"] = {
        "median": statistics.median(
            summary["configs"]["rllib_1runner"]["rates"][i]
            / summary["configs"]["ppo_1proc"]["rates"][i]
            for i in range(opts.rounds)
        )
    }
    summary["ratios"] = ratios
    print(json.dumps(summary, indent=2))
    if opts.json is not None:
        opts.json.write_text(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
