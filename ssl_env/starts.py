"""Random start states of the scenarios (:func:`sample_start`, the only randomness of a
``reset``); split from :mod:`ssl_env.scenarios`, which re-exports both names.

Units are SI (m, s); regions are ``(x_min, x_max, y_min, y_max)`` in the blue team's frame.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from heuristics.geometry import BALL_RADIUS, CENTER_TO_DRIBBLER, ROBOT_RADIUS, Field

if TYPE_CHECKING:
    from ssl_env.scenarios import ScenarioConfig

Region = tuple[float, float, float, float]
"""(x_min, x_max, y_min, y_max) [m] in the blue team's field frame."""


def _clip_box(box: Region, fld: Field, margin: float = 0.25) -> Region:
    return (
        max(box[0], -fld.half_length + margin),
        min(box[1], fld.half_length - margin),
        max(box[2], -fld.half_width + margin),
        min(box[3], fld.half_width - margin),
    )


@dataclass(frozen=True, eq=False)
class StartState:
    """A sampled episode start (field frame, blue attacks +x).

    Attributes:
        ball_pos: (2,) [m]; blue_pos (n_blue, 2), yellow_pos (n_yellow, 2) [m];
        blue_orientation (n_blue,), yellow_orientation (n_yellow,) [rad].
        carrier: our robot placed at the ball (it gets the ball in the first frames), or -1
            (their kick-off).
        restart: ``"running"``, ``"free_kick"`` or ``"kickoff"`` (the referee stage, blue executes).
        roles: the opponent profile drawn for every yellow robot.
    """

    ball_pos: NDArray[np.float64]
    blue_pos: NDArray[np.float64]
    yellow_pos: NDArray[np.float64]
    blue_orientation: NDArray[np.float64]
    yellow_orientation: NDArray[np.float64]
    carrier: int
    restart: str
    roles: tuple[str, ...]


_SEPARATION = 2 * ROBOT_RADIUS + 0.15
"""Minimum centre distance between robots at the start [m]."""


def _sample_points(
    rng: np.random.Generator,
    count: int,
    box: Region,
    taken: list[NDArray[np.float64]],
    fld: Field,
    separation: float = _SEPARATION,
) -> list[NDArray[np.float64]]:
    """``count`` points in ``box`` outside both penalty areas, ``separation`` from ``taken``."""
    points: list[NDArray[np.float64]] = []
    for _ in range(count):
        for attempt in range(400):
            p = rng.uniform((box[0], box[2]), (box[1], box[3]))
            if fld.in_any_penalty_area(p, margin=ROBOT_RADIUS + 0.05) and attempt < 399:
                continue
            others = taken + points
            if all(float(np.hypot(*(p - q))) >= separation for q in others) or attempt == 399:
                points.append(p)
                break
    return points


def sample_start(
    config: ScenarioConfig, rng: np.random.Generator, kickoff_team: str = "blue"
) -> StartState:
    """Random start positions for ``config`` from ``rng`` (the only randomness used).

    ``kickoff_team`` (``"blue"`` or ``"yellow"``) is the team that kicks off when
    ``config.start`` is ``"kickoff"`` (a game restarts with their kick-off after our goal).

    * ``attack`` / ``free_kick``: the ball somewhere in ``start_region`` with our first field
      player right behind it facing +x, the other field players spread over ``start_region``;
      their keeper in front of their goal, the other opponents between the ball and their goal,
      at least 0.6 m (free kick: 0.7 m) from the ball.
    * ``keepaway``: our robots near three corners of the region, the ball at one of them, the
      opponents near the fourth corner (the classic takers' start).
    * ``kickoff``: the ball on the centre spot, the kicker of ``kickoff_team`` behind it,
      everybody else in its own half outside the centre circle (teams of any sizes: every
      robot gets its own spot).
    """
    if kickoff_team not in ("blue", "yellow"):
        raise ValueError(f"kickoff_team must be 'blue' or 'yellow', got {kickoff_team!r}")
    fld = config.field_geometry
    roles = tuple(str(pool[int(rng.integers(len(pool)))]) for pool in config.opponents)
    n, m = config.n_blue, config.n_yellow
    box = _clip_box(config.start_region, fld)
    blue: list[NDArray[np.float64]] = [np.zeros(2)] * n
    yellow: list[NDArray[np.float64]] = [np.zeros(2)] * m
    carrier = 1 if (config.blue_keeper and n > 1) else 0
    first_yellow = 1 if config.yellow_keeper else 0
    restart = {"free_kick": "free_kick", "kickoff": "kickoff"}.get(config.start, "running")
    if config.blue_keeper:
        blue[0] = np.array([-fld.half_length + 0.25, rng.uniform(-0.2, 0.2)])
    if config.yellow_keeper and m:
        yellow[0] = np.array([fld.half_length - 0.25, rng.uniform(-0.2, 0.2)])
    behind = CENTER_TO_DRIBBLER + BALL_RADIUS + 0.01

    if config.start == "keepaway":
        corners = np.array([[box[0], box[2]], [box[1], box[2]], [box[1], box[3]], [box[0], box[3]]])
        inset = 0.35 * np.sign(-corners)
        takers = int(rng.integers(4))
        keeper_corners = [c for c in range(4) if c != takers]
        for i in range(n):
            c = keeper_corners[i % 3]
            jitter = rng.uniform(-0.15, 0.15, size=2)
            blue[i] = corners[c] + inset[c] + jitter + (i // 3) * np.array([0.0, 0.3])
        ball = blue[carrier] + np.array([behind, 0.0])
        corner = corners[takers]
        near = corner + inset[takers]
        lo, hi = (
            np.minimum(corner, near + 2 * inset[takers]),
            np.maximum(corner, near + 2 * inset[takers]),
        )
        takers_box = (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1]))
        opp = list(range(first_yellow, m))
        taken_k = [*blue, ball]
        for j, p in zip(opp, _sample_points(rng, len(opp), takers_box, taken_k, fld), strict=True):
            yellow[j] = p
    elif config.start == "kickoff" and kickoff_team == "yellow":
        # their kick-off (games, after our goal): their kicker behind the ball facing -x
        ball = np.zeros(2)
        carrier = -1
        own = _clip_box((-fld.half_length, -0.7, -fld.half_width, fld.half_width), fld, 0.4)
        theirs = _clip_box((0.7, fld.half_length, -fld.half_width, fld.half_width), fld, 0.4)
        kicker = 1 if (config.yellow_keeper and m > 1) else 0
        opp = [j for j in range(m) if j != kicker and not (first_yellow and j == 0)]
        taken_y = [ball, *([yellow[0]] if first_yellow and kicker != 0 else [])]
        if m:
            yellow[kicker] = np.array([behind, 0.0])
            taken_y.append(yellow[kicker])
        for j, p in zip(opp, _sample_points(rng, len(opp), theirs, taken_y, fld), strict=True):
            yellow[j] = p
        rest = [i for i in range(n) if not (config.blue_keeper and i == 0)]
        taken = [ball, *([blue[0]] if config.blue_keeper else [])]
        for i, p in zip(rest, _sample_points(rng, len(rest), own, taken, fld), strict=True):
            blue[i] = p
    elif config.start == "kickoff":
        ball = np.zeros(2)
        blue[carrier] = np.array([-behind, 0.0])
        own = _clip_box((-fld.half_length, -0.7, -fld.half_width, fld.half_width), fld, 0.4)
        theirs = _clip_box((0.7, fld.half_length, -fld.half_width, fld.half_width), fld, 0.4)
        rest = [i for i in range(n) if i != carrier and not (config.blue_keeper and i == 0)]
        taken = [blue[carrier], ball, *([blue[0]] if config.blue_keeper else [])]
        for i, p in zip(rest, _sample_points(rng, len(rest), own, taken, fld), strict=True):
            blue[i] = p
        opp = list(range(first_yellow, m))
        taken_y = [ball, *([yellow[0]] if first_yellow else [])]
        for j, p in zip(opp, _sample_points(rng, len(opp), theirs, taken_y, fld), strict=True):
            yellow[j] = p
    else:
        margin = 0.6 if config.start == "attack" else 0.7
        ball = rng.uniform((box[0] + behind, box[2]), (box[1], box[3]))
        blue[carrier] = ball - np.array([behind, 0.0])
        rest = [i for i in range(n) if i != carrier and not (config.blue_keeper and i == 0)]
        taken = [blue[carrier], ball]
        for i, p in zip(rest, _sample_points(rng, len(rest), box, taken, fld), strict=True):
            blue[i] = p
        x_front = fld.half_length - fld.penalty_area_depth - 0.3
        opp_box = _clip_box((min(ball[0] + 0.3, x_front - 0.5), x_front, box[2], box[3]), fld)
        opp = list(range(first_yellow, m))
        ball_zone = [ball + margin * np.array([np.cos(a), np.sin(a)]) for a in np.linspace(0, 6, 8)]
        taken_y = [*blue, ball, *ball_zone, *([yellow[0]] if first_yellow else [])]
        for j, p in zip(opp, _sample_points(rng, len(opp), opp_box, taken_y, fld), strict=True):
            yellow[j] = p
    blue_arr = np.array(blue, dtype=np.float64).reshape(n, 2)
    yellow_arr = np.array(yellow, dtype=np.float64).reshape(m, 2)
    to_ball = ball - blue_arr
    blue_ori = np.arctan2(to_ball[:, 1], to_ball[:, 0])
    blue_ori[carrier] = (
        0.0
        if config.start != "keepaway"
        else float(np.arctan2(ball[1] - blue_arr[carrier, 1], ball[0] - blue_arr[carrier, 0]))
    )
    to_ball_y = ball - yellow_arr
    yellow_ori = np.arctan2(to_ball_y[:, 1], to_ball_y[:, 0]) if m else np.zeros(0)
    return StartState(
        ball_pos=np.asarray(ball, dtype=np.float64),
        blue_pos=blue_arr,
        yellow_pos=yellow_arr,
        blue_orientation=blue_ori,
        yellow_orientation=yellow_ori,
        carrier=carrier,
        restart=restart,
        roles=roles,
    )


__all__ = ["StartState", "sample_start"]
