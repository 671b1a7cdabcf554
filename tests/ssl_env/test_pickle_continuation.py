"""A pickled or deep-copied env continues exactly like the original (issue 4).

The copy is taken at chosen points of a seeded episode played with the heuristic actions
(the first step, with the ball held at a dribbler, mid-pass); the original and both copies
then play the same actions for 60+ steps, resetting (unseeded, so the rng state carries on)
when an episode ends, and every output, the global state and the float64 simulator state must
agree bit for bit.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import pickle
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import ssl_env
from heuristics.passes import KickType
from ssl_env import sim_pickle
from ssl_env.physics import KickCommand, RobotCommand, Simulation

FURTHER_STEPS = 60


def _heuristic(env: ssl_env.SslParallelEnv, infos: dict[str, dict[str, Any]]) -> dict[str, int]:
    return {a: infos[a]["heuristic_action"] for a in env.agents}


def _same(a: Any, b: Any) -> bool:
    """Bit-for-bit equality of nested outputs (floats by their bits, NaN equal to itself)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        a, b = np.asarray(a), np.asarray(b)
        return bool(a.dtype == b.dtype) and a.shape == b.shape and a.tobytes() == b.tobytes()
    if isinstance(a, float) and isinstance(b, float):
        return np.float64(a).tobytes() == np.float64(b).tobytes()
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return type(a) is type(b) and len(a) == len(b) and all(map(_same, a, b))
    if dataclasses.is_dataclass(a) and not isinstance(a, type):
        return type(a) is type(b) and _same(
            {f.name: getattr(a, f.name) for f in dataclasses.fields(a)},
            {f.name: getattr(b, f.name) for f in dataclasses.fields(b)},
        )
    equal: bool = type(a) is type(b) and bool(a == b)
    return equal


def _sim_state(env: ssl_env.SslParallelEnv) -> Any:
    sim, _ = env._require()
    return sim.get_state(), sim._read().copy(), sim.time


def _ball_held(env: ssl_env.SslParallelEnv) -> bool:
    return env._require()[0].possession is not None


def _mid_pass(env: ssl_env.SslParallelEnv) -> bool:
    sim, _ = env._require()
    return env._ep.ledger.ongoing is not None and sim.possession is None


POINTS: dict[str, Callable[[ssl_env.SslParallelEnv], bool]] = {
    "first_step": lambda env: True,
    "ball_held": _ball_held,
    "mid_pass": _mid_pass,
}


def _play_to(
    env: ssl_env.SslParallelEnv, seed: int, point: str, limit: int = 150
) -> dict[str, dict[str, Any]]:
    """Reset with ``seed`` and play heuristic steps until the ``point`` condition holds after
    at least one step (resetting unseeded when an episode ends); returns the last infos."""
    _, infos = env.reset(seed=seed)
    for _ in range(limit):
        if not env.agents:
            _, infos = env.reset()
        _, _, _, _, infos = env.step(_heuristic(env, infos))
        if env.agents and POINTS[point](env):
            return infos
    pytest.fail(f"{env.config.name}: no {point} state within {limit} steps")


def _continue_together(
    env: ssl_env.SslParallelEnv,
    copies: list[ssl_env.SslParallelEnv],
    infos: dict[str, dict[str, Any]],
    steps: int = FURTHER_STEPS,
) -> None:
    for step in range(steps):
        if not env.agents:
            started = env.reset()
            for twin in copies:
                assert _same(started, twin.reset()), f"reset after step {step}"
            infos = started[1]
        actions = _heuristic(env, infos)
        out = env.step(actions)
        for twin in copies:
            got = twin.step(actions)
            for name, a, b in zip(
                ("observations", "rewards", "terminations", "truncations", "infos"),
                out,
                got,
                strict=True,
            ):
                assert _same(a, b), f"{name} differ {step + 1} steps after the copy"
            assert _same(env.state(), twin.state()), f"state() differs at step {step + 1}"
            assert _same(_sim_state(env), _sim_state(twin)), f"simulator at step {step + 1}"
            assert twin.agents == env.agents
        infos = out[4]


# An event step lasts until the next decision, which a flying pass never is: event steps end
# with the ball held or loose, so the mid-pass copy is a fixed-period case only (and the slow
# event steps are sampled more sparsely).
CASES = [
    *[
        (scenario, "fixed", point)
        for scenario in ("pass_3v2", "keepaway_3v2")
        for point in ("first_step", "ball_held", "mid_pass")
    ],
    ("pass_3v2", "event", "first_step"),
    ("pass_3v2", "event", "ball_held"),
    ("keepaway_3v2", "event", "ball_held"),
    ("game_6v6", "event", "first_step"),
    ("attack_4v3", "fixed", "ball_held"),
]


@pytest.mark.parametrize(("scenario", "decision", "point"), CASES)
def test_copies_continue_bit_identically(scenario: str, decision: str, point: str) -> None:
    env = ssl_env.parallel_env(scenario, decision=decision)
    infos = _play_to(env, seed=3, point=point)
    pickled = pickle.loads(pickle.dumps(env))
    deep = copy.deepcopy(env)
    _continue_together(env, [pickled, deep], infos)


def test_a_copy_of_a_copy_continues_and_copying_keeps_the_state() -> None:
    """A pickle of a deep copy continues like the original, and copying leaves the state of
    the original as it was (copying re-bases only pymunk's collision index, see
    ``Simulation.__getstate__``)."""
    env = ssl_env.parallel_env("keepaway_3v2", decision="event")
    infos = _play_to(env, seed=8, point="ball_held")
    before = (_sim_state(env), env.state(), env._rng.bit_generator.state)
    chain = pickle.loads(pickle.dumps(copy.deepcopy(env)))
    assert _same((_sim_state(env), env.state(), env._rng.bit_generator.state), before)
    _continue_together(env, [chain], infos, steps=40)


# ----------------------------------------------------------------------------- physics level


def _push_and_pass(sim: Simulation, frames: int, phase: int) -> None:
    """Robots pushing into each other, a wall and the ball, and a kick: many live contacts,
    whose solver warm start a copy has to keep."""
    rng = np.random.default_rng(phase)
    for f in range(frames):
        k = phase + f
        kick = None
        if k % 90 == 60:
            kick = KickCommand(KickType.CHIP if k % 180 == 150 else KickType.STRAIGHT, 3.0)
        sim.set_command("blue", 0, RobotCommand((0.3, 0.0), 0.0, dribble=True, kick=kick))
        sim.set_command("yellow", 0, RobotCommand((-0.3, 0.02), math.pi))
        sim.set_command("blue", 1, RobotCommand((-1.0, -4.0), -math.pi / 2))
        sim.set_command("yellow", 1, RobotCommand((1.0, 0.5 * math.sin(k / 20)), 0.0))
        sim.step(rng)


def test_simulation_copies_keep_the_solver_state() -> None:
    sim = Simulation(ssl_env.parallel_env("pass_3v2").field, 2, 2)
    sim.reset(
        (0.0, 0.0),
        [(-0.3, 0.0), (-1.0, -2.9)],
        [(0.3, 0.0), (1.0, 0.4)],
        ball_vel=(0.5, 0.0),
    )
    _push_and_pass(sim, 120, 0)
    assert sim._space._get_arbiters(), "the scenario must have live contacts at the copy"
    copies = [pickle.loads(pickle.dumps(sim)), copy.deepcopy(sim), copy.copy(sim)]
    assert all(twin._space is not sim._space for twin in copies)
    for phase in range(120, 420, 60):
        _push_and_pass(sim, 60, phase)
        for twin in copies:
            _push_and_pass(twin, 60, phase)
            assert _same(sim.get_state(), twin.get_state()), f"frame {phase + 60}"
            assert _same(sim._read(), twin._read())


def test_joint_impulse_layout_matches_this_pymunk() -> None:
    """The pivot / gear accumulated impulses are read at fixed struct offsets; with another
    pymunk layout a copy would lose them, so the installed pymunk must match."""
    assert sim_pickle._joint_layout_ok()
    sim = Simulation(ssl_env.parallel_env("pass_3v2").field, 2, 2)
    _push_and_pass(sim, 30, 0)
    impulses = sim_pickle.joint_impulses(sim._space)
    assert impulses is not None and any(any(v != 0.0 for v in j) for j in impulses)
    twin = pickle.loads(pickle.dumps(sim))
    assert sim_pickle.joint_impulses(twin._space) == impulses
