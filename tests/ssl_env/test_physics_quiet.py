"""Quiet frames in one go (issue 12): a frame in which nothing can touch anything and no robot
holds the ball is stepped by :meth:`Simulation._quiet_frame` without the per-step contact
bookkeeping. It must give the same bits as the general substep loop (``_fast_quiet=False``)."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import ssl_env
from heuristics.geometry import Field
from heuristics.passes import KickType
from ssl_env.physics import KickCommand, PhysicsConfig, RobotCommand, Simulation
from ssl_env.sim_types import _QUIET_ITERATIONS

FRONT = 0.0715
BALL_R = 0.0215


def _state_bits(sim: Simulation) -> bytes:
    """Every body's position, velocity, angle and angular velocity plus the ball's model state
    (height, vertical speed, spin, band), as raw bytes."""
    sim._cache = None
    ball = (sim._z, sim._vz, *sim._bv, *sim._spin, float(sim._band), float(sim._first_hop))
    return sim._read().tobytes() + np.array(ball).tobytes() + sim._free_impulses.tobytes()


def _kick_run(kind: KickType, speed: float, fast: bool) -> tuple[list[bytes], list[str], int]:
    """A recorded kick from (-3, 0) along +x, two robots far off the line (so most frames are
    quiet), stepped for 3 s. Returns the state bits per frame, the events and the number of
    frames that went through the quiet path."""
    sim = Simulation(Field.div_a(), 2, 1)
    sim._fast_quiet = fast
    kicker = np.array([-3.0, 0.0])
    sim.reset(
        kicker + np.array([FRONT + BALL_R + 0.001, 0.0]),
        [kicker, [2.0, 3.0]],
        [[0.0, -3.0]],
        blue_orientation=[0.0, np.pi],
    )
    sim.set_command("blue", 0, RobotCommand(tuple(kicker), 0.0, kick=KickCommand(kind, speed)))
    sim.set_command("blue", 1, RobotCommand((1.0, 3.5), 0.5))
    sim.set_command("yellow", 0, RobotCommand((-1.0, -2.5), 2.0))
    gen = np.random.default_rng(7)
    states, events, quiet = [], [], 0
    for _ in range(180):
        events += [e.kind for e in sim.step(gen)]
        quiet += sim._iterations == _QUIET_ITERATIONS and sim._n_detached == sim._n
        states.append(_state_bits(sim))
    return states, events, quiet


@pytest.mark.parametrize(("kind", "speed"), [(KickType.STRAIGHT, 6.5), (KickType.CHIP, 5.0)])
def test_quiet_frames_give_the_bits_of_the_substep_loop(kind: KickType, speed: float) -> None:
    slow, slow_events, slow_quiet = _kick_run(kind, speed, fast=False)
    fast, fast_events, fast_quiet = _kick_run(kind, speed, fast=True)
    assert fast_quiet == slow_quiet > 100  # most frames were quiet (the ball in flight)
    assert fast_events == slow_events
    assert fast_events[0] == "kick"
    first = next((i for i, (a, b) in enumerate(zip(fast, slow, strict=True)) if a != b), None)
    assert first is None, f"frame {first} differs"


def test_quiet_frames_keep_seeded_episodes_bit_identical() -> None:
    def run(fast: bool) -> tuple[list[bytes], int]:
        env = ssl_env.parallel_env("pass_3v2", decision="event")
        _, infos = env.reset(seed=3)
        env._sim._fast_quiet = fast
        states = []
        for _ in range(12):
            actions = {a: infos[a]["heuristic_action"] for a in env.agents}
            _, _, _, _, infos = env.step(actions)
            states.append(_state_bits(env._sim))
            if not env.agents:
                break
        return states, env.physics_frames

    assert run(False) == run(True)


def test_a_copy_continues_a_quiet_frame_bit_identically() -> None:
    sim = Simulation(Field.div_b(), 2, 2, PhysicsConfig())
    sim.place_ball((0.0, 0.0), (3.0, 1.0))
    gen = np.random.default_rng(1)
    for _ in range(3):
        sim.step(gen)
    twin, twin_gen = copy.deepcopy(sim), copy.deepcopy(gen)
    for _ in range(30):
        sim.step(gen)
        twin.step(twin_gen)
        assert _state_bits(sim) == _state_bits(twin)
    assert sim._iterations == _QUIET_ITERATIONS


def test_the_kept_read_out_equals_a_fresh_one() -> None:
    """After a frame with free robots the written state is kept as the read-out; it must be
    what the space returns."""
    sim = Simulation(Field.div_b(), 3, 3)
    sim.place_ball((0.5, 0.2), (2.0, -1.0))
    for i in range(3):
        sim.set_command("blue", i, RobotCommand((-1.0 - i, 2.0 - i), 0.5))
        sim.set_command("yellow", i, RobotCommand((0.6 + i, 0.0), -0.5))
    gen = np.random.default_rng(2)
    kept = 0
    for _ in range(150):
        sim.step(gen)
        if sim._cache is not None:
            kept += 1
            cached = sim._cache.copy()
            sim._cache = None
            assert sim._read().tobytes() == cached.tobytes()
    assert kept > 100
