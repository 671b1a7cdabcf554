"""Self-play training (issue 14 §1): both teams in one shared policy, league-lite, the flags."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import ssl_env
from agents.learned import CheckpointError, build_actor, describe_space, save_checkpoint
from train import evaluate, ppo, rllib
from train.selfplay import (
    PoolOpponentEnv,
    check_selfplay,
    evaluation_overrides,
    pool_checkpoints,
    pool_path,
)

SHORT = ("max_episode_time=3.0",)


def _ppo_args(out: Path, **kw: Any) -> ppo.Args:
    base: dict[str, Any] = {
        "scenario": "freekick_4v4",
        "opponents": "agents",
        "out": out,
        "n_envs": 1,
        "n_steps": 8,
        "batch_size": 16,
        "eval_every": 0,
        "checkpoint_every": 16,
        "eval_episodes": 1,
        "progress": False,
        "env_override": SHORT,
    }
    base.update(kw)
    return ppo.Args(**base)


def _save_policy(path: Path, env: Any, seed: int, width: int | None = None) -> None:
    """A random actor fitting yellow's spaces of ``env`` (or of another ``width``)."""
    import torch

    torch.manual_seed(seed)
    obs_space = env.observation_space("yellow_0")
    act_space = env.action_space("yellow_0")
    d = int(obs_space["observation"].shape[0]) if width is None else width
    actor = build_actor(d, int(act_space.n), [8], "tanh")
    meta = {
        "observation_space": {**describe_space(obs_space), "shape": [d]},
        "action_space": describe_space(act_space),
        "network": {"hidden": [8], "activation": "tanh"},
        "heuristic_hint": False,
    }
    save_checkpoint(path, actor.state_dict(), meta)


def _heuristic_actions(venv: Any) -> np.ndarray:
    return np.array(
        [
            int(info.get("heuristic_action", np.flatnonzero(m)[-1]))
            for info, m in zip(venv.last_infos, venv.action_masks(), strict=True)
        ]
    )


# ------------------------------------------------------------------ the flags, before any work
def test_bad_selfplay_flags_fail_early_and_name_the_problem(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match=r"'attack_4v3' has 4 blue and 3 yellow"):
        _ppo_args(tmp_path, scenario="attack_4v3").validate()
    with pytest.raises(ValueError, match=r"'pass_3v2' has 3 blue and 2 yellow"):
        rllib.Args(scenario="pass_3v2", opponents="agents", out=tmp_path).validate()
    with pytest.raises(ValueError, match="--opponent-pool needs --opponents agents"):
        _ppo_args(tmp_path, opponents="heuristic", opponent_pool="auto").validate()
    with pytest.raises(ValueError, match=r"--pool-latest-prob must be in \[0, 1\]"):
        _ppo_args(tmp_path, opponent_pool="auto", pool_latest_prob=1.5).validate()
    with pytest.raises(ValueError, match="needs --env parallel"):
        _ppo_args(tmp_path, env="pass_select").validate()
    (tmp_path / "afile").write_text("x")
    with pytest.raises(ValueError, match="is a file"):
        _ppo_args(tmp_path, opponent_pool=str(tmp_path / "afile")).validate()
    # also through --env-override opponent_mode=...
    with pytest.raises(ValueError, match="equal team sizes"):
        ppo.Args(scenario="attack_4v3", env_override=('opponent_mode="agents"',)).validate()
    # accepted: equal sizes, in both scripts and for the evaluation of a mirror match
    _ppo_args(tmp_path / "ok").validate()
    _ppo_args(tmp_path / "ok", opponent_pool="auto").validate()
    rllib.Args(scenario="game_6v6", opponents="agents", out=tmp_path / "r").validate()
    evaluate.Args(
        agent=("heuristic",), scenario="attack_4v3", opponents="agents", out=tmp_path / "e.json"
    ).validate()  # the heuristic reads any width


def test_evaluate_refuses_a_checkpoint_mirror_match_with_unequal_teams(tmp_path: Path) -> None:
    env = ssl_env.parallel_env("attack_4v3", opponents="agents")
    policy = tmp_path / "p.pt"
    _save_policy(policy, env, 0, width=int(env.observation_space("blue_0")["observation"].shape[0]))
    with pytest.raises(ValueError, match=r"'attack_4v3' has 4 blue and 3 yellow"):
        evaluate.Args(
            agent=(str(policy),), scenario="attack_4v3", opponents="agents", out=tmp_path / "e"
        ).validate()


def test_selfplay_counts_both_teams_and_evaluates_against_the_tigers_team(tmp_path: Path) -> None:
    args = _ppo_args(tmp_path)
    assert args.n_agents() == 8  # 4 blue + 4 yellow slots per copy
    assert _ppo_args(tmp_path, opponent_pool="auto").n_agents() == 4  # yellow: frozen copies
    assert evaluation_overrides(args.overrides())["opponent_mode"] == "heuristic"
    ev = ppo.env_factory(args, evaluation=True)()
    assert ev.config.opponent_mode == "heuristic" and ev.possible_agents[-1] == "blue_3"
    check_selfplay("pass_3v2", {})  # no-op in the other modes


# ------------------------------------------------------------------ shared policy, both teams
def test_yellow_slots_get_the_negated_team_reward(tmp_path: Path) -> None:
    venv = ppo.make_vec_env(_ppo_args(tmp_path, env_override=("max_episode_time=6.0",)))
    assert venv.agent_ids[4:] == ("yellow_0", "yellow_1", "yellow_2", "yellow_3")
    venv.seed(1)
    venv.reset()
    nonzero = 0
    for _ in range(200):
        alive = venv.alive
        _, r, dones, _ = venv.step(_heuristic_actions(venv))
        blue, yellow = r[:4][alive[:4]], r[4:][alive[4:]]
        if blue.size and yellow.size:
            assert np.all(blue == blue[0]) and np.all(yellow == -blue[0])
            nonzero += int(blue[0] != 0)
        if dones.all():
            break
    assert nonzero > 0  # the check above saw real rewards, not only zeros
    venv.close()


def test_the_shared_policy_gets_both_teams_samples(tmp_path: Path) -> None:
    args = _ppo_args(tmp_path)
    venv = ppo.make_vec_env(args)
    model = ppo.make_model(args, venv)
    model.learn(total_timesteps=args.n_steps * venv.num_envs)
    obs = model.rollout_buffer.observations
    # flattened by the update, slot-major (SB3's swap_and_flatten); else (n_steps, slots, d)
    flat = obs.ndim == 2
    obs = obs.reshape(venv.num_envs, args.n_steps, -1) if flat else obs.swapaxes(0, 1)
    live = np.any(obs != 0, axis=-1)  # (slots, n_steps): padding slots see zeros
    blue, yellow = int(live[:4].sum()), int(live[4:].sum())
    assert blue > 0 and yellow > 0
    assert blue == yellow  # both teams play every step of an episode: as many samples
    assert blue + yellow <= args.n_steps * venv.num_envs
    venv.close()


# ------------------------------------------------------------------ league-lite
def _pool_env(pool: Path, prob: float) -> PoolOpponentEnv:
    env = ssl_env.parallel_env("freekick_4v4", opponents="agents", max_episode_time=3.0)
    return PoolOpponentEnv(env, pool, prob)


def test_pool_draws_deterministically_from_the_saved_checkpoints(tmp_path: Path) -> None:
    pool = tmp_path / "pool"
    probe = ssl_env.parallel_env("freekick_4v4", opponents="agents")
    for k, step in enumerate((0, 16, 32)):
        _save_policy(pool_path(pool, step), probe, k)
    names = [p.name for p in pool_checkpoints(pool)]
    assert names == ["step_000000000000.pt", "step_000000000016.pt", "step_000000000032.pt"]

    def draws(seed: int, prob: float) -> list[str]:
        env = _pool_env(pool, prob)
        obs, infos = env.reset(seed=seed)
        assert set(obs) == set(infos) == {"blue_0", "blue_1", "blue_2", "blue_3"}
        for _ in range(7):
            env.reset()
        return env.draws

    first = draws(5, 0.0)
    assert first == draws(5, 0.0)  # same seed, same opponents
    assert set(first) <= set(names) and len(set(first)) > 1
    assert draws(6, 0.0) != first
    # latest_prob = 1 without a current policy yet: the TIGERs actions play yellow
    assert set(draws(5, 1.0)) == {"heuristic"}
    mixed = draws(5, 0.5)
    assert "heuristic" in mixed and set(mixed) - {"heuristic"}
    # the frozen copy plays yellow, and blue only is seen
    env = _pool_env(pool, 0.0)
    _, infos = env.reset(seed=5)
    out = env.step({a: int(infos[a]["heuristic_action"]) for a in env.agents})
    assert all(set(d) <= set(env.possible_agents) for d in out)
    # a pool file that does not fit yellow's observation is named
    _save_policy(pool / "bad.pt", probe, 9, width=7)
    with pytest.raises(CheckpointError, match=r"bad\.pt"):
        _pool_env(pool, 0.5)


@pytest.mark.slow
def test_pool_run_saves_checkpoints_and_resume_keeps_the_pool(tmp_path: Path) -> None:
    out = tmp_path / "run"
    args = _ppo_args(out, opponent_pool="auto", timesteps=32, n_steps=8, batch_size=8)
    result = ppo.train(args)
    first = [p.name for p in pool_checkpoints(out / "pool")]
    assert first[0] == "step_000000000000.pt" and len(first) >= 2
    assert result["timesteps"] >= 32
    state = json.loads((out / "checkpoints" / "last.json").read_text())
    assert state["config"]["opponent_pool"] == "auto"
    with pytest.raises(ValueError, match="--opponent-pool"):
        _ppo_args(out, timesteps=64, resume=True).validate()  # the pool flag must match
    resumed = _ppo_args(
        out, opponent_pool="auto", timesteps=64, n_steps=8, batch_size=8, resume=True
    )
    resumed.validate()
    ppo.train(resumed)
    after = [p.name for p in pool_checkpoints(out / "pool")]
    assert after[: len(first)] == first and len(after) > len(first)
    venv = ppo.make_vec_env(resumed)  # the wrapper loads every pool file
    assert len(venv.envs[0]._cache) == len(after)
    venv.close()


@pytest.mark.slow
def test_short_selfplay_run_on_game_6v6(tmp_path: Path) -> None:
    """A few hundred robot decisions of self-play on game_6v6, evaluated vs the TIGERs team."""
    out = tmp_path / "g6"
    args = _ppo_args(
        out,
        scenario="game_6v6",
        timesteps=384,
        n_steps=16,
        batch_size=64,
        checkpoint_every=192,
        env_override=("max_episode_time=8.0",),
    )
    args.validate()
    result = ppo.train(args)
    assert result["timesteps"] >= 384
    config = json.loads((out / "config.json").read_text())
    assert config["agents"][6:] == [f"yellow_{i}" for i in range(6)] and config["slots"] == 12
    ev = result["eval"]
    assert ev["learned"]["return"]["n"] == 1  # blue vs the TIGERs team, one seed
    from agents import LearnedAgent

    agent = LearnedAgent.load(out / "policy.pt")
    assert agent.scenario == "game_6v6"
    # the policy plays yellow too: a mirror match in train.evaluate
    res = evaluate.evaluate(
        evaluate.Args(
            agent=(str(out / "policy.pt"),),
            scenario="game_6v6",
            episodes=1,
            opponents="agents",
            out=tmp_path / "mirror.json",
            quiet=True,
            env_override=("max_episode_time=4.0",),
        )
    )
    assert res["env_overrides"]["opponent_mode"] == "agents"


# ------------------------------------------------------------------ evaluation, RLlib mapping
def test_evaluate_mirror_match_reports_blue(tmp_path: Path) -> None:
    from agents.team import EpisodeResult

    rec = evaluate.episode_record(
        EpisodeResult(returns={"blue_0": 1.5, "blue_1": 1.5, "yellow_0": -1.5}), 0
    )
    assert rec["return"] == 1.5  # ours, not the mean with yellow's negated return
    res = evaluate.evaluate(
        evaluate.Args(
            agent=("heuristic",),
            scenario="freekick_4v4",
            episodes=1,
            opponents="agents",
            out=tmp_path / "m.json",
            quiet=True,
            env_override=SHORT,
        )
    )
    assert res["env_overrides"] == {"opponent_mode": "agents", "max_episode_time": 3.0}
    assert set(res["metrics"]) >= {"return", "goal_difference"}


def test_rllib_maps_both_teams_to_the_one_module() -> None:
    for agent in ("blue_0", "yellow_5"):
        assert rllib._map_to_shared(agent) == rllib.MODULE_ID
    args = rllib.Args(scenario="game_6v6", opponents="agents")
    assert args.overrides() == {"opponent_mode": "agents"}
    env = ssl_env.parallel_env("game_6v6", **args.overrides())
    first = env.observation_space("blue_0")
    assert len(env.possible_agents) == 12  # one module reads all of them
    assert all(env.observation_space(a) == first for a in env.possible_agents)


@pytest.mark.skipif(not rllib.ray_available(), reason="ray[rllib] is not installed")
def test_rllib_env_adapter_has_both_teams() -> None:
    from train.rllib_parts import SslPassMultiAgentEnv

    env = SslPassMultiAgentEnv({"scenario": "game_6v6", "overrides": {"opponent_mode": "agents"}})
    obs, _ = env.reset(seed=0)
    assert {a for a in obs if a.startswith("yellow_")} == {f"yellow_{i}" for i in range(6)}


@pytest.mark.parametrize("vec", ["dummy", pytest.param("subproc", marks=pytest.mark.slow)])
def test_the_current_policy_reaches_every_copy_as_latest(tmp_path: Path, vec: str) -> None:
    args = _ppo_args(tmp_path, opponent_pool="auto", pool_latest_prob=1.0, n_envs=2, vec=vec)
    venv = ppo.make_vec_env(args)
    try:
        assert venv.num_envs == 8 and all(a.startswith("blue_") for a in venv.agent_ids)
        model = ppo.make_model(args, venv)
        venv.seed(3)
        venv.reset()  # before the push: yellow plays its TIGERs actions
        assert [d[-1] for d in venv.get_attr("draws", [0, 4])] == ["heuristic", "heuristic"]
        ppo.push_latest(model, args, venv)
        venv.seed(3)
        venv.reset()
        assert [d[-1] for d in venv.get_attr("draws", [0, 4])] == ["latest", "latest"]
        _, r, _, _ = venv.step(_heuristic_actions(venv))  # the frozen copy acts for yellow
        assert r.shape == (8,)
    finally:
        venv.close()
