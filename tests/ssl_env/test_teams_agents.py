"""``opponents="agents"``: yellow's robots as PettingZoo agents (issue 14 §1)."""

from __future__ import annotations

import copy
import pickle
from typing import Any

import numpy as np
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test

import ssl_env
from ssl_env.observations import ObservationLayout
from ssl_env.wrappers import PassSelectEnv


def make(name: str = "game_6v6", **overrides: Any) -> ssl_env.SslParallelEnv:
    return ssl_env.parallel_env(
        name, **{"opponents": "agents", "max_episode_time": 6.0, **overrides}
    )


def heuristic(env: ssl_env.SslParallelEnv, infos: dict[str, dict[str, Any]]) -> dict[str, int]:
    return {a: infos[a]["heuristic_action"] for a in env.agents}


def masked_random(
    env: ssl_env.SslParallelEnv, obs: dict[str, Any], rng: np.random.Generator
) -> dict[str, int]:
    return {a: int(rng.choice(np.flatnonzero(obs[a]["action_mask"]))) for a in env.agents}


def test_agents_of_both_teams_and_their_spaces() -> None:
    env = make("pass_3v2")
    assert env.possible_agents == ["blue_0", "blue_1", "blue_2", "yellow_0", "yellow_1"]
    cfg = env.config
    # yellow's own view: n and m swapped (3v2: different widths), same actions
    width = ObservationLayout(2, 3, cfg.n_candidates, env.field).size
    assert env.observation_space("yellow_0")["observation"].shape == (width,)
    assert env.observation_space("blue_0")["observation"].shape == (env.layout.size,)
    assert env.observation_space("yellow_0")["observation"].shape != (env.layout.size,)
    assert env.action_space("yellow_1") == env.action_space("blue_0")
    obs, infos = env.reset(seed=3)
    assert sorted(obs) == sorted(infos) == sorted(env.possible_agents)
    for a in env.possible_agents:
        assert env.observation_space(a).contains(obs[a])
    # the default and the heuristic modes keep blue-only agents
    assert ssl_env.parallel_env("game_6v6", opponents="heuristic").possible_agents[-1] == "blue_5"


def test_game_spaces_are_shared_between_teams() -> None:
    env = make()
    assert env.observation_space("yellow_3") == env.observation_space("blue_3")


def test_parallel_api() -> None:
    parallel_api_test(make(max_episode_time=4.0), num_cycles=20)
    parallel_api_test(make("pass_3v2", max_episode_time=3.0), num_cycles=12)


def test_parallel_seed() -> None:
    parallel_seed_test(lambda: make(max_episode_time=2.0), num_cycles=12)


@pytest.mark.filterwarnings("ignore:Observation space for each agent probably should be")
@pytest.mark.filterwarnings("ignore:Observation is not a NumPy array")
def test_aec_api() -> None:
    api_test(ssl_env.env("game_6v6", opponents="agents", max_episode_time=2.0), num_cycles=12)


def test_yellow_infos_carry_masked_heuristic_actions_and_rewards_are_zero_sum() -> None:
    env = make(max_episode_time=12.0, kickoff_team="yellow")
    obs, infos = env.reset(seed=2)
    yellow_carrier_seen = False
    while env.agents:
        for a in env.agents:
            h = infos[a]["heuristic_action"]
            assert obs[a]["action_mask"][h] == 1, (a, h)
        yellow_carrier_seen |= infos["yellow_0"]["carrier"] is not None
        assert infos["yellow_0"]["carrier"] in (None, *env.possible_agents[6:])
        obs, rewards, _, _, infos = env.step(heuristic(env, infos))
        for i in range(6):
            assert rewards[f"yellow_{i}"] == -rewards[f"blue_{i}"]
            y, b = infos[f"yellow_{i}"], infos[f"blue_{i}"]
            assert sum(y["reward_components"].values()) == pytest.approx(rewards[f"yellow_{i}"])
            assert sum(b["reward_components"].values()) == pytest.approx(rewards[f"blue_{i}"])
    assert yellow_carrier_seen  # yellow kicked off: its carrier was reported


def test_yellow_reward_scale_hook() -> None:
    env = make(max_episode_time=30.0, yellow_reward_scale=0.5, kickoff_team="yellow")
    _, infos = env.reset(seed=4)
    nonzero = 0
    while env.agents:
        _, rewards, _, _, infos = env.step(heuristic(env, infos))
        assert rewards["yellow_2"] == 0.5 * rewards["blue_2"]
        nonzero += rewards["blue_2"] != 0.0
    assert nonzero > 0
    with pytest.raises(ValueError, match="yellow_reward_scale"):
        make(yellow_reward_scale=float("nan"))


def _episode_digest(seed: int) -> list[bytes]:
    env = make(max_episode_time=4.0)
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    out = []
    while env.agents:
        obs, rewards, _, _, _ = env.step(masked_random(env, obs, rng))
        out.append(b"".join(obs[a]["observation"].tobytes() for a in sorted(obs)))
        out.append(repr(sorted(rewards.items())).encode())
    return out


def test_deterministic() -> None:
    assert _episode_digest(7) == _episode_digest(7)
    assert _episode_digest(7) != _episode_digest(8)


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_copy_mid_episode_continues_identically(how: str) -> None:
    env = make(max_episode_time=8.0, kickoff_team="yellow")
    rng = np.random.default_rng(0)
    obs, _ = env.reset(seed=5)
    for _ in range(4):
        obs, *_ = env.step(masked_random(env, obs, rng))
    clone = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
    obs_c = obs
    rng_c = copy.deepcopy(rng)
    while env.agents:
        obs, ra, *_ = env.step(masked_random(env, obs, rng))
        obs_c, rb, *_ = clone.step(masked_random(clone, obs_c, rng_c))
        assert ra == rb
        for a in obs:
            assert obs[a]["observation"].tobytes() == obs_c[a]["observation"].tobytes()
    assert not clone.agents


def test_yellow_actions_are_used() -> None:
    """Yellow's carrier always holding (or always passing its first slot) changes the game."""

    def run(yellow_action: str) -> tuple[int, dict[str, int]]:
        env = make(max_episode_time=10.0, kickoff_team="yellow")
        _, infos = env.reset(seed=6)
        while env.agents:
            actions = heuristic(env, infos)
            if yellow_action == "hold":
                for a in env.agents:
                    if a.startswith("yellow"):
                        actions[a] = env.config.n_actions - 1
            _obs, _, _, _, infos = env.step(actions)
        assert env.yellow_team is not None
        return env.decision_count, dict(env.yellow_team.stats)

    steps_h, stats_h = run("heuristic")
    steps_hold, stats_hold = run("hold")
    assert stats_h["passes_attempted"] + stats_h["shots"] > 0
    assert stats_hold["passes_attempted"] + stats_hold["shots"] == 0
    assert (steps_h, stats_h) != (steps_hold, stats_hold)


def test_step_ends_when_yellow_must_decide() -> None:
    """A step in which only yellow has the ball and its carrier holds lasts at most the hold
    time (yellow's hold expiry ends the step, not blue's events)."""
    env = make(max_episode_time=12.0, kickoff_team="yellow")
    team = env.yellow_team
    assert team is not None
    _, infos = env.reset(seed=1)
    hold = env.config.n_actions - 1
    checked = 0
    while env.agents:
        d = team.decision
        yellow_holds = (
            d is not None and d.carrier is not None and infos["blue_0"]["carrier"] is None
        )
        actions = heuristic(env, infos)
        if yellow_holds:
            assert d is not None and d.carrier is not None
            actions[f"yellow_{d.carrier}"] = hold
        before = infos["blue_0"]["time"]
        _obs, _, _, _, infos = env.step(actions)
        if yellow_holds and env.agents:
            assert infos["blue_0"]["time"] - before <= env.config.hold_time + 1.5 / 60
            checked += 1
    assert checked > 0


def test_bad_actions_raise_and_change_nothing() -> None:
    env = make()
    _obs, infos = env.reset(seed=0)
    before = pickle.dumps(env)
    actions: dict[str, Any] = heuristic(env, infos)
    with pytest.raises(ValueError, match="yellow_9"):
        env.step({**actions, "yellow_9": 0})
    with pytest.raises(ValueError, match="yellow_2"):
        env.step({**actions, "yellow_2": 99})
    with pytest.raises(ValueError, match="yellow_2"):
        env.step({**actions, "yellow_2": 1.5})
    assert pickle.dumps(env) == before


def test_single_agent_view_plays_yellow_by_the_heuristic() -> None:
    view = PassSelectEnv("game_6v6", opponents="agents", max_episode_time=4.0)
    obs, info = view.reset(seed=3)
    assert info["agent"].startswith("blue")
    done = False
    while not done:
        obs, _, term, trunc, info = view.step(int(np.flatnonzero(obs["action_mask"])[-1]))
        assert info["agent"].startswith("blue")
        done = term or trunc


def test_training_scripts_accept_agents_mode_with_equal_teams_only() -> None:
    # self-play training itself is tested in tests/train/test_selfplay.py
    from train import ppo
    from train.evaluate import env_overrides

    ppo.Args(scenario="game_6v6", opponents="agents").validate()
    ppo.Args(scenario="game_6v6", env_override=('opponent_mode="agents"',)).validate()
    assert env_overrides("game_6v6", opponents="agents") == {"opponent_mode": "agents"}
    with pytest.raises(ValueError, match="equal team sizes"):
        ppo.Args(scenario="pass_3v2", opponents="agents").validate()
    ppo.Args(scenario="game_6v6", opponents="heuristic").validate()  # still accepted
