"""``opponent_markers``: which opponents the interception rater treats as man-to-man markers."""

from __future__ import annotations

import numpy as np
import pytest

import ssl_env
from ssl_env.scenarios import REACTING_PROFILES


def _markers(**overrides: object) -> tuple[tuple[str, ...], np.ndarray]:
    env = ssl_env.parallel_env("pass_3v2", **overrides)
    env.reset(seed=3)
    world = env._observed_world()
    return env._ep.opponents.roles, np.asarray(world.their_markers)


def test_reacting_profiles_are_markers_by_default_and_the_keeper_is_not() -> None:
    for profile in ("interceptor", "marker", "zone", "passive"):
        roles, markers = _markers(opponent_profile=profile)
        assert roles[0] == "keeper" and not markers[0]
        assert markers[1] == (profile in REACTING_PROFILES)


@pytest.mark.parametrize(("mode", "expected"), [("none", [False, False]), ("all", [True, True])])
def test_marker_modes(mode: str, expected: list[bool]) -> None:
    _, markers = _markers(opponent_markers=mode)
    assert markers.tolist() == expected


def test_markers_reach_the_pipeline_and_lower_interception_scores() -> None:
    """A marker reacts during our preparation: no pass is rated safer with markers on."""
    scores = {}
    for mode in ("none", "all"):
        env = ssl_env.parallel_env("pass_3v2", opponent_markers=mode)
        env.reset(seed=11)
        out = env._pipeline.run(env._observed_world(), rng=np.random.default_rng(0))
        scores[mode] = out.score_array[:, 2]
    assert scores["none"].shape == scores["all"].shape and scores["none"].size > 0
    assert np.all(scores["all"] <= scores["none"] + 1e-12)
    assert np.sum(scores["all"] < scores["none"] - 0.05) >= 5  # and it matters for many


def test_bad_marker_mode_is_refused() -> None:
    with pytest.raises(ValueError, match="opponent_markers must be one of"):
        ssl_env.parallel_env("pass_3v2", opponent_markers="some")
