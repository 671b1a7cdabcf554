"""Restarts in the games: make room at the ball's restart spot, re-place both teams for a
kick-off (the referee's side is :mod:`ssl_env.rules`)."""

from __future__ import annotations

import dataclasses

import numpy as np

from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS
from ssl_env.physics import Simulation
from ssl_env.scenarios import StartState


def clear_restart_spot(sim: Simulation, distance: float = 0.5) -> None:
    """Move robots off the spot where the referee just placed the ball (games only).

    The referee puts the ball on the restart position regardless of robots standing there;
    a real team would make room, so a robot within reach of the ball is moved to the first
    free place (clear of every other robot) on rings of ``distance`` [m] and more around the
    ball, starting straight away from it, before play goes on.
    """
    state = sim.get_state()
    ball = state.ball_pos3[:2]
    n_blue = state.blue_pos.shape[0]
    pos = np.concatenate([state.blue_pos, state.yellow_pos])
    near = np.linalg.norm(pos - ball, axis=1) < ROBOT_RADIUS + BALL_RADIUS + 0.05
    if not near.any():
        return
    inside = sim.field.rect_with_boundary.with_margin(-2 * ROBOT_RADIUS)
    for g in np.flatnonzero(near):
        away = pos[g] - ball
        base = float(np.arctan2(away[1], away[0])) if np.hypot(*away) > 1e-6 else np.pi
        angles = base + np.deg2rad(np.array([0, 30, -30, 60, -60, 90, -90, 135, -135, 180]))
        others = np.delete(pos, g, axis=0)
        for radius in (distance, distance + 0.25, distance + 0.5):
            spots = ball + radius * np.column_stack([np.cos(angles), np.sin(angles)])
            ok = inside.contains(spots)
            gaps = np.linalg.norm(spots[:, None] - others[None], axis=2).min(axis=1)
            ok &= gaps > 2 * ROBOT_RADIUS + 0.05
            if ok.any():
                pos[g] = spots[int(np.argmax(ok))]
                break
    sim.set_state(
        dataclasses.replace(state, blue_pos=pos[:n_blue], yellow_pos=pos[n_blue:]),
        keep_commands=True,
    )


def kickoff_placement(sim: Simulation, start: StartState) -> None:
    """Put the ball on the centre spot and both teams in ``start``'s kick-off formation (drawn by
    :func:`~ssl_env.scenarios.sample_start` with ``kickoff_team``, which places each team for
    its own role and size), robots at rest facing the other goal; the simulation time runs on."""
    n_blue, n_yellow = sim.n_blue, sim.n_yellow
    sim.reset(
        np.zeros(2),
        start.blue_pos,
        start.yellow_pos,
        blue_orientation=np.zeros(n_blue),
        yellow_orientation=np.full(n_yellow, np.pi),
        time=sim.time,
    )


__all__ = ["clear_restart_spot", "kickoff_placement"]
