"""Game play of the TIGERs team (issue 14, docs/results.md §6.1): the field players stay in
front of their own penalty area, our restart taker waits for a pass and holds without turning."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics.geometry import ROBOT_RADIUS, Field
from heuristics.world import GameState, WorldState
from ssl_env import assignment as assign
from ssl_env.behaviours import BehaviourConfig, Task, TaskKind, task_command
from ssl_env.decision import carrier_must_play

FIELD = Field(length=9.0, width=6.0, goal_width=1.0, penalty_area_depth=1.0, penalty_area_width=2.0)
LINE = -(4.5 - 1.0) + ROBOT_RADIUS + BehaviourConfig().defence_line_margin


def _world(ball: tuple[float, float], ours: np.ndarray, state: GameState) -> WorldState:
    theirs = np.array([[4.3, 0.0], [-3.0, 1.5]])
    return WorldState(
        field=FIELD,
        ball_pos=np.array(ball),
        ball_vel=np.zeros(2),
        our_pos=ours,
        our_vel=np.zeros_like(ours),
        their_pos=theirs,
        their_vel=np.zeros_like(theirs),
        our_orientation=np.full(len(ours), 0.7),
        their_orientation=np.zeros(len(theirs)),
        our_keeper=0,
        game_state=state,
    )


OURS = np.array([[-4.3, 0.0], [-4.4, 1.3], [-4.0, -0.5], [-2.0, 0.5]])


def test_defence_line_keeps_field_players_in_front_of_their_area() -> None:
    world = _world((-4.0, 2.5), OURS, GameState.RUNNING)
    targets = np.array([[-4.2, 0.1], [-4.41, 1.19], [-3.9, -1.5], [-2.0, 0.5]])
    out = assign.defence_line(world, targets, 0, BehaviourConfig())
    np.testing.assert_array_equal(out[0], targets[0])  # the keeper stays in its area
    np.testing.assert_allclose(out[1:3, 0], LINE)  # beside / behind the area: onto the line
    np.testing.assert_allclose(out[1:3, 1], targets[1:3, 1])
    np.testing.assert_array_equal(out[3], targets[3])  # in front already
    assert LINE > -(4.5 - 1.0) + ROBOT_RADIUS  # clear of the rules' area (robot inside)


def test_defence_line_keeps_restart_distance() -> None:
    world = _world((-3.0, 1.0), OURS, GameState.FREE_KICK_THEM)
    targets = np.array([[-4.2, 0.1], [-4.41, 1.19], [-3.9, 0.7], [-2.0, -1.0]])
    cfg = BehaviourConfig()
    out = assign.defence_line(world, targets, 0, cfg)
    np.testing.assert_allclose(out[1:3, 0], LINE)
    dist = np.hypot(out[1:3, 0] + 3.0, out[1:3, 1] - 1.0)
    np.testing.assert_allclose(dist, cfg.restart_distance)
    assert out[1, 1] > 1.0 > out[2, 1]  # slid along the line to the side they were on


def test_positions_of_field_players_never_beside_their_area() -> None:
    rng = np.random.default_rng(3)
    cfg = BehaviourConfig()
    for _ in range(20):
        ball = (float(rng.uniform(-4.4, -2.5)), float(rng.uniform(-2.9, 2.9)))
        ours = np.column_stack([rng.uniform(-4.4, 0.0, 4), rng.uniform(-2.9, 2.9, 4)])
        anchors = np.column_stack([rng.uniform(-4.5, -1.0, 4), rng.uniform(-2.9, 2.9, 4)])
        world = _world(ball, ours, GameState.RUNNING)
        out = assign.positions(world, anchors, None, None, True, 0, cfg)
        assert np.all(out[1:, 0] >= LINE - 1e-12)


@pytest.mark.parametrize(
    ("state", "held", "keeper", "expected"),
    [
        (GameState.FREE_KICK_US, 0.3, False, False),  # the ball may still roll: wait
        (GameState.FREE_KICK_US, 1.0, False, True),
        (GameState.KICKOFF_US, 0.0, False, False),
        (GameState.KICKOFF_US, 1.2, False, True),
        (GameState.RUNNING, 2.9, False, False),
        (GameState.RUNNING, 3.0, False, True),
        (GameState.RUNNING, 0.0, True, True),
    ],
)
def test_restart_taker_waits_before_it_must_play(
    state: GameState, held: float, keeper: bool, expected: bool
) -> None:
    assert carrier_must_play(state, keeper, held, BehaviourConfig()) is expected


def test_hold_at_our_restart_does_not_turn() -> None:
    ours = np.array([[-4.3, 0.0], [1.0, 2.0]])
    hold = Task(TaskKind.HOLD)
    cfg = BehaviourConfig()
    for state in (GameState.FREE_KICK_US, GameState.KICKOFF_US):
        cmd = task_command(hold, _world((1.07, 2.0), ours, state), 1, ours[1], cfg)
        assert cmd.target_orientation == pytest.approx(0.7)
        assert cmd.dribble
    cmd = task_command(hold, _world((1.07, 2.0), ours, GameState.RUNNING), 1, ours[1], cfg)
    assert cmd.target_orientation == pytest.approx(np.arctan2(-2.0, 3.5))


def test_lines_while_attacking_and_in_front_of_their_area() -> None:
    cfg = BehaviourConfig()
    world = _world((-3.0, 2.5), OURS, GameState.RUNNING)
    targets = np.array([[-4.2, 0.1], [-3.2, 1.5], [4.2, 0.3], [-2.0, 0.5]])
    out = assign.defence_line(world, targets, 0, cfg, attacking=True)
    # with the ball: out of the pipeline's no-pass zone in front of our area
    assert out[1, 0] == pytest.approx(-3.5 + cfg.support_line_depth)
    assert out[3, 0] == pytest.approx(-3.5 + cfg.support_line_depth)
    # never beyond their area's front line
    assert out[2, 0] == pytest.approx(3.5 - ROBOT_RADIUS - cfg.defence_line_margin)
    np.testing.assert_array_equal(out[0], targets[0])


def test_supporters_move_ahead_of_the_ball_with_it() -> None:
    cfg = BehaviourConfig()
    world = _world((0.0, 0.0), OURS, GameState.RUNNING)
    anchors = np.array([[-4.0, 0.0], [-2.5, 1.5], [-2.0, -1.5], [-1.0, 0.0]])
    without = assign.positions(world, anchors, None, None, True, 0, cfg)
    with_ball = assign.positions(world, anchors, 3, None, True, 0, cfg)
    assert np.all(with_ball[1:3, 0] > without[1:3, 0] + 1.0)


def test_reset_does_not_carry_the_last_decision() -> None:
    """A reset plays as from a fresh env: the last episode's carrier shifted the warm-up's
    positioning targets (found by gymnasium's step-determinism check on game_11v11)."""
    import ssl_env

    def run(env: ssl_env.SslParallelEnv, seed: int) -> list[bytes]:
        obs, infos = env.reset(seed=seed)
        out = [obs["blue_1"]["observation"].tobytes()]
        for _ in range(4):
            if not env.agents:
                break
            obs, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
            out.append(obs["blue_1"]["observation"].tobytes())
        return out

    used = ssl_env.parallel_env("game_6v6", max_episode_time=20.0)
    run(used, 5)
    assert run(used, 2) == run(ssl_env.parallel_env("game_6v6", max_episode_time=20.0), 2)
