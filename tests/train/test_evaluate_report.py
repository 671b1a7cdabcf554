"""Evaluation maths on synthetic records and the report writer (no simulator needed)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from agents.team import EpisodeResult
from tests.train.fake_env import FakeParallelEnv
from train import evaluate, ppo, report


def _records(
    rng: np.random.Generator, n: int, p_complete: float, bonus: float
) -> list[dict[str, Any]]:
    out = []
    for k in range(n):
        attempts = int(rng.integers(0, 5))
        out.append(
            {
                "seed": k,
                "return": float(rng.normal(bonus, 0.2)),
                "steps": 5,
                "duration": float(rng.uniform(2, 8)),
                "goals": int(rng.random() < 0.2 + bonus / 10),
                "conceded": 0,
                "pass_attempts": attempts,
                "pass_completions": int(rng.binomial(attempts, p_complete)),
                "interceptions": int(rng.integers(0, 2)),
                "ball_out": int(rng.random() < 0.3),
                "shots": 0,
                "possession_time": float(rng.uniform(1, 5)),
            }
        )
    return out


def test_episode_record_reads_the_env_counters() -> None:
    stats = {
        "passes_attempted": 3.0,
        "passes_completed": 2.0,
        "interceptions": 1.0,
        "goals": 1.0,
        "conceded": 0.0,
        "ball_out": 0.0,
        "shots": 1.0,
        "possession_time": 4.25,
    }
    infos = [
        {"blue_0": {"stats": dict.fromkeys(stats, 0.0), "time": 0.0}},
        {"blue_0": {"stats": stats, "time": 6.5, "end_reason": "goal"}, "blue_1": {}},
    ]
    result = EpisodeResult({"blue_0": 1.0, "blue_1": 1.0}, 1, True, False, infos)
    rec = evaluate.episode_record(result, 7)
    assert rec["pass_attempts"] == 3 and rec["pass_completions"] == 2
    assert rec["goals"] == 1 and rec["interceptions"] == 1 and rec["possession_time"] == 4.25
    assert rec["duration"] == 6.5 and rec["end_reason"] == "goal" and rec["seed"] == 7
    assert rec["return"] == 1.0 and rec["terminated"] and not rec["truncated"]


def test_a_pass_still_rolling_at_the_time_limit_is_unfinished_not_failed() -> None:
    stats = {"passes_attempted": 3.0, "passes_completed": 1.0}
    events = [{"outcome": "completed"}]
    infos = [
        {"blue_0": {"stats": dict.fromkeys(stats, 0.0), "time": 0.0, "pass_events": []}},
        {"blue_0": {"stats": stats, "time": 9.0, "pass_events": events}},
        {
            "blue_0": {
                "stats": stats,
                "time": 20.0,
                "end_reason": "time_limit",
                "pass_events": events,
            }
        },
    ]
    truncated = evaluate.episode_record(EpisodeResult({"blue_0": 0.0}, 2, False, True, infos), 1)
    # 3 kicked, 2 ended (one per step above): 1 still rolling
    assert truncated["pass_unfinished"] == 1
    m = evaluate.aggregate([truncated])
    assert m["pass_success_rate"].n == 2 and m["pass_success_rate"].mean == pytest.approx(0.5)
    ended = evaluate.episode_record(EpisodeResult({"blue_0": 0.0}, 2, True, False, infos), 1)
    assert ended["pass_unfinished"] == 0  # a terminated episode leaves no pass open
    assert evaluate.aggregate([ended])["pass_success_rate"].n == 3


def test_aggregate_and_compare() -> None:
    rng = np.random.default_rng(0)
    a = _records(rng, 60, 0.9, 1.0)
    b = _records(rng, 60, 0.3, 0.0)
    m = evaluate.aggregate(a)
    assert set(m) == set(evaluate.METRICS)
    att = sum(r["pass_attempts"] for r in a)
    comp = sum(r["pass_completions"] for r in a)
    assert m["pass_success_rate"].mean == pytest.approx(comp / att)
    assert m["pass_success_rate"].method == "wilson" and m["pass_success_rate"].n == att
    assert m["ball_out_rate"].n == 60
    for s in m.values():
        assert s.ci_low <= s.mean <= s.ci_high
    cmps = {c["metric"]: c for c in evaluate.compare("a", a, "b", b, np.random.default_rng(0))}
    assert cmps["return"]["verdict"] == "a better on return"
    assert cmps["pass_success_rate"]["verdict"] == "a better on pass_success_rate"
    # Neutral metric: a verdict names the higher one, not the "better" one.
    assert cmps["pass_attempts_per_episode"]["higher_is_better"] is None
    with pytest.raises(ValueError, match="same seeds"):
        evaluate.compare("a", a, "b", b[::-1], np.random.default_rng(0))


def test_overrides_and_flags() -> None:
    assert evaluate.parse_overrides(["kick_noise=0.05", "region=[0, 4, -3, 3]", "name=x"]) == {
        "kick_noise": 0.05,
        "region": (0, 4, -3, 3),
        "name": "x",
    }
    with pytest.raises(ValueError, match="KEY=VALUE"):
        evaluate.parse_overrides(["oops"])
    o = evaluate.env_overrides("pass_3v2", opponent_profile="marker")
    assert o["opponents"] == (("keeper",), ("marker",))
    with pytest.raises(ValueError, match="opponent-profile"):
        evaluate.env_overrides("pass_3v2", opponent_profile="bogus")
    flags = evaluate.env_overrides("pass_3v2", dynamic_scoring=False, persist_statistics=True)
    assert flags == {"dynamic_scoring": False, "persist_statistics": True}
    args = evaluate.Args(agent=("heuristic",))
    with pytest.raises(ValueError, match="unknown"):
        evaluate.Args(scenario="nope").validate()
    with pytest.raises(ValueError, match="checkpoint file"):
        evaluate.Args(agent=("no/such/file.pt",)).validate()
    with pytest.raises(ValueError, match="twice"):
        evaluate.Args(agent=("random", "random")).validate()
    assert args.dynamic_scoring


def test_report_tables_and_plots(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    rng = np.random.default_rng(1)
    recs = {"learned": _records(rng, 20, 0.8, 1.0), "heuristic": _records(rng, 20, 0.8, 0.9)}
    result = {
        "scenario": "pass_3v2",
        "seeds": list(range(20)),
        "agents": {
            k: {
                "metrics": {n: s.to_json() for n, s in evaluate.aggregate(v).items()},
                "episodes": v,
            }
            for k, v in recs.items()
        },
        "comparisons": evaluate.compare(
            "learned", recs["learned"], "heuristic", recs["heuristic"], np.random.default_rng(0)
        ),
    }
    res_file = tmp_path / "eval.json"
    evaluate.write_json_atomic(res_file, evaluate._clean(result))
    json.loads(res_file.read_text())  # strict JSON
    # A tiny training run on the fake env for the learning curves.
    monkeypatch.setattr(
        ppo, "env_factory", lambda args, evaluation=False: lambda: FakeParallelEnv(max_steps=5)
    )
    run = tmp_path / "run"
    ppo.train(
        ppo.Args(
            timesteps=128,
            out=run,
            n_steps=16,
            batch_size=32,
            eval_every=64,
            eval_episodes=2,
            checkpoint_every=64,
            progress=False,
        )
    )
    out = tmp_path / "report"
    path = report.write_report(report.Args(results=(res_file,), runs=(run,), out=out))
    text = path.read_text()
    assert "| learned |" in text and "| heuristic |" in text
    assert "learned − heuristic" in text
    assert "![metrics](metrics.png)" in text and "![learning curves](learning_curves.png)" in text
    assert (out / "metrics.png").stat().st_size > 10_000
    assert (out / "learning_curves.png").stat().st_size > 10_000
    scalars = report.read_scalars(run / "tb")
    assert "eval/learned_return" in scalars and "charts/episodic_return" in scalars
    assert any(t.startswith("losses/") for t in scalars)
    with pytest.raises(ValueError, match="at least one"):
        report.Args().validate()
