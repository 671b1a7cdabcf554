"""The pass pipeline end to end: determinism, memory via ``previous``, degenerate worlds, config."""

from __future__ import annotations

import json

import numpy as np
import pytest

from heuristics.filters import FILTER_NAMES
from heuristics.generation import generate_passes
from heuristics.geometry import Field
from heuristics.passes import PassBatch
from heuristics.pipeline import (
    NO_KICK_ORIGIN,
    NO_RECEIVERS,
    RATING_ORDER,
    STAGES,
    PassPipeline,
    PipelineConfig,
    PipelineOutput,
    RatedPass,
    RetryConfig,
    default_rng,
)
from heuristics.rating import PassRating, RateCombination
from heuristics.scenes import random_world
from heuristics.selection import RELEASE_PHASES, SelectionConfig, select
from heuristics.world import GameState, WorldState

KNOWN_NAMES = set(FILTER_NAMES) | {NO_KICK_ORIGIN, NO_RECEIVERS}


def world_of(seed: int, n_ours: int = 6, n_theirs: int = 6, field: Field | None = None):
    return random_world(np.random.default_rng(seed), field or Field.div_b(), n_ours, n_theirs)


@pytest.fixture(scope="module")
def pipeline() -> PassPipeline:
    return PassPipeline()


@pytest.fixture(scope="module")
def outputs(pipeline: PassPipeline) -> list[PipelineOutput]:
    return [pipeline.run(world_of(s), rng=np.random.default_rng(s)) for s in range(12)]


def same_output(a: PipelineOutput, b: PipelineOutput) -> None:
    for key in PassBatch.__dataclass_fields__:
        np.testing.assert_array_equal(getattr(a.batch, key), getattr(b.batch, key))
    np.testing.assert_array_equal(a.score_array, b.score_array)
    assert (a.selected, a.selected_phase) == (b.selected, b.selected_phase)
    assert a.rejections == b.rejections
    assert a.receiver_targets.keys() == b.receiver_targets.keys()
    for robot in a.receiver_targets:
        np.testing.assert_array_equal(a.receiver_targets[robot], b.receiver_targets[robot])


def test_output_is_consistent(outputs: list[PipelineOutput]) -> None:
    assert any(len(o.batch) for o in outputs), "no world produced a rated pass"
    assert any(o.selected is not None for o in outputs), "no world produced a selection"
    for out in outputs:
        n = len(out.batch)
        assert out.score_array.shape == (n, len(RATING_ORDER))
        assert tuple(PassRating) == RATING_ORDER
        assert len(out.passes) == n
        assert all(isinstance(p, RatedPass) for p in out.passes)
        for i in range(0, n, max(1, n // 5)):
            rp = out.passes[i]
            assert rp.pass_ == out.batch.get(i)
            assert [rp.scores[r] for r in RATING_ORDER] == list(out.score_array[i])
        if out.selected is None:
            assert out.selected_phase is None and out.selected_pass is None
        else:
            assert out.selected_pass == out.passes[out.selected].pass_
            assert out.selected_phase in {p.name for p in SelectionConfig().phases}
        # The selection is exactly what the selector says about these scores.
        assert select(out.batch, out.scores, out.world.game_state, None) == (
            out.selected,
            out.selected_phase,
        )
        assert set(out.rejections) <= KNOWN_NAMES
        assert all(isinstance(c, int) and c > 0 for c in out.rejections.values())
        for robot, targets in out.receiver_targets.items():
            names = out.receiver_target_filters[robot]
            assert targets.shape == (len(names), 2)
            assert set(names) - {None} <= set(FILTER_NAMES)
        assert set(out.timings) == set(STAGES)
        assert all(t >= 0 for t in out.timings.values())
        if n:
            np.testing.assert_allclose(
                out.batch.source, np.broadcast_to(out.kick_origin.pos, (n, 2))
            )
            assert set(out.batch.receiver) <= set(out.receiver_targets)


def test_rejection_counts_match_candidate_labels(outputs: list[PipelineOutput]) -> None:
    for out in outputs:
        labels: dict[str, int] = {}
        for names in out.receiver_target_filters.values():
            for name in names:
                if name is not None:
                    labels[name] = labels.get(name, 0) + 1
        for name, count in labels.items():
            assert out.rejections[name] == count


def test_same_world_and_seed_give_identical_output(pipeline: PassPipeline) -> None:
    world = world_of(5)
    same_output(
        pipeline.run(world, rng=np.random.default_rng(7)),
        pipeline.run(world, rng=np.random.default_rng(7)),
    )
    # rng=None: a generator seeded from world.time, so also deterministic.
    same_output(pipeline.run(world), pipeline.run(world))
    a = default_rng(world).random(3)
    np.testing.assert_array_equal(a, default_rng(world).random(3))
    later = world.replace(time=world.time + 0.016)
    assert not np.array_equal(a, default_rng(later).random(3))


def test_matches_generate_passes_for_a_ball_at_rest() -> None:
    """Without retries the pipeline's explicit wiring of the generation stages equals
    ``generate_passes``."""
    pipeline = PassPipeline(PipelineConfig(retry=RetryConfig(min_viable_passes=0)))
    world = world_of(2)
    out = pipeline.run(world, rng=np.random.default_rng(3))
    cfg = pipeline.config
    gen = generate_passes(
        world,
        out.kick_origin,
        np.random.default_rng(3),
        config=cfg.generation,
        creation=cfg.creation,
        filters=cfg.filters,
        ball=cfg.ball,
    )
    np.testing.assert_array_equal(gen.batch.target, out.batch.target)
    np.testing.assert_array_equal(gen.batch.kick_vel, out.batch.kick_vel)
    for name, count in gen.rejections.items():
        assert out.rejections.get(name) == count


def test_previous_output_is_reused(pipeline: PassPipeline) -> None:
    """The previous selected target is a candidate again, its scores get the rating hysteresis
    (x1.25: same receiver +0.1, same target +0.15) and the choice is mostly kept."""
    checked = kept = 0
    for seed in range(12):
        world = world_of(seed)
        first = pipeline.run(world, rng=np.random.default_rng(seed))
        if first.selected_pass is None:
            continue
        old = first.selected_pass
        later = world.replace(time=world.time + 1 / 60)
        second = pipeline.run(later, first, rng=np.random.default_rng(seed + 100))
        target = np.asarray(old.target)
        assert np.any(np.all(second.receiver_targets[old.receiver] == target, axis=1))
        same = np.flatnonzero(
            np.all(second.batch.target == target, axis=1) & (second.batch.is_chip == old.is_chip)
        )
        assert len(same) >= 1, "previous selected pass not rated again"
        np.testing.assert_allclose(
            second.score_array[same[0]], 1.25 * first.score_array[first.selected], rtol=1e-9
        )
        checked += 1
        kept += second.selected_pass is not None and np.allclose(
            second.selected_pass.target, target
        )
    assert checked >= 3
    assert kept >= 0.6 * checked


def test_too_few_viable_passes_trigger_new_random_targets() -> None:
    once = PassPipeline(PipelineConfig(retry=RetryConfig(min_viable_passes=0)))
    retry = PassPipeline(PipelineConfig(retry=RetryConfig(min_viable_passes=1000, max_retries=2)))
    world = world_of(3)
    a = once.run(world, rng=np.random.default_rng(0))
    b = retry.run(world, rng=np.random.default_rng(0))
    n_a = sum(len(t) for t in a.receiver_targets.values())
    n_b = sum(len(t) for t in b.receiver_targets.values())
    # the first draw is the same; each of the two retries adds up to 5 random targets per
    # receiver (no centre, no previous targets)
    assert n_a < n_b <= n_a + 2 * 5 * len(a.receiver_targets)
    np.testing.assert_array_equal(b.batch.target[: len(a.batch)], a.batch.target)
    assert len(b.batch) >= len(a.batch)
    # enough viable passes in the first draw: no retry at all
    enough = PassPipeline(PipelineConfig(retry=RetryConfig(min_viable_passes=1, max_retries=2)))
    c = enough.run(world, rng=np.random.default_rng(0))
    if len(a.batch) >= 1:
        same_output(a, c)
    with pytest.raises(ValueError, match="max_retries"):
        RetryConfig(max_retries=-1)


def test_no_receivers(pipeline: PassPipeline) -> None:
    world = world_of(1, n_ours=2)  # keeper + ball handler
    out = pipeline.run(world)
    assert out.rejections == {NO_RECEIVERS: 1}
    assert out.selected is None and out.selected_phase is None and len(out.batch) == 0
    assert out.score_array.shape == (0, 6)
    assert out.passes == []
    assert out.kick_origin is not None


@pytest.mark.parametrize("where", ["their", "our"])
def test_ball_in_a_penalty_area_gives_no_kick_origin(pipeline: PassPipeline, where: str) -> None:
    world = world_of(4)
    field = world.field
    x = field.half_length - 0.3 if where == "their" else -field.half_length + 0.3
    ball = np.array([x, 0.2])
    our = world.our_pos.copy()
    our[1] = ball - np.array([0.1, 0.0])
    moved = world.replace(ball_pos=ball, our_pos=our)
    out = pipeline.run(moved)
    assert out.rejections == {NO_KICK_ORIGIN: 1}
    assert out.selected is None and out.kick_origin is None and len(out.batch) == 0


def test_no_own_robots(pipeline: PassPipeline) -> None:
    out = pipeline.run(world_of(6, n_ours=0, n_theirs=3))
    assert out.rejections == {NO_KICK_ORIGIN: 1}
    assert out.selected is None


def test_no_opponents_is_not_a_rejection(pipeline: PassPipeline) -> None:
    found = False
    for seed in range(8):
        # keeper, ball handler and one receiver: nobody else can be in the way
        out = pipeline.run(world_of(seed, n_ours=3, n_theirs=0))
        assert "NoOpponents" not in out.rejections
        assert set(out.rejections) <= set(FILTER_NAMES)
        if len(out.batch):
            found = True
            # no robot is considered at all: INTERCEPTION is 1, without the chip penalty
            np.testing.assert_allclose(out.score(PassRating.INTERCEPTION), 1.0)
    assert found


def test_bad_arguments(pipeline: PassPipeline) -> None:
    world = world_of(0)
    with pytest.raises(ValueError, match="world"):
        pipeline.run("world")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="rng"):
        pipeline.run(world, rng=0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="previous"):
        pipeline.run(world, previous=world)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="config"):
        PassPipeline({"selection": {}})  # type: ignore[arg-type]


def test_release_preset_runs_and_may_use_the_free_kick_chip_phase() -> None:
    pipe = PassPipeline(PipelineConfig.release())
    assert pipe.config.selection.phases == RELEASE_PHASES
    names = {p.name for p in RELEASE_PHASES}
    for seed in range(4):
        world = world_of(seed).replace(game_state=GameState.FREE_KICK_US)
        out = pipe.run(world)
        assert out.selected_phase is None or out.selected_phase in names


# ------------------------------------------------------------------------------ configuration


def test_config_round_trip_through_json() -> None:
    for config in (PipelineConfig(), PipelineConfig.release()):
        data = json.loads(json.dumps(config.to_dict()))
        assert PipelineConfig.from_dict(data) == config
    assert set(PipelineConfig().to_dict()) == {
        "ball",
        "creation",
        "generation",
        "filters",
        "rating",
        "selection",
        "retry",
    }


def test_config_partial_overrides_keep_defaults() -> None:
    config = PipelineConfig.from_dict(
        {
            "ball": {"acc_roll": -0.4},
            "rating": {"interception": {"rate_combination": "reciprocal_sum"}},
            "selection": {"phases": "release", "grouping_factor": 0.9},
        }
    )
    assert config.ball.acc_roll == -0.4
    assert config.ball.acc_slide == PipelineConfig().ball.acc_slide
    assert config.rating.interception.rate_combination is RateCombination.RECIPROCAL_SUM
    assert config.selection.phases == RELEASE_PHASES
    assert config.selection.grouping_factor == 0.9
    assert config.filters == PipelineConfig().filters


@pytest.mark.parametrize(
    ("data", "path"),
    [
        ({"speed": 1}, "PipelineConfig.speed"),
        ({"ball": {"drag": 0.1}}, "PipelineConfig.ball.drag"),
        ({"rating": {"interception": {"foo": 1}}}, "PipelineConfig.rating.interception.foo"),
        ({"selection": {"grouping": 0.9}}, "grouping"),
    ],
)
def test_config_unknown_keys_are_named(data: dict, path: str) -> None:
    with pytest.raises(ValueError, match=path.replace(".", r"\.")):
        PipelineConfig.from_dict(data)


def test_config_bad_values() -> None:
    with pytest.raises(ValueError, match="rate_combination"):
        PipelineConfig.from_dict({"rating": {"interception": {"rate_combination": "mean"}}})
    with pytest.raises(ValueError, match=r"PipelineConfig\.ball must be a BallParams"):
        PipelineConfig(ball=SelectionConfig())  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"PipelineConfig\.ball must be a BallParams, got int"):
        PipelineConfig.from_dict({"ball": 3})
    with pytest.raises(ValueError, match="must be a mapping"):
        PipelineConfig.from_dict([("ball", {})])  # type: ignore[arg-type]


def test_worlds_are_valid_and_reproducible() -> None:
    for n_ours, n_theirs in [(0, 0), (1, 0), (2, 1), (6, 6), (11, 11)]:
        a = world_of(3, n_ours, n_theirs, Field.div_a())
        b = world_of(3, n_ours, n_theirs, Field.div_a())
        assert isinstance(a, WorldState)
        np.testing.assert_array_equal(a.our_pos, b.our_pos)
        np.testing.assert_array_equal(a.their_pos, b.their_pos)
        pos = np.concatenate([a.our_pos, a.their_pos])
        if len(pos) > 1:
            d = np.linalg.norm(pos[:, None] - pos[None], axis=-1)
            assert d[np.triu_indices(len(pos), 1)].min() >= 0.18
        if n_ours >= 1:
            assert a.shooter == (1 if n_ours >= 2 else 0)
            assert np.linalg.norm(a.our_pos[a.shooter] - a.ball_pos) < 0.1


def test_rolling_ball_uses_the_interception_point(pipeline: PassPipeline) -> None:
    rated = 0
    for seed in range(6):
        world = random_world(np.random.default_rng(seed), Field.div_b(), 6, 6, max_ball_speed=3.0)
        out = pipeline.run(world)
        if world.ball_speed <= 0.2:
            continue
        assert out.kick_origin is not None and not out.kick_origin.at_rest
        assert out.kick_origin.impact_time > 0
        np.testing.assert_allclose(out.batch.impact_time, out.kick_origin.impact_time)
        rated += len(out.batch)
    assert rated > 0


def test_scores_do_not_depend_on_the_other_passes(outputs: list[PipelineOutput]) -> None:
    """Why the orientation filter may run before rating: every pass is rated on its own."""
    from heuristics.rating import RatingContext, rate_all

    out = max(outputs, key=lambda o: len(o.batch))
    ctx = RatingContext.build(out.world, PipelineConfig().rating)
    full = rate_all(out.batch, ctx)
    half = np.arange(len(out.batch))[::2]
    part = rate_all(out.batch.take(half), RatingContext.build(out.world, PipelineConfig().rating))
    for rating in PassRating:
        np.testing.assert_allclose(part[rating], full[rating][half], rtol=1e-12, atol=1e-12)


def test_pipeline_config_and_output_pickle(outputs: list[PipelineOutput]) -> None:
    """Vectorised envs copy and pickle environments that hold these objects."""
    import copy
    import pickle

    for config in (PipelineConfig(), PipelineConfig.release()):
        assert pickle.loads(pickle.dumps(config)) == config
        assert copy.deepcopy(config) == config
    pipe = pickle.loads(pickle.dumps(PassPipeline(PipelineConfig.release())))
    assert pipe.config == PipelineConfig.release()
    out = max(outputs, key=lambda o: len(o.batch))
    assert out.passes  # cached objects travel along
    back = pickle.loads(pickle.dumps(out))
    same_output(out, back)
    assert back.passes == out.passes


@pytest.mark.parametrize("preset", ["paper", "release"])
def test_soak_random_worlds_game_states_and_frame_chains(preset: str) -> None:
    """Many random worlds (both fields, all game states, rolling balls, 1-11 robots a side),
    each run for three frames with ``previous``: no exception, invariants hold."""
    pipe = PassPipeline(PipelineConfig.paper() if preset == "paper" else PipelineConfig.release())
    rng = np.random.default_rng(11)
    states = list(GameState)
    names = {p.name for p in pipe.config.selection.phases}
    for k in range(30):
        field = Field.div_a() if k % 2 else Field.div_b()
        n_ours, n_theirs = int(rng.integers(1, 12)), int(rng.integers(0, 12))
        world = random_world(
            rng,
            field,
            n_ours,
            n_theirs,
            max_ball_speed=float(rng.choice([0.0, 2.5])),
            game_state=states[k % len(states)],
        )
        previous = None
        for frame in range(3):
            out = pipe.run(world.replace(time=world.time + frame / 60), previous, rng=rng)
            n = len(out.batch)
            assert out.score_array.shape == (n, 6)
            assert np.all(np.isfinite(out.score_array))
            assert np.all(out.score_array >= 0)
            assert np.all(out.score_array <= 1.25 + 1e-9)  # hysteresis may lift scores
            assert set(out.rejections) <= KNOWN_NAMES
            if out.selected is not None:
                assert 0 <= out.selected < n and out.selected_phase in names
                assert out.selected_pass.receiver != out.kick_origin.shooter
            previous = out


@pytest.mark.parametrize("seed", range(6))
def test_is_reachable_times_equal_the_creators_own_receiver_times(seed: int) -> None:
    """The pipeline hands IsReachable's receiver times to the pass creator instead of planning
    the same trajectories again; both ways give the same times and passes."""
    from heuristics.filters import PASSED, FilterContext, run_point_checks
    from heuristics.generation import (
        candidate_targets,
        considered_receivers,
        generation_circles,
        kick_origins,
    )
    from heuristics.passes import create_passes_to_targets, receiver_arrival_times

    cfg = PipelineConfig()
    world = random_world(np.random.default_rng(seed), Field.div_a(), 11, 11, max_ball_speed=2.0)
    origins = kick_origins(world, cfg.generation, ball=cfg.ball)
    assert origins
    origin = origins[0]
    receivers = considered_receivers(world, origin.shooter)
    circles = generation_circles(world, origin, receivers, cfg.generation, cfg.creation)
    cand = candidate_targets(circles, np.random.default_rng(seed), cfg.generation)
    ctx = FilterContext.build(world, origin, cfg.filters, ball=cfg.ball)
    checked = run_point_checks(ctx, cand.targets, cand.receivers)
    ok = checked.codes == PASSED
    assert ok.any()
    tgt, recv = cand.targets[ok], cand.receivers[ok]
    fresh = receiver_arrival_times(world, origin.pos_array, tgt, recv)
    np.testing.assert_array_equal(checked.receiver_times[ok], fresh)
    a, ra = create_passes_to_targets(world, origin, tgt, recv, cfg.creation, ball=cfg.ball)
    b, rb = create_passes_to_targets(
        world, origin, tgt, recv, cfg.creation, ball=cfg.ball,
        receiver_times=checked.receiver_times[ok],
    )  # fmt: skip
    np.testing.assert_array_equal(ra, rb)
    for key in PassBatch.__dataclass_fields__:
        np.testing.assert_array_equal(getattr(a, key), getattr(b, key))


def test_stage_timings_use_the_pipeline_clock() -> None:
    ticks = iter(range(10_000))
    calls = []

    def fake_clock() -> float:
        calls.append(1)
        return float(next(ticks))  # one second per reading

    w = world_of(3)
    timed = PassPipeline(clock=fake_clock).run(w, rng=np.random.default_rng(0))
    assert calls and all(v >= 1.0 and v == int(v) for v in timed.timings.values())
    plain = PassPipeline().run(w, rng=np.random.default_rng(0))
    assert np.array_equal(plain.score_array, timed.score_array)  # the clock changes nothing else
    assert all(v < 1.0 for v in plain.timings.values())
    with pytest.raises(ValueError, match="clock"):
        PassPipeline(clock=0.5)  # type: ignore[arg-type]
