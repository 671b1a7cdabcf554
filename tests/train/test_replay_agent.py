"""``python -m train.replay``: a learned policy chooses the passes on a recorded game."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

pytest.importorskip("google.protobuf")
torch = pytest.importorskip("torch")

from agents.learned import LearnedAgent, build_actor, describe_space, save_checkpoint  # noqa: E402
from heuristics.geometry import Field  # noqa: E402
from ssl_env.behaviours import BehaviourConfig  # noqa: E402
from ssl_env.league.synthetic import write_synthetic_log  # noqa: E402
from ssl_env.observations import ObservationLayout  # noqa: E402
from ssl_env.replay import ReplayConfig, replay  # noqa: E402
from ssl_env.scenarios import make_config  # noqa: E402
from train.replay import AgentChooser, main, scenario_of  # noqa: E402

FIELD = Field.div_b()


@pytest.fixture(scope="module")
def log_6v6(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("agent_replay") / "game.log"
    write_synthetic_log(path, 4.0, seed=3, n_per_team=6, field=FIELD)
    return path


def _checkpoint(path: Path, scenario: str, *, copy_hint: bool) -> Path:
    """A policy for ``scenario``: with ``copy_hint`` it plays the heuristic's action (its
    weights read only the one-hot hint), else random weights without a hint."""
    cfg = make_config(scenario)
    layout = ObservationLayout(cfg.n_blue, cfg.n_yellow, cfg.n_candidates, FIELD)
    n_act = cfg.n_candidates + 2
    torch.manual_seed(0)
    if copy_hint:
        actor = build_actor(layout.size + n_act, n_act, [], "tanh")
        with torch.no_grad():
            actor[0].weight.zero_()
            actor[0].bias.zero_()
            actor[0].weight[:, layout.size :] = 100.0 * torch.eye(n_act)
    else:
        actor = build_actor(layout.size, n_act, [16], "tanh")
    meta: dict[str, Any] = {
        "observation_space": describe_space(layout.space()),
        "action_space": {"type": "Discrete", "n": n_act},
        "network": {"hidden": [] if copy_hint else [16], "activation": "tanh"},
        "heuristic_hint": copy_hint,
        "scenario": scenario,
        "env_overrides": {},
    }
    save_checkpoint(path, actor.state_dict(), meta)
    return path


def _config() -> ReplayConfig:
    return ReplayConfig(field="div_b", pictures=False, progress=False)


def test_a_policy_that_copies_the_heuristic_picks_the_phase_selectors_passes(
    log_6v6: Path, tmp_path: Path
) -> None:
    agent = LearnedAgent.load(_checkpoint(tmp_path / "p.pt", "game_6v6", copy_hint=True))
    chooser = AgentChooser(agent, scenario_of(agent))
    result = replay(log_6v6, _config(), chooser=chooser)
    s = chooser.summary()
    assert s["decisions"] > 20  # the synthetic game holds and passes the ball
    assert s["agreement_with_heuristic"] == 1.0
    assert s["passes"] + s["shots"] + s["holds"] == s["decisions"]
    assert s["not_decided"]["team_size"] == 0
    # A slot decodes to the phase selector's own pass wherever the selector chose one; where it
    # chose none the heuristic plays slot 0 only when it must (our restart, or held too long).
    passes = [d for d in chooser.decisions if d["kind"] == "pass"]
    assert passes
    for d in passes:
        if d["selector_index"] is not None:
            assert d["pass_index"] == d["selector_index"]
        else:
            assert d["action"] == 0
            assert d["our_restart"] or d["held_for"] >= BehaviourConfig().max_hold_time
    assert any(d["selector_index"] is not None for d in passes)
    # Every frame is either decided or counted with its reason.
    assert s["decisions"] + s["not_decided"]["no_carrier"] == result.pipeline_runs


def test_a_random_policy_changes_the_choices(log_6v6: Path, tmp_path: Path) -> None:
    agent = LearnedAgent.load(_checkpoint(tmp_path / "r.pt", "game_6v6", copy_hint=False))
    chooser = AgentChooser(agent, scenario_of(agent))
    result = replay(log_6v6, _config(), chooser=chooser)
    baseline = replay(log_6v6, _config())
    assert chooser.summary()["agreement_with_heuristic"] < 1.0
    chosen = [(r["frame"], r["target_x"], r["target_y"]) for r in result.rows]
    phase = [(r["frame"], r["target_x"], r["target_y"]) for r in baseline.rows]
    assert chosen != phase


def test_a_policy_of_other_team_sizes_is_not_asked_and_says_so(
    log_6v6: Path, tmp_path: Path
) -> None:
    agent = LearnedAgent.load(_checkpoint(tmp_path / "s.pt", "pass_3v2", copy_hint=False))
    chooser = AgentChooser(agent, scenario_of(agent))
    result = replay(log_6v6, _config(), chooser=chooser)
    baseline = replay(log_6v6, _config())
    s = chooser.summary()
    assert s["decisions"] == 0
    assert s["not_decided"]["team_size"] == result.pipeline_runs
    assert [r["frame"] for r in result.rows] == [r["frame"] for r in baseline.rows]


def test_cli_writes_agent_json(log_6v6: Path, tmp_path: Path) -> None:
    ckpt = _checkpoint(tmp_path / "p.pt", "game_6v6", copy_hint=True)
    out = tmp_path / "out"
    main(
        [
            *(str(log_6v6), "--team", "blue", "--out", str(out), "--agent", str(ckpt)),
            *("--field", "div_b", "--no-pictures", "--no-progress", "--max-frames", "60"),
        ]
    )
    summary = json.loads((out / "agent.json").read_text())
    assert summary["scenario"] == "game_6v6"
    assert summary["decisions"] + summary["not_decided"]["no_carrier"] == 60
    assert (out / "passes.csv").is_file() and (out / "summary.json").is_file()


def test_cli_bad_input_is_named(log_6v6: Path, tmp_path: Path) -> None:
    base = [str(log_6v6), "--team", "blue", "--out", str(tmp_path / "o"), "--no-progress"]
    with pytest.raises(SystemExit, match="no checkpoint at"):
        main([*base, "--agent", str(tmp_path / "missing.pt")])
    ckpt = _checkpoint(tmp_path / "p.pt", "game_6v6", copy_hint=True)
    with pytest.raises(SystemExit, match=r"time_left must be a fraction in \[0, 1\]"):
        main([*base, "--agent", str(ckpt), "--time-left", "1.5"])
    # A file where the output directory should be: named before the replay runs.
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(SystemExit, match="error"):
        main([str(log_6v6), "--team", "blue", "--out", str(blocker), "--agent", str(ckpt)])


def test_carrier_needs_the_ball_at_the_robot(tmp_path: Path) -> None:
    from heuristics.world import WorldState

    agent = LearnedAgent.load(_checkpoint(tmp_path / "p.pt", "game_6v6", copy_hint=True))
    chooser = AgentChooser(agent, scenario_of(agent))
    ours = np.array([[-4.0, 0.0], [1.0, 0.0], [2.0, 1.0], [2.0, -1.0], [0.0, 2.0], [0.0, -2.0]])
    theirs = -ours
    zeros = np.zeros((6, 2))
    near = WorldState(FIELD, np.array([1.1, 0.0]), np.zeros(2), ours, zeros, theirs, zeros)
    far = WorldState(FIELD, np.array([1.5, 0.0]), np.zeros(2), ours, zeros, theirs, zeros)
    assert chooser.carrier(near) == 1
    assert chooser.carrier(far) is None
