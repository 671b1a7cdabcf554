"""Phase-based selection (spec §10): priority order, grouping, tie-breaks, hysteresis, presets."""

from __future__ import annotations

import numpy as np
import pytest

from heuristics.passes import KickType, Pass, PassBatch, ReceiveMode
from heuristics.rating import PassRating
from heuristics.selection import (
    PAPER_PHASES,
    RELEASE_PHASES,
    SelectionConfig,
    SelectionPhase,
    hysteresis_mask,
    phase_names,
    select,
)
from heuristics.world import GameState

IC = PassRating.INTERCEPTION
R = PassRating.REDIRECT_GOAL_KICK
G = PassRating.GOAL_KICK
F = PassRating.FINISHER
PR = PassRating.PRESSURE
PA = PassRating.PASSABILITY
RUNNING = GameState.RUNNING


def make_batch(n: int, source=(0.0, 0.0), targets=None, chip=None) -> PassBatch:
    """``n`` passes from ``source``; targets default to (1 + i, 0)."""
    tgt = (
        np.array(targets, dtype=float)
        if targets is not None
        else np.c_[1.0 + np.arange(n), 0 * np.arange(n)]
    )
    chip_mask = np.zeros(n, dtype=bool) if chip is None else np.asarray(chip, dtype=bool)
    kick_vel = np.zeros((n, 3))
    kick_vel[:, 0] = 3.0
    kick_vel[chip_mask, 2] = 2.0
    f = np.ones(n)
    return PassBatch(
        source=np.tile(np.asarray(source, dtype=float), (n, 1)),
        target=tgt,
        kick_vel=kick_vel,
        kick_speed=3.0 * f,
        duration=f,
        receiving_speed=2.0 * f,
        shooter=np.zeros(n, dtype=np.int64),
        receiver=np.ones(n, dtype=np.int64),
        redirect=np.zeros(n, dtype=bool),
        preparation_time=0.1 * f,
        impact_time=0.0 * f,
    )


def scores_of(rows: list[dict[PassRating, float]]) -> dict[PassRating, np.ndarray]:
    """Score arrays from per-pass dicts; unspecified ratings are 0."""
    return {r: np.array([row.get(r, 0.0) for row in rows]) for r in PassRating}


# One pass per phase, each admissible in exactly its own phase (paper preset).
REDIRECT = {IC: 0.4, R: 0.7, PA: 0.8}
GOAL_KICK = {IC: 0.6, G: 0.7, PA: 0.8}
PRESSURE = {IC: 0.6, PR: 0.4, PA: 0.8}
LAST_RESORT = {IC: 0.6, PA: 0.6, G: 0.35}
NOTHING = {IC: 0.9, PA: 0.9}  # good but no objective at all
FINISHER = {IC: 0.6, F: 0.8, PA: 0.8}


def previous_pass(source=(0.0, 0.0), target=(1.0, 0.0)) -> Pass:
    return Pass(
        source=source,
        target=target,
        kick=KickType.STRAIGHT,
        duration=1.0,
        kick_speed=3.0,
        receiving_speed=2.0,
        shooter=0,
        receiver=1,
        receive_mode=ReceiveMode.RECEIVE,
        preparation_time=0.1,
        kick_vel=(3.0, 0.0, 0.0),
    )


def test_paper_preset_is_the_default_and_has_the_papers_four_phases() -> None:
    assert SelectionConfig().phases == PAPER_PHASES
    assert phase_names(PAPER_PHASES) == ["redirect", "goal_kick", "pressure", "last_resort"]
    assert phase_names(RELEASE_PHASES) == [
        "redirect",
        "goal_kick",
        "finisher",
        "pressure",
        "last_resort",
        "free_kick_chip",
    ]


@pytest.mark.parametrize(
    ("rows", "expected"),
    [
        ([NOTHING, LAST_RESORT, PRESSURE, GOAL_KICK, REDIRECT], (4, "redirect")),
        ([NOTHING, LAST_RESORT, PRESSURE, GOAL_KICK], (3, "goal_kick")),
        ([NOTHING, LAST_RESORT, PRESSURE], (2, "pressure")),
        ([NOTHING, LAST_RESORT], (1, "last_resort")),
        ([NOTHING], (None, None)),
    ],
)
def test_first_phase_with_a_pass_wins(rows, expected) -> None:
    assert select(make_batch(len(rows)), scores_of(rows), RUNNING) == expected


def test_crafted_passes_are_admissible_in_their_own_phase_and_none_earlier() -> None:
    rows = [REDIRECT, GOAL_KICK, PRESSURE, LAST_RESORT, NOTHING]
    arrays = scores_of(rows)
    no_hyst = np.zeros(len(rows), dtype=bool)
    chip = np.zeros(len(rows), dtype=bool)
    masks = np.array([p.admissible(arrays, no_hyst, chip) for p in PAPER_PHASES])
    expected = np.eye(4, 5, dtype=bool)
    expected[3, 1:3] = True  # the last resort also takes the goal-kick and pressure passes
    np.testing.assert_array_equal(masks, expected)


def test_thresholds_are_strict() -> None:
    at_threshold = {IC: 0.5, PR: 0.3, PA: 0.7}
    assert select(make_batch(1), scores_of([at_threshold]), RUNNING) == (None, None)
    just_above = {IC: 0.5000001, PR: 0.3000001, PA: 0.7000001}
    assert select(make_batch(1), scores_of([just_above]), RUNNING) == (0, "pressure")


def test_grouping_then_interception_breaks_the_tie() -> None:
    rows = [
        {IC: 0.40, R: 0.90, PA: 0.8},  # best redirect score
        {IC: 0.90, R: 0.86, PA: 0.8},  # within 0.95·0.9 = 0.855: same group, safer -> chosen
        {IC: 0.99, R: 0.80, PA: 0.8},  # safest, but outside the group
    ]
    assert select(make_batch(3), scores_of(rows), RUNNING) == (1, "redirect")
    # Narrow the group: only the best redirect pass remains.
    config = SelectionConfig(grouping_factor=0.99)
    assert select(make_batch(3), scores_of(rows), RUNNING, config=config) == (0, "redirect")


def test_equal_interception_goes_to_the_higher_phase_score_then_to_the_later_pass() -> None:
    rows = [{IC: 0.8, G: 0.70, PA: 0.8}, {IC: 0.8, G: 0.72, PA: 0.8}, {IC: 0.8, G: 0.71, PA: 0.8}]
    assert select(make_batch(3), scores_of(rows), RUNNING) == (1, "goal_kick")
    # Full equality: the release's incoming order puts equal scores in reverse generation order.
    rows = [{IC: 0.8, G: 0.7, PA: 0.8}] * 3
    assert select(make_batch(3), scores_of(rows), RUNNING) == (2, "goal_kick")


def test_last_resort_needs_one_objective_and_picks_max_interception_without_grouping() -> None:
    rows = [
        {IC: 0.9, PA: 0.6, PR: 0.31},  # pressure objective met, but PA too low for phase 3
        {IC: 0.95, PA: 0.6},  # no objective
        {IC: 0.7, PA: 0.6, R: 0.9},  # high redirect score, PA too low for phase 1
    ]
    assert select(make_batch(3), scores_of(rows), RUNNING) == (0, "last_resort")


def test_nan_scores_are_never_admissible() -> None:
    rows = [{IC: np.nan, PR: 0.9, PA: 0.9}]
    assert select(make_batch(1), scores_of(rows), RUNNING) == (None, None)


# ------------------------------------------------------------------------- hysteresis


def test_relaxed_thresholds_apply_to_the_previous_target_of_the_matched_kick_origin() -> None:
    weak = {IC: 0.4, PR: 0.2, PA: 0.5}  # fails pressure (0.5/0.3/0.7), passes relaxed (0.3/0.1/0.3)
    batch = make_batch(2, targets=[(1.0, 0.0), (2.0, 0.0)])
    rows = [weak, NOTHING]
    assert select(batch, scores_of(rows), RUNNING) == (None, None)
    prev = previous_pass(target=(1.003, 0.0))  # 3 mm from pass 0's target
    assert select(batch, scores_of(rows), RUNNING, prev) == (0, "pressure")
    # Same target but the previous pass was planned from another kick origin (> 5 cm away).
    moved = previous_pass(source=(0.06, 0.0), target=(1.0, 0.0))
    assert select(batch, scores_of(rows), RUNNING, moved) == (None, None)
    # A kick origin that moved by less than 5 cm is still matched.
    close = previous_pass(source=(0.03, 0.0), target=(1.0, 0.0))
    assert select(batch, scores_of(rows), RUNNING, close) == (0, "pressure")
    # Target too far away (1 cm > 5 mm): no relief.
    far = previous_pass(target=(1.01, 0.0))
    assert select(batch, scores_of(rows), RUNNING, far) == (None, None)


def test_quirk_fix_hysteresis_mask_matches_old_kick_origin_by_distance() -> None:
    """[QUIRK fixed] the release keyed the old pass by the new kick origin (value equality), so
    a kick origin that moved by a millimetre lost its hysteresis; we match within 50 mm."""
    batch = make_batch(3, source=(0.001, -0.002), targets=[(1.0, 0.0), (1.0, 0.004), (1.0, 0.1)])
    mask = hysteresis_mask(batch, previous_pass(), SelectionConfig())
    np.testing.assert_array_equal(mask, [True, True, False])
    assert not hysteresis_mask(batch, None, SelectionConfig()).any()
    tight = SelectionConfig(kick_origin_match_distance=0.001)
    assert not hysteresis_mask(batch, previous_pass(), tight).any()


def test_last_resort_has_no_hysteresis() -> None:
    weak = {IC: 0.45, PA: 0.45, PR: 0.05, G: 0.35}
    prev = previous_pass(target=(1.0, 0.0))
    assert select(make_batch(1), scores_of([weak]), RUNNING, prev) == (None, None)
    assert not PAPER_PHASES[-1].uses_hysteresis


# ------------------------------------------------------------------------- release preset


def test_release_preset_inserts_finisher_between_goal_kick_and_pressure() -> None:
    release = SelectionConfig.release()
    rows = [PRESSURE, FINISHER]
    assert select(make_batch(2), scores_of(rows), RUNNING, config=release) == (1, "finisher")
    # The paper preset has no finisher phase: the pressure pass wins.
    assert select(make_batch(2), scores_of(rows), RUNNING) == (0, "pressure")
    rows = [PRESSURE, FINISHER, GOAL_KICK]
    assert select(make_batch(3), scores_of(rows), RUNNING, config=release) == (2, "goal_kick")


def test_free_kick_chip_fallback_only_in_our_restarts_and_only_for_chips() -> None:
    release = SelectionConfig.release()
    rows = [{PA: 0.2, IC: 0.9}, {PA: 0.3, IC: 0.1}, {PA: 0.3, IC: 0.2}, {PA: 0.9, IC: 0.9}]
    batch = make_batch(4, chip=[True, True, True, False])
    for state in (GameState.FREE_KICK_US, GameState.KICKOFF_US):
        # lexicographic (PA, IC, R, G, PR) among chips: PA ties between 1 and 2, IC decides.
        assert select(batch, scores_of(rows), state, config=release) == (2, "free_kick_chip")
    for state in (RUNNING, GameState.FREE_KICK_THEM, GameState.STOP):
        assert select(batch, scores_of(rows), state, config=release) == (None, None)
    assert select(batch, scores_of(rows), GameState.FREE_KICK_US) == (None, None)  # paper preset


# ------------------------------------------------------------------------- validation / data


def test_missing_rating_or_bad_shape_is_a_clear_error() -> None:
    scores = scores_of([REDIRECT])
    del scores[PA]
    with pytest.raises(ValueError, match="passability"):
        select(make_batch(1), scores, RUNNING)
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        select(make_batch(2), scores_of([REDIRECT]), RUNNING)
    with pytest.raises(ValueError, match="game_state"):
        select(make_batch(1), scores_of([REDIRECT]), "running")  # type: ignore[arg-type]
    assert select(PassBatch.empty(), {}, RUNNING) == (None, None)


def test_phase_validation() -> None:
    with pytest.raises(ValueError, match="unknown rating 'speed'"):
        SelectionPhase("x", IC, {"speed": 0.5})
    with pytest.raises(ValueError, match="without a min_scores entry"):
        SelectionPhase("x", IC, {IC: 0.5}, relaxed_scores={PA: 0.1})
    with pytest.raises(ValueError, match="grouping=True needs a phase_score"):
        SelectionPhase("x", None, {IC: 0.5})
    with pytest.raises(ValueError, match="duplicate names"):
        SelectionConfig(phases=(PAPER_PHASES[0], PAPER_PHASES[0]))
    with pytest.raises(ValueError, match="grouping_factor"):
        SelectionConfig(grouping_factor=1.5)
    phase = SelectionPhase("x", "goal_kick", {"INTERCEPTION": 0.5})
    assert phase.phase_score is G and dict(phase.min_scores) == {IC: 0.5}
    assert phase.pick_order == (IC, G)
    with pytest.raises(TypeError):
        phase.min_scores[IC] = 0.0  # type: ignore[index]
    assert hash(phase) == hash(SelectionPhase("x", G, {IC: 0.5}))


@pytest.mark.parametrize("config", [SelectionConfig.paper(), SelectionConfig.release()])
def test_config_round_trip(config: SelectionConfig) -> None:
    data = config.to_dict()
    assert isinstance(data["phases"], str)
    assert SelectionConfig.from_dict(data) == config


def test_custom_table_round_trip_and_unknown_keys() -> None:
    custom = SelectionConfig(phases=(RELEASE_PHASES[-1], PAPER_PHASES[2]), grouping_factor=0.9)
    data = custom.to_dict()
    assert isinstance(data["phases"], list)
    assert SelectionConfig.from_dict(data) == custom
    with pytest.raises(ValueError, match="grouping"):
        SelectionConfig.from_dict({"grouping": 0.9})
    with pytest.raises(ValueError, match="'weight'"):
        SelectionConfig.from_dict({"phases": [{**PAPER_PHASES[0].to_dict(), "weight": 1}]})
    with pytest.raises(ValueError, match="unknown preset 'tigers'"):
        SelectionConfig.from_dict({"phases": "tigers"})


def test_phases_and_configs_pickle_and_hash() -> None:
    import copy
    import pickle

    for config in (SelectionConfig.paper(), SelectionConfig.release()):
        back = pickle.loads(pickle.dumps(config))
        assert back == config and hash(back) == hash(config)
        assert copy.deepcopy(config) == config
    a = SelectionPhase("x", G, {IC: 0.5, PA: 0.7})
    b = SelectionPhase("x", G, {PA: 0.7, IC: 0.5})  # order does not matter
    assert a == b and hash(a) == hash(b)
    assert a != SelectionPhase("x", G, {IC: 0.5, PA: 0.71})


def test_admissible_counts_explain_the_choice() -> None:
    from heuristics.selection import admissible_counts

    rows = [NOTHING, LAST_RESORT, PRESSURE, PRESSURE]
    counts = admissible_counts(make_batch(4), scores_of(rows), RUNNING)
    assert counts == {"redirect": 0, "goal_kick": 0, "pressure": 2, "last_resort": 3}
    release = SelectionConfig.release()
    assert "free_kick_chip" not in admissible_counts(
        make_batch(4), scores_of(rows), RUNNING, config=release
    )
    counts = admissible_counts(
        make_batch(4), scores_of(rows), GameState.FREE_KICK_US, None, release
    )
    assert counts["free_kick_chip"] == 0  # no chips in the batch
    assert admissible_counts(PassBatch.empty(), {}, RUNNING) == dict.fromkeys(
        phase_names(PAPER_PHASES), 0
    )


def _select_loop(
    batch: PassBatch,
    scores: dict[PassRating, np.ndarray],
    state: GameState,
    previous: Pass | None,
    config: SelectionConfig,
) -> tuple[int | None, str | None]:
    """The phase loop in Python (admissible + _pick), the reference of the compiled one."""
    from heuristics.selection import _pick, hysteresis_mask

    continues = hysteresis_mask(batch, previous, config)
    for phase in config.phases:
        if phase.runs_in(state):
            mask = phase.admissible(scores, continues, batch.is_chip)
            if mask.any():
                return _pick(phase, scores, mask, config.grouping_factor), phase.name
    return None, None


@pytest.mark.parametrize("preset", ["paper", "release"])
def test_compiled_selection_equals_the_python_loop(preset: str) -> None:
    from heuristics.geometry import Field
    from tests.heuristics.test_rating_support import random_passes

    rng = np.random.default_rng(31 if preset == "paper" else 32)
    config = SelectionConfig.release() if preset == "release" else SelectionConfig()
    levels = np.array([0.0, 0.05, 0.2, 0.35, 0.5, 0.8, 1.0, 1.2])
    outcomes = set()
    for trial in range(300):
        _, batch = random_passes(rng, int(rng.integers(1, 40)), 6, 6, Field.div_b())
        n = len(batch)
        scores = {}
        for r in PassRating:
            # coarse levels give exact ties; some continuous values; rare infinities and NaN
            s = np.where(
                rng.random(n) < 0.6, levels[rng.integers(0, levels.size, n)], rng.random(n)
            )
            s[rng.random(n) < 0.02] = np.inf
            s[rng.random(n) < 0.02] = -np.inf
            s[rng.random(n) < 0.02] = np.nan  # never passes a threshold
            scores[r] = s
        state = list(GameState)[trial % len(GameState)]
        previous = batch.get(int(rng.integers(0, n))) if trial % 3 else None
        got = select(batch, scores, state, previous, config)
        assert got == _select_loop(batch, scores, state, previous, config)
        outcomes.add(got[1])
    assert len(outcomes) >= 3  # several phases (and "none") occur
