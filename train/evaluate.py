"""Evaluate agents on a scenario with honest statistics.

Usage::

    python -m train.evaluate --agent heuristic --scenario pass_3v2 --episodes 50 --seed 0 \
        --out out/eval.json
    python -m train.evaluate --agent runs/demo/policy.pt heuristic random --episodes 50 ...

Episode ``k`` of every agent is reset with seed ``seed + k`` (and a random agent's own generator
is re-seeded with the same number), so all agents play the same starts and opponent draws:
common random numbers. With two or more agents every pair is compared episode by episode
(:mod:`train.stats`), and a verdict is written only when the 95 % interval of the difference
excludes zero.

Metrics (each ``{"mean", "ci_low", "ci_high", "n", "method"}``):

=============================  ========================================================  ========
name                           definition                                                interval
=============================  ========================================================  ========
``goals_per_episode``          goals we scored per episode                                t
``conceded_per_episode``       goals the opponents scored per episode                     t
``goal_difference``            goals minus conceded per episode                           t
``pass_attempts_per_episode``  passes we kicked per episode                               t
``pass_success_rate``          completed passes / finished passes, pooled over episodes   Wilson
``interceptions_per_episode``  our passes the opponents intercepted, per episode          t
``ball_out_rate``              fraction of episodes in which the ball went out            Wilson
``possession_time``            time [s] our team held the ball per episode                t
``return``                     episode return (team reward, mean over our agents)         t
``episode_length``             episode duration [s] (or decision steps without a clock)   t
=============================  ========================================================  ========

A finished pass is an attempted one whose outcome is known: a pass still rolling when an episode
is truncated at its time limit (``pass_unfinished`` in the episode record) is neither completed
nor failed, so it is left out of the success rate (before this, it counted as a failure, which
cost the heuristic about 2 points on pass_3v2).

Comparisons: per-episode metrics by a paired t interval of the per-episode differences; the
pass success rate by a paired bootstrap of the pooled ratio (episodes resampled jointly, drawn
from a generator seeded with ``--bootstrap-seed``).

The JSON holds ``args``, ``versions``, ``metrics`` and ``episodes`` of the first agent (the
contract), ``agents`` (every agent's metrics and episodes) and ``comparisons``.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import platform
import sys
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from train import stats
from train.args import parse_args

# --------------------------------------------------------------------------------------------
# Metric definitions
# --------------------------------------------------------------------------------------------

METRICS = (
    "goals_per_episode",
    "conceded_per_episode",
    "goal_difference",
    "pass_attempts_per_episode",
    "pass_success_rate",
    "interceptions_per_episode",
    "ball_out_rate",
    "possession_time",
    "return",
    "episode_length",
)

HIGHER_IS_BETTER: dict[str, bool | None] = {
    "goals_per_episode": True,
    "conceded_per_episode": False,
    "goal_difference": True,
    "pass_attempts_per_episode": None,  # neither direction is better in itself
    "pass_success_rate": True,
    "interceptions_per_episode": False,
    "ball_out_rate": False,
    "possession_time": True,
    "return": True,
    "episode_length": None,
}

_PER_EPISODE = {
    "goals_per_episode": "goals",
    "conceded_per_episode": "conceded",
    "goal_difference": "goal_difference",
    "pass_attempts_per_episode": "pass_attempts",
    "interceptions_per_episode": "interceptions",
    "possession_time": "possession_time",
    "return": "return",
    "episode_length": "duration",
}

# Episode counters in the env's ``info[agent]["stats"]`` (ssl_env.env) → record field names.
STATS_FIELDS = {
    "goals": "goals",
    "conceded": "conceded",
    "pass_attempts": "passes_attempted",
    "pass_completions": "passes_completed",
    "interceptions": "interceptions",
    "ball_out": "ball_out",
    "shots": "shots",
    "possession_time": "possession_time",
}


def _num(x: Any) -> float:
    try:
        value = float(x)
    except (TypeError, ValueError):
        return 0.0
    return value if math.isfinite(value) else 0.0


def episode_record(result: Any, seed: int | None, dt: float | None = None) -> dict[str, Any]:
    """Per-episode record from an :class:`agents.team.EpisodeResult`.

    The event counts are the episode counters of the env's last info (``info["stats"]``, the
    same for every agent); the duration is the last info's ``time`` [s] (without one:
    ``steps · dt``, or decision steps if ``dt`` is ``None``). ``return`` is the mean over our
    agents of their episode return (the team reward makes them equal).
    """
    last: Mapping[str, Any] = {}
    for step_infos in reversed(result.infos):
        if step_infos:
            last = next(iter(step_infos.values()))
            break
    counters = last.get("stats", {}) if isinstance(last.get("stats"), Mapping) else {}
    # our agents only: with opponents="agents" yellow's returns (-1 x ours) are in there too
    returns = [v for a, v in result.returns.items() if not a.startswith("yellow_")]
    duration = _num(last["time"]) if "time" in last else result.steps * (dt or 1.0)
    record: dict[str, Any] = {
        "seed": seed,
        "return": float(np.mean(returns)) if returns else 0.0,
        "steps": int(result.steps),
        "duration": float(duration),
        "terminated": bool(result.terminated),
        "truncated": bool(result.truncated and not result.terminated),
        "end_reason": last.get("end_reason"),
    }
    for name, key in STATS_FIELDS.items():
        value = _num(counters.get(key, 0.0))
        record[name] = value if name == "possession_time" else round(value)
    record["goal_difference"] = record["goals"] - record["conceded"]
    record["pass_unfinished"] = 0
    if record["truncated"]:
        # every pass that ended is one ground-truth pass event; the rest were still rolling
        ended = sum(
            len(next(iter(step_infos.values())).get("pass_events", ()))
            for step_infos in result.infos
            if step_infos
        )
        record["pass_unfinished"] = max(0, record["pass_attempts"] - ended)
    return record


def _value(record: Mapping[str, Any], key: str) -> float:
    """``record[key]``; ``goal_difference`` from goals and conceded in records made before it
    existed."""
    if key == "goal_difference" and key not in record:
        return float(record["goals"]) - float(record.get("conceded", 0))
    return float(record[key])


def _finished(record: Mapping[str, Any]) -> int:
    """Passes of an episode with a known outcome (attempted minus still rolling at truncation)."""
    return int(record["pass_attempts"]) - int(record.get("pass_unfinished", 0))


def aggregate(records: Sequence[Mapping[str, Any]], confidence: float = 0.95) -> dict[str, Any]:
    """Metrics of :data:`METRICS` over per-episode ``records`` (see the module docstring)."""
    out: dict[str, stats.Summary] = {}
    for name, key in _PER_EPISODE.items():
        out[name] = stats.t_interval([_value(r, key) for r in records], confidence)
    attempts = sum(_finished(r) for r in records)
    completions = sum(int(r["pass_completions"]) for r in records)
    out["pass_success_rate"] = stats.wilson_interval(
        min(completions, attempts), attempts, confidence
    )
    outs = sum(1 for r in records if int(r["ball_out"]) > 0)
    out["ball_out_rate"] = stats.wilson_interval(outs, len(records), confidence)
    return {name: out[name] for name in METRICS}


def compare(
    name_a: str,
    rec_a: Sequence[Mapping[str, Any]],
    name_b: str,
    rec_b: Sequence[Mapping[str, Any]],
    rng: np.random.Generator,
    confidence: float = 0.95,
) -> list[dict[str, Any]]:
    """Paired comparisons ``a - b`` for every metric (records in the same seed order)."""
    seeds_a = [r["seed"] for r in rec_a]
    seeds_b = [r["seed"] for r in rec_b]
    if seeds_a != seeds_b:
        raise ValueError("paired comparison needs the same seeds in the same order for both agents")
    results: list[dict[str, Any]] = []
    for metric in METRICS:
        direction = HIGHER_IS_BETTER[metric]
        hib = True if direction is None else direction
        if metric == "pass_success_rate":
            cmp = stats.paired_ratio_difference(
                [r["pass_completions"] for r in rec_a],
                [_finished(r) for r in rec_a],
                [r["pass_completions"] for r in rec_b],
                [_finished(r) for r in rec_b],
                rng,
                metric=metric,
                a=name_a,
                b=name_b,
                higher_is_better=hib,
                confidence=confidence,
            )
        elif metric == "ball_out_rate":
            cmp = stats.paired_difference(
                [float(r["ball_out"] > 0) for r in rec_a],
                [float(r["ball_out"] > 0) for r in rec_b],
                metric=metric,
                a=name_a,
                b=name_b,
                higher_is_better=hib,
                confidence=confidence,
            )
        else:
            key = _PER_EPISODE[metric]
            cmp = stats.paired_difference(
                [_value(r, key) for r in rec_a],
                [_value(r, key) for r in rec_b],
                metric=metric,
                a=name_a,
                b=name_b,
                higher_is_better=hib,
                confidence=confidence,
            )
        entry = cmp.to_json()
        if direction is None:
            entry["higher_is_better"] = None
            if entry["verdict"] is not None:
                lo = cmp.difference.ci_low
                entry["verdict"] = f"{name_a if lo > 0 else name_b} higher on {metric}"
        results.append(entry)
    return results


# --------------------------------------------------------------------------------------------
# Environments and agents
# --------------------------------------------------------------------------------------------

EnvKind = Literal["parallel", "pass_select"]
FieldProfile = Literal["interceptor", "passive", "marker", "zone", "anticipating"]
"""The values ``--opponent-profile`` accepts: the env's opponent profiles except ``keeper``
(``ssl_env.scenarios.OPPONENT_PROFILES``; a test keeps the two equal)."""


def parse_overrides(items: Sequence[str]) -> dict[str, Any]:
    """``("key=value", ...)`` → dict; values are JSON (lists become tuples), else strings."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or not key:
            raise ValueError(f"--env-override expects KEY=VALUE, got {item!r}")
        try:
            value = json.loads(raw)
        except json.JSONDecodeError:
            value = raw
        out[key.strip()] = _tuplify(value)
    return out


def _tuplify(value: Any) -> Any:
    if isinstance(value, list):
        return tuple(_tuplify(v) for v in value)
    return value


def make_env(scenario: str, kind: EnvKind = "parallel", **overrides: Any) -> Any:
    """A parallel env of ``scenario`` (``pass_select``: the single-agent Gymnasium env, adapted)."""
    import ssl_env

    if kind == "parallel":
        return ssl_env.parallel_env(scenario=scenario, **overrides)
    if kind == "pass_select":
        import gymnasium as gym

        from train.vec_env import GymAsParallel

        # The env's own tests run Gymnasium's checker; here it would only re-check every step.
        inner = gym.make(ssl_env.GYM_ID, scenario=scenario, disable_env_checker=True, **overrides)
        return GymAsParallel(inner)
    raise ValueError(f"env kind must be 'parallel' or 'pass_select', got {kind!r}")


def env_overrides(
    scenario: str,
    opponent_profile: str | None = None,
    dynamic_scoring: bool = True,
    persist_statistics: bool = False,
    extra: Mapping[str, Any] | None = None,
    opponent_preset: str | None = None,
    opponents: str = "scripted",
) -> dict[str, Any]:
    """Env overrides for the evaluation options.

    ``opponents``: who plays yellow (the scenario override ``opponents=NAME``, i.e.
    ``opponent_mode``: ``"scripted"``, ``"heuristic"`` = the TIGERs team, ``"heuristic_attack"``).

    ``opponent_preset``: the scenario override ``opponent_preset`` (e.g. ``"strong"``, see
    ``ssl_env.scenarios.OPPONENT_PRESETS``); ``opponent_profile`` wins over its profile.

    ``opponent_profile``: every opponent that is not the keeper plays this profile (``opponents``
    override). ``dynamic_scoring=False`` / ``persist_statistics=True`` are passed as the env
    options ``dynamic_scoring`` / ``persist_statistics`` (only when they differ from the
    defaults, so the flags exist before the env supports them; an env that does not know a key
    rejects it with a ``ValueError`` naming it).
    """
    out: dict[str, Any] = dict(extra or {})
    if opponent_preset is not None:
        from ssl_env.scenarios import OPPONENT_PRESETS

        if opponent_preset not in OPPONENT_PRESETS:
            raise ValueError(
                f"--opponent-preset must be one of {sorted(OPPONENT_PRESETS)}, "
                f"got {opponent_preset!r}"
            )
        out["opponent_preset"] = opponent_preset
    if opponent_profile is not None:
        from ssl_env.scenarios import OPPONENT_PROFILES, make_config

        accepted = [p for p in OPPONENT_PROFILES if p != "keeper"]
        if opponent_profile not in accepted:
            raise ValueError(
                f"--opponent-profile must be one of {accepted}, got {opponent_profile!r}"
            )
        cfg = make_config(scenario, **out)
        pools = tuple(
            ("keeper",) if (i == 0 and cfg.yellow_keeper) else (opponent_profile,)
            for i in range(cfg.n_yellow)
        )
        out["opponents"] = pools
    if opponents != "scripted":
        from ssl_env.scenarios import OPPONENT_MODES

        if opponents not in OPPONENT_MODES:
            raise ValueError(f"--opponents must be one of {OPPONENT_MODES}, got {opponents!r}")
        out["opponent_mode"] = opponents
    if not dynamic_scoring:
        out["dynamic_scoring"] = False
    if persist_statistics:
        out["persist_statistics"] = True
    return out


def _agent_env(env: Any, agent_id: str) -> tuple[Any, Any]:
    return env.observation_space(agent_id), env.action_space(agent_id)


def build_agent(
    spec: str,
    env: Any,
    scenario: str,
    sample: bool = False,
    allow_scenario_mismatch: bool = False,
) -> Any:
    """``heuristic``, ``random`` or a checkpoint path → an agent checked against ``env``."""
    from agents import HeuristicAgent, LearnedAgent, RandomAgent
    from agents.learned import CheckpointError

    if spec == "heuristic":
        return HeuristicAgent.for_env(env)
    if spec == "random":
        space = env.action_space(env.possible_agents[0])
        return RandomAgent(n_actions=int(space.n))
    agent = LearnedAgent.load(spec, deterministic=not sample)
    if agent.scenario is not None and agent.scenario != scenario and not allow_scenario_mismatch:
        raise CheckpointError(
            f"checkpoint {spec!r} was trained on scenario {agent.scenario!r}, not {scenario!r} "
            f"(pass --allow-scenario-mismatch to evaluate it anyway)"
        )
    agent.check_spaces(*_agent_env(env, env.possible_agents[0]))
    from ssl_env.version import ENV_VERSION

    if agent.env_version is not None and agent.env_version != ENV_VERSION:
        # Same spaces, other dynamics: the figures are still valid for this env, but the user
        # should know the policy met another one in training.
        print(
            f"warning: checkpoint {spec!r} was trained on env v{agent.env_version}, "
            f"this is env v{ENV_VERSION}",
            file=sys.stderr,
        )
    return agent


def agent_label(spec: str, specs: Sequence[str]) -> str:
    """Display name: ``heuristic``/``random``, ``learned`` (or ``learned:<stem>`` if several)."""
    if spec in ("heuristic", "random"):
        return spec
    learned = [s for s in specs if s not in ("heuristic", "random")]
    return "learned" if len(learned) == 1 else f"learned:{Path(spec).stem}"


def run_agent(
    env: Any,
    agent: Any,
    seeds: Sequence[int],
    on_episode: Callable[[int, dict[str, Any]], None] | None = None,
) -> list[dict[str, Any]]:
    """Play one episode per seed with ``agent`` acting for every robot; the records."""
    from agents.team import Team, run_episode

    dt = _step_seconds(env)
    records = []
    for k, seed in enumerate(seeds):
        reseed = getattr(agent, "reseed", None)
        if callable(reseed):
            reseed(seed)
        result = run_episode(env, Team(agent), seed=int(seed))
        record = episode_record(result, int(seed), dt)
        records.append(record)
        if on_episode is not None:
            on_episode(k, record)
    return records


def _step_seconds(env: Any) -> float | None:
    config = getattr(getattr(env, "unwrapped", env), "config", None)
    if config is not None and getattr(config, "decision", None) == "fixed":
        return float(config.control_period)
    return None


def versions() -> dict[str, str]:
    """Versions of the packages a result depends on."""
    out = {"python": platform.python_version()}
    for name in ("numpy", "gymnasium", "pettingzoo", "pymunk", "torch", "stable_baselines3"):
        module = sys.modules.get(name)
        if module is None:
            try:
                module = __import__(name)
            except ImportError:
                continue
        out[name] = str(getattr(module, "__version__", "?"))
    try:
        import heuristics

        out["ssl_pass"] = str(heuristics.__version__)
    except (ImportError, AttributeError):
        pass
    return out


def write_json_atomic(path: Path, payload: Any) -> None:
    """Write JSON to ``path`` via a temp file and rename (no half-written result files)."""
    from agents.learned import atomic_write

    text = json.dumps(payload, indent=2, allow_nan=False, default=str) + "\n"
    atomic_write(path, lambda fh: fh.write(text.encode()))


def _clean(value: Any) -> Any:
    """Replace non-finite floats by ``None`` so the JSON is standard."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


# --------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Args:
    """Evaluate agents on identical seeds and write metrics with 95 % intervals as JSON."""

    agent: tuple[str, ...] = ("heuristic",)
    """agents to evaluate: 'heuristic', 'random' or a policy checkpoint path; several are compared
    pairwise on the same seeds"""
    scenario: str = "pass_3v2"
    """scenario preset name (ssl_env.scenarios.SCENARIOS)"""
    episodes: int = 20
    """episodes per agent; episode k uses seed SEED + k"""
    seed: int = 0
    """first episode seed"""
    out: Path = Path("out/eval.json")
    """result JSON file"""
    env: Literal["parallel", "pass_select"] = "parallel"
    """'parallel': the agent acts for every robot of our team; 'pass_select': only the ball
    carrier (ssl_env/PassSelect-v3), teammates heuristic"""
    sample: bool = False
    """learned agents sample from their policy instead of acting greedily"""
    opponent_profile: FieldProfile | None = None
    """make every non-keeper opponent play this profile"""
    opponent_preset: str | None = None
    """opponent preset (scenario override opponent_preset): 'strong' = every non-keeper
    anticipating; --opponent-profile wins over its profile"""
    opponents: Literal["scripted", "heuristic", "heuristic_attack", "agents"] = "scripted"
    """who plays yellow: the scripted profiles, 'heuristic' = the TIGERs team (attack and
    defence, mirrored), 'heuristic_attack' = TIGERs with the ball, scripted without, 'agents' =
    a mirror match: each evaluated agent plays both teams (a checkpoint: equal team sizes
    only; with --env pass_select yellow plays its TIGERs actions); the metrics are blue's"""
    dynamic_scoring: bool = True
    """the pipeline's dynamic success-ratio scoring (--no-dynamic-scoring turns it off)"""
    persist_statistics: bool = False
    """keep the pipeline's pass statistics across episodes"""
    env_override: tuple[str, ...] = ()
    """extra scenario overrides as KEY=VALUE (VALUE parsed as JSON), e.g. kick_noise=0.05"""
    allow_scenario_mismatch: bool = False
    """evaluate a checkpoint on another scenario than it was trained on (spaces must still match)"""
    confidence: float = 0.95
    """confidence level of all intervals"""
    bootstrap_seed: int = 0
    """seed of the generator for bootstrap intervals"""
    quiet: bool = False
    """no per-episode progress output"""

    def validate(self) -> None:
        from ssl_env.scenarios import SCENARIOS

        if self.scenario not in SCENARIOS:
            raise ValueError(
                f"--scenario {self.scenario!r} is unknown; accepted: {sorted(SCENARIOS)}"
            )
        if self.episodes < 1:
            raise ValueError(f"--episodes must be >= 1, got {self.episodes}")
        for name in ("seed", "bootstrap_seed"):
            if getattr(self, name) < 0:
                raise ValueError(
                    f"--{name.replace('_', '-')} must be a non-negative integer, "
                    f"got {getattr(self, name)}"
                )
        check_output_path(self.out, "--out")
        if not 0.0 < self.confidence < 1.0:
            raise ValueError(f"--confidence must be in (0, 1), got {self.confidence}")
        if not self.agent:
            raise ValueError("--agent needs at least one agent")
        for spec in self.agent:
            if spec not in ("heuristic", "random") and not Path(spec).is_file():
                raise ValueError(
                    f"--agent {spec!r} is neither 'heuristic', 'random' nor an existing "
                    f"checkpoint file"
                )
        if len(set(self.agent)) != len(self.agent):
            raise ValueError(f"--agent lists an agent twice: {list(self.agent)}")
        from ssl_env.scenarios import make_config

        # Unknown keys (also dynamic_scoring / persist_statistics while the env lacks them) fail
        # here, naming the key, before any episode runs.
        overrides = env_overrides(
            self.scenario,
            self.opponent_profile,
            self.dynamic_scoring,
            self.persist_statistics,
            parse_overrides(self.env_override),
            self.opponent_preset,
            self.opponents,
        )
        make_config(self.scenario, **overrides)
        if self.env == "parallel" and any(s not in ("heuristic", "random") for s in self.agent):
            from train.selfplay import check_selfplay

            # a checkpoint reads one observation width: in a mirror match both teams need it
            check_selfplay(self.scenario, overrides, self.env)


def check_output_path(path: Path, name: str) -> None:
    """Make sure a file can be written at ``path`` before any work: create its directory, and
    raise ``ValueError`` naming ``name`` if ``path`` is a directory, its parent is a file, or
    the directory is not writable."""
    path = Path(path)
    if path.is_dir():
        raise ValueError(f"{name} {path} is a directory; give a file path, e.g. {path}/eval.json")
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError) as exc:
        raise ValueError(
            f"{name} {path}: cannot create its directory {path.parent} "
            f"(a file is in the way: {exc.filename})"
        ) from None
    except OSError as exc:
        raise ValueError(f"{name} {path}: cannot create its directory: {exc}") from None
    try:
        fd, probe = tempfile.mkstemp(prefix=path.name + ".", suffix=".probe", dir=path.parent)
    except OSError as exc:
        raise ValueError(f"{name} {path}: the directory is not writable: {exc}") from None
    os.close(fd)
    Path(probe).unlink(missing_ok=True)


def evaluate(args: Args) -> dict[str, Any]:
    """Run the evaluation described by ``args``; the result dict (also written to ``args.out``).

    The output location is checked (and its directory created) before the first episode."""
    check_output_path(args.out, "--out")
    overrides = env_overrides(
        args.scenario,
        args.opponent_profile,
        args.dynamic_scoring,
        args.persist_statistics,
        parse_overrides(args.env_override),
        args.opponent_preset,
        args.opponents,
    )
    probe = make_env(args.scenario, args.env, **overrides)
    seeds = [args.seed + k for k in range(args.episodes)]
    labels = [agent_label(s, args.agent) for s in args.agent]
    # Every checkpoint is checked against the env before any episode runs.
    built = [
        build_agent(s, probe, args.scenario, args.sample, args.allow_scenario_mismatch)
        for s in args.agent
    ]
    probe.close()
    per_agent: dict[str, Any] = {}
    records: dict[str, list[dict[str, Any]]] = {}
    for label, spec, agent in zip(labels, args.agent, built, strict=True):

        def progress(k: int, rec: dict[str, Any], label: str = label) -> None:
            if not args.quiet:
                print(
                    f"[{label}] episode {k + 1}/{args.episodes} seed {rec['seed']}: "
                    f"return {rec['return']:.3f}, passes {rec['pass_completions']}/"
                    f"{rec['pass_attempts']}, goals {rec['goals']}",
                    file=sys.stderr,
                )

        # A fresh env per agent: state the env keeps across episodes (persist_statistics) must
        # not leak from one agent's episodes into the next agent's, or the pairing breaks.
        env = make_env(args.scenario, args.env, **overrides)
        records[label] = run_agent(env, agent, seeds, progress)
        env.close()
        metrics = aggregate(records[label], args.confidence)
        per_agent[label] = {
            "spec": spec,
            "metrics": {k: v.to_json() for k, v in metrics.items()},
            "episodes": records[label],
        }
    rng = np.random.default_rng(args.bootstrap_seed)
    comparisons = []
    for a, b in itertools.combinations(labels, 2):
        comparisons.extend(compare(a, records[a], b, records[b], rng, args.confidence))
    first = labels[0]
    args_json = {k: (str(v) if isinstance(v, Path) else v) for k, v in asdict(args).items()}
    result = {
        "args": args_json,
        "scenario": args.scenario,
        "env_overrides": {k: v for k, v in overrides.items()},
        "seeds": seeds,
        "agent": first,
        "metrics": per_agent[first]["metrics"],
        "episodes": per_agent[first]["episodes"],
        "agents": per_agent,
        "comparisons": comparisons,
        "versions": versions(),
    }
    result = _clean(result)
    write_json_atomic(args.out, result)
    return result


def summary_lines(result: Mapping[str, Any]) -> list[str]:
    """A short human-readable summary of a result dict."""
    lines = []
    for label, data in result["agents"].items():
        m = data["metrics"]

        def fmt(name: str, m: Mapping[str, Any] = m) -> str:
            s = m[name]
            if s["mean"] is None:
                return f"{name} n/a"
            lo = "?" if s["ci_low"] is None else f"{s['ci_low']:.3f}"
            hi = "?" if s["ci_high"] is None else f"{s['ci_high']:.3f}"
            return f"{name} {s['mean']:.3f} [{lo}, {hi}]"

        lines.append(
            f"{label}: "
            + "; ".join(
                fmt(n)
                for n in ("return", "pass_success_rate", "goals_per_episode", "goal_difference")
            )
        )
    for c in result["comparisons"]:
        if c["verdict"]:
            d = c["difference"]
            lines.append(
                f"  {c['a']} - {c['b']} {c['metric']}: {d['mean']:+.3f} "
                f"[{d['ci_low']:+.3f}, {d['ci_high']:+.3f}] -> {c['verdict']}"
            )
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(Args, argv, prog="python -m train.evaluate")
    try:
        result = evaluate(args)
    except ValueError as exc:  # a checkpoint that does not fit, an override the env rejects
        print(f"error: {exc}", file=sys.stderr)
        return 2
    for line in summary_lines(result):
        print(line)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
