"""The env with the clients people use (issue 10 §2-§3): render modes through ``gym.make``, the
PettingZoo state API, unknown keywords, tensor actions, AEC action errors, ``infos="numeric"``
(TorchRL's ``PettingZooWrapper``, Tianshou's vector env) and that none of it changes episodes."""

from __future__ import annotations

import warnings
from typing import Any

import gymnasium
import numpy as np
import pytest
from pettingzoo.test import state_test

import ssl_env
from ssl_env.aec import DoneAgentActionError, SslAecEnv
from ssl_env.infos import END_REASONS, EVENT_KINDS, STATS, numeric_keys
from ssl_env.wrappers import PassSelectEnv, PassSelectFlatEnv

SHORT: dict[str, Any] = {"max_episode_time": 3.0}


def heuristic(infos: dict[str, dict[str, Any]], agents: list[str]) -> dict[str, int]:
    return {a: int(infos[a]["heuristic_action"]) for a in agents}


# ----------------------------------------------------------------------------- render modes


@pytest.mark.parametrize(
    "cls", [ssl_env.SslParallelEnv, SslAecEnv, PassSelectEnv, PassSelectFlatEnv]
)
def test_class_level_metadata_lists_every_render_mode(cls: type) -> None:
    # gym.make reads the metadata of the class, before any instance exists
    assert set(cls.metadata["render_modes"]) == {"human", "rgb_array"}
    assert cls.metadata["render_fps"] > 0


@pytest.mark.parametrize("gym_id", ssl_env.GYM_IDS)
def test_gym_make_rgb_array_without_warning(gym_id: str) -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        env = gymnasium.make(gym_id, render_mode="rgb_array", **SHORT)
    env.reset(seed=0)
    frame = env.render()
    assert isinstance(frame, np.ndarray) and frame.ndim == 3 and frame.shape[2] == 3
    env.close()


@pytest.mark.parametrize("gym_id", ssl_env.GYM_IDS)
def test_gym_make_rgb_array_list_collects_frames(gym_id: str) -> None:
    env = gymnasium.make(gym_id, render_mode="rgb_array_list", **SHORT)
    _, info = env.reset(seed=1)
    for _ in range(2):
        _, _, terminated, truncated, info = env.step(int(info["heuristic_action"]))
        if terminated or truncated:
            break
    frames = env.render()
    # Gymnasium's RenderCollection: one frame per reset and per step, emptied by render()
    assert isinstance(frames, list) and len(frames) >= 2
    assert all(f.dtype == np.uint8 and f.shape == frames[0].shape for f in frames)
    assert env.render() == []
    env.close()


# ----------------------------------------------------------------------------- state


def test_pettingzoo_state_test_passes() -> None:
    state_test(ssl_env.env(**SHORT), ssl_env.parallel_env(**SHORT))


def test_state_space_holds_the_state_and_matches_the_observation() -> None:
    env = ssl_env.parallel_env(**SHORT)
    assert isinstance(env.state_space, gymnasium.spaces.Box)
    assert env.state_space.dtype == np.float64
    obs, _ = env.reset(seed=4)
    state = env.state()
    assert env.state_space.contains(state)
    np.testing.assert_array_equal(state, obs["blue_0"]["observation"].astype(np.float64))


def test_state_before_reset_raises_the_reset_error() -> None:
    env = ssl_env.parallel_env(**SHORT)
    with pytest.raises(ValueError, match=r"call reset\(\)"):
        env.state()
    with pytest.raises(ValueError, match=r"call reset\(\)"):
        env.step({})


# ----------------------------------------------------------------------------- unknown keywords


@pytest.mark.parametrize(
    "factory",
    [
        lambda **kw: ssl_env.parallel_env("pass_3v2", **kw),
        lambda **kw: ssl_env.env("pass_3v2", **kw),
        lambda **kw: gymnasium.make(ssl_env.GYM_ID, **kw),
        lambda **kw: gymnasium.make(ssl_env.GYM_FLAT_ID, **kw),
    ],
    ids=["parallel_env", "env", "PassSelect", "PassSelectFlat"],
)
def test_unknown_keyword_is_value_and_type_error(factory: Any) -> None:
    with pytest.raises(ssl_env.UnknownOverrideError) as caught:
        factory(frameskip=1)
    assert isinstance(caught.value, ValueError) and isinstance(caught.value, TypeError)
    # Python's wording (clients match it) and the accepted keys
    assert "unexpected keyword argument 'frameskip'" in str(caught.value)
    assert "max_episode_time" in str(caught.value)


def test_bad_override_value_stays_a_plain_value_error() -> None:
    with pytest.raises(ValueError, match="decision") as caught:
        ssl_env.parallel_env(decision="sometimes")
    assert not isinstance(caught.value, TypeError)


def test_infos_argument_is_validated() -> None:
    with pytest.raises(ValueError, match=r"infos must be one of \['full', 'numeric'\]"):
        ssl_env.parallel_env(infos="compact")
    with pytest.raises(ValueError, match="infos must be one of"):
        gymnasium.make(ssl_env.GYM_ID, infos=None)


# ----------------------------------------------------------------------------- tensor actions


def test_zero_d_tensor_actions_play_like_ints() -> None:
    torch = pytest.importorskip("torch", reason="torch is in the train extra")
    a, b = ssl_env.parallel_env(**SHORT), ssl_env.parallel_env(**SHORT)
    obs_a, infos = a.reset(seed=7)
    obs_b, _ = b.reset(seed=7)
    while a.agents:
        acts = heuristic(infos, a.agents)
        obs_a, rew_a, _, _, infos = a.step(acts)
        obs_b, rew_b, _, _, _ = b.step({k: torch.tensor(v) for k, v in acts.items()})
        assert rew_a == rew_b
        for agent in obs_a:
            np.testing.assert_array_equal(obs_a[agent]["observation"], obs_b[agent]["observation"])
    assert not b.agents


def test_bad_tensor_actions_name_the_agent() -> None:
    torch = pytest.importorskip("torch", reason="torch is in the train extra")
    env = ssl_env.parallel_env(**SHORT)
    env.reset(seed=0)
    for bad in (torch.tensor(1.0), torch.tensor([1, 2]), torch.tensor(True), torch.tensor(99)):
        with pytest.raises(ValueError, match="'blue_1'"):
            env.step({"blue_1": bad})


def test_array_like_that_does_not_convert_is_a_value_error() -> None:
    class Broken:
        def __array__(self, *args: Any, **kwargs: Any) -> Any:
            raise RuntimeError("device memory")

    env = ssl_env.parallel_env(**SHORT)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"'blue_0'.*Broken.*device memory"):
        env.step({"blue_0": Broken()})


# ----------------------------------------------------------------------------- AEC errors


def test_aec_invalid_action_raises_at_its_step_naming_the_agent() -> None:
    env = ssl_env.env(**SHORT)
    env.reset(seed=3)
    first = env.agent_selection
    env.step(int(env.infos[first]["heuristic_action"]))
    second = env.agent_selection
    assert second != first
    with pytest.raises(ValueError, match=f"{second!r}"):
        env.step(99)
    # nothing was stored: the same agent is asked again, and a good action goes on
    assert env.agent_selection == second
    env.step(int(env.infos[second]["heuristic_action"]))
    while env.agents:
        _, _, term, trunc, info = env.last()
        env.step(None if term or trunc else int(info["heuristic_action"]))


def test_aec_action_for_a_done_agent_is_a_named_error() -> None:
    env = ssl_env.env(max_episode_time=0.5)
    env.reset(seed=0)
    for _ in range(10_000):
        _, _, term, trunc, info = env.last()
        if term or trunc:
            break
        env.step(int(info["heuristic_action"]))
    else:
        pytest.fail("the 0.5 s episode did not end")
    done = env.agent_selection
    with pytest.raises(DoneAgentActionError, match=f"{done!r}.*None"):
        env.step(int(info["heuristic_action"]))
    assert isinstance(DoneAgentActionError("x"), ValueError)
    env.step(None)  # the done agent steps with None as the API says


# ----------------------------------------------------------------------------- numeric infos


def _episode(
    infos_mode: str, seed: int, scenario: str = "pass_3v2", **overrides: Any
) -> tuple[list[Any], list[dict[str, dict[str, Any]]]]:
    env = ssl_env.parallel_env(scenario, infos=infos_mode, **{**SHORT, **overrides})
    obs, infos = env.reset(seed=seed)
    trace: list[Any] = [obs]
    all_infos = [infos]
    rng = np.random.default_rng(seed)
    while env.agents:
        # random valid actions: the same sequence in both modes (masks are in the observation)
        acts = {a: int(rng.choice(np.flatnonzero(obs[a]["action_mask"]))) for a in env.agents}
        obs, rew, term, trunc, infos = env.step(acts)
        trace.append((obs, rew, term, trunc))
        all_infos.append(infos)
    return trace, all_infos


def _same(x: Any, y: Any) -> None:
    if isinstance(x, dict):
        assert x.keys() == y.keys()
        for k in x:
            _same(x[k], y[k])
    elif isinstance(x, tuple):
        for u, v in zip(x, y, strict=True):
            _same(u, v)
    elif isinstance(x, np.ndarray):
        assert x.dtype == y.dtype
        np.testing.assert_array_equal(x, y)
    else:
        assert x == y


@pytest.mark.parametrize(("scenario", "seed"), [("pass_3v2", 11), ("keepaway_3v2", 2)])
def test_numeric_infos_do_not_change_the_episode(scenario: str, seed: int) -> None:
    full_trace, full_infos = _episode("full", seed, scenario)
    num_trace, num_infos = _episode("numeric", seed, scenario)
    assert len(full_trace) == len(num_trace) > 2
    for f, n in zip(full_trace, num_trace, strict=True):
        _same(f, n)  # observations, rewards, terminations, truncations bit for bit
    # ... and the numbers are the full infos' numbers
    for f_step, n_step in zip(full_infos, num_infos, strict=True):
        assert f_step.keys() == n_step.keys()
        for agent, f in f_step.items():
            n = n_step[agent]
            assert n["heuristic_action"] == f["heuristic_action"]
            assert n["is_carrier"] == f["is_carrier"]
            assert n["shoot_score"] == f["shoot_score"]
            assert n["time"] == f["time"] and n["decision_steps"] == f["decision_steps"]
            code = n["end_reason"]
            assert (END_REASONS[code - 1] if code else None) == f["end_reason"]
            carrier = None if n["carrier"] < 0 else f"blue_{n['carrier']}"
            assert carrier == f["carrier"]
            for name in STATS:
                assert n[f"stats_{name}"] == f["stats"][name]
            for name, value in f["reward_components"].items():
                assert n[f"reward_{name}"] == value
                assert n[f"tally_{name}"] == f["tally"][name]
            for kind in EVENT_KINDS:
                assert n[f"events_{kind}"] == f["events"].count(kind)
            assert sum(n[f"events_{k}"] for k in EVENT_KINDS) == len(f["events"])
            assert n["passes_ended"] == len(f["pass_events"])
            assert n["passes_tracked"] == len(f["tracked_passes"])


def test_numeric_infos_have_fixed_keys_and_scalar_numbers() -> None:
    keys = numeric_keys()
    _, step_infos = _episode("numeric", 5, max_episode_time=6.0)
    types: dict[str, type] = {}
    for infos in step_infos:
        for info in infos.values():
            assert tuple(info) == keys  # same keys, same order, every step
            assert "action_mask" not in info
            for k, v in info.items():
                assert type(v) in (int, float, bool), (k, v)
                assert types.setdefault(k, type(v)) is type(v), k  # one type per key
    assert {types["time"], types["shoot_score"], types["stats_goals"]} == {float}
    assert types["heuristic_action"] is int and types["is_carrier"] is bool


def test_numeric_infos_through_the_gym_wrappers() -> None:
    env = gymnasium.make(ssl_env.GYM_FLAT_ID, infos="numeric", **SHORT)
    _, info = env.reset(seed=2)
    inner = env.unwrapped
    assert isinstance(inner, PassSelectFlatEnv)
    for _ in range(50):
        assert isinstance(info["agent"], int)
        assert info["agent"] == inner.parallel.possible_agents.index(inner.inner.agent or "")
        mask = inner.action_masks()
        assert mask.dtype == np.bool_ and mask.any()
        _, _, terminated, truncated, info = env.step(int(info["heuristic_action"]))
        if terminated or truncated:
            break
    # default stays the full info with the agent id
    _, full = gymnasium.make(ssl_env.GYM_ID, **SHORT).reset(seed=2)
    assert isinstance(full["agent"], str) and "action_mask" in full


def test_numeric_infos_reject_an_unknown_end_reason() -> None:
    from ssl_env.infos import NumericInfos

    with pytest.raises(ValueError, match="END_REASONS"):
        NumericInfos().build(
            ["blue_0"],
            ["blue_0"],
            carrier=None,
            heuristic=[0],
            shoot_score=0.0,
            time=0.0,
            decision_steps=0,
            end_reason="meteor",
            weighted={},
            tally={},
            stats={},
            events=[],
            passes_ended=0,
            passes_tracked=0,
        )


# ----------------------------------------------------------------------------- clients


@pytest.mark.slow
def test_torchrl_pettingzoo_wrapper_specs_and_rollout() -> None:
    pytest.importorskip("torchrl", reason="TorchRL is in the ecosystem extra, not in all")
    from torchrl.envs import PettingZooWrapper
    from torchrl.envs.utils import check_env_specs

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="PettingZoo in TorchRL is tested")
        env = PettingZooWrapper(
            ssl_env.parallel_env("pass_3v2", infos="numeric", **SHORT),
            categorical_actions=True,
        )
    check_env_specs(env)
    # random actions end episodes quickly: go on through the resets
    td = env.rollout(40, break_when_any_done=False)
    assert td.batch_size[0] == 40
    assert bool(td["next", "done"].any())
    assert ("blue", "info", "heuristic_action") in td.keys(True, True)
    assert ("blue", "action_mask") in td.keys(True, True)


@pytest.mark.slow
@pytest.mark.parametrize("gym_id", ssl_env.GYM_IDS)
def test_torchrl_gym_env_builds_both_ids(gym_id: str) -> None:
    pytest.importorskip("torchrl", reason="TorchRL is in the ecosystem extra, not in all")
    from torchrl.envs import GymEnv
    from torchrl.envs.utils import check_env_specs

    # GymEnv passes frameskip=1 and retries without it on a TypeError
    env = GymEnv(gym_id, infos="numeric", **SHORT)
    check_env_specs(env)
    assert env.rollout(5).batch_size[0] >= 1


@pytest.mark.slow
def test_tianshou_dummy_vector_env_steps_and_resets() -> None:
    pytest.importorskip("tianshou", reason="Tianshou is in the ecosystem extra, not in all")
    from tianshou.data import Batch, VectorReplayBuffer
    from tianshou.env import DummyVectorEnv

    venv = DummyVectorEnv(
        [lambda: gymnasium.make(ssl_env.GYM_FLAT_ID, infos="numeric", **SHORT) for _ in range(2)]
    )
    venv.seed([0, 1])
    obs, info = venv.reset()
    buffer = VectorReplayBuffer(400, 2)
    resets = 0
    for _ in range(60):
        act = np.array([i["heuristic_action"] for i in info])
        obs_next, rew, term, trunc, info = venv.step(act)
        buffer.add(
            Batch(
                obs=obs,
                act=act,
                rew=rew,
                terminated=term,
                truncated=trunc,
                obs_next=obs_next,
                info=info,
            )
        )
        done = np.flatnonzero(np.logical_or(term, trunc))
        if len(done):
            reset_obs, reset_info = venv.reset(done)
            obs_next[done] = reset_obs
            info[done] = reset_info
            resets += len(done)
        obs = obs_next
    assert resets >= 1 and len(buffer) == 120
    assert buffer.info["heuristic_action"].shape == (400,)
    venv.close()
