"""bench/oracle.py: copy forks continue exactly, fair forks do not, the CLI works."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import ssl_env
from agents import HeuristicAgent
from agents.team import run_episode

_PATH = Path(__file__).resolve().parents[2] / "bench" / "oracle.py"


@pytest.fixture(scope="module")
def oracle() -> ModuleType:
    spec = importlib.util.spec_from_file_location("oracle_bench", _PATH)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["oracle_bench"] = module
    spec.loader.exec_module(module)
    return module


def _first_choice(oracle: ModuleType, kind: str, seed: int, stream: int = 0) -> tuple:
    env = ssl_env.parallel_env("pass_3v2")
    agent = HeuristicAgent.for_env(env)
    obs, infos = env.reset(seed=seed)
    actions = {a: agent.act(o, infos[a]) for a, o in obs.items()}
    choice = oracle.carrier_choice(env, obs, actions, agent, kind, 2, np.random.default_rng(stream))
    assert choice is not None, "pass_3v2 starts with a carrier that has a choice"
    return choice, actions


def test_copy_fork_of_the_heuristic_action_is_the_heuristic_episode(oracle: ModuleType) -> None:
    seed = 3
    (carrier, best, values), actions = _first_choice(oracle, "copy", seed)
    env = ssl_env.parallel_env("pass_3v2")
    played = run_episode(env, HeuristicAgent.for_env(env), seed=seed)
    expected = float(np.mean(list(played.returns.values())))
    assert values[actions[carrier]] == pytest.approx(expected, abs=1e-9)
    assert len(values) >= 2
    assert values[best] >= values[actions[carrier]]


def test_fair_forks_are_reseeded_and_reproducible(oracle: ModuleType) -> None:
    (_, _, copy_values), _ = _first_choice(oracle, "copy", 3)
    (_, _, fair_a), _ = _first_choice(oracle, "fair", 3, stream=5)
    (_, _, fair_b), _ = _first_choice(oracle, "fair", 3, stream=5)
    assert fair_a == fair_b
    assert fair_a.keys() == copy_values.keys()
    assert fair_a != copy_values


def test_horizon_cuts_the_rollout(oracle: ModuleType) -> None:
    env = ssl_env.parallel_env("keepaway_3v2")
    agent = HeuristicAgent.for_env(env)
    obs, infos = env.reset(seed=0)
    actions = {a: agent.act(o, infos[a]) for a, o in obs.items()}
    full = oracle.copy.deepcopy(env)
    start = full.unwrapped._sim.time
    oracle.rollout(full, actions, agent)
    whole = full.unwrapped._sim.time - start
    assert whole > 2.0, "the test needs an episode longer than the horizon"
    cut = oracle.copy.deepcopy(env)
    oracle.rollout(cut, actions, agent, horizon=1.0)
    elapsed = cut.unwrapped._sim.time - start
    # stops at the first step ending >= 1 s after the fork, well before the episode's end
    assert 1.0 <= elapsed < whole
    assert cut.agents, "the cut fork is still mid-episode"


def test_cli_writes_json_and_markdown(oracle: ModuleType, tmp_path: Path) -> None:
    out = tmp_path / "o.json"
    argv = ["--scenario", "attack_4v3", "--opponent-preset", "strong", "--copy", "--seeds", "2"]
    assert oracle.main([*argv, "--out", str(out), "--no-progress"]) == 0
    payload = json.loads(out.read_text())
    summary = payload["summary"]
    assert summary["episodes"] == 2
    assert set(payload["records"]) == {"oracle", "heuristic", "random"}
    # the copy oracle never does worse than the heuristic it falls back to
    for o, h in zip(payload["records"]["oracle"], payload["records"]["heuristic"], strict=True):
        assert o["seed"] == h["seed"]
        assert o["return"] >= h["return"] - 1e-9
    assert "oracle-heuristic" in summary["comparisons"]
    assert "paired difference" in out.with_suffix(".md").read_text()


def test_dump_choices_records_values_of_legal_actions(oracle: ModuleType, tmp_path: Path) -> None:
    out, dump = tmp_path / "o.json", tmp_path / "d.npz"
    argv = ["--scenario", "attack_4v3", "--fair", "--rollouts", "1", "--seeds", "2"]
    assert (
        oracle.main([*argv, "--out", str(out), "--dump-choices", str(dump), "--no-progress"]) == 0
    )
    data = np.load(dump)
    payload = json.loads(out.read_text())
    n = len(data["seed"])
    assert n == sum(r["steps"] for r in payload["records"]["oracle"])
    assert data["obs"].shape[0] == data["mask"].shape[0] == data["values"].shape[0] == n
    evaluated = ~np.isnan(data["values"])
    # values exist only for legal actions, and every carrier choice is there
    assert not (evaluated & ~data["mask"]).any()
    assert evaluated.any(axis=1).sum() == sum(
        r["carrier_choices"] for r in payload["records"]["oracle"]
    )
    rows = np.flatnonzero(evaluated.any(axis=1))
    assert evaluated[rows, data["heuristic"][rows]].all()
    assert set(data["seed"].tolist()) == {0, 1}


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--rollouts", "0"], "--rollouts must be >= 1"),
        (["--scenario", "nope"], "is unknown"),
        (["--seeds", "0"], "--seeds must be >= 1"),
        (["--horizon", "-1"], "--horizon must be"),
        (["--horizon", "nan"], "--horizon must be"),
        (["--fair", "--dump-choices", "x.npy"], "must end in .npz"),
        (["--copy", "--dump-choices", "x.npz"], "needs --fair"),
    ],
)
def test_cli_rejects_bad_arguments(
    oracle: ModuleType,
    tmp_path: Path,
    extra: list[str],
    message: str,
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        oracle.parse([*extra, "--out", str(tmp_path / "x.json")])
    assert message in capsys.readouterr().err
