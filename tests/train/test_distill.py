"""train.distill: soft targets, the validation gain, and a checkpoint that LearnedAgent loads."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from agents import LearnedAgent
from train import distill
from train.evaluate import make_env


def _spaces(scenario: str = "attack_4v3") -> tuple[int, int]:
    env = make_env(scenario, "pass_select")
    a = env.possible_agents[0]
    return int(env.observation_space(a)["observation"].shape[0]), int(env.action_space(a).n)


def _data(path: Path, rows: int, d: int, n: int, seed: int = 0) -> Path:
    """Rows where the oracle finds action 1 better than the heuristic's when feature 0 > 0."""
    gen = np.random.default_rng(seed)
    obs = gen.normal(size=(rows, d)).astype(np.float32)
    mask = np.zeros((rows, n), dtype=bool)
    mask[:, :3] = True
    heuristic = np.zeros(rows, dtype=np.int64)
    values = np.full((rows, n), np.nan)
    choice = np.arange(rows) % 2 == 0  # every other row is a carrier choice
    obs[:, 1] = np.where(choice, 3.0, -3.0)  # which the features show (as "has the ball" does)
    values[choice, 0] = 0.0
    values[choice, 1] = np.where(obs[choice, 0] > 0, 0.5, -0.5) + gen.normal(0, 0.2, choice.sum())
    values[choice, 2] = -1.0
    np.savez(
        path,
        obs=obs,
        mask=mask,
        heuristic=heuristic,
        values=values,
        seed=np.arange(rows) // 2,
        step=np.arange(rows) % 2,
    )
    return path


def test_soft_targets() -> None:
    values = np.array([[0.0, 0.1, np.nan], [np.nan, np.nan, np.nan]])
    mask = np.array([[True, True, False], [True, True, True]])
    t = distill.soft_targets(values, np.array([0, 2]), mask, temperature=0.1)
    assert t[0, 2] == 0.0 and t[0, 1] > t[0, 0] > 0
    assert t[0, :2].sum() == pytest.approx(1.0)
    assert t[0, 1] / t[0, 0] == pytest.approx(np.e)
    np.testing.assert_array_equal(t[1], [0.0, 0.0, 1.0])


def test_gain_per_choice() -> None:
    values = np.array([[0.0, 0.3, -1.0], [0.0, -0.2, 0.1], [np.nan, np.nan, np.nan]])
    mask = np.ones((3, 3), dtype=bool)
    logits = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 9.0]])
    gain, oracle, changed, choices = distill.gain_per_choice(logits, values, np.zeros(3, int), mask)
    assert choices == 2
    assert gain == pytest.approx(0.15)
    assert oracle == pytest.approx(0.2)
    assert changed == pytest.approx(0.5)


def test_learns_when_to_deviate_and_loads(tmp_path: Path) -> None:
    d, n = _spaces()
    data = _data(tmp_path / "d.npz", 1600, d, n)
    out = tmp_path / "p.pt"
    args = distill.parse(
        [
            str(data),
            "--scenario",
            "attack_4v3",
            "--out",
            str(out),
            "--epochs",
            "40",
            "--hidden",
            "32",
        ]
    )
    report = distill.train(args)
    # the right rule (deviate to 1 when feature 0 > 0) gains 0.25 per choice on average
    assert report["val_gain_per_choice"] > 0.15
    assert 0.3 < report["val_changed"] < 0.7
    agent = LearnedAgent.load(out)
    assert agent.uses_hint and agent.metadata["env"] == "pass_select"
    assert agent.scenario == "attack_4v3" and agent.env_version is not None
    env = make_env("attack_4v3", "pass_select")
    obs, infos = env.reset(seed=0)
    a = env.possible_agents[0]
    action = agent.act(obs[a], infos[a])
    assert bool(np.asarray(obs[a]["action_mask"])[action])


def test_bad_input_fails_early(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        distill.parse([str(tmp_path / "x.npz"), "--scenario", "attack_4v3", "--out", "p.zip"])
    assert "--out must end in .pt" in capsys.readouterr().err
    args = distill.parse(
        [str(tmp_path / "x.npz"), "--scenario", "attack_4v3", "--out", str(tmp_path / "p.pt")]
    )
    with pytest.raises(ValueError, match="does not exist"):
        distill.train(args)
    wrong = _data(tmp_path / "w.npz", 20, 5, 3)
    args = distill.parse([str(wrong), "--scenario", "attack_4v3", "--out", str(tmp_path / "p.pt")])
    with pytest.raises(ValueError, match="another scenario"):
        distill.train(args)
    assert not (tmp_path / "p.pt").exists()


def test_mixed_env_versions_are_refused(tmp_path: Path) -> None:
    d, n = _spaces()
    a = _data(tmp_path / "a.npz", 20, d, n)
    b = tmp_path / "b.npz"
    np.savez(b, **{**dict(np.load(a)), "env_version": np.array(99)})
    with pytest.raises(ValueError, match="different env versions"):
        distill.load_rows([a, b])
    assert int(distill.load_rows([b])["env_version"]) == 99


def test_the_committed_policy_loads_and_fits_the_env() -> None:
    from ssl_env.version import ENV_VERSION

    path = Path(__file__).resolve().parents[2] / "results" / "policies" / "attack_4v3_strong.pt"
    agent = LearnedAgent.load(path)
    assert agent.scenario == "attack_4v3"
    assert agent.metadata["env_overrides"]["opponent_preset"] == "strong"
    # trained on oracle data of env v2; evaluated on this env (docs/results.md §9)
    assert agent.env_version is not None and agent.env_version <= ENV_VERSION
    env = make_env("attack_4v3", "pass_select", opponent_preset="strong")
    a = env.possible_agents[0]
    agent.check_spaces(env.observation_space(a), env.action_space(a))
