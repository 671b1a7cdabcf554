"""train.guided on the fake env: guide penalty, value pre-training, validation selection, flags."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from agents import LearnedAgent
from tests.train.fake_env import FakeParallelEnv
from train import guided, ppo


@pytest.fixture
def fake_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(
        ppo, "env_factory", lambda args, evaluation=False: lambda: FakeParallelEnv(max_steps=5)
    )


def _args(out: Path, **kw: object) -> ppo.Args:
    base: dict[str, Any] = {
        "scenario": "pass_3v2",
        "timesteps": 256,
        "out": out,
        "n_envs": 2,
        "n_steps": 16,
        "batch_size": 32,
        "eval_every": 0,
        "checkpoint_every": 128,
        "eval_episodes": 4,
        "progress": False,
        "bc_steps": 500,
        "bc_epochs": 10,
    }
    base.update(kw)
    return ppo.Args(**base)


def test_guide_coefficient_halves_every_half_life() -> None:
    assert guided.guide_coefficient(0.8, 0, 10_000) == 0.8
    assert guided.guide_coefficient(0.8, 1000, 0) == pytest.approx(0.8)
    assert guided.guide_coefficient(0.8, 1000, 1000) == pytest.approx(0.4)
    assert guided.guide_coefficient(0.8, 1000, 3000) == pytest.approx(0.1)


def test_recorded_targets_align_with_the_rollout_buffer(tmp_path: Path, fake_env: None) -> None:
    # The fake env's heuristic action is argmax(obs[:3]) of the same observation: a recorder
    # that is off by one step would match only by chance (~1/3).
    args = _args(tmp_path / "run", timesteps=64, guide_coef=1.0)
    venv = ppo.make_vec_env(args)
    model = ppo.make_model(args, venv)
    seen: list[tuple[np.ndarray, np.ndarray]] = []
    original = guided.guide_step

    def spy(model: Any, targets: np.ndarray, coef: float, batch_size: int, seed: int) -> Any:
        seen.append((np.asarray(model.rollout_buffer.observations).copy(), targets.copy()))
        return original(model, targets, coef, batch_size, seed)

    guided.guide_step = spy  # type: ignore[assignment]
    try:
        cb = guided.make_guided_callback(args, venv, _NullWriter(), None, lambda: None, print, {})
        model.learn(total_timesteps=64, callback=cb)
    finally:
        guided.guide_step = original  # type: ignore[assignment]
    assert seen
    for obs, targets in seen:
        live = targets >= 0
        assert live.mean() > 0.5
        best = np.argmax(obs[..., :3], axis=-1)
        assert np.array_equal(best[live], targets[live])


class _NullWriter:
    def add_scalar(self, *args: Any) -> None:
        pass


def test_guide_penalty_pulls_towards_the_heuristic(tmp_path: Path, fake_env: None) -> None:
    plain = ppo.train(_args(tmp_path / "plain", timesteps=192, learning_rate=1e-3))
    guided_run = ppo.train(
        _args(tmp_path / "guided", timesteps=192, learning_rate=1e-3, guide_coef=5.0)
    )
    # the heuristic's return is 5 (always the rewarded action); the guide gets close to it,
    # plain PPO on this budget does not
    g = guided_run["eval"]["learned"]["return"]["mean"]
    p = plain["eval"]["learned"]["return"]["mean"]
    assert g >= 4.5 and g > p


def test_value_pretraining_fits_the_value_net_only(tmp_path: Path, fake_env: None) -> None:
    import torch

    args = _args(tmp_path / "run")
    venv = ppo.make_vec_env(args)
    model = ppo.make_model(args, venv)
    pi_before = [p.detach().clone() for p in model.policy.mlp_extractor.policy_net.parameters()]
    report = guided.pretrain_value(model, venv, 400, epochs=20, seed=1)
    assert report["value_mse_after"] < 0.5 * report["value_mse_before"]
    pi_after = list(model.policy.mlp_extractor.policy_net.parameters())
    assert all(torch.equal(a, b) for a, b in zip(pi_before, pi_after, strict=True))


def test_validation_keeps_the_best_policy(tmp_path: Path, fake_env: None) -> None:
    out = tmp_path / "run"
    result = ppo.train(
        _args(
            out,
            init_from="heuristic",
            vf_pretrain_steps=200,
            lr_after_bc=1e-4,
            ent_after_bc=0.0,
            val_seeds=4,
            val_every=64,
        )
    )
    state = result["guided"]
    steps = [v["step"] for v in state["validation"]]
    assert steps[0] == 0 and steps == sorted(steps) and len(steps) >= 3
    best = max(v["return"] for v in state["validation"])
    assert state["best_return"] == best
    agent = LearnedAgent.load(out / "best.pt")
    assert agent.metadata["validation"]["return"] == best
    saved = json.loads((out / "checkpoints" / "last.json").read_text())
    assert saved["guided"]["best_step"] == state["best_step"]


def test_after_bc_settings_reach_the_model(tmp_path: Path, fake_env: None) -> None:
    args = _args(tmp_path / "run", init_from="heuristic", lr_after_bc=5e-5, ent_after_bc=0.001)
    model = ppo.make_model(args, ppo.make_vec_env(args))
    assert model.learning_rate == 5e-5 and model.ent_coef == 0.001
    plain = _args(tmp_path / "run2", lr_after_bc=None)
    assert plain.ppo_learning_rate() == plain.learning_rate


@pytest.mark.parametrize(
    ("kw", "message"),
    [
        ({"lr_after_bc": 1e-4}, "--lr-after-bc needs the warm start"),
        ({"init_from": "heuristic", "lr_after_bc": 0.0}, "--lr-after-bc must be > 0"),
        ({"init_from": "heuristic", "ent_after_bc": -1.0}, "--ent-after-bc must be >= 0"),
        ({"guide_coef": -0.1}, "--guide-coef must be >= 0"),
        ({"guide_decay": -5}, "--guide-decay must be >= 0"),
        ({"vf_pretrain_steps": -1}, "--vf-pretrain-steps must be >= 0"),
        ({"val_seeds": 4, "val_every": 0}, "--val-every must be >= 1"),
        ({"val_seeds": 4, "val_seed": 10_002}, "overlaps the evaluation seeds"),
    ],
)
def test_guided_flags_are_checked_early(tmp_path: Path, kw: dict[str, Any], message: str) -> None:
    with pytest.raises(ValueError, match=message):
        _args(tmp_path / "x", **kw).validate()
    assert not (tmp_path / "x").exists()
