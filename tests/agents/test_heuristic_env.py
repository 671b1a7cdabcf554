"""The agents on the real environment: rule/info agreement and heuristic vs random."""

from __future__ import annotations

import numpy as np
import pytest

import ssl_env
from agents import HeuristicAgent, RandomAgent, Team, run_episode
from train.stats import wilson_interval


def test_rule_from_the_observation_agrees_with_the_env() -> None:
    env = ssl_env.parallel_env("pass_3v2")
    from_obs = HeuristicAgent.for_env(env, prefer_info=False)
    agree = total = carriers = 0
    for seed in (1, 2, 3):
        obs, infos = env.reset(seed=seed)
        while env.agents:
            actions = {}
            for agent in env.agents:
                want = infos[agent]["heuristic_action"]
                got = from_obs.act(obs[agent], infos[agent])
                agree += got == want
                total += 1
                carriers += bool(infos[agent]["is_carrier"])
                actions[agent] = want
            obs, _, _, _, infos = env.step(actions)
    assert carriers > 0
    # Exact up to float32 rounding of the shoot score at the threshold.
    assert agree / total >= 0.98


def _play(env: object, agent: object, seeds: range) -> list[dict[str, float]]:
    """Per-episode ``info["stats"]`` plus ``return`` and ``unfinished_passes``: a pass still
    rolling when the episode is truncated by the time limit (kicked, never ended: it is not in
    any step's ``info["pass_events"]``), whose outcome is unknown (right-censored)."""
    out = []
    for seed in seeds:
        if isinstance(agent, RandomAgent):
            agent.reseed(seed)
        result = run_episode(env, Team(agent), seed=seed)
        last = next(iter(result.infos[-1].values()))
        stats = dict(last["stats"])
        stats["return"] = float(np.mean(list(result.returns.values())))
        ended = sum(len(next(iter(i.values()))["pass_events"]) for i in result.infos if i)
        truncated = last["end_reason"] == "time_limit"
        stats["unfinished_passes"] = stats["passes_attempted"] - ended if truncated else 0.0
        out.append(stats)
    return out


@pytest.mark.slow  # 80 episodes: ~15 s of CPU
def test_heuristic_beats_random_on_return() -> None:
    env = ssl_env.parallel_env("pass_3v2")
    n_actions = int(env.action_space(env.possible_agents[0]).n)
    seeds = range(500, 540)
    h = _play(env, HeuristicAgent.for_env(env), seeds)
    r = _play(env, RandomAgent(n_actions=n_actions), seeds)
    diff = np.array([a["return"] - b["return"] for a, b in zip(h, r, strict=True)])
    # Measured (40 seeds): heuristic -0.24, random -0.60 per episode. Margin 0.15.
    assert diff.mean() > 0.15, (
        np.mean([x["return"] for x in h]),
        np.mean([x["return"] for x in r]),
    )
    assert sum(x["goals"] for x in h) > sum(x["goals"] for x in r)


@pytest.mark.slow  # 400 episodes: ~50 s of CPU
# Measured 2026-12-13, passes still rolling at the time limit left out (they have no outcome):
# seeds 5000-5199 heuristic 0.926 vs random 0.871 (bench/pass_failures.py, same counting); a
# fresh block 5200-5399: 625/673 = 0.929 vs 542/628 = 0.863. Before the env flagged reacting
# opponents as markers (opponent_markers, spec 9.3) the heuristic lost (0.836 vs 0.853): the
# rater assumed the defender keeps its velocity during our preparation, and the selector picked
# the passes this made look safest. Margin: 3 points, and the heuristic's Wilson interval above
# random's rate.
def test_heuristic_beats_random_on_pass_success() -> None:
    env = ssl_env.parallel_env("pass_3v2")
    n_actions = int(env.action_space(env.possible_agents[0]).n)
    seeds = range(5000, 5200)
    h = _play(env, HeuristicAgent.for_env(env), seeds)
    r = _play(env, RandomAgent(n_actions=n_actions), seeds)

    def rate(stats: list[dict[str, float]]) -> tuple[int, int]:
        ok = int(sum(x["passes_completed"] for x in stats))
        finished = int(sum(x["passes_attempted"] - x["unfinished_passes"] for x in stats))
        return ok, finished

    (h_ok, h_n), (r_ok, r_n) = rate(h), rate(r)
    # The requirement, with a margin: the heuristic's Wilson interval lies above the
    # random agent's point estimate and its rate is at least 3 points higher.
    assert h_ok / h_n >= r_ok / r_n + 0.03, (h_ok, h_n, r_ok, r_n)
    assert wilson_interval(h_ok, h_n).ci_low > r_ok / r_n, (h_ok, h_n, r_ok, r_n)


@pytest.mark.parametrize("kind", ["parallel", "pass_select"])
def test_vec_env_on_the_real_env(kind: str) -> None:
    from train.evaluate import make_env
    from train.vec_env import ParallelVecEnv

    venv = ParallelVecEnv([lambda: make_env("pass_3v2", kind, max_episode_time=2.0)])  # type: ignore[arg-type]
    venv.seed(0)
    obs = venv.reset()
    assert obs.shape == (venv.num_envs, *venv.observation_space.shape)
    assert venv.observation_space.contains(obs[0])
    saw_done = False
    for _ in range(40):
        masks = venv.action_masks()
        actions = np.array([np.flatnonzero(m)[-1] for m in masks])
        obs, _, dones, infos = venv.step(actions)
        if dones.any():
            saw_done = True
            j = int(np.flatnonzero(dones)[0])
            assert "TimeLimit.truncated" in infos[j]
            assert "terminal_observation" in infos[j]
            break
    assert saw_done
