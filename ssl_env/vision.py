"""Vision: the observed ``WorldState`` snapshots the env hands to skills, opponents, the pass
tracker and the pipeline, built fast from the simulator (beside ``Simulation.world_state``).

:func:`blue_world` is our team's snapshot (``Simulation.world_state("blue", ...)``, built without
re-validation when there is no observation noise or latency); :func:`mirrored_world` the
opponents' view of it (point reflection). ``tests/ssl_env/test_env_parts.py`` checks both equal
the validated snapshots.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

from heuristics.world import GameState, WorldState
from ssl_env.physics import Simulation

_WORLD_FIELDS = frozenset(WorldState.__dataclass_fields__)
_WORLD_ARRAYS = (
    "ball_pos",
    "ball_vel",
    "our_pos",
    "our_vel",
    "their_pos",
    "their_vel",
    "our_orientation",
    "their_orientation",
    "our_angular_vel",
    "their_angular_vel",
    "their_markers",
    "ball_spin",
)
"""The ``WorldState`` fields that hold arrays (or ``None``); frozen read-only."""


def trusted_world(values: dict[str, Any]) -> WorldState:
    """A ``WorldState`` from values that are already valid (skips ``__post_init__``).

    Building and validating a ``WorldState`` costs about 0.07 ms; the env needs both teams'
    snapshots every physics frame, straight from the simulator, so it skips the checks there.
    ``tests/ssl_env/test_env_parts.py`` checks both fast paths equal ``Simulation.world_state``.
    """
    assert values.keys() == _WORLD_FIELDS
    world = object.__new__(WorldState)
    for key in _WORLD_ARRAYS:
        value = values[key]
        if value is not None:
            value.setflags(write=False)
    # a frozen dataclass without slots keeps its fields in __dict__
    world.__dict__.update(values)
    return world


def blue_world(
    sim: Simulation,
    game_state: GameState,
    our_keeper: int | None,
    their_keeper: int | None,
    rng: np.random.Generator | None = None,
    their_markers: NDArray[np.bool_] | None = None,
) -> WorldState:
    """``sim.world_state("blue", ..., rng=rng)``; without observation noise and latency
    (``PhysicsConfig.obs_*``) the same snapshot built without re-validation. ``rng`` draws the
    noise (required with noise); ``their_markers`` (m,) flags the opponents the pipeline treats
    as man-to-man markers (default none)."""
    cfg = sim.config
    if (
        cfg.obs_pos_noise
        or cfg.obs_vel_noise
        or cfg.obs_orientation_noise
        or (cfg.obs_latency_frames)
    ):
        return sim.world_state(
            "blue",
            game_state,
            our_keeper=our_keeper,
            their_keeper=their_keeper,
            rng=rng,
            their_markers=their_markers,
        )
    ball_pos, ball_vel, ball_z, ball_vel_z, spin = sim.ball_arrays()
    holder = sim.possession
    (our_pos, our_vel, our_ori, our_w), (their_pos, their_vel, their_ori, their_w) = (
        sim.team_arrays()
    )
    n_blue, n_yellow = our_pos.shape[0], their_pos.shape[0]
    return trusted_world(
        {
            "field": sim.field,
            "ball_pos": ball_pos,
            "ball_vel": ball_vel,
            "our_pos": our_pos,
            "our_vel": our_vel,
            "their_pos": their_pos,
            "their_vel": their_vel,
            "our_orientation": our_ori,
            "their_orientation": their_ori,
            "our_keeper": our_keeper if n_blue else None,
            "their_keeper": their_keeper if n_yellow else None,
            "game_state": game_state,
            "ball_z": ball_z,
            "ball_vel_z": ball_vel_z,
            "time": float(sim.time),
            "our_angular_vel": our_w,
            "their_angular_vel": their_w,
            "our_limits": cfg.blue_limits,
            "their_limits": cfg.yellow_limits,
            "ball_handler": holder[1] if holder is not None and holder[0] == "blue" else None,
            "their_markers": (
                np.zeros(n_yellow, dtype=bool) if their_markers is None else their_markers
            ),
            "ball_spin": spin / cfg.ball.radius,
        }
    )


def mirrored_world(
    world: WorldState, game_state: GameState, ball_handler: int | None
) -> WorldState:
    """``world`` seen by the other team (``WorldState.mirrored``) without re-validation: point
    reflection, orientation + π."""

    assert world.our_orientation is not None and world.their_orientation is not None
    # both teams' orientations + π in one pass (elementwise, the same values)
    both = np.concatenate([world.their_orientation, world.our_orientation])
    turned: NDArray[np.float64] = np.mod(both + 2 * np.pi, 2 * np.pi) - np.pi
    m = world.n_theirs
    return trusted_world(
        {
            "field": world.field,
            "ball_pos": -world.ball_pos,
            "ball_vel": -world.ball_vel,
            "our_pos": -world.their_pos,
            "our_vel": -world.their_vel,
            "their_pos": -world.our_pos,
            "their_vel": -world.our_vel,
            "our_orientation": turned[:m],
            "their_orientation": turned[m:],
            "our_keeper": world.their_keeper,
            "their_keeper": world.our_keeper,
            "game_state": game_state,
            "ball_z": world.ball_z,
            "ball_vel_z": world.ball_vel_z,
            "time": world.time,
            "our_angular_vel": world.their_angular_vel,
            "their_angular_vel": world.our_angular_vel,
            "our_limits": world.their_limits,
            "their_limits": world.our_limits,
            "ball_handler": ball_handler,
            "their_markers": np.zeros(world.n_ours, dtype=bool),
            "ball_spin": None if world.ball_spin is None else -world.ball_spin,
        }
    )


def with_ball_handler(world: WorldState, handler: int) -> WorldState:
    """``world.replace(ball_handler=handler)`` without re-validation (``handler`` must be a
    valid row of ``world.our_pos``)."""
    return trusted_world({**world.__dict__, "ball_handler": int(handler)})


__all__ = ["blue_world", "mirrored_world", "trusted_world", "with_ball_handler"]
