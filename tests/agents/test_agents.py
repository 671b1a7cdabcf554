"""Agents without the simulator: random, heuristic rule, learned checkpoints, team runner."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from gymnasium import spaces

from agents import CheckpointError, HeuristicAgent, LearnedAgent, RandomAgent, Team, run_episode
from agents.learned import CHECKPOINT_FORMAT, build_actor, save_checkpoint
from heuristics.geometry import Field
from ssl_env.observations import ObservationLayout
from tests.train.fake_env import FakeParallelEnv

K = 8
N_ACT = K + 2


# ------------------------------------------------------------------------------- RandomAgent
def test_random_agent_is_uniform_over_valid_actions() -> None:
    mask = np.array([1, 0, 1, 1, 0, 0, 0, 0, 0, 1], dtype=np.int8)
    agent = RandomAgent(seed=3)
    draws = np.array(
        [agent.act({"observation": np.zeros(3), "action_mask": mask}) for _ in range(4000)]
    )
    assert set(np.unique(draws)) == {0, 2, 3, 9}
    counts = np.bincount(draws, minlength=N_ACT)[[0, 2, 3, 9]]
    # 4000 draws over 4 actions: 1000 each, sd ~27; 5 sd is a safe but real bound.
    assert np.all(np.abs(counts - 1000) < 140)
    again = RandomAgent(seed=3)
    assert [again.act({"action_mask": mask, "observation": 0}) for _ in range(50)] == draws[
        :50
    ].tolist()


def test_random_agent_mask_from_info_and_errors() -> None:
    agent = RandomAgent(seed=0)
    assert agent.act(np.zeros(3), {"action_mask": np.eye(5)[2]}) == 2
    with pytest.raises(ValueError, match="no action"):
        agent.act({"observation": 0, "action_mask": np.zeros(4)})
    with pytest.raises(ValueError, match="n_actions"):
        agent.act(np.zeros(3))
    assert 0 <= RandomAgent(n_actions=4, seed=1).act(np.zeros(3)) < 4
    with pytest.raises(ValueError, match="rng or seed"):
        RandomAgent(rng=np.random.default_rng(), seed=1)


# ---------------------------------------------------------------------------- HeuristicAgent
def _layout() -> ObservationLayout:
    return ObservationLayout(3, 2, K, Field.div_b())


def _vector(
    layout: ObservationLayout,
    carrier: bool,
    shoot_available: bool = True,
    shoot_score: float = 0.0,
    valid: tuple[int, ...] = (0, 1, 2),
    selected: int | None = None,
) -> dict[str, np.ndarray]:
    v = np.zeros(layout.size, dtype=np.float32)
    v[layout.offsets["self"].start + 6] = float(carrier)
    shoot = layout.offsets["shoot"].start
    v[shoot] = float(shoot_available)
    v[shoot + 1] = shoot_score
    slots = layout.slot_view(v)
    for i in valid:
        slots[i, 0] = 1.0
    if selected is not None:
        slots[selected, 14] = 1.0
    mask = np.zeros(N_ACT, dtype=np.int8)
    mask[list(valid)] = 1
    mask[K] = int(shoot_available and carrier)
    mask[K + 1] = 1
    return {"observation": v, "action_mask": mask}


def test_heuristic_rule_for_the_carrier() -> None:
    lay = _layout()
    agent = HeuristicAgent(layout=lay, shoot_threshold=0.5)
    assert agent.act(_vector(lay, True, shoot_score=0.6, selected=1)) == K  # shoot
    assert agent.act(_vector(lay, True, shoot_score=0.5, selected=1)) == K  # at the threshold
    assert agent.act(_vector(lay, True, shoot_score=0.4, selected=1)) == 1  # the selected pass
    assert agent.act(_vector(lay, True, shoot_available=False, shoot_score=0.9, selected=2)) == 2
    assert agent.act(_vector(lay, True, shoot_score=0.1)) == K + 1  # nothing selected: hold
    strict = HeuristicAgent(layout=lay, shoot_threshold=0.95)
    assert strict.act(_vector(lay, True, shoot_score=0.9, selected=0)) == 0


def test_heuristic_rule_for_the_others() -> None:
    lay = _layout()
    env_mode = HeuristicAgent(layout=lay)
    assert env_mode.act(_vector(lay, False, selected=1)) == 1  # receiver: run to the target
    assert env_mode.act(_vector(lay, False)) == K + 1  # the env's support positioning
    spots = HeuristicAgent(layout=lay, positioning="spots")
    assert spots.act(_vector(lay, False, selected=2)) == 2  # receiver: run to the pass target
    assert spots.act(_vector(lay, False)) == 0  # best-rated reception spot
    assert spots.act(_vector(lay, False, valid=())) == K + 1  # no spot: hold


def test_heuristic_prefers_the_env_action_and_validates() -> None:
    lay = _layout()
    agent = HeuristicAgent(layout=lay)
    assert agent.act(_vector(lay, True, shoot_score=0.9), {"heuristic_action": 4}) == 4
    assert HeuristicAgent().act({"observation": np.zeros(3)}, {"heuristic_action": 7}) == 7
    with pytest.raises(ValueError, match="layout"):
        HeuristicAgent().act({"observation": np.zeros(3)}, {})
    with pytest.raises(ValueError, match="features"):
        agent.decide({"observation": np.zeros(3)})
    with pytest.raises(ValueError, match="shoot_threshold"):
        HeuristicAgent(shoot_threshold=2.0)
    with pytest.raises(ValueError, match="positioning"):
        HeuristicAgent(positioning="nowhere")


# ------------------------------------------------------------------------------ LearnedAgent
def _meta(obs_dim: int = 5, n: int = 4, hidden: tuple[int, ...] = (8,)) -> dict[str, object]:
    return {
        "observation_space": {"type": "Box", "shape": [obs_dim], "dtype": "float32"},
        "action_space": {"type": "Discrete", "n": n},
        "network": {"hidden": list(hidden), "activation": "tanh"},
        "scenario": "pass_3v2",
    }


def _save(path: Path, obs_dim: int = 5, n: int = 4) -> object:
    import torch

    torch.manual_seed(0)
    actor = build_actor(obs_dim, n, [8], "tanh")
    save_checkpoint(path, actor.state_dict(), _meta(obs_dim, n))
    return actor


def test_checkpoint_round_trip(tmp_path: Path) -> None:
    import torch

    path = tmp_path / "p.pt"
    actor = _save(path)
    agent = LearnedAgent.load(path)
    x = np.random.default_rng(0).normal(size=(7, 5)).astype(np.float32)
    with torch.no_grad():
        want = actor(torch.from_numpy(x)).numpy()  # type: ignore[operator]
    np.testing.assert_allclose(agent.logits(x), want, rtol=1e-6)
    assert agent.scenario == "pass_3v2"
    assert [p.name for p in tmp_path.iterdir()] == ["p.pt"]  # no temp file left behind
    # Greedy respects the mask; sampling only draws valid actions and is seeded.
    best = int(np.argmax(want[0]))
    mask = np.ones(4, dtype=np.int8)
    mask[best] = 0
    assert agent.act({"observation": x[0], "action_mask": mask}) != best
    s1 = LearnedAgent.load(path, deterministic=False, seed=5)
    s2 = LearnedAgent.load(path, deterministic=False, seed=5)
    d1 = [s1.act({"observation": x[0], "action_mask": mask}) for _ in range(30)]
    d2 = [s2.act({"observation": x[0], "action_mask": mask}) for _ in range(30)]
    assert d1 == d2 and best not in d1
    agent.check_spaces(
        spaces.Dict(
            {
                "observation": spaces.Box(-1, 1, (5,), np.float32),
                "action_mask": spaces.Box(0, 1, (4,), np.int8),
            }
        ),
        spaces.Discrete(4),
    )


def test_bad_checkpoints_are_refused_with_a_reason(tmp_path: Path) -> None:
    import torch

    with pytest.raises(CheckpointError, match="not found"):
        LearnedAgent.load(tmp_path / "missing.pt")
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"\x00not a checkpoint at all" * 10)
    with pytest.raises(CheckpointError, match="corrupt"):
        LearnedAgent.load(garbage)
    good = tmp_path / "good.pt"
    _save(good)
    truncated = tmp_path / "truncated.pt"
    truncated.write_bytes(good.read_bytes()[: good.stat().st_size // 2])
    with pytest.raises(CheckpointError, match="corrupt"):
        LearnedAgent.load(truncated)
    other = tmp_path / "other.pt"
    torch.save({"format": "something-else", "state_dict": {}}, other)
    with pytest.raises(CheckpointError, match=f"not an '{CHECKPOINT_FORMAT}'"):
        LearnedAgent.load(other)
    payload = torch.load(good, weights_only=True)
    payload["format_version"] = 99
    future = tmp_path / "future.pt"
    torch.save(payload, future)
    with pytest.raises(CheckpointError, match="format version 99"):
        LearnedAgent.load(future)
    # Weights that do not fit the declared network.
    mism = tmp_path / "mismatch.pt"
    actor = build_actor(6, 4, [8], "tanh")
    save_checkpoint(mism, actor.state_dict(), _meta(obs_dim=5))
    with pytest.raises(CheckpointError, match="do not fit"):
        LearnedAgent.load(mism)


def test_space_mismatch_is_named(tmp_path: Path) -> None:
    path = tmp_path / "p.pt"
    _save(path)
    agent = LearnedAgent.load(path)
    with pytest.raises(CheckpointError, match=r"observation space mismatch.*\(5,\).*\(7,\)"):
        agent.check_spaces(spaces.Box(-1, 1, (7,), np.float32), spaces.Discrete(4))
    with pytest.raises(CheckpointError, match="action space mismatch"):
        agent.check_spaces(spaces.Box(-1, 1, (5,), np.float32), spaces.Discrete(6))
    with pytest.raises(ValueError, match="expects 5"):
        agent.act(np.zeros(7))


def test_import_agents_does_not_import_torch() -> None:
    code = (
        "import sys, agents; agents.HeuristicAgent(); agents.RandomAgent(seed=0); "
        "print('torch' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


# ------------------------------------------------------------------------------------ Team
def test_team_runs_an_episode_and_counts_returns() -> None:
    env = FakeParallelEnv(max_steps=6)
    result = run_episode(env, HeuristicAgent(), seed=1)  # the fake env's heuristic is optimal
    assert result.steps == 6 and result.truncated and not result.terminated
    assert result.returns == {"a_0": 6.0, "a_1": 6.0}
    assert len(result.infos) == 7
    mixed = Team({"a_0": HeuristicAgent()}, default=RandomAgent(seed=0))
    r2 = run_episode(env, mixed, seed=1)
    assert r2.returns["a_0"] == 6.0 and r2.returns["a_1"] < 6.0
    with pytest.raises(KeyError, match="no policy"):
        Team({"a_0": HeuristicAgent()}).policy("a_1")
