"""The PPO script's machinery in-process on the fake env: BC warm start, eval, checkpoints, resume.

The subprocess smoke runs on the real simulator are in ``test_scripts.py``.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from agents import LearnedAgent
from tests.train.fake_env import FakeParallelEnv
from train import ppo
from train.bc import discounted_returns


@pytest.fixture
def fake_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(
        ppo, "env_factory", lambda args, evaluation=False: lambda: FakeParallelEnv(max_steps=5)
    )


def _args(out: Path, **kw: object) -> ppo.Args:
    base = {
        "scenario": "pass_3v2",
        "timesteps": 256,
        "out": out,
        "n_envs": 2,
        "n_steps": 16,
        "batch_size": 32,
        "eval_every": 128,
        "checkpoint_every": 128,
        "eval_episodes": 4,
        "progress": False,
        "bc_steps": 1000,
        "bc_epochs": 20,
    }
    base.update(kw)
    return ppo.Args(**base)  # type: ignore[arg-type]


def test_bc_warm_start_starts_at_the_heuristic(tmp_path: Path, fake_env: None) -> None:
    result = ppo.train(_args(tmp_path / "run", init_from="heuristic"))
    assert result["timesteps"] >= 256
    state = json.loads((tmp_path / "run" / "checkpoints" / "last.json").read_text())
    first = state["eval_history"][0]
    assert first["step"] == 0
    # The fake env's heuristic action is the optimal one (return 5 per episode); after cloning
    # the greedy policy plays it almost always.
    assert first["heuristic"]["return"]["mean"] == 5.0
    assert first["learned"]["return"]["mean"] >= 4.5
    agent = LearnedAgent.load(tmp_path / "run" / "policy.pt")
    assert agent.metadata["scenario"] == "pass_3v2"
    assert agent.metadata["config"]["init_from"] == "heuristic"
    assert "torch" in agent.metadata["versions"]
    from ssl_env.version import ENV_VERSION

    assert agent.env_version == ENV_VERSION
    tags = {p.name for p in (tmp_path / "run" / "tb").iterdir()}
    assert tags  # an events file exists


def test_random_init_is_far_from_the_heuristic(tmp_path: Path, fake_env: None) -> None:
    result = ppo.train(_args(tmp_path / "run", timesteps=64, eval_every=0))
    state = json.loads((tmp_path / "run" / "checkpoints" / "last.json").read_text())
    assert state["eval_history"][0]["learned"]["return"]["mean"] < 4.0
    assert result["timesteps"] >= 64


def test_resume_continues_from_the_checkpoint(tmp_path: Path, fake_env: None) -> None:
    out = tmp_path / "run"
    ppo.train(_args(out, timesteps=128))
    first = json.loads((out / "checkpoints" / "last.json").read_text())
    assert first["timesteps"] == 128
    with pytest.raises(ValueError, match="--resume"):
        _args(out, timesteps=256).validate()
    with pytest.raises(ValueError, match="differs"):
        _args(out, timesteps=256, resume=True, hidden=(32,)).validate()
    resumed = _args(out, timesteps=256, resume=True)
    resumed.validate()
    ppo.train(resumed)
    state = json.loads((out / "checkpoints" / "last.json").read_text())
    assert state["timesteps"] == 256
    steps = [h["step"] for h in state["eval_history"]]
    assert steps[0] == 0 and steps == sorted(steps) and steps[-1] == 256
    assert not list((out / "checkpoints").glob("*.tmp"))


def test_invalid_args_fail_before_work(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="unknown"):
        _args(tmp_path, scenario="nope").validate()
    with pytest.raises(ValueError, match="batch-size"):
        _args(tmp_path, batch_size=10_000).validate()
    with pytest.raises(ValueError, match="no checkpoint"):
        _args(tmp_path / "empty", resume=True).validate()
    with pytest.raises(ValueError, match="timesteps"):
        _args(tmp_path, timesteps=0).validate()
    assert not (tmp_path / "empty").exists()


def test_discounted_returns() -> None:
    r = np.array([[1.0], [1.0], [1.0]])
    d = np.array([[0.0], [1.0], [0.0]])
    np.testing.assert_allclose(discounted_returns(r, d, 0.5), [[1.5], [1.0], [1.0]])


def test_hinted_policy_round_trip(tmp_path: Path, fake_env: None) -> None:
    out = tmp_path / "run"
    ppo.train(_args(out, timesteps=64, eval_every=0, heuristic_hint=True, init_from="heuristic"))
    agent = LearnedAgent.load(out / "policy.pt")
    assert agent.uses_hint and agent.obs_dim == 4 + 3
    assert agent.metadata["observation_space"]["shape"] == [4]  # the env's own observation
    obs = {"observation": np.zeros(4, np.float32), "action_mask": np.ones(3, np.int8)}
    assert agent.act(obs, {"heuristic_action": 2}) == 2  # cloned: follows the hint
    with pytest.raises(ValueError, match="heuristic_action"):
        agent.act(obs, {})


def test_plain_ppo_without_masks(tmp_path: Path, fake_env: None) -> None:
    out = tmp_path / "run"
    ppo.train(_args(out, timesteps=64, eval_every=0, masking="none", init_from="heuristic"))
    agent = LearnedAgent.load(out / "policy.pt")
    assert agent.metadata["algorithm"] == "PPO"
    first = json.loads((out / "checkpoints" / "last.json").read_text())["eval_history"][0]
    assert first["learned"]["return"]["mean"] >= 4.5


def test_evaluate_warns_on_another_env_version(
    tmp_path: Path, fake_env: None, capsys: pytest.CaptureFixture[str]
) -> None:
    from agents.learned import load_checkpoint, save_checkpoint
    from train.evaluate import build_agent

    ppo.train(_args(tmp_path / "run", timesteps=64, eval_every=0))
    meta, state = load_checkpoint(tmp_path / "run" / "policy.pt")
    meta["env_version"] = -1
    old = tmp_path / "old.pt"
    save_checkpoint(old, state, meta)
    env = FakeParallelEnv(max_steps=5)
    build_agent(str(tmp_path / "run" / "policy.pt"), env, "pass_3v2")
    assert "trained on env" not in capsys.readouterr().err
    build_agent(str(old), env, "pass_3v2")
    assert "trained on env v-1" in capsys.readouterr().err
