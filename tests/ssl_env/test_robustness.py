"""Soak: 100,000 random-action decision steps across all scenarios (slow; run with -m slow).

Every step: no exception, no NaN, every observation inside its space, no robot overlapping
another robot or the ball by more than 1 cm (the robot shape is the circle cut flat at the
dribbler; checked geometrically, independent of the simulator's contact solver), the ball never
outside the boundary walls.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

import ssl_env
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS


def _load_soak() -> object:
    path = Path(__file__).resolve().parents[2] / "bench" / "soak.py"
    spec = importlib.util.spec_from_file_location("soak", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("soak", module)
    spec.loader.exec_module(module)
    return module


_soak = _load_soak()
# the geometric checks live in bench/soak.py (one implementation for the soak and this test)
robot_ball_overlap = _soak.robot_ball_overlap  # type: ignore[attr-defined]
robot_robot_overlap = _soak.robot_robot_overlap  # type: ignore[attr-defined]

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
    d = np.where(
        np.arange(len(robots)) < env.config.n_blue,
        sim.config.blue_limits.center_to_dribbler,
        sim.config.yellow_limits.center_to_dribbler,
    )
    # Robots are circles cut flat at the dribbler: two facing robots may be closer than 2 R.
    depth = robot_robot_overlap(robots, oris, d)
    assert depth <= TOLERANCE, f"robots overlap by {depth:.4f} m: {where}"
    # A chipped ball above the robots cannot touch them; below, it never sits inside one (one
    # that comes down onto a robot lands outside it).
    if ball3[2] <= sim.config.ball.max_interceptable_height:
        over = float(robot_ball_overlap(robots, oris, ball3[:2], d).max())
        assert over <= TOLERANCE, f"ball overlaps a robot by {over:.4f} m: {where}"


def test_robot_overlap_helper_on_crafted_cases() -> None:
    d = np.full(2, 0.0715)
    facing = np.array([[0.0, 0.0], [2 * 0.0715 + 0.001, 0.0]])
    assert robot_robot_overlap(facing, np.array([0.0, np.pi]), d) == 0.0  # flat fronts touch
    backs = np.array([[0.0, 0.0], [2 * ROBOT_RADIUS - 0.02, 0.0]])
    depth = robot_robot_overlap(backs, np.array([np.pi, 0.0]), d)
    assert depth == pytest.approx(0.02, abs=1e-3)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(SHARE))
def test_random_action_soak(name: str) -> None:
    steps = int(TOTAL_STEPS * SHARE[name])
    env = ssl_env.parallel_env(name, decision="fixed", max_episode_time=15.0)
    rng = np.random.default_rng(2024)
    observations, _ = env.reset(seed=0)
    episode = 0
    overlaps: list[str] = []  # geometric violations are collected, so one run reports them all
    events: list[str] = []
    for step in range(steps):
        where = f"{name} episode {episode} step {step}"
        for agent, obs in observations.items():
            assert env.observation_space(agent).contains(obs), where
            assert not np.any(np.isnan(obs["observation"])), where
        try:
            _check_world(env, where)
        except AssertionError as exc:
            overlaps.append(f"{exc} (events of the step before: {events[-4:]})")
        actions = {a: int(rng.integers(env.config.n_actions)) for a in env.agents}
        observations, rewards, _, _, infos = env.step(actions)
        assert all(np.isfinite(r) for r in rewards.values()), where
        events = list(next(iter(infos.values()))["events"]) if infos else []
        if not env.agents:
            episode += 1
            observations, _ = env.reset(seed=episode)
    assert episode > 0
    assert not overlaps, f"{len(overlaps)} of {steps} steps violate the geometry: {overlaps[:5]}"
