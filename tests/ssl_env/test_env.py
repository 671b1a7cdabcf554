"""The env against the shipped checkers (PettingZoo, Gymnasium, stable-baselines3), plus
determinism, pickling, bad inputs, bounds and reward bookkeeping."""

from __future__ import annotations

import pickle
import warnings
from typing import Any

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env as gym_check_env
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, seed_test

import ssl_env
from ssl_env.scenarios import SCENARIOS, RewardWeights
from ssl_env.wrappers import PassSelectEnv, PassSelectFlatEnv

# Short episodes keep every checker fast; the timing of a step does not depend on them.
SHORT: dict[str, dict[str, Any]] = {
    name: {"max_episode_time": 1.5 if name.startswith("game") else 3.0} for name in SCENARIOS
}
CYCLES = 12


# PettingZoo's api_test advises Box/Discrete NumPy observations except for a hard-coded list of
# its own env names, although its action-mask convention is the Dict {"observation",
# "action_mask"} we follow; that advice is not a defect, every other warning still fails.
def DICT_SPACE_ADVICE(test: Any) -> Any:
    for text in (
        "Observation space for each agent probably should be",
        "Observation is not a NumPy array",
    ):
        test = pytest.mark.filterwarnings(f"ignore:{text}:UserWarning")(test)
    return test


def make(name: str = "pass_3v2", **overrides: Any) -> ssl_env.SslParallelEnv:
    return ssl_env.parallel_env(name, **{**SHORT[name], **overrides})


def heuristic_actions(env: ssl_env.SslParallelEnv, infos: dict[str, dict[str, Any]]) -> dict:
    return {a: infos[a]["heuristic_action"] for a in env.agents}


# ----------------------------------------------------------------------------- checkers


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_parallel_api(name: str) -> None:
    parallel_api_test(make(name), num_cycles=CYCLES)


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_parallel_seed(name: str) -> None:
    parallel_seed_test(lambda: make(name), num_cycles=CYCLES)


@DICT_SPACE_ADVICE
@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_aec_api(name: str) -> None:
    api_test(ssl_env.env(name, **SHORT[name]), num_cycles=CYCLES)


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_aec_seed(name: str) -> None:
    seed_test(lambda: ssl_env.env(name, **SHORT[name]), num_cycles=CYCLES)


# Gymnasium's checker asserts that one step does not truncate; an event step can outlast a short
# episode, so these run with the scenario's own episode length.
@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_gymnasium_check_env(name: str) -> None:
    gym_check_env(PassSelectEnv(name), skip_render_check=True)
    gym_check_env(PassSelectFlatEnv(name), skip_render_check=True)


@pytest.mark.parametrize("name", sorted(SCENARIOS))
def test_stable_baselines3_check_env(name: str) -> None:
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sb3_check_env(PassSelectFlatEnv(name), warn=True)
        sb3_check_env(PassSelectEnv(name), warn=True)  # the Dict (MultiInputPolicy) variant


def test_gymnasium_ids_are_registered_on_import() -> None:
    for gym_id in ssl_env.GYM_IDS:
        assert gym_id in gymnasium.envs.registration.registry
    env = gymnasium.make(ssl_env.GYM_ID, scenario="keepaway_3v2", max_episode_time=2.0)
    obs, info = env.reset(seed=1)
    assert env.observation_space.contains(obs)
    assert info["agent"] == info["carrier"]
    flat = gymnasium.make(ssl_env.GYM_FLAT_ID, max_episode_time=2.0)
    obs, _ = flat.reset(seed=1)
    assert flat.observation_space.contains(obs) and obs.ndim == 1
    env.close()
    flat.close()


# ----------------------------------------------------------------------------- spaces, timing


def test_shared_spaces_and_agent_ids() -> None:
    env = make("attack_4v3")
    assert env.possible_agents == ["blue_0", "blue_1", "blue_2", "blue_3"]
    first = env.observation_space("blue_0")
    for agent in env.possible_agents:
        assert env.observation_space(agent) == first
        assert env.action_space(agent) == gymnasium.spaces.Discrete(env.config.n_candidates + 2)


def test_event_mode_first_decision_has_a_carrier_with_choices() -> None:
    env = make()
    observations, infos = env.reset(seed=5)
    carrier = infos["blue_0"]["carrier"]
    assert carrier is not None and infos[carrier]["is_carrier"]
    mask = observations[carrier]["action_mask"]
    assert mask[-1] == 1  # hold is always valid
    assert mask.sum() >= 2, "the carrier should have a pass or a shot to choose from"
    assert observations[carrier]["observation"][env.layout.offsets["self"]][6] == 1.0


def test_fixed_mode_steps_last_one_control_period() -> None:
    env = make(decision="fixed", control_period=0.1)
    _, infos = env.reset(seed=2)
    t0 = infos["blue_0"]["time"]
    _, _, term, trunc, infos = env.step(heuristic_actions(env, infos))
    if not (term["blue_0"] or trunc["blue_0"]):
        assert infos["blue_0"]["time"] - t0 == pytest.approx(0.1, abs=1e-9)


def test_event_mode_steps_end_when_we_must_choose_again() -> None:
    env = make(max_episode_time=10.0)
    _, infos = env.reset(seed=3)
    durations = []
    while env.agents:
        t0 = infos["blue_0"]["time"]
        _, _, _, _, infos = env.step(heuristic_actions(env, infos))
        durations.append(infos["blue_0"]["time"] - t0)
        if env.agents:
            assert infos["blue_0"]["carrier"] is not None or durations[-1] >= 7.99
    assert max(durations) <= env.config.max_step_time + 1e-9


def test_truncation_at_the_time_limit() -> None:
    env = make(max_episode_time=0.5, decision="fixed")
    _, infos = env.reset(seed=0)
    for _ in range(20):
        hold = {a: env.config.n_candidates + 1 for a in env.agents}
        _, _, term, trunc, infos = env.step(hold)
        if term["blue_0"] or trunc["blue_0"]:
            break
    assert not env.agents
    if trunc["blue_0"]:
        assert infos["blue_0"]["end_reason"] == "time_limit"
        assert infos["blue_0"]["time"] == pytest.approx(0.5, abs=1e-6)
    else:
        assert infos["blue_0"]["end_reason"] != "time_limit"


def test_max_decision_steps_truncates() -> None:
    env = make(max_decision_steps=2, decision="fixed")
    _, infos = env.reset(seed=0)
    flags = []
    while env.agents:
        _, _, term, trunc, infos = env.step(heuristic_actions(env, infos))
        flags.append((term["blue_0"], trunc["blue_0"]))
    assert len(flags) <= 2
    assert flags[-1][0] or flags[-1][1]


# ----------------------------------------------------------------------------- determinism, pickle


def _episode(env: ssl_env.SslParallelEnv, seed: int, steps: int = 25) -> list[Any]:
    observations, infos = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    trace: list[Any] = [observations]
    for _ in range(steps):
        if not env.agents:
            break
        actions = {a: int(rng.integers(env.config.n_actions)) for a in env.agents}
        observations, rewards, term, trunc, infos = env.step(actions)
        trace.append((observations, rewards, term, trunc, infos["blue_0"]["stats"]))
    return trace


def _equal(a: Any, b: Any) -> bool:
    from gymnasium.utils.env_checker import data_equivalence

    return bool(data_equivalence(a, b, exact=True))


@pytest.mark.parametrize("decision", ["event", "fixed"])
def test_same_seed_same_actions_bit_identical(decision: str) -> None:
    a = _episode(make(decision=decision), seed=11)
    b = _episode(make(decision=decision), seed=11)
    assert len(a) == len(b) and _equal(a, b)
    c = _episode(make(decision=decision), seed=12)
    assert not _equal(a[0], c[0])


def test_env_pickles_mid_episode_and_continues_identically() -> None:
    env = make(decision="fixed")
    _, infos = env.reset(seed=4)
    for _ in range(3):
        _, _, _, _, infos = env.step(heuristic_actions(env, infos))
    clone = pickle.loads(pickle.dumps(env))
    actions = heuristic_actions(env, infos)
    for _ in range(5):
        if not env.agents:
            break
        out_a = env.step(actions)
        out_b = clone.step(actions)
        assert _equal(out_a[0], out_b[0]) and _equal(out_a[1], out_b[1])
        actions = heuristic_actions(env, out_a[4])


def test_fresh_env_pickles() -> None:
    env = make()
    clone = pickle.loads(pickle.dumps(env))
    assert _equal(env.reset(seed=1)[0], clone.reset(seed=1)[0])


# ----------------------------------------------------------------------------- bad input


@pytest.mark.parametrize(
    ("action", "pattern"),
    [
        (99, "out of range"),
        (-1, "out of range"),
        (float("nan"), "must be an integer"),
        (1.0, "must be an integer"),
        ("2", "must be an integer"),
        (True, "bool"),
        (np.array([1, 2]), "single integer"),
    ],
)
def test_bad_action_raises_and_env_stays_usable(action: Any, pattern: str) -> None:
    env = make(decision="fixed")
    _, infos = env.reset(seed=0)
    before = env.state().copy()
    good = heuristic_actions(env, infos)
    with pytest.raises(ValueError, match=pattern):
        env.step({**good, "blue_1": action})
    assert np.array_equal(env.state(), before)
    env.step(good)  # still usable


def test_unknown_agent_raises_naming_accepted_agents() -> None:
    env = make()
    _, infos = env.reset(seed=0)
    with pytest.raises(ValueError, match=r"unknown agent 'blue_9'.*blue_0"):
        env.step({**heuristic_actions(env, infos), "blue_9": 0})
    with pytest.raises(ValueError, match="unknown agent"):
        env.observation_space("red_0")
    env.step(heuristic_actions(env, infos))


def test_unknown_scenario_and_override_raise() -> None:
    with pytest.raises(ValueError, match="unknown scenario 'pass_9v9'"):
        ssl_env.parallel_env("pass_9v9")
    with pytest.raises(ValueError, match=r"unknown override key\(s\) \['speed'\]"):
        ssl_env.parallel_env("pass_3v2", speed=3)
    with pytest.raises(ValueError, match="render_mode"):
        ssl_env.parallel_env("pass_3v2", render_mode="ascii")


def test_step_before_reset_raises() -> None:
    with pytest.raises(ValueError, match="reset"):
        make().step({"blue_0": 0})


# ----------------------------------------------------------------------------- rewards, info


def test_rewards_are_the_sum_of_reported_components() -> None:
    env = make("keepaway_3v2", decision="fixed")
    _, infos = env.reset(seed=2)
    weights = env.config.reward
    seen_time = 0.0
    while env.agents:
        _, rewards, _, _, infos = env.step(heuristic_actions(env, infos))
        comp = infos["blue_0"]["reward_components"]
        assert set(comp) == set(RewardWeights.names())
        assert rewards["blue_0"] == pytest.approx(sum(comp.values()))
        assert len(set(rewards.values())) == 1  # team reward
        tally = infos["blue_0"]["tally"]
        for key in comp:
            assert comp[key] == pytest.approx(getattr(weights, key) * tally[key])
        seen_time += tally["time_held"]
    assert seen_time > 0.0  # keepaway rewards time held


def test_info_carries_the_heuristic_action_inside_the_mask() -> None:
    env = make("attack_4v3")
    observations, infos = env.reset(seed=9)
    for agent in env.agents:
        action = infos[agent]["heuristic_action"]
        assert observations[agent]["action_mask"][action] == 1
        assert np.array_equal(infos[agent]["action_mask"], observations[agent]["action_mask"])


def test_observations_stay_inside_their_space_under_random_actions() -> None:
    env = make("pass_3v2", decision="fixed", max_episode_time=4.0)
    rng = np.random.default_rng(0)
    for seed in range(2):
        observations, _ = env.reset(seed=seed)
        while env.agents:
            for agent, obs in observations.items():
                assert env.observation_space(agent).contains(obs), agent
                assert np.all(np.isfinite(obs["observation"]))
            actions = {a: int(rng.integers(env.config.n_actions)) for a in env.agents}
            observations, *_ = env.step(actions)


# ----------------------------------------------------------------------------- goals and restarts


def _score_a_goal(env: ssl_env.SslParallelEnv) -> tuple[dict, dict, dict]:
    """Roll the ball into their goal and step (holding) until the goal is seen."""
    env.reset(seed=0)
    sim = env._sim
    assert sim is not None
    half = env.field.half_length
    sim.place_ball([half - 0.4, 0.0], [3.0, 0.0])
    hold = env.config.n_candidates + 1
    for _ in range(20):
        _, rewards, terms, _, infos = env.step({a: hold for a in env.agents})
        if "goal" in infos["blue_0"]["events"]:
            return rewards, terms, infos
    raise AssertionError("no goal event")


def test_goal_terminates_a_scenario_with_the_goal_reward() -> None:
    env = make("pass_3v2", decision="fixed")
    rewards, terms, infos = _score_a_goal(env)
    assert terms["blue_0"] and infos["blue_0"]["end_reason"] == "goal"
    assert infos["blue_0"]["tally"]["goal"] == 1
    # the step's time_elapsed component (negative in the attack scenarios) comes on top
    elapsed = infos["blue_0"]["reward_components"]["time_elapsed"]
    assert elapsed <= 0.0
    assert rewards["blue_0"] >= env.config.reward.goal + elapsed - 1e-9
    assert infos["blue_0"]["stats"]["goals"] == 1


def test_goal_in_a_game_restarts_with_their_kickoff() -> None:
    env = make("game_6v6", decision="fixed", max_episode_time=10.0)
    _, terms, infos = _score_a_goal(env)
    assert not terms["blue_0"] and env.agents
    assert infos["blue_0"]["reward_components"]["goal"] == env.config.reward.goal
    sim = env._sim
    assert sim is not None
    # the ball went back to the centre spot (they may already have kicked off in this step)
    assert np.linalg.norm(sim.ball_pos) < 0.6
    assert np.all(sim.robot_pos("blue")[:, 0] < 0.1)  # we waited in our half
    assert np.all(sim.robot_pos("yellow")[1:, 0] > -0.1)
    assert infos["blue_0"]["end_reason"] is None
