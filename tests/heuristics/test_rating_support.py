"""Shared builders for the rater tests (spec §9.3 reference passes, simple worlds)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence

import numpy as np

from heuristics.geometry import Field
from heuristics.passes import PassBatch
from heuristics.scenes import random_world
from heuristics.world import RobotLimits, WorldState

STRAIGHT_3M = {"v0": 4.092994, "duration": 0.999904, "v_recv": 2.586930}
CHIP_3M = {"v0": 4.153318, "duration": 1.184323, "v_recv": 1.952378}


def spec_pass(
    chip: bool = False, prep: float = 0.0, shooter: int = 1, receiver: int = 2
) -> PassBatch:
    """The spec §9.3 reference pass (0, 0) → (3, 0), minimum duration 1 s."""
    ref = CHIP_3M if chip else STRAIGHT_3M
    v0 = ref["v0"]
    kick_vel = [v0 / np.sqrt(2), 0.0, v0 / np.sqrt(2)] if chip else [v0, 0.0, 0.0]
    return PassBatch(
        source=np.array([[0.0, 0.0]]),
        target=np.array([[3.0, 0.0]]),
        kick_vel=np.array([kick_vel]),
        kick_speed=np.array([v0]),
        duration=np.array([ref["duration"]]),
        receiving_speed=np.array([ref["v_recv"]]),
        shooter=np.array([shooter]),
        receiver=np.array([receiver]),
        redirect=np.array([False]),
        preparation_time=np.array([prep]),
        impact_time=np.array([0.0]),
    )


def straight_batch(
    sources: Sequence[Sequence[float]],
    targets: Sequence[Sequence[float]],
    speed: float = 4.0,
    duration: float = 1.0,
    prep: float = 0.0,
    shooter: int = 1,
    receiver: int = 2,
    receiving_speed: float = 2.5,
) -> PassBatch:
    """Straight passes with given (not model-consistent) timing, for the goal-kick raters."""
    src = np.asarray(sources, dtype=float)
    tgt = np.asarray(targets, dtype=float)
    n = len(src)
    d = tgt - src
    u = d / np.linalg.norm(d, axis=1, keepdims=True)
    return PassBatch(
        source=src,
        target=tgt,
        kick_vel=np.column_stack([u * speed, np.zeros(n)]),
        kick_speed=np.full(n, speed),
        duration=np.full(n, duration),
        receiving_speed=np.full(n, receiving_speed),
        shooter=np.full(n, shooter),
        receiver=np.full(n, receiver),
        redirect=np.zeros(n, bool),
        preparation_time=np.full(n, prep),
        impact_time=np.zeros(n),
    )


def spec_world(
    opponents: Sequence[Sequence[float]],
    velocities: Sequence[Sequence[float]] | None = None,
    markers: Sequence[bool] | None = None,
    ours: Sequence[Sequence[float]] = ((-5.5, 0.0), (-0.1, 0.0), (3.1, 0.0)),
    field: Field | None = None,
) -> WorldState:
    """Our keeper far away, shooter behind (0, 0), receiver at (3.1, 0); opponent vMax 3,
    aMax 3 (spec §9.3 table); their keeper (row 0) far away in their goal."""
    field = field or Field.div_a()
    opp = np.array([[field.half_length - 0.3, 0.0], *opponents], dtype=float)
    vel = np.zeros_like(opp)
    if velocities is not None:
        vel[1:] = velocities
    mk = np.zeros(len(opp), bool)
    if markers is not None:
        mk[1:] = markers
    return WorldState(
        field=field,
        ball_pos=np.zeros(2),
        ball_vel=np.zeros(2),
        our_pos=np.asarray(ours, dtype=float),
        our_vel=np.zeros((len(ours), 2)),
        their_pos=opp,
        their_vel=vel,
        their_limits=dataclasses.replace(RobotLimits.theirs(), acc_max=3.0),
        their_markers=mk,
    )


def random_passes(
    rng: np.random.Generator,
    n_passes: int,
    n_ours: int = 6,
    n_theirs: int = 6,
    field: Field | None = None,
) -> tuple[WorldState, PassBatch]:
    """A random world and model-consistent straight + chip passes from the ball."""
    from heuristics.passes import create_passes

    field = field or Field.div_b()
    world = random_world(rng, field, n_ours, n_theirs, max_robot_speed=2.5)
    shooter = world.shooter
    assert shooter is not None
    k = max(n_passes // 2, 1)
    others = np.array([i for i in range(1, world.n_ours) if i != shooter] or [shooter])
    receivers = rng.choice(others, size=k)
    lim = np.array([field.half_length - 0.2, field.half_width - 0.2])
    targets = np.clip(world.our_pos[receivers] + rng.normal(0.0, 0.6, (k, 2)), -lim, lim)
    batch, _ = create_passes(
        world,
        np.repeat(world.ball_pos[None], 2 * k, axis=0),
        np.concatenate([targets, targets]),
        shooter,
        np.concatenate([receivers, receivers]),
        np.concatenate([np.zeros(k, int), np.ones(k, int)]),
        rng.uniform(0.0, 1.5, 2 * k),
        rng.uniform(0.0, 0.4, 2 * k),
    )
    return world, batch


def test_spec_pass_is_consistent() -> None:
    b = spec_pass(chip=True)
    assert b.is_chip[0] and np.isclose(np.linalg.norm(b.kick_vel[0]), CHIP_3M["v0"])
