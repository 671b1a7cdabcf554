"""Two-team play (issue 14 §1): ``opponents="heuristic"`` lets yellow play the TIGERs team."""

from __future__ import annotations

import copy
import pickle
from typing import Any

import numpy as np
import pytest
from pettingzoo.test import parallel_api_test

import ssl_env
from heuristics.world import GameState
from ssl_env.behaviours import TaskKind
from ssl_env.scenarios import OPPONENT_MODES, make_config
from ssl_env.teams import first_kickoff
from train.evaluate import env_overrides

SHORT = {"max_episode_time": 12.0}


def _play(env: ssl_env.SslParallelEnv, seed: int, steps: int = 10_000) -> list[Any]:
    """Play the heuristic actions for blue; returns per-step (rewards, blue obs of robot 1)."""
    _, infos = env.reset(seed=seed)
    out: list[Any] = []
    for _ in range(steps):
        if not env.agents:
            break
        obs, rewards, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
        out.append((dict(rewards), obs["blue_1"]["observation"].tobytes()))
    return out


def test_opponents_override_maps_to_opponent_mode() -> None:
    assert make_config("game_6v6").opponent_mode == "scripted"
    for mode in OPPONENT_MODES:
        cfg = make_config("game_6v6", opponents=mode)
        assert cfg.opponent_mode == mode
        assert cfg.opponents == make_config("game_6v6").opponents  # the profile pools stay
    # a tuple of pools still sets the pools
    pools = tuple(("keeper",) if i == 0 else ("passive",) for i in range(6))
    assert make_config("game_6v6", opponents=pools).opponents == pools


@pytest.mark.parametrize("bad", ["Agents", "tigers", ""])
def test_bad_opponents_value_lists_accepted(bad: str) -> None:
    with pytest.raises(ValueError, match=r"scripted.*heuristic"):
        ssl_env.parallel_env("game_6v6", opponents=bad)


def test_bad_kickoff_team_lists_accepted() -> None:
    with pytest.raises(ValueError, match="kickoff_team must be one of"):
        make_config("game_6v6", kickoff_team="red")


def test_scripted_is_the_default_and_has_no_yellow_team() -> None:
    a = ssl_env.parallel_env("pass_3v2")
    b = ssl_env.parallel_env("pass_3v2", opponents="scripted")
    assert a.yellow_team is None and b.yellow_team is None
    assert _play(a, 3) == _play(b, 3)


def test_first_kickoff_alternates_by_seed_parity() -> None:
    rng = np.random.default_rng(0)
    cfg = make_config("game_6v6", kickoff_team="alternate")
    assert [first_kickoff(cfg, s, rng) for s in range(4)] == ["blue", "yellow", "blue", "yellow"]
    assert first_kickoff(make_config("game_6v6"), 1, rng) == "blue"
    assert first_kickoff(cfg, None, rng) in ("blue", "yellow")


def test_yellow_kickoff_start() -> None:
    env = ssl_env.parallel_env("game_6v6", kickoff_team="yellow", **SHORT)
    env.reset(seed=0)
    _, referee = env._require()
    # the warm-up is skipped, so the kick-off is still to be taken at the first decision
    assert referee.game_state("blue") is GameState.KICKOFF_THEM
    assert all(t.kind is not TaskKind.INTERCEPT for t in env._episode().tasks)


def test_heuristic_yellow_plays_passes_and_shoots() -> None:
    """Over a few short games the yellow TIGERs team kicks passes planned by its pipeline and
    takes shots (the scripted team never passes)."""
    env = ssl_env.parallel_env("game_6v6", opponents="heuristic", max_episode_time=30.0)
    team = env.yellow_team
    assert team is not None
    passes = shots = 0
    pass_records: list[dict[str, Any]] = []
    for seed in range(3):
        _play(env, seed)
        passes += team.stats["passes_attempted"]
        shots += team.stats["shots"]
        pass_records += team.passes
    assert team.decisions > 0
    assert passes > 0 and shots > 0
    # every ended yellow pass carries the plan of the yellow pipeline, in yellow's frame
    planned = [r for r in pass_records if r["pass"] is not None]
    assert planned
    assert all(r["outcome"] for r in pass_records)


def test_heuristic_attack_uses_scripted_defence() -> None:
    """In ``heuristic_attack`` yellow is commanded by the TIGERs team only with the ball."""
    env = ssl_env.parallel_env("game_6v6", opponents="heuristic_attack", **SHORT)
    env.reset(seed=0)  # blue kicks off: yellow defends first
    team = env.yellow_team
    assert team is not None and team.defence == "scripted"
    assert not team.active
    full = ssl_env.parallel_env("game_6v6", opponents="heuristic", **SHORT)
    full.reset(seed=0)
    assert full.yellow_team is not None and full.yellow_team.active


def test_heuristic_mode_is_deterministic_and_differs_from_scripted() -> None:
    a = ssl_env.parallel_env("game_6v6", opponents="heuristic", **SHORT)
    b = ssl_env.parallel_env("game_6v6", opponents="heuristic", **SHORT)
    s = ssl_env.parallel_env("game_6v6", **SHORT)
    assert _play(a, 5) == _play(b, 5)
    assert _play(a, 5) != _play(s, 5)


@pytest.mark.parametrize("how", ["pickle", "deepcopy"])
def test_heuristic_mode_copies_continue_identically(how: str) -> None:
    env = ssl_env.parallel_env("game_6v6", opponents="heuristic", **SHORT)
    _, infos = env.reset(seed=2)
    for _ in range(3):
        _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
    clone = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
    infos_c = copy.deepcopy(infos)
    for _ in range(15):
        if not env.agents:
            break
        oa, ra, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
        ob, rb, _, _, infos_c = clone.step(
            {a: infos_c[a]["heuristic_action"] for a in clone.agents}
        )
        assert ra == rb
        assert oa["blue_1"]["observation"].tobytes() == ob["blue_1"]["observation"].tobytes()
    assert env.yellow_team is not None and clone.yellow_team is not None
    assert env.yellow_team.stats == clone.yellow_team.stats


def test_parallel_api_with_heuristic_opponents() -> None:
    parallel_api_test(
        ssl_env.parallel_env("game_6v6", opponents="heuristic", max_episode_time=6.0),
        num_cycles=20,
    )


def test_yellow_decision_reads_yellow_possession() -> None:
    """Yellow's observation says "ours" when yellow holds the ball (possession one-hot)."""
    env = ssl_env.parallel_env(
        "game_6v6", opponents="heuristic", kickoff_team="yellow", max_episode_time=20.0
    )
    team = env.yellow_team
    assert team is not None
    _, infos = env.reset(seed=1)
    for _ in range(50):
        if (team.decision is not None and team.decision.carrier is not None) or not env.agents:
            break
        _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
    d = team.decision
    assert d is not None and d.carrier is not None
    game = d.observations[d.carrier][team.layout.offsets["game"]]
    assert game[6:9].tolist() == [1.0, 0.0, 0.0]  # possession: ours, not theirs, not loose


def test_evaluate_opponents_override() -> None:
    assert env_overrides("game_6v6", opponents="heuristic") == {"opponent_mode": "heuristic"}
    assert env_overrides("game_6v6") == {}
    with pytest.raises(ValueError, match="--opponents must be one of"):
        env_overrides("game_6v6", opponents="tigers")
    assert env_overrides("game_6v6", opponents="agents") == {"opponent_mode": "agents"}


def test_gymnasium_view_with_heuristic_opponents() -> None:
    """The single-agent view works unchanged (yellow is not an agent in this mode)."""
    import gymnasium as gym
    from gymnasium.utils.env_checker import check_env

    env = gym.make(
        ssl_env.GYM_ID,
        scenario="pass_3v2",
        opponents="heuristic",
        max_episode_time=4.0,
        disable_env_checker=True,
    )
    check_env(env.unwrapped, skip_render_check=True)
    env.close()
