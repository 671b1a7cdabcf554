"""Scripted opponent profiles (issue 4), mixed per scenario by role.

A profile maps the world (in the opponents' own attacking frame: they defend −x there) to one
robot's command. Profiles:

* ``interceptor``: goes for a rolling ball at its earliest reachable interception point, else
  presses the ball.
* ``passive``: holds a home position; challenges a rolling ball only when it comes very close.
* ``marker``: man-to-man on the other team's receivers (goal side of its man, in the passing
  lane).
* ``zone``: stands on the line between the ball and its own goal (spread by zone index).
* ``keeper``: on an arc in front of its goal between ball and goal centre; blocks the ball's
  path when it rolls towards the goal.

:class:`OpponentTeam` assigns a profile per robot (``roles``) and produces the whole team's
commands each frame; ``profile_override`` replaces every non-keeper role.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from heuristics.world import WorldState
from ssl_env.physics import RobotCommand
from ssl_env.skills import SkillConfig

PROFILES: tuple[str, ...] = ("interceptor", "passive", "marker", "zone", "keeper")
"""Names of the scripted profiles."""


@dataclass(frozen=True)
class OpponentConfig:
    """Opponent behaviour parameters (SI units).

    Attributes:
        rolling_speed: a ball faster than this counts as rolling [m/s].
        passive_challenge_radius: a passive robot goes for the ball only this close [m].
        marking_distance: marker's distance from its man towards the ball [m].
        zone_distances: distances from the own goal centre of the zone defenders [m].
        keeper_radius: keeper's arc radius around the goal centre [m].
        press_distance: how close pressers stand off a ball carrier [m].
        skills: skill parameters.
    """

    rolling_speed: float = 0.3
    passive_challenge_radius: float = 0.4
    marking_distance: float = 0.4
    zone_distances: tuple[float, ...] = (2.5, 3.5, 4.5)
    keeper_radius: float = 0.5
    press_distance: float = 0.25
    skills: SkillConfig = SkillConfig()


class Profile(Protocol):
    """One robot's behaviour: ``(world, robot, context) -> command`` (team frame)."""

    def __call__(
        self, world: WorldState, robot: int, context: TeamContext, rng: np.random.Generator
    ) -> RobotCommand: ...


@dataclass(frozen=True)
class TeamContext:
    """Per-frame data shared by the profiles of one team.

    Attributes:
        config: opponent parameters.
        marks: robot → index of the other team's robot it marks (markers only).
        zone_index: robot → its index among the zone defenders.
    """

    config: OpponentConfig
    marks: Mapping[int, int]
    zone_index: Mapping[int, int]


class OpponentTeam:
    """Commands for a scripted team.

    Args:
        roles: one profile name per robot (row order); see :data:`PROFILES`.
        profile_override: if given, every robot that is not the keeper plays this profile.
        config: parameters.
        keeper: index of the keeper (``None``: none); forced to the ``keeper`` profile.
    """

    def __init__(
        self,
        roles: Sequence[str],
        profile_override: str | None = None,
        config: OpponentConfig | None = None,
        keeper: int | None = 0,
    ) -> None:
        raise NotImplementedError

    @property
    def roles(self) -> tuple[str, ...]:
        """The effective profile per robot."""
        raise NotImplementedError

    def commands(self, world: WorldState, rng: np.random.Generator) -> list[RobotCommand]:
        """One command per robot, in the team's own attacking frame (``world`` is that frame)."""
        raise NotImplementedError
