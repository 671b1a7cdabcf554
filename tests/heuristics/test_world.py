"""WorldState validation and derived views."""

import numpy as np
import pytest

from heuristics.geometry import Field
from heuristics.world import GameState, RobotLimits, WorldState


def make(**kw: object) -> WorldState:
    base: dict[str, object] = dict(
        field=Field.div_b(),
        ball_pos=[0.0, 0.0],
        ball_vel=[0.0, 0.0],
        our_pos=[[-4.0, 0.0], [0.2, 0.0], [1.0, 1.0]],
        our_vel=None,
        their_pos=[[4.0, 0.0], [2.0, -1.0]],
        their_vel=None,
    )
    base.update(kw)
    return WorldState(**base)  # type: ignore[arg-type]


def test_defaults_and_shapes() -> None:
    w = make()
    assert w.n_ours == 3 and w.n_theirs == 2
    assert w.our_vel.shape == (3, 2) and w.our_orientation is not None
    assert w.game_state is GameState.RUNNING
    assert w.shooter == 1  # closest field player; the keeper (row 0) is skipped
    assert not w.our_pos.flags.writeable


@pytest.mark.parametrize(
    ("key", "value", "message"),
    [
        ("ball_pos", [np.nan, 0.0], "ball_pos"),
        ("ball_vel", [0.0], "ball_vel"),
        ("our_pos", [[0.0, 0.0, 0.0]], "our_pos"),
        ("our_vel", [[0.0, 0.0]], "our_vel"),
        ("their_pos", [[20.0, 0.0], [0.0, 0.0]], "their_pos"),
        ("our_keeper", 7, "our_keeper"),
        ("our_orientation", [0.0, np.inf, 0.0], "our_orientation"),
        ("ball_z", -0.1, "ball_z"),
        ("game_state", "running", "game_state"),
    ],
)
def test_invalid_fields_are_named(key: str, value: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        make(**{key: value})


def test_empty_teams_are_legal() -> None:
    w = make(their_pos=np.zeros((0, 2)), their_keeper=0)
    assert w.n_theirs == 0 and w.their_keeper is None
    w2 = make(our_pos=np.zeros((0, 2)))
    assert w2.shooter is None


def test_mirrored_swaps_teams() -> None:
    w = make(game_state=GameState.FREE_KICK_US, our_orientation=[0.0, 0.5, 1.0])
    m = w.mirrored()
    np.testing.assert_allclose(m.our_pos, -w.their_pos)
    np.testing.assert_allclose(m.their_pos, -w.our_pos)
    assert m.game_state is GameState.FREE_KICK_THEM
    np.testing.assert_allclose(np.cos(m.their_orientation), -np.cos(w.our_orientation))
    np.testing.assert_allclose(m.mirrored().our_pos, w.our_pos)


def test_replace_and_limits() -> None:
    w = make().replace(ball_pos=[1.0, 1.0])
    np.testing.assert_allclose(w.ball_pos, [1.0, 1.0])
    with pytest.raises(TypeError, match="unknown"):
        make().replace(nope=1)
    assert RobotLimits.theirs().acc_max == 3.5
    with pytest.raises(ValueError, match="v_max"):
        RobotLimits(v_max=-1.0)


def test_kicker_pos_uses_orientation() -> None:
    w = make(our_orientation=[0.0, np.pi / 2, np.pi])
    np.testing.assert_allclose(w.kicker_pos()[1], [0.2, 0.0715], atol=1e-12)
