"""Pass tracking in the env (issue 6): ground-truth events, tracker records, statistics source."""

from __future__ import annotations

from typing import Any

import pytest

import ssl_env
from heuristics.tracking import PassOutcome

OUTCOMES = {o.value for o in PassOutcome}


def _play(source: str, episodes: int = 4) -> tuple[Any, list[dict[str, Any]], list[dict[str, Any]]]:
    env = ssl_env.parallel_env("pass_3v2", statistics_source=source, persist_statistics=True)
    truth: list[dict[str, Any]] = []
    tracked: list[dict[str, Any]] = []
    for seed in range(episodes):
        _, infos = env.reset(seed=seed)
        while env.agents:
            _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
            info = next(iter(infos.values()))
            truth += info["pass_events"]
            tracked += info["tracked_passes"]
    return env, truth, tracked


@pytest.mark.parametrize("source", ["tracker", "ground_truth"])
def test_pass_events_and_tracked_records_agree(source: str) -> None:
    env, truth, tracked = _play(source)
    assert len(truth) >= 5
    for g in truth:
        assert g["outcome"] in OUTCOMES
        assert g["kick"] in ("STRAIGHT", "CHIP")
        assert g["end_time"] >= g["kick_time"]
    paired = 0
    agree = 0
    for g in truth:
        near = [t for t in tracked if abs(t["kick_time"] - g["kick_time"]) < 0.1]
        if near:
            paired += 1
            t = near[0]
            agree += (t["receiver"] == g["receiver"]) and (
                (t["outcome"] == "success") == (g["outcome"] == "success")
            )
    assert paired >= 0.8 * len(truth)
    assert agree >= 0.8 * paired
    stats = env.pass_statistics
    expected = len(tracked) if source == "tracker" else sum(g["pass"] is not None for g in truth)
    # the tracker leaves out passes blocked right at the kick (spec §12.1), hence <=
    assert 0 < stats.n_passes <= expected


def test_statistics_source_is_validated() -> None:
    with pytest.raises(ValueError, match="statistics_source"):
        ssl_env.parallel_env("pass_3v2", statistics_source="oracle")
