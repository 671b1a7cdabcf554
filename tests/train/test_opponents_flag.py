"""``--opponents`` of train.ppo, train.rllib and train.evaluate (issue 14 §1)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from train import evaluate, ppo, rllib


def test_ppo_opponents_flag_sets_the_opponent_mode(tmp_path: Path) -> None:
    args = ppo.Args(scenario="game_6v6", opponents="heuristic", out=tmp_path / "r")
    assert args.overrides() == {"opponent_mode": "heuristic"}
    assert ppo.Args(scenario="game_6v6", out=tmp_path / "r").overrides() == {}
    args.validate()
    env = ppo.env_factory(args)()
    assert env.config.opponent_mode == "heuristic" and env.yellow_team is not None


def test_rllib_opponents_flag_sets_the_opponent_mode(tmp_path: Path) -> None:
    args = rllib.Args(scenario="game_6v6", opponents="heuristic_attack", out=tmp_path / "r")
    assert args.overrides() == {"opponent_mode": "heuristic_attack"}
    args.validate()
    assert "opponents" in rllib._RESUME_KEYS


def test_tiny_ppo_run_against_the_tigers_team(tmp_path: Path) -> None:
    """A tiny PPO budget trains and evaluates against yellow's TIGERs team end to end."""
    args = ppo.Args(
        scenario="pass_3v2",
        opponents="heuristic",
        timesteps=64,
        out=tmp_path / "run",
        n_envs=1,
        n_steps=32,
        batch_size=32,
        eval_every=0,
        checkpoint_every=64,
        eval_episodes=1,
        progress=False,
        env_override=("max_episode_time=4.0",),
    )
    result = ppo.train(args)
    assert result["timesteps"] >= 64
    state = json.loads((tmp_path / "run" / "checkpoints" / "last.json").read_text())
    assert state["config"]["opponents"] == "heuristic"


def test_evaluate_against_the_tigers_team(tmp_path: Path) -> None:
    out = tmp_path / "eval.json"
    args = evaluate.Args(
        agent=("heuristic", "random"),
        scenario="pass_3v2",
        episodes=2,
        opponents="heuristic",
        out=out,
        quiet=True,
        env_override=("max_episode_time=4.0",),
    )
    result = evaluate.evaluate(args)
    assert result["env_overrides"] == {"opponent_mode": "heuristic", "max_episode_time": 4.0}
    m = result["agents"]["heuristic"]["metrics"]
    assert {"goal_difference", "conceded_per_episode"} <= set(m)
    with pytest.raises(ValueError, match="--opponents must be one of"):
        evaluate.env_overrides("pass_3v2", opponents="tigers")
    assert evaluate.env_overrides("pass_3v2", opponents="agents") == {"opponent_mode": "agents"}
