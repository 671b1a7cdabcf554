"""The flattening VecEnv: slots, seeds, truncation, padding, masks, and reproducible training."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tests.train.fake_env import FakeParallelEnv
from train.vec_env import ParallelVecEnv


def _venv(n: int = 2, **kw: object) -> ParallelVecEnv:
    return ParallelVecEnv([lambda: FakeParallelEnv(**kw) for _ in range(n)])  # type: ignore[arg-type]


def test_slots_are_copies_times_agents() -> None:
    venv = _venv(3)
    assert venv.num_envs == 6
    assert venv.observation_space.shape == (4,)
    venv.seed(10)
    obs = venv.reset()
    assert obs.shape == (6, 4)
    assert [e.resets for e in venv.envs] == [[10], [11], [12]]
    masks = np.stack(venv.env_method("action_masks"))
    assert masks.shape == (6, 3) and masks.dtype == bool
    # The mask of a slot is the one its agent observed.
    for j in range(6):
        copy, agent = divmod(j, 2)
        env = venv.envs[copy]
        np.testing.assert_array_equal(obs[j], env._obs[env.possible_agents[agent]]["observation"])
        assert venv.last_infos[j]["heuristic_action"] == env._best[env.possible_agents[agent]]
    assert venv.has_attr("action_masks")


def test_seeded_resets_are_identical_and_autoresets_continue_the_generator() -> None:
    runs = []
    for _ in range(2):
        venv = _venv(2, max_steps=3)
        venv.seed(4)
        trace = [venv.reset()]
        for _ in range(7):
            trace.append(venv.step(np.zeros(4, dtype=np.int64))[0])
        runs.append(np.stack(trace))
        # Only the first reset is seeded; auto-resets continue the copy's generator.
        assert venv.envs[0].resets == [4, None, None]
    np.testing.assert_array_equal(runs[0], runs[1])


def test_truncation_is_reported_and_termination_is_not_truncation() -> None:
    venv = _venv(1, max_steps=2)
    venv.seed(0)
    venv.reset()
    _, _, dones, infos = venv.step(np.zeros(2, dtype=np.int64))
    assert not dones.any()
    env = venv.envs[0]
    returned = []
    real_step = env.step

    def recording_step(actions: dict[str, int]) -> tuple[object, ...]:
        out = real_step(actions)
        returned.append(out[0]["a_0"]["observation"].copy())
        return out

    env.step = recording_step  # type: ignore[method-assign]
    obs, _, dones, infos = venv.step(np.zeros(2, dtype=np.int64))
    last_obs = returned[-1]
    assert dones.all()
    assert all(i["TimeLimit.truncated"] for i in infos)
    np.testing.assert_array_equal(infos[0]["terminal_observation"], last_obs)
    # After the auto-reset the returned observation is the new episode's first one.
    np.testing.assert_array_equal(obs[0], venv.envs[0]._obs["a_0"]["observation"])
    assert not np.array_equal(obs[0], infos[0]["terminal_observation"])

    term = _venv(1, max_steps=50, p_terminate=1.0)
    term.seed(0)
    term.reset()
    _, _, dones, infos = term.step(np.zeros(2, dtype=np.int64))
    assert dones.all()
    assert not any(i["TimeLimit.truncated"] for i in infos)


def test_agent_done_early_is_padded_until_the_copy_resets() -> None:
    venv = _venv(1, max_steps=3, staggered=True)
    venv.seed(0)
    venv.reset()
    obs, rew, dones, infos = venv.step(np.zeros(2, dtype=np.int64))
    assert dones.tolist() == [False, True]
    assert infos[1]["TimeLimit.truncated"] is False
    assert np.all(obs[1] == 0)
    assert venv.action_masks()[1].all()  # a padded slot allows every action
    obs, rew, dones, infos = venv.step(np.zeros(2, dtype=np.int64))
    assert dones.tolist() == [False, False] and rew[1] == 0.0
    obs, rew, dones, infos = venv.step(np.zeros(2, dtype=np.int64))
    # a_0 truncates; the padding episode of a_1 is closed in the same step.
    assert dones.tolist() == [True, True]
    assert infos[0]["TimeLimit.truncated"] is True
    assert infos[1]["TimeLimit.truncated"] is False
    assert not np.all(obs[1] == 0)  # both slots restarted


def test_rejects_bad_setups() -> None:
    with pytest.raises(ValueError, match="at least one"):
        ParallelVecEnv([])
    with pytest.raises(ValueError, match="possible_agents"):
        ParallelVecEnv([FakeParallelEnv], agents=["nobody"])


def _train(seed: int) -> list[torch.Tensor]:
    from sb3_contrib import MaskablePPO

    venv = _venv(2)
    model = MaskablePPO("MlpPolicy", venv, n_steps=16, batch_size=32, n_epochs=2, seed=seed)
    model.learn(128)
    return [p.detach().clone() for p in model.policy.parameters()]


def test_seeded_training_gives_identical_weights() -> None:
    a, b, c = _train(3), _train(3), _train(4)
    assert all(torch.equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(torch.equal(x, y) for x, y in zip(a, c, strict=True))


def test_heuristic_hint_appends_the_one_hot() -> None:
    venv = ParallelVecEnv([FakeParallelEnv], heuristic_hint=True)
    assert venv.observation_space.shape == (7,)
    venv.seed(0)
    obs = venv.reset()
    env = venv.envs[0]
    for j, agent in enumerate(env.possible_agents):
        np.testing.assert_array_equal(obs[j, :4], env._obs[agent]["observation"])
        np.testing.assert_array_equal(obs[j, 4:], np.eye(3)[env._best[agent]])
    obs, *_ = venv.step(np.zeros(2, dtype=np.int64))
    assert obs[:, 4:].sum(axis=1).tolist() == [1.0, 1.0]
