"""Headroom probe: a one-step lookahead oracle against the heuristic (issue 16 §1).

At every decision step where our ball carrier has more than one legal action, the oracle forks
the env once per legal carrier action (and ``--rollouts`` times each), plays every fork to the
end of the episode with the heuristic (:class:`agents.HeuristicAgent`) for every robot, and
plays the action with the best mean return from that step on. Everything else (the other
robots, every later step of a fork) is the heuristic. No learned selector that acts only on the
carrier's choice can expect more than this oracle with the same rollouts, except by planning
more than one step ahead.

Two kinds of fork (``--copy`` / ``--fair``):

* ``copy``: a deep copy of the env, which continues bit-identically (same kick noise, vision
  noise and opponent draws as the real continuation would meet). This oracle *knows the future
  noise*: an upper bound that no policy can reach. One rollout per action (more would repeat).
* ``fair``: every fork is reseeded (:func:`ssl_env.forking.reseed`) from a fresh stream, and
  the ``--rollouts`` K values are averaged; rollout ``r`` of every action shares one stream
  (common random numbers across the actions). The oracle sees only what a policy could know:
  the current state and the distributions of what follows.

``--horizon H`` stops each rollout H simulated seconds after the fork (the value is then the
return within H seconds), which makes long episodes such as keepaway affordable; the oracle
then looks only that far ahead, so it is a weaker bound than the full rollout.

Ties keep the heuristic's action (so an oracle that finds nothing better plays the heuristic).
The same seeds are played by the heuristic and by a random agent (``random``, its generator
re-seeded with the episode seed), and every pair is compared per episode
(:func:`train.evaluate.compare`: paired-t intervals; pass success by a paired bootstrap).

Usage (from the repository root)::

    python bench/oracle.py --scenario pass_3v2 --seeds 40 --fair --rollouts 4 \
        --out results/oracle/pass_3v2_fair.json
    python bench/oracle.py --scenario attack_4v3 --opponent-preset strong --copy --seeds 40 ...

Writes ``--out`` (JSON: arguments, versions, the per-episode records of oracle, heuristic and
random, their metrics, the paired comparisons, the share of changed carrier choices) after every
episode, so a run that is stopped leaves its partial result, and ``--out`` with ``.md`` instead of
``.json`` (a markdown table).
"""

from __future__ import annotations

import argparse
import copy
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import ssl_env
from agents import HeuristicAgent, RandomAgent
from agents.team import EpisodeResult
from ssl_env.forking import reseed
from train import evaluate as ev

KINDS = ("copy", "fair")
TABLE_METRICS = ("return", "goals_per_episode", "pass_success_rate", "pass_attempts_per_episode")


# ============================================================================================
# Oracle
# ============================================================================================


def _mean_reward(rewards: Mapping[str, Any]) -> float:
    return float(np.mean([float(r) for r in rewards.values()])) if rewards else 0.0


def _live(observations: Mapping[str, Any], terms: Mapping[str, Any], truncs: Mapping[str, Any]):
    return {a: o for a, o in observations.items() if not (terms[a] or truncs.get(a, False))}


def _sim_time(env: Any) -> float:
    return float(env.unwrapped._sim_time)


def rollout(
    env: Any, actions: Mapping[str, int], agent: HeuristicAgent, horizon: float = 0.0
) -> float:
    """Play ``env`` (a fork) one step with ``actions``, then the heuristic to the end; the
    undiscounted team return [reward units] from this step on.

    ``horizon`` > 0 [s of simulated time]: stop after the first step that ends at least that
    long after the fork, so the value is the return within the horizon (every action of one
    choice gets the same horizon; what happens later is not counted).
    """
    total = 0.0
    start = _sim_time(env)
    observations, rewards, terms, truncs, infos = env.step(dict(actions))
    total += _mean_reward(rewards)
    observations = _live(observations, terms, truncs)
    while env.agents and not (horizon > 0.0 and _sim_time(env) - start >= horizon):
        acts = {a: agent.act(o, infos.get(a, {})) for a, o in observations.items()}
        observations, rewards, terms, truncs, infos = env.step(acts)
        total += _mean_reward(rewards)
        observations = _live(observations, terms, truncs)
    return total


def carrier_choice(
    env: Any,
    observations: Mapping[str, Any],
    actions: Mapping[str, int],
    agent: HeuristicAgent,
    kind: str,
    rollouts: int,
    stream: np.random.Generator,
    horizon: float = 0.0,
) -> tuple[str, int, dict[int, float]] | None:
    """The oracle's carrier action at this step: ``(carrier id, action, mean return per legal
    action)``, or ``None`` if there is no carrier with a choice (one legal action or none)."""
    decision = env._current_decision()
    if decision.carrier is None:
        return None
    carrier = env.possible_agents[decision.carrier]
    if carrier not in observations:
        return None
    legal = np.flatnonzero(np.asarray(observations[carrier]["action_mask"]) > 0)
    if legal.size < 2:
        return None
    k = 1 if kind == "copy" else rollouts
    # rollout r of every action meets the same fresh stream (common random numbers)
    seeds = [stream.integers(0, 2**63) for _ in range(k)]
    values: dict[int, float] = {}
    for action in legal:
        acts = dict(actions)
        acts[carrier] = int(action)
        total = 0.0
        for r in range(k):
            fork = copy.deepcopy(env)
            if kind == "fair":
                reseed(fork, np.random.default_rng(int(seeds[r])))
            total += rollout(fork, acts, agent, horizon)
        values[int(action)] = total / k
    base = int(actions[carrier])
    best = base
    for action, value in values.items():
        if value > values.get(best, -np.inf) + 1e-12:
            best = action
    return carrier, best, values


def oracle_episode(
    env: Any,
    agent: HeuristicAgent,
    seed: int,
    kind: str,
    rollouts: int,
    stream_seed: int,
    horizon: float = 0.0,
    dump: list[dict[str, Any]] | None = None,
) -> tuple[dict[str, Any], dict[str, int]]:
    """One oracle episode on ``seed``: the episode record and ``{"choices", "changed"}``.

    ``dump``: if given, one row per decision step is appended for the single-agent view's
    deciding robot (:meth:`SslParallelEnv.active_agent`): ``obs`` (d,), ``mask`` (n,),
    ``heuristic`` action, ``values`` (n,) mean rollout return per action (NaN where not
    evaluated: illegal actions, or a step that was not a carrier choice), ``seed``, ``step``.
    """
    stream = np.random.default_rng([stream_seed, seed])
    observations, infos = env.reset(seed=seed)
    result = EpisodeResult(returns={a: 0.0 for a in env.agents}, infos=[dict(infos)])
    choices = changed = 0
    n_actions = int(env.action_space(env.possible_agents[0]).n)
    while env.agents:
        actions = {a: agent.act(o, infos.get(a, {})) for a, o in observations.items()}
        active = env.active_agent() if dump is not None else None
        choice = carrier_choice(env, observations, actions, agent, kind, rollouts, stream, horizon)
        if dump is not None and active in observations:
            values = np.full(n_actions, np.nan)
            if choice is not None and choice[0] == active:
                for action, value in choice[2].items():
                    values[action] = value
            dump.append(
                {
                    "obs": np.asarray(observations[active]["observation"], dtype=np.float32),
                    "mask": np.asarray(observations[active]["action_mask"], dtype=bool),
                    "heuristic": int(infos[active]["heuristic_action"]),
                    "values": values,
                    "seed": seed,
                    "step": result.steps,
                }
            )
        if choice is not None:
            carrier, best, _ = choice
            choices += 1
            changed += int(best != actions[carrier])
            actions[carrier] = best
        observations, rewards, terms, truncs, infos = env.step(actions)
        result.steps += 1
        for a, r in rewards.items():
            result.returns[a] = result.returns.get(a, 0.0) + float(r)
        result.terminated |= any(bool(v) for v in terms.values())
        result.truncated |= any(bool(v) for v in truncs.values())
        result.infos.append(dict(infos))
        observations = _live(observations, terms, truncs)
    record = ev.episode_record(result, seed, ev._step_seconds(env))
    record["carrier_choices"] = choices
    record["changed_choices"] = changed
    return record, {"choices": choices, "changed": changed}


# ============================================================================================
# Report
# ============================================================================================


def summarise(
    records: Mapping[str, Sequence[Mapping[str, Any]]], bootstrap_seed: int = 0
) -> dict[str, Any]:
    """Metrics per agent and paired comparisons oracle-heuristic, oracle-random,
    heuristic-random over the seeds every agent has played."""
    n = min(len(v) for v in records.values())
    recs = {name: list(v)[:n] for name, v in records.items()}
    out: dict[str, Any] = {"episodes": n, "metrics": {}, "comparisons": {}}
    if n < 2:
        return out
    for name, rs in recs.items():
        out["metrics"][name] = {k: v.to_json() for k, v in ev.aggregate(rs).items()}
    rng = np.random.default_rng(bootstrap_seed)
    for a, b in (("oracle", "heuristic"), ("oracle", "random"), ("heuristic", "random")):
        if a in recs and b in recs:
            out["comparisons"][f"{a}-{b}"] = ev.compare(a, recs[a], b, recs[b], rng)
    oracle = recs.get("oracle", [])
    choices = sum(int(r["carrier_choices"]) for r in oracle)
    changed = sum(int(r["changed_choices"]) for r in oracle)
    out["carrier_choices"] = choices
    out["changed_choices"] = changed
    out["changed_share"] = changed / choices if choices else float("nan")
    return out


def _fmt(m: Mapping[str, Any]) -> str:
    return f"{m['mean']:+.3f} [{m['ci_low']:+.3f}, {m['ci_high']:+.3f}]"


def markdown(payload: Mapping[str, Any]) -> str:
    """A markdown table of the summary (metrics per agent, paired differences)."""
    args, summ = payload["args"], payload["summary"]
    title = f"{args['scenario']}" + (
        f" (opponent_preset={args['opponent_preset']})" if args["opponent_preset"] else ""
    )
    lines = [
        f"### {title}: {args['kind']} oracle, {args['rollouts']} rollout(s), "
        f"{summ['episodes']} paired seeds",
        "",
    ]
    if not summ.get("metrics"):
        return "\n".join([*lines, "(fewer than 2 episodes)", ""])
    head = "| agent | " + " | ".join(TABLE_METRICS) + " |"
    lines += [head, "|" + "---|" * (len(TABLE_METRICS) + 1)]
    for name, ms in summ["metrics"].items():
        cells = [f"{ms[k]['mean']:.3f}" for k in TABLE_METRICS]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += ["", "| paired difference | " + " | ".join(TABLE_METRICS) + " |"]
    lines.append("|" + "---|" * (len(TABLE_METRICS) + 1))
    for pair, cmps in summ["comparisons"].items():
        by = {c["metric"]: c["difference"] for c in cmps}
        lines.append(f"| {pair} | " + " | ".join(_fmt(by[k]) for k in TABLE_METRICS) + " |")
    lines += [
        "",
        f"Changed carrier choices: {summ['changed_choices']} of {summ['carrier_choices']} "
        f"({100 * summ['changed_share']:.1f} %).",
        "",
    ]
    return "\n".join(lines)


# ============================================================================================
# CLI
# ============================================================================================


def parse(argv: Sequence[str] | None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--scenario", default="pass_3v2", help="scenario preset name")
    p.add_argument("--seeds", type=int, default=40, help="paired episodes (seeds first-seed ...)")
    p.add_argument("--first-seed", type=int, default=0, help="seed of the first episode")
    kind = p.add_mutually_exclusive_group()
    kind.add_argument(
        "--copy",
        dest="kind",
        action="store_const",
        const="copy",
        help="bit-identical forks (knows the future noise)",
    )
    kind.add_argument(
        "--fair",
        dest="kind",
        action="store_const",
        const="fair",
        help="reseeded forks, mean of --rollouts (default)",
    )
    p.set_defaults(kind="fair")
    p.add_argument("--rollouts", type=int, default=4, help="rollouts per legal action (fair)")
    p.add_argument(
        "--horizon",
        type=float,
        default=0.0,
        help="rollouts stop this many simulated seconds after the fork (0: at the episode's end)",
    )
    p.add_argument("--opponent-preset", default=None, help="e.g. 'strong'")
    p.add_argument("--stream-seed", type=int, default=12345, help="seed of the fair forks' streams")
    p.add_argument("--out", type=Path, required=True, help="JSON output (a .md is written beside)")
    p.add_argument(
        "--dump-choices",
        type=Path,
        default=None,
        help="also write every decision step's observation, mask, heuristic action and the "
        "oracle's values per action to this .npz (training data for train.distill)",
    )
    p.add_argument("--no-baselines", action="store_true", help="oracle only (no heuristic/random)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=True)
    args = p.parse_args(argv)
    from ssl_env.scenarios import SCENARIOS

    if args.scenario not in SCENARIOS:
        p.error(f"--scenario {args.scenario!r} is unknown; accepted: {sorted(SCENARIOS)}")
    if args.seeds < 1:
        p.error(f"--seeds must be >= 1, got {args.seeds}")
    if not np.isfinite(args.horizon) or args.horizon < 0:
        p.error(f"--horizon must be a finite number of seconds >= 0, got {args.horizon}")
    if args.rollouts < 1:
        p.error(f"--rollouts must be >= 1, got {args.rollouts}")
    if args.out.suffix != ".json":
        p.error(f"--out must end in .json, got {args.out}")
    if args.dump_choices is not None:
        if args.dump_choices.suffix != ".npz":
            p.error(f"--dump-choices must end in .npz, got {args.dump_choices}")
        if args.kind != "fair":
            p.error("--dump-choices needs --fair (copy forks know the future noise)")
        args.dump_choices.parent.mkdir(parents=True, exist_ok=True)
    if args.kind == "copy":
        args.rollouts = 1
    return args


def write_dump(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    """The dumped rows as one .npz of stacked arrays (written atomically)."""
    arrays = {
        "obs": np.stack([r["obs"] for r in rows]),
        "mask": np.stack([r["mask"] for r in rows]),
        "heuristic": np.array([r["heuristic"] for r in rows], dtype=np.int64),
        "values": np.stack([r["values"] for r in rows]),
        "seed": np.array([r["seed"] for r in rows], dtype=np.int64),
        "step": np.array([r["step"] for r in rows], dtype=np.int64),
        "env_version": np.array(ssl_env.version.ENV_VERSION, dtype=np.int64),
    }
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(tmp, **arrays)
    tmp.replace(path)


def run(args: argparse.Namespace) -> dict[str, Any]:
    overrides = ev.env_overrides(args.scenario, opponent_preset=args.opponent_preset)
    env = ssl_env.parallel_env(args.scenario, **overrides)
    agent = HeuristicAgent.for_env(env)
    n_actions = int(env.action_space(env.possible_agents[0]).n)
    seeds = [args.first_seed + k for k in range(args.seeds)]
    records: dict[str, list[dict[str, Any]]] = {"oracle": []}
    if not args.no_baselines:
        records["heuristic"], records["random"] = [], []
    args.out.parent.mkdir(parents=True, exist_ok=True)
    cpu0 = time.process_time()
    bar = None
    if args.progress:
        from tqdm import tqdm

        bar = tqdm(total=len(seeds), desc=f"{args.scenario} {args.kind}", unit="ep")
    payload: dict[str, Any] = {}
    dump: list[dict[str, Any]] | None = [] if args.dump_choices is not None else None
    for seed in seeds:
        rec, _ = oracle_episode(
            env, agent, seed, args.kind, args.rollouts, args.stream_seed, args.horizon, dump
        )
        if dump:
            write_dump(args.dump_choices, dump)
        records["oracle"].append(rec)
        if not args.no_baselines:
            records["heuristic"] += ev.run_agent(env, agent, [seed])
            rand = RandomAgent(n_actions=n_actions)
            records["random"] += ev.run_agent(env, rand, [seed])
        payload = {
            "args": {k: (str(v) if isinstance(v, Path) else v) for k, v in vars(args).items()},
            "command": " ".join(sys.argv),
            "versions": ev.versions(),
            "env_version": ssl_env.version.ENV_VERSION,
            "cpu_seconds": time.process_time() - cpu0,
            "summary": summarise(records),
            "records": records,
        }
        ev.write_json_atomic(args.out, ev._clean(payload))
        args.out.with_suffix(".md").write_text(markdown(payload))
        if bar is not None:
            s = payload["summary"]
            bar.set_postfix(changed=f"{s.get('changed_share', 0):.2f}")
            bar.update(1)
    if bar is not None:
        bar.close()
    return payload


def main(argv: Sequence[str] | None = None) -> int:
    args = parse(argv)
    payload = run(args)
    print(markdown(payload))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
