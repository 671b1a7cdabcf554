"""Soak: 100,000 random-action decision steps across all scenarios (slow; run with -m slow).

Every step: no exception, no NaN, every observation inside its space, no robot overlapping
another robot or the ball by more than 1 cm (the robot shape is the circle cut flat at the
dribbler: pymunk's exact shape queries, plus an independent exact robot–ball distance), the ball
never outside the boundary walls.
"""

from __future__ import annotations

import numpy as np
import pytest

import ssl_env
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS

TOTAL_STEPS = 100_000
SHARE = {
    "pass_3v2": 0.3,
    "keepaway_3v2": 0.2,
    "attack_4v3": 0.15,
    "freekick_4v4": 0.15,
    "game_6v6": 0.12,
    "game_11v11": 0.08,
}
TOLERANCE = 0.01
"""Overlap allowed [m] (the issue's 1 cm)."""


def robot_ball_overlap(
    robot_pos: np.ndarray,
    orientation: np.ndarray,
    ball: np.ndarray,
    center_to_dribbler: float | np.ndarray,
) -> np.ndarray:
    """(n,) how deep [m] the ball (centre ``ball`` (2,)) reaches into each robot's shape.

    The shape is the circle of radius ROBOT_RADIUS cut by the dribbler chord at
    ``center_to_dribbler`` (scalar or (n,)); exact distance to that convex set.
    """
    rel = ball - robot_pos
    c, s = np.cos(orientation), np.sin(orientation)
    x = c * rel[:, 0] + s * rel[:, 1]  # along the robot's heading
    y = -s * rel[:, 0] + c * rel[:, 1]
    r = np.hypot(x, y)
    d = center_to_dribbler
    h = np.sqrt(ROBOT_RADIUS**2 - d**2)
    inside = (r <= ROBOT_RADIUS) & (x <= d)
    inside_sdf = np.maximum(r - ROBOT_RADIUS, x - d)
    front = (x >= d) & (np.abs(y) <= h)
    on_arc = (x * h <= d * np.abs(y)) & ~front  # direction hits the arc, not the chord
    corner = np.hypot(x - d, np.abs(y) - h)
    outside = np.where(front, x - d, np.where(on_arc, r - ROBOT_RADIUS, corner))
    distance = np.where(inside, inside_sdf, outside)
    return np.maximum(BALL_RADIUS - distance, 0.0)


def test_overlap_helper_on_crafted_cases() -> None:
    pos = np.zeros((1, 2))
    d = 0.0715
    at_dribbler = np.array([d + BALL_RADIUS, 0.0])
    assert robot_ball_overlap(pos, np.zeros(1), at_dribbler, d)[0] == pytest.approx(0.0, abs=1e-12)
    behind = np.array([-(ROBOT_RADIUS + BALL_RADIUS) + 0.02, 0.0])
    assert robot_ball_overlap(pos, np.zeros(1), behind, d)[0] == pytest.approx(0.02)
    turned = robot_ball_overlap(pos, np.array([np.pi]), at_dribbler, d)[0]
    assert turned == pytest.approx(ROBOT_RADIUS + BALL_RADIUS - (d + BALL_RADIUS) + 0.0)


def _check_world(env: ssl_env.SslParallelEnv, where: str) -> None:
    sim = env._sim  # the soak inspects the simulator directly
    assert sim is not None
    fld = env.field
    ball3 = sim.ball_pos3
    assert np.all(np.isfinite(ball3)), where
    assert fld.is_inside_walls(ball3[None, :2], margin=1e-3)[0], f"ball outside walls: {where}"
    robots = np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")])
    oris = np.concatenate([sim.robot_orientation("blue"), sim.robot_orientation("yellow")])
    assert np.all(np.isfinite(robots)) and np.all(np.isfinite(oris)), where
    # Robots are circles cut flat at the dribbler, so two robots face to face may be closer than
    # 2 R: the exact overlap comes from pymunk's shape queries, the centre distance only bounds it.
    depth = sim.max_penetration()
    assert depth <= TOLERANCE, f"shapes overlap by {depth:.4f} m: {where}"
    gap = np.linalg.norm(robots[:, None] - robots[None], axis=2) + np.eye(len(robots))
    closest = 2 * min(sim.config.blue_limits.center_to_dribbler, 0.074)
    assert gap.min() >= closest - TOLERANCE, f"robot centres {gap.min():.4f} m apart: {where}"
    if ball3[2] < 0.15:  # a chipped ball above the robots cannot touch them
        n_blue = env.config.n_blue
        d = np.where(
            np.arange(len(robots)) < n_blue,
            sim.config.blue_limits.center_to_dribbler,
            sim.config.yellow_limits.center_to_dribbler,
        )
        over = float(robot_ball_overlap(robots, oris, ball3[:2], d).max())
        assert over <= TOLERANCE, f"ball overlaps a robot by {over:.4f} m: {where}"


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SHARE))
def test_random_action_soak(name: str) -> None:
    steps = int(TOTAL_STEPS * SHARE[name])
    env = ssl_env.parallel_env(name, decision="fixed", max_episode_time=15.0)
    rng = np.random.default_rng(2024)
    observations, _ = env.reset(seed=0)
    episode = 0
    for step in range(steps):
        where = f"{name} episode {episode} step {step}"
        for agent, obs in observations.items():
            assert env.observation_space(agent).contains(obs), where
            assert not np.any(np.isnan(obs["observation"])), where
        _check_world(env, where)
        actions = {a: int(rng.integers(env.config.n_actions)) for a in env.agents}
        observations, rewards, _, _, _ = env.step(actions)
        assert all(np.isfinite(r) for r in rewards.values()), where
        if not env.agents:
            episode += 1
            observations, _ = env.reset(seed=episode)
    assert episode > 0
