"""Soak: 100,000 random-action decision steps across all scenarios (slow; run with -m slow).

Every step: no exception, no NaN, every observation inside its space, no robot overlapping
another robot or the ball by more than 1 cm (the robot shape is the circle cut flat at the
dribbler; checked geometrically, independent of the simulator's contact solver), the ball never
outside the boundary walls.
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


def _boundary_samples(d: float, n_arc: int = 40, n_chord: int = 8) -> np.ndarray:
    """(k, 2) points on the outline of a robot (circle cut at ``d``), robot frame."""
    cut = np.arccos(d / ROBOT_RADIUS)
    a = np.linspace(cut, 2 * np.pi - cut, n_arc)
    h = np.sqrt(ROBOT_RADIUS**2 - d**2)
    arc = ROBOT_RADIUS * np.column_stack([np.cos(a), np.sin(a)])
    chord = np.column_stack([np.full(n_chord, d), np.linspace(-h, h, n_chord)])
    return np.concatenate([arc, chord])


def robot_robot_overlap(pos: np.ndarray, ori: np.ndarray, d: np.ndarray) -> float:
    """Deepest overlap [m] between any two robots (outlines sampled every ~1.3 cm; inside a
    robot the signed distance max(|p| - R, x - d) is exact)."""
    n = pos.shape[0]
    deepest = 0.0
    for i in range(n):
        c, s = np.cos(ori[i]), np.sin(ori[i])
        local = _boundary_samples(float(d[i]))
        world = pos[i] + local @ np.array([[c, s], [-s, c]])  # (k, 2) outline of robot i
        for j in range(n):
            if j == i or np.hypot(*(pos[j] - pos[i])) > 2 * ROBOT_RADIUS:
                continue
            rel = world - pos[j]
            cj, sj = np.cos(ori[j]), np.sin(ori[j])
            x = cj * rel[:, 0] + sj * rel[:, 1]
            y = -sj * rel[:, 0] + cj * rel[:, 1]
            sdf = np.maximum(np.hypot(x, y) - ROBOT_RADIUS, x - d[j])
            deepest = max(deepest, float(-sdf.min()))
    return deepest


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
    # A chipped ball above the robots cannot touch them; one that comes down onto a robot passes
    # through it by the physics' design (its "ghost" state, no contact) until it is clear.
    in_contact = ball3[2] < sim.config.ball.max_interceptable_height and not getattr(
        sim, "_ghost", False
    )
    if in_contact:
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
