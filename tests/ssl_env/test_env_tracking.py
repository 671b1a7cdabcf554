"""Pass tracking in the env (issue 6): ground-truth events, tracker records, statistics source."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np
import pytest

import ssl_env
from heuristics.tracking import PassOutcome
from ssl_env.behaviours import TaskKind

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


def _force_redirect(env: Any) -> None:
    """Mark every candidate of the current decision as planned with receive mode REDIRECT."""
    d = env._decision
    out = d.output
    batch = dataclasses.replace(out.batch, redirect=np.ones(len(out.batch), dtype=bool))
    env._decision = dataclasses.replace(d, output=dataclasses.replace(out, batch=batch))


def test_redirect_pass_is_redirected_not_stopped() -> None:
    # replan_hz=0: the forced REDIRECT plan must stay the plan (re-planning would replace it
    # with the pipeline's own receive mode 3 frames on)
    env = ssl_env.parallel_env("pass_3v2", kick_noise=0.0, decision="fixed", replan_hz=0)
    redirected = 0
    for seed in range(8):
        _, infos = env.reset(seed=seed)
        carrier = next(iter(infos.values()))["carrier"]
        slots = env._decision.slots[env.possible_agents.index(carrier)]
        if not slots.valid[0]:
            continue
        _force_redirect(env)
        receiver = int(env._decision.output.batch.receiver[slots.pass_index[0]])
        _, _, _, _, infos = env.step({carrier: 0})
        assert env._ep.tasks[receiver].kind is TaskKind.REDIRECT
        assert env._ep.tasks[receiver].aim[0] == pytest.approx(env.field.half_length)  # their goal
        events: list[str] = []
        while env.agents and not any(
            e["receiver"] == receiver for e in next(iter(infos.values()))["pass_events"]
        ):
            _, _, _, _, infos = env.step({})
            events += next(iter(infos.values()))["events"]
        if "pass_received" in events:
            # kicked on at once: counted as a shot, nobody holds the ball afterwards
            assert events[events.index("pass_received") + 1] == "kick"
            assert env._ep.ledger.stats["shots"] == 1
            assert env._ep.ledger.stats["passes_completed"] == 1
            redirected += 1
    assert redirected >= 2
