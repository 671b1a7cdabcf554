"""Blue and the TIGERs yellow decide the same way (issue 14 §1): mirrored states, mirrored
decisions, with re-planning and their own robots' targets on both sides."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import ssl_env
from heuristics.world import GameState
from ssl_env.behaviours import Task, TaskKind
from ssl_env.rules import Stage
from ssl_env.sim_types import RobotCommand

# a loose ball at the centre circle's edge, the getters 0.3 m from it
BALL = np.array([0.5, 0.2])
OURS = np.array([[-4.3, 0.0], [0.8, 0.3], [-1.0, 1.5], [-1.2, -1.4], [1.6, 2.0], [2.4, -1.0]])
THEIRS = np.array([[4.3, 0.1], [1.5, -0.3], [1.0, 1.2], [2.5, 0.8], [3.0, -1.8], [-0.8, -2.2]])
# commanded targets (our frame) away from the positions: the raters must follow them
TARGETS = OURS + np.array([[0.0, 0.0], [0.4, 0.2], [1.5, 0.0], [1.0, -1.0], [0.5, 1.0], [1.2, 0.5]])


def _env() -> ssl_env.SslParallelEnv:
    env = ssl_env.parallel_env("game_6v6", opponents="heuristic", kickoff_team="blue")
    env.reset(seed=0)
    return env


def _place(env: ssl_env.SslParallelEnv, blue_side: bool) -> None:
    """The state (OURS, THEIRS, BALL in the deciding team's frame) with blue (``blue_side``)
    or yellow deciding; robots at rest, play running, the robot 1 of the deciding team fetching
    the ball."""
    sim, referee = env._require()
    ours, theirs, ball = (OURS, THEIRS, BALL) if blue_side else (-OURS, -THEIRS, -BALL)
    facing = np.zeros(6) if blue_side else np.full(6, np.pi)
    sim.reset(
        ball, ours if blue_side else theirs, theirs if blue_side else ours,
        blue_orientation=facing if blue_side else facing - np.pi,
        yellow_orientation=facing - np.pi if blue_side else facing,
    )  # fmt: skip
    referee.start(Stage.RUNNING)
    env._observed = None
    ep = env._episode()
    ep.ledger.control = None
    ep.previous = ep.selected_pass = None
    ep.start_time = ep.held_since = sim.time
    team = env.yellow_team
    assert team is not None
    team.reset(theirs * -1.0 if blue_side else OURS.copy(), sim.time, False)
    getter = Task(TaskKind.INTERCEPT, since=sim.time)
    commands = [RobotCommand((float(x), float(y))) for x, y in TARGETS]
    if blue_side:
        ep.tasks = [ep.tasks[0], getter, *ep.tasks[2:]]
        for i, c in enumerate(commands):
            sim.set_command("blue", i, c)
    else:
        team.tasks = [team.tasks[0], getter, *team.tasks[2:]]
        sim.set_commands("yellow", commands, team_frame=True)
        team._sent = commands  # what TigersTeam.commands returned in the last frame


def _blue_decision(env: ssl_env.SslParallelEnv) -> Any:
    _place(env, True)
    env._rng = np.random.default_rng(7)
    return env._decide()


def _yellow_decision(env: ssl_env.SslParallelEnv) -> Any:
    _place(env, False)
    sim, _ = env._require()
    _, world = env._worlds()
    team = env.yellow_team
    assert team is not None
    assert world.game_state is GameState.RUNNING
    return team._decide(
        world, sim.possession, None, env._pipeline, np.random.default_rng(7), sim.time
    )


def test_mirrored_state_gives_mirrored_decisions() -> None:
    env = _env()
    blue, yellow = _blue_decision(env), _yellow_decision(env)
    assert blue.world.ball_handler == yellow.world.ball_handler == 1
    np.testing.assert_allclose(yellow.world.our_targets, TARGETS)
    np.testing.assert_allclose(blue.world.our_targets, TARGETS)
    a, b = blue.output, yellow.output
    assert len(a.batch) == len(b.batch) > 0
    np.testing.assert_allclose(a.batch.target, b.batch.target, atol=1e-9)
    for rater, scores in a.scores.items():
        np.testing.assert_allclose(scores, b.scores[rater], atol=1e-9, err_msg=rater)
    assert a.selected == b.selected
    assert blue.heuristic == yellow.heuristic
    assert blue.free == yellow.free
    np.testing.assert_allclose(blue.observations, yellow.observations, atol=1e-5)
    np.testing.assert_array_equal(blue.masks, yellow.masks)


@pytest.mark.parametrize("mode", ["heuristic", "agents"])
def test_yellow_replans_its_passes(mode: str) -> None:
    """Yellow's prepared passes are re-planned (moved or aborted) as blue's."""
    env = ssl_env.parallel_env(
        "game_6v6", opponents=mode, kickoff_team="yellow", max_episode_time=30.0
    )
    team = env.yellow_team
    assert team is not None
    assert team.replanning.period == 3 and team.replanning.team == "yellow"
    _, infos = env.reset(seed=1)
    while env.agents:
        _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
    assert team.replans > 0
    assert team.preparing is None or team.tasks[team.preparing.shooter].kind is TaskKind.PASS


def test_replan_hz_zero_turns_yellow_replanning_off() -> None:
    env = ssl_env.parallel_env("game_6v6", opponents="heuristic", replan_hz=0)
    env.reset(seed=1)
    team = env.yellow_team
    assert team is not None and team.replanning.period == 0
    for _ in range(20):
        if not env.agents:
            break
        env.step(dict.fromkeys(env.agents, 0))
        assert team.preparing is None
    assert team.replans == 0
