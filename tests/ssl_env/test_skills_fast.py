"""The plain-float / compiled skills give the same bits as their former numpy formulation
(``tests/ssl_env/_skills_reference.py``): on random worlds, on the edge cases of the guarded
comparisons, and on every skill call of seeded episodes."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest

import ssl_env
from heuristics.ball import BallParams, ChipBallTrajectory
from heuristics.geometry import Field
from heuristics.passes import KickType
from heuristics.world import WorldState
from ssl_env import _skills_kernels as kernels
from ssl_env import skills
from ssl_env.physics import RobotCommand
from tests.ssl_env import _skills_reference as ref

FIELDS = (Field.div_a(), Field.div_b())


def _same(a: Any, b: Any) -> bool:
    """Equal values of the same types (floats compared bit for bit)."""
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray)
            and isinstance(b, np.ndarray)
            and a.shape == b.shape
            and a.dtype == b.dtype
            and a.tobytes() == b.tobytes()
        )
    if isinstance(a, RobotCommand) and isinstance(b, RobotCommand):
        return all(_same(getattr(a, k), getattr(b, k)) for k in a.__dataclass_fields__) and type(
            a.target_orientation
        ) is type(b.target_orientation)
    if isinstance(a, float) and isinstance(b, float):
        return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)
    return bool(a == b) and type(a) is type(b)


def _world(gen: np.random.Generator, field: Field, near_areas: bool) -> WorldState:
    walls = field.rect_with_boundary
    scale = np.array([walls.x_max - 0.1, walls.y_max - 0.1])
    n, m = int(gen.integers(1, 5)), int(gen.integers(0, 4))

    def points(k: int) -> np.ndarray:
        pts = gen.uniform(-1.0, 1.0, (k, 2)) * scale
        if near_areas:  # around the penalty areas' corners and front edges
            front = field.half_length - field.penalty_area_depth
            half_w = field.penalty_area_width / 2
            base = np.array([front, half_w]) * gen.choice([-1.0, 1.0], (k, 2))
            pts = np.where(gen.random((k, 1)) < 0.7, base + gen.normal(0, 0.4, (k, 2)), pts)
        return np.clip(pts, -scale, scale)

    ball = points(1)[0]
    speed = gen.choice([0.0, 0.3, 0.5, 2.0, 5.0])
    ball_vel = gen.normal(size=2) * speed
    chip = gen.random() < 0.15
    our_pos = points(n)
    if gen.random() < 0.3:  # the ball at a robot's dribbler (or nearly)
        i = int(gen.integers(n))
        ori0 = gen.uniform(-math.pi, math.pi)
        reach = 0.073 + 0.0215 + gen.choice([0.0, 0.01, 0.03, 0.06])
        ball = our_pos[i] - reach * np.array([math.cos(ori0), math.sin(ori0)])
        ball = np.clip(ball, -scale, scale)
    return WorldState(
        field=field,
        ball_pos=ball,
        ball_vel=ball_vel,
        our_pos=our_pos,
        our_vel=gen.normal(size=(n, 2)) * gen.choice([0.0, 1.0, 3.0]),
        their_pos=points(m),
        their_vel=np.zeros((m, 2)),
        our_orientation=gen.uniform(-math.pi, math.pi, n),
        our_keeper=None if gen.random() < 0.3 else int(gen.integers(n)),
        ball_z=float(gen.uniform(0.0, 0.3)) if chip else 0.0,
        ball_vel_z=float(gen.uniform(0.0, 3.0)) if chip else 0.0,
        ball_handler=int(gen.integers(n)) if gen.random() < 0.3 else None,
        ball_spin=gen.normal(size=2) * 30.0 if gen.random() < 0.3 else None,
    )


def _worlds(count: int, seed: int) -> Iterator[tuple[WorldState, np.random.Generator]]:
    gen = np.random.default_rng(seed)
    for i in range(count):
        field = FIELDS[i % 2]
        yield _world(gen, field, near_areas=i % 3 != 0), gen


def _targets(world: WorldState, gen: np.random.Generator) -> list[Any]:
    walls = world.field.rect_with_boundary
    pts = gen.uniform(-1.1, 1.1, (2, 2)) * (walls.x_max, walls.y_max)
    ball = world.ball_pos
    return [
        pts[0],
        (float(pts[1, 0]), float(pts[1, 1])),
        [ball[0] + 0.1, ball[1]],
        ball.copy(),
        world.our_pos[0],
        np.asarray(pts[0], dtype=np.float32),
    ]


CONFIGS = (skills.SkillConfig(), skills.SkillConfig(area_margin=0.0, reaction_time=0.1))


def _compare(new: Callable[..., Any], old: Callable[..., Any], *args: Any, **kw: Any) -> None:
    got, want = new(*args, **kw), old(*args, **kw)
    assert _same(got, want), (new.__name__, args, kw, got, want)


def test_skills_match_the_numpy_formulation_on_random_worlds() -> None:
    for world, gen in _worlds(300, 0):
        for cfg in CONFIGS:
            for r in range(world.n_ours):
                for target in _targets(world, gen):
                    _compare(skills.move_to, ref.move_to, world, r, target, config=cfg)
                    _compare(skills.move_to, ref.move_to, world, r, target, 0.5, max_speed=1.0)
                    for kick in (KickType.STRAIGHT, KickType.CHIP):
                        _compare(skills.kick_to, ref.kick_to, world, r, target, kick, 3.0, cfg)
                    _compare(skills.receive_at, ref.receive_at, world, r, target, cfg)
                    _compare(skills.redirect_at, ref.redirect_at, world, r, target, (0.0, 0.0), 4.0)
                    goal = np.array(target, dtype=np.float64).reshape(2)
                    _compare(skills.area_speed_cap, ref.area_speed_cap, world, r, goal)
                _compare(skills.intercept_ball, ref.intercept_ball, world, r, config=cfg)
                for tol in (0.03, 0.05, 0.001):
                    _compare(skills.ball_at_dribbler, ref.ball_at_dribbler, world, r, tol)


def test_intercept_points_match_the_numpy_formulation() -> None:
    params = BallParams()
    for i, (world, gen) in enumerate(_worlds(300, 1)):
        k = int(gen.integers(1, 6))
        rp = gen.uniform(-4.0, 4.0, (k, 2))
        rv = gen.normal(size=(k, 2)) * gen.choice([0.0, 2.0])
        args = (world.ball_pos, world.ball_vel, rp, rv, 3.0, 3.0, params)
        kw: dict[str, Any] = {
            "horizon": float(gen.choice([0.5, 4.0, 20.0])),
            "dt": float(gen.choice([0.05, 0.02, 0.3])),
            "reaction_time": float(gen.choice([0.0, 0.2])),
            "field": world.field if i % 3 else None,
            "ball_z": world.ball_z,
            "ball_vel_z": world.ball_vel_z,
            "ball_spin": world.ball_spin,
        }
        _compare(skills.intercept_points, ref.intercept_points, *args, **kw)
    # a fast ball leaving the field right away (at least one sample is kept)
    field = FIELDS[0]
    edge = (field.rect_with_boundary.x_max - 0.03, 0.0)
    _compare(
        skills.intercept_points,
        ref.intercept_points,
        edge,
        (5.0, 0.0),
        [[0.0, 0.0]],
        [[0.0, 0.0]],
        3.0,
        3.0,
        params,
        field=field,
    )
    for kernel in (kernels.flat_path, kernels.chip_path, kernels.first_reachable):
        assert len(kernel.signatures) == 1  # type: ignore[attr-defined]


def test_chip_path_matches_the_chip_trajectory() -> None:
    """The compiled chip path equals ``ChipBallTrajectory.from_state(...).pos_at`` bit for bit
    (hops, falling balls, balls too low to hop, spin), and so does its time at rest."""
    gen = np.random.default_rng(11)
    params = BallParams()
    times = np.concatenate([[-0.1], np.linspace(0.0, 6.0, 301), gen.uniform(0.0, 6.0, 50)])
    for i in range(400):
        pos, vel = gen.uniform(-4.0, 4.0, 2), gen.normal(size=2) * gen.choice([0.0, 1.0, 4.0])
        z = float(gen.choice([0.0, 0.001, gen.uniform(0.0, 1.0)]))
        vz = float(gen.choice([0.0, 0.1, gen.uniform(-3.0, 5.0)]))
        if z == 0.0 and vz < 0:
            vz = -vz
        spin = gen.normal(size=2) * 20.0 if i % 2 else None
        traj = ChipBallTrajectory.from_state(
            np.array([pos[0], pos[1], z]), np.array([vel[0], vel[1], vz]), params, spin=spin
        )
        hops, roll, t_rest = skills._chip_tables(
            (float(pos[0]), float(pos[1])),
            (float(vel[0]), float(vel[1])),
            z,
            vz,
            spin is not None,
            params,
        )
        assert t_rest == float(traj.time_at_rest)
        assert len(hops) == traj.n_hops
        got = kernels.chip_path(times, hops, roll)
        assert got.tobytes() == traj.pos_at(times).tobytes()


def test_guarded_comparisons_at_their_thresholds() -> None:
    """Points exactly at (and one ulp around) the thresholds the guards decide with numpy."""
    world = WorldState(
        field=FIELDS[0],
        ball_pos=np.array([1.0, 0.5]),
        ball_vel=np.zeros(2),
        our_pos=np.array([[0.0, 0.0], [3.0, 1.0]]),
        our_vel=np.zeros((2, 2)),
        their_pos=np.zeros((0, 2)),
        their_vel=np.zeros((0, 2)),
    )
    ball = world.ball_pos
    for dist in (0.3, math.nextafter(0.3, 1.0), math.nextafter(0.3, 0.0)):
        for angle in np.linspace(0.0, 2 * math.pi, 17):
            target = ball + dist * np.array([math.cos(angle), math.sin(angle)])
            _compare(skills.kick_to, ref.kick_to, world, 0, target, KickType.STRAIGHT, 2.0)
    for speed in (0.5, math.nextafter(0.5, 1.0), math.nextafter(0.5, 0.0)):
        moving = world.replace(ball_vel=np.array([speed * 0.6, speed * 0.8]))
        for r in (0, 1):
            _compare(skills.intercept_ball, ref.intercept_ball, moving, r)
            _compare(skills.receive_at, ref.receive_at, moving, r, (2.0, 2.0))
    assert skills._norm_vs(0.3, 0.4, 0.5) == kernels.hypot(0.3, 0.4)
    assert skills._dot_vs(1.0, 1.0, 1.0, -1.0, 0.0) == 0.0
    gen = np.random.default_rng(5)
    xy = gen.normal(size=(20000, 2))
    assert all(
        kernels.hypot(x, y) == float(np.hypot(x, y)) for x, y in xy.tolist()
    )  # the C hypot numpy calls


def test_segment_and_route_quick_rejects_agree_with_liang_barsky() -> None:
    gen = np.random.default_rng(7)
    box = (4.0, 7.0, -1.5, 1.5)
    for _ in range(20000):
        p = tuple(gen.uniform(-8.0, 8.0, 2) if gen.random() < 0.5 else gen.normal(4.0, 0.3, 2))
        q = tuple(gen.uniform(-8.0, 8.0, 2) if gen.random() < 0.5 else gen.normal(4.0, 0.3, 2))
        got = skills._segment_hits_box(p, q, box)  # type: ignore[arg-type]
        assert got == ref._segment_hits_box(p, q, box)  # type: ignore[arg-type]
    for field in FIELDS:
        front = field.half_length - field.penalty_area_depth
        for _ in range(5000):
            a, b = gen.normal(0.0, 1.0, (2, 2)) * (1.5, 1.5) + (
                front * gen.choice([-1.0, 1.0], 2),
                gen.choice([-1.0, 0.0, 1.0], 2) * field.penalty_area_width / 2,
            )
            p, q = (float(a[0]), float(b[0])), (float(a[1]), float(b[1]))
            for keeper in (False, True):
                got = skills.route_around_penalty_areas(field, p, q, keeper, 0.05)
                assert got == ref.route_around_penalty_areas(field, p, q, keeper, 0.05)


@pytest.mark.parametrize("scenario", ["pass_3v2", "keepaway_3v2", "attack_4v3"])
def test_every_skill_call_of_seeded_episodes_matches(
    scenario: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Each skill call of the team behaviour and the opponents, checked against the numpy
    formulation on the same arguments (the episode runs on the fast results)."""
    calls: dict[str, int] = {}

    def checked(name: str) -> Callable[..., Any]:
        new, old = getattr(skills, name), getattr(ref, name)

        def call(*args: Any, **kw: Any) -> Any:
            got = new(*args, **kw)
            assert _same(got, old(*args, **kw)), (name, args, kw)
            calls[name] = calls.get(name, 0) + 1
            return got

        return call

    for name in ("move_to", "kick_to", "receive_at", "redirect_at", "intercept_ball"):
        monkeypatch.setattr(skills, name, checked(name))
    env = ssl_env.parallel_env(scenario, decision="fixed")
    for seed in (0, 1):
        _, infos = env.reset(seed=seed)
        for _ in range(40):
            actions = {a: infos[a]["heuristic_action"] for a in env.agents}
            _, _, _, _, infos = env.step(actions)
            if not env.agents:
                break
    assert calls.get("move_to", 0) > 100
