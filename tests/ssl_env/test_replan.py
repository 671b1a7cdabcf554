"""Re-planning the pass being prepared at ``replan_hz`` (issue 13 §2, :mod:`ssl_env.replan`)."""

from __future__ import annotations

import copy
import dataclasses
import importlib
import itertools
import math
import pickle
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import ssl_env
import ssl_env.replan as rp
from heuristics.pipeline import PassPipeline, PipelineOutput
from heuristics.rating import RATING_ORDER, PassRating
from heuristics.selection import SelectionConfig
from ssl_env.behaviours import TaskKind
from ssl_env.infos import EVENT_KINDS, numeric_keys
from ssl_env.scenarios import make_config
from tests.ssl_env.test_pickle_continuation import _same

ENV_MODULE = importlib.import_module("ssl_env.env")  # the package's ``env`` is a function
Policy = Callable[[ssl_env.SslParallelEnv, dict[str, dict[str, Any]]], dict[str, int]]


def heuristic(env: ssl_env.SslParallelEnv, infos: dict[str, dict[str, Any]]) -> dict[str, int]:
    return {a: int(infos[a]["heuristic_action"]) for a in env.agents}


def masked_random(seed: int) -> Policy:
    rng = np.random.default_rng(seed)

    def act(env: ssl_env.SslParallelEnv, infos: dict[str, dict[str, Any]]) -> dict[str, int]:
        return {a: int(rng.choice(np.flatnonzero(infos[a]["action_mask"]))) for a in env.agents}

    return act


def best_slot(env: ssl_env.SslParallelEnv, infos: dict[str, dict[str, Any]]) -> dict[str, int]:
    """A policy that is not the selector: the carrier always passes to slot 0 (best
    INTERCEPTION) when it is valid, the others do what the heuristic does."""
    actions = heuristic(env, infos)
    for a in env.agents:
        if infos[a]["is_carrier"] and infos[a]["action_mask"][0]:
            actions[a] = 0
    return actions


def play(env: ssl_env.SslParallelEnv, seed: int, policy: Policy, max_steps: int = 400) -> list[Any]:
    """Every output of one seeded episode."""
    obs, infos = env.reset(seed=seed)
    outputs: list[Any] = [obs, infos]
    for _ in range(max_steps):
        if not env.agents:
            break
        out = env.step(policy(env, infos))
        infos = out[4]
        outputs.append(out)
    return outputs


class Spy:
    """Wraps :func:`ssl_env.replan.replan` (the env calls it through the module) and keeps
    every call's preparation and result."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        self.calls: list[tuple[rp.Preparation, rp.Replanned]] = []
        real = rp.replan

        def spy(*args: Any, **kwargs: Any) -> rp.Replanned:
            result = real(*args, **kwargs)
            self.calls.append((args[1], result))
            return result

        monkeypatch.setattr(rp, "replan", spy)


# ------------------------------------------------------------------------------ the override


@pytest.mark.parametrize(
    "bad", [-1.0, -20, math.nan, math.inf, 61.0, 120, 25.0, 7.0, True, "20", None]
)
def test_bad_replan_hz_is_rejected_naming_it(bad: Any) -> None:
    with pytest.raises(ValueError, match="replan_hz"):
        make_config("pass_3v2", replan_hz=bad)


@pytest.mark.parametrize(("hz", "frames"), [(0, 0), (0.0, 0), (20, 3), (60, 1), (1.5, 40)])
def test_accepted_replan_hz_and_its_period(hz: float, frames: int) -> None:
    config = make_config("pass_3v2", replan_hz=hz)
    assert config.replan_hz == float(hz)
    assert rp.replan_period(config.replan_hz) == frames


def test_default_is_20_hz() -> None:
    assert make_config("pass_3v2").replan_hz == rp.DEFAULT_REPLAN_HZ == 20.0


def test_pass_aborted_is_a_numeric_event_kind() -> None:
    assert rp.PASS_ABORTED in EVENT_KINDS
    assert "events_pass_aborted" in numeric_keys()


# ------------------------------------------------------------------------------ replan_hz = 0


@pytest.mark.parametrize("decision", ["event", "fixed"])
def test_zero_never_replans(monkeypatch: pytest.MonkeyPatch, decision: str) -> None:
    """0 = plan once per decision: the re-planning is never entered (so neither the rng nor
    the tasks are touched; bench/episode_digest.py --set replan_hz=0 compares whole episodes
    with the code before re-planning)."""

    def fail(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("re-planned with replan_hz=0")

    monkeypatch.setattr(rp, "replan", fail)
    monkeypatch.setattr(rp, "replan_episode", fail)
    monkeypatch.setattr(ENV_MODULE, "start_preparation", fail)
    monkeypatch.setattr(ENV_MODULE, "replan_episode", fail)
    env = ssl_env.parallel_env("pass_3v2", replan_hz=0, decision=decision)
    for seed in range(3):
        outputs = play(env, seed, heuristic)
        assert env._episode().preparing is None
        assert all(rp.PASS_ABORTED not in o[4]["blue_0"]["events"] for o in outputs[2:])


# ------------------------------------------------------------------------------ 20 Hz


def test_target_follows_the_replanned_pass(monkeypatch: pytest.MonkeyPatch) -> None:
    """At 20 Hz the prepared pass is re-planned every 3 frames, keeps its receiver, and its
    target moves; the shooter's task, the receiver's task and the judged plan move with it."""
    spy = Spy(monkeypatch)
    env = ssl_env.parallel_env("pass_3v2", replan_hz=20)
    moved = 0
    checked = 0
    real_retask = rp.retask

    def checking_retask(tasks: Any, plan: Any, world: Any, behaviour: Any) -> Any:
        nonlocal checked
        new = real_retask(tasks, plan, world, behaviour)
        assert new[plan.shooter].kind is TaskKind.PASS
        assert new[plan.shooter].target == plan.target
        assert new[plan.shooter].speed == plan.kick_speed
        assert new[plan.shooter].since == tasks[plan.shooter].since  # timeout from the decision
        if new[plan.receiver].kind in (TaskKind.RECEIVE, TaskKind.REDIRECT):
            assert new[plan.receiver].target == plan.target
        checked += 1
        return new

    monkeypatch.setattr(rp, "retask", checking_retask)
    for seed in range(4):
        play(env, seed, heuristic)
    assert spy.calls
    for prep, result in spy.calls:
        if result.preparation is not None:
            assert result.preparation.receiver == prep.receiver
            assert result.preparation.plan.receiver == prep.receiver
            assert result.preparation.plan.shooter == prep.shooter
            memory = result.preparation.memory
            assert memory.selected is not None
            assert memory.selected_pass == result.preparation.plan
            if result.preparation.plan.target != prep.plan.target:
                moved += 1
    assert moved > 0
    assert checked > 0


def test_kicks_are_judged_against_the_replanned_plan(monkeypatch: pytest.MonkeyPatch) -> None:
    spy = Spy(monkeypatch)
    env = ssl_env.parallel_env("pass_3v2", replan_hz=20)
    planned_targets = set()
    kicked = 0
    for seed in range(6):
        for out in play(env, seed, heuristic)[2:]:
            for event in out[4]["blue_0"]["pass_events"]:
                if event["pass"] is not None:
                    kicked += 1
                    planned_targets.add(tuple(event["target"]))
    replanned = {r.preparation.plan.target for _, r in spy.calls if r.preparation is not None}
    assert kicked > 0
    assert planned_targets & replanned  # passes were kicked at re-planned targets


class Collapsing(PassPipeline):
    """A pipeline whose INTERCEPTION scores collapse to 0 from the first re-planning on."""

    collapse = False

    def run(self, *args: Any, **kwargs: Any) -> PipelineOutput:
        out = super().run(*args, **kwargs)
        if not self.collapse:
            return out
        scores = out.score_array.copy()
        scores[:, RATING_ORDER.index(PassRating.INTERCEPTION)] = 0.0
        return dataclasses.replace(out, score_array=scores)


def test_a_collapsing_pass_is_aborted_with_the_event(monkeypatch: pytest.MonkeyPatch) -> None:
    """When no pass to the receiver passes its phase any more: the event ``pass_aborted``, the
    shooter holds the ball, the receiver is released, no kick, and the step ends at once with a
    new decision."""
    env = ssl_env.parallel_env("pass_3v2", replan_hz=20)
    pipeline = Collapsing(env._pipeline.config)
    env._pipeline = pipeline
    real = rp.replan
    seen: list[rp.Replanned] = []

    def collapse_then_replan(*args: Any, **kwargs: Any) -> rp.Replanned:
        pipeline.collapse = True
        try:
            result = real(*args, **kwargs)
        finally:
            pipeline.collapse = False
        seen.append(result)
        return result

    monkeypatch.setattr(rp, "replan", collapse_then_replan)
    aborted_steps = 0
    for seed in range(6):
        _, infos = env.reset(seed=seed)
        while env.agents:
            actions = heuristic(env, infos)
            carrier = next((a for a in env.agents if infos[a]["is_carrier"]), None)
            passing = (
                carrier is not None
                and actions[carrier] < env.config.n_candidates
                and infos[carrier]["selected_phase"] is not None
            )
            t0 = infos["blue_0"]["time"]
            _, _, _, _, infos = env.step(actions)
            if not passing or rp.PASS_ABORTED not in infos["blue_0"]["events"]:
                continue
            aborted_steps += 1
            ep = env._episode()
            assert "kick" not in infos["blue_0"]["events"]
            assert infos["blue_0"]["time"] - t0 < 0.1  # the first re-planning, 3 frames on
            shooter = env.possible_agents.index(carrier)
            assert ep.tasks[shooter].kind is TaskKind.HOLD
            assert all(t.kind not in (TaskKind.RECEIVE, TaskKind.REDIRECT) for t in ep.tasks)
            assert shooter not in ep.ledger.plans
            assert ep.preparing is None
            assert infos[carrier]["is_carrier"]  # the new decision: the carrier chooses again
    assert aborted_steps > 0
    assert any(r.preparation is None for r in seen)


def test_a_pass_no_phase_admitted_is_never_aborted(monkeypatch: pytest.MonkeyPatch) -> None:
    """A learned agent's (or a forced) pass that no phase admitted is kicked as planned when
    nothing to its receiver passes a phase: it follows only passes some phase admits."""
    env = ssl_env.parallel_env("pass_3v2", replan_hz=20)
    pipeline = Collapsing(env._pipeline.config)
    env._pipeline = pipeline
    real = rp.replan
    results: list[tuple[rp.Preparation, rp.Replanned]] = []

    def collapse_then_replan(*args: Any, **kwargs: Any) -> rp.Replanned:
        pipeline.collapse = True
        try:
            result = real(*args, **kwargs)
        finally:
            pipeline.collapse = False
        results.append((args[1], result))
        return result

    monkeypatch.setattr(rp, "replan", collapse_then_replan)
    for seed in range(8):
        play(env, seed, masked_random(seed))
    unphased = [(p, r) for p, r in results if p.phase is None]
    assert unphased
    for prep, result in unphased:
        assert result.preparation is prep  # unchanged, not aborted
        assert not result.changed
    phased = [r for p, r in results if p.phase is not None]
    assert all(r.preparation is None for r in phased)


@pytest.mark.parametrize("policy_name", ["random", "best_slot"])
def test_learned_and_random_agents_are_replanned_too(
    monkeypatch: pytest.MonkeyPatch, policy_name: str
) -> None:
    """Execution re-plans whoever chose the pass: passes other than the selector's are
    re-planned (and moved) like the heuristic's."""
    spy = Spy(monkeypatch)
    real_start = rp.start_preparation
    others: set[tuple[int, int]] = set()

    def recording_start(decision: Any, intents: Any, plans: Any, ep: Any, pipe: Any) -> Any:
        prep = real_start(decision, intents, plans, ep, pipe)
        for robot in plans:
            if intents[robot].pass_index != decision.output.selected:
                others.add((prep.start_frame, prep.shooter))
        return prep

    monkeypatch.setattr(ENV_MODULE, "start_preparation", recording_start)
    env = ssl_env.parallel_env("pass_3v2", replan_hz=20)
    replanned_others = 0
    for seed in range(6):
        others.clear()
        spy.calls.clear()
        play(env, seed, masked_random(seed) if policy_name == "random" else best_slot)
        replanned_others += sum((p.start_frame, p.shooter) in others for p, _ in spy.calls)
    assert replanned_others > 0


# ------------------------------------------------------------------------------ phase_of


def test_phase_of_selected_and_other_passes() -> None:
    env = ssl_env.parallel_env("pass_3v2", replan_hz=20)
    selection: SelectionConfig = env._pipeline.config.selection
    checked_selected = checked_other = 0
    for seed in range(10):
        env.reset(seed=seed)
        out = env._current_decision().output
        for index in range(len(out.batch)):
            phase = rp.phase_of(out, index, selection)
            if index == out.selected:
                assert phase == out.selected_phase
                checked_selected += 1
                continue
            checked_other += 1
            if phase is None:
                continue
            row = selection.phases[[p.name for p in selection.phases].index(phase)]
            one = {r: v[index : index + 1] for r, v in out.scores.items()}
            assert row.admissible(one, np.zeros(1, bool), out.batch.is_chip[index : index + 1])[0]
    assert checked_selected > 0
    assert checked_other > 0


# ------------------------------------------------------------------------------ determinism


def test_same_seed_same_episode_at_20_hz() -> None:
    a = ssl_env.parallel_env("attack_4v3", replan_hz=20)
    b = ssl_env.parallel_env("attack_4v3", replan_hz=20)
    for seed in (3, 4):
        assert _same(play(a, seed, heuristic), play(b, seed, heuristic))


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_copy_mid_preparation_continues_identically(how: str) -> None:
    """In fixed mode a preparation spans decision steps: a copy taken while a pass is
    prepared (``ep.preparing`` set, the kick not done) continues bit for bit."""
    env = ssl_env.parallel_env("pass_3v2", replan_hz=20, decision="fixed")
    copied = None
    for seed in range(10):
        _, infos = env.reset(seed=seed)
        for _ in range(200):
            if not env.agents:
                break
            _, _, _, _, infos = env.step(heuristic(env, infos))
            prep = env._episode().preparing if env.agents else None
            if prep is not None and env._episode().tasks[prep.shooter].kind is TaskKind.PASS:
                copied = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
                break
        if copied is not None:
            break
    assert copied is not None, "no step ended while a pass was prepared"
    assert copied._episode().preparing is not None
    infos_a = infos_b = infos
    for _ in range(40):
        if not env.agents:
            break
        out_a = env.step(heuristic(env, infos_a))
        out_b = copied.step(heuristic(copied, infos_b))
        assert _same(out_a, out_b)
        infos_a, infos_b = out_a[4], out_b[4]


def test_next_decision_remembers_the_last_replanning(monkeypatch: pytest.MonkeyPatch) -> None:
    """The decision after a re-planning runs the pipeline with that re-planning's output as
    ``previous=`` (the original carries the last frame's output)."""
    log: list[tuple[str, Any]] = []

    class Recording(PassPipeline):
        def run(self, *args: Any, **kwargs: Any) -> PipelineOutput:
            log.append(("run", kwargs.get("previous")))
            return super().run(*args, **kwargs)

    real = rp.replan

    def spy(*args: Any, **kwargs: Any) -> rp.Replanned:
        result = real(*args, **kwargs)
        log.append(("replan", result.output))
        return result

    monkeypatch.setattr(rp, "replan", spy)
    env = ssl_env.parallel_env("pass_3v2", replan_hz=20)
    env._pipeline = Recording(env._pipeline.config)
    for seed in range(3):
        play(env, seed, heuristic)
    checked = 0
    for (kind, output), (next_kind, previous) in itertools.pairwise(log):
        if kind == "replan" and next_kind == "run":  # the next re-planning's or the decision's
            assert previous is output
            checked += 1
    assert checked > 0
