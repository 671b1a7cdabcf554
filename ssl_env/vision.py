"""Vision: the observed ``WorldState`` snapshots the env hands to skills, opponents, the pass
tracker and the pipeline. :func:`noisy_snapshot` and :func:`observed_world` are the steps of
``Simulation.world_state`` (a frame's snapshot, possibly ``obs_latency_frames`` old, its
observation noise, the team's frame).

:func:`blue_world` is our team's snapshot (``Simulation.world_state("blue", ...)``, built without
re-validation when there is no observation noise or latency); :func:`mirrored_world` the
opponents' view of it (point reflection). ``tests/ssl_env/test_env_parts.py`` checks both equal
the validated snapshots.
"""

from __future__ import annotations

import math
from typing import Any, Protocol

import numpy as np
from numpy.typing import ArrayLike, NDArray

from heuristics.geometry import Field
from heuristics.world import GameState, WorldState
from ssl_env.sim_types import FloatArray, PhysicsConfig, TeamName, other_team, wrap_angle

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
    "our_targets",
)
"""The ``WorldState`` fields that hold arrays (or ``None``); frozen read-only."""


Snapshot = tuple[FloatArray, ...]
"""One frame as the vision sees it, field frame: ``(ball_pos3 (3,), ball_vel3 (3,), spin (2,),
robot pos (n, 2), vel (n, 2), orientation (n,), angular vel (n,), (time, holder or -1))``, all
robots blue rows first (``Simulation._snapshot``; kept ``obs_latency_frames`` frames back for the
latency)."""


def noisy_snapshot(
    snap: Snapshot, config: PhysicsConfig, field: Field, rng: np.random.Generator
) -> Snapshot:
    """``snap`` with the observation noise of ``config`` (``obs_*``) drawn from ``rng``:
    Gaussian on ball and robot positions, velocities and orientations, positions clipped to
    the walls of ``field``."""
    ball3, vel3, spin, pos, vel, ang, w, when = snap
    ball3 = ball3.copy()
    ball3[:2] += rng.normal(0.0, config.obs_pos_noise, 2)
    vel3 = vel3.copy()
    vel3[:2] += rng.normal(0.0, config.obs_vel_noise, 2)
    pos = pos + rng.normal(0.0, config.obs_pos_noise, pos.shape)
    vel = vel + rng.normal(0.0, config.obs_vel_noise, vel.shape)
    ang = wrap_angle(ang + rng.normal(0.0, config.obs_orientation_noise, ang.shape))
    walls = field.rect_with_boundary
    lo, hi = np.array([walls.x_min, walls.y_min]), np.array([walls.x_max, walls.y_max])
    pos = np.clip(pos, lo, hi)
    ball3[:2] = np.clip(ball3[:2], lo, hi)
    return ball3, vel3, spin, pos, vel, ang, w, when


def observed_world(
    snap: Snapshot,
    team: TeamName,
    n_blue: int,
    field: Field,
    config: PhysicsConfig,
    game_state: GameState,
    our_keeper: int | None,
    their_keeper: int | None,
    holder: tuple[TeamName, int] | None,
    their_markers: NDArray[np.bool_] | None,
) -> WorldState:
    """The validated ``WorldState`` of ``snap`` in ``team``'s attacking frame (blue as is,
    yellow point-mirrored); ``holder``: who holds the ball (team, index) in ``snap``."""
    ball3, vel3, spin, pos, vel, ang, w, when = snap
    blue, yellow = slice(0, n_blue), slice(n_blue, None)
    ours, theirs = (blue, yellow) if team == "blue" else (yellow, blue)
    sign = 1.0 if team == "blue" else -1.0
    turn = 0.0 if team == "blue" else math.pi
    return WorldState(
        field=field,
        ball_pos=sign * ball3[:2],
        ball_vel=sign * vel3[:2],
        our_pos=sign * pos[ours],
        our_vel=sign * vel[ours],
        their_pos=sign * pos[theirs],
        their_vel=sign * vel[theirs],
        our_orientation=wrap_angle(ang[ours] + turn),
        their_orientation=wrap_angle(ang[theirs] + turn),
        our_keeper=our_keeper,
        their_keeper=their_keeper,
        game_state=game_state,
        ball_z=float(ball3[2]),
        ball_vel_z=float(vel3[2]),
        time=float(when[0]),
        our_angular_vel=w[ours],
        their_angular_vel=w[theirs],
        our_limits=config.limits(team),
        their_limits=config.limits(other_team(team)),
        ball_handler=holder[1] if holder is not None and holder[0] == team else None,
        their_markers=their_markers,
        ball_spin=sign * spin / config.ball.radius,
    )


class SimulatorView(Protocol):
    """What :func:`blue_world` reads of a :class:`~ssl_env.physics.Simulation`."""

    @property
    def config(self) -> PhysicsConfig: ...

    @property
    def field(self) -> Field: ...

    @property
    def time(self) -> float: ...

    @property
    def possession(self) -> tuple[TeamName, int] | None: ...

    def ball_arrays(self) -> tuple[FloatArray, FloatArray, float, float, FloatArray]: ...

    def team_arrays(
        self,
    ) -> tuple[
        tuple[FloatArray, FloatArray, FloatArray, FloatArray],
        tuple[FloatArray, FloatArray, FloatArray, FloatArray],
    ]: ...

    def world_state(
        self,
        team: str,
        game_state: GameState = GameState.RUNNING,
        *,
        our_keeper: int | None = 0,
        their_keeper: int | None = 0,
        rng: np.random.Generator | None = None,
        their_markers: NDArray[np.bool_] | None = None,
    ) -> WorldState: ...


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
    sim: SimulatorView,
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
            "our_targets": None,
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
            "our_targets": None,
        }
    )


def with_our_targets(world: WorldState, targets: ArrayLike) -> WorldState:
    """``world.replace(our_targets=targets)`` without re-validation: ``targets`` (n, 2) the
    positions [m] our robots are commanded to drive to (finite; the env's skill commands)."""
    return trusted_world({**world.__dict__, "our_targets": np.array(targets, dtype=np.float64)})


def with_ball_handler(world: WorldState, handler: int) -> WorldState:
    """``world.replace(ball_handler=handler)`` without re-validation (``handler`` must be a
    valid row of ``world.our_pos``)."""
    return trusted_world({**world.__dict__, "ball_handler": int(handler)})


__all__ = [
    "SimulatorView",
    "Snapshot",
    "blue_world",
    "mirrored_world",
    "noisy_snapshot",
    "observed_world",
    "trusted_world",
    "with_ball_handler",
    "with_our_targets",
]
