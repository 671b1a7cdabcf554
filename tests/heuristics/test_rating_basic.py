"""Passability, pressure, dynamic interception, hysteresis, registry and configuration."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from heuristics.geometry import Field
from heuristics.passes import PassBatch
from heuristics.rating import (
    RATERS,
    DynamicInterceptionConfig,
    HysteresisConfig,
    InterceptionConfig,
    PassabilityConfig,
    PassRating,
    RatingConfig,
    RatingContext,
    apply_hysteresis,
    rate_all,
)
from heuristics.rating.dynamic import (
    apply_zone_bonus,
    scoring_factor_offset,
    zone_bonus_table,
)
from heuristics.rating.pressure import PressureConfig, pressure
from tests.heuristics.test_rating_support import random_passes, spec_pass, spec_world

# ------------------------------------------------------------------ passability (§9.1)


def _with(batch: PassBatch, **changes: np.ndarray) -> PassBatch:
    return dataclasses.replace(batch, **changes)


def test_passability() -> None:
    ctx = RatingContext.build(spec_world([]))
    b = spec_pass()
    rater = RATERS[PassRating.PASSABILITY]
    cases = [(4.0, 2.5, 1.0), (4.0, 1.0, 0.5), (4.0, 0.0, 0.0), (0.9, 2.5, 0.0), (1.0, 0.5, 0.25)]
    for kick, recv, expected in cases:
        got = rater.rate(
            _with(b, kick_speed=np.array([kick]), receiving_speed=np.array([recv])), ctx
        )
        assert got[0] == pytest.approx(expected)


# ------------------------------------------------------------------ pressure (§9.2)

PRESSURE_REF = [
    ((0.0, 0.0), (0.0, 0.0), 0.151235),
    ((0.0, 0.0), (4.5, 1.5), 1.0),
    ((0.0, 0.0), (3.0, 0.0), 0.689300),
    ((3.0, 0.0), (4.5, -1.5), 1.0),
    ((-2.0, 0.0), (1.0, 3.0), 0.397140),
    ((0.0, 0.0), (-3.0, 0.0), 0.0),
    ((4.0, 0.0), (5.5, 4.0), 0.763889),
]


@pytest.mark.parametrize(("src", "tgt", "expected"), PRESSURE_REF)
def test_pressure_reference_values(src: tuple, tgt: tuple, expected: float) -> None:
    got = pressure(np.array(src), np.array(tgt), 12.0, 9.0, PressureConfig())
    assert float(got) == pytest.approx(expected, abs=1e-6)


def test_pressure_rises_towards_their_goal() -> None:
    xs = np.linspace(-5.5, 5.5, 60)
    tgt = np.stack([xs, np.full_like(xs, 1.5)], axis=1)
    p = pressure(np.zeros((60, 2)), tgt, 12.0, 9.0, PressureConfig())
    assert np.all(np.diff(p) >= -1e-12)
    assert p[0] == 0.0 and p[-1] == 1.0


def test_pressure_rater_uses_the_field() -> None:
    b = PassBatch.from_passes(spec_pass().to_passes())
    ctx = RatingContext.build(spec_world([]))
    assert RATERS[PassRating.PRESSURE].rate(b, ctx)[0] == pytest.approx(0.689300, abs=1e-6)


# ------------------------------------------------------------------ dynamic (§9.4)


@pytest.mark.parametrize(
    ("ratio", "offset"), [(0.2, -0.30), (0.5, -0.12), (0.7, 0.0), (0.8, 0.06), (1.0, 0.18)]
)
def test_dynamic_offset_examples(ratio: float, offset: float) -> None:
    got = scoring_factor_offset(100, round(100 * ratio), DynamicInterceptionConfig())
    assert got == pytest.approx(offset, abs=1e-12)


def test_dynamic_offset_needs_more_than_min_passes() -> None:
    cfg = DynamicInterceptionConfig()
    assert scoring_factor_offset(10, 0, cfg) == 0.0
    assert scoring_factor_offset(11, 0, cfg) == pytest.approx(-0.3)
    assert scoring_factor_offset(11, 0, DynamicInterceptionConfig(enabled=False)) == 0.0
    with pytest.raises(ValueError, match="n_successful"):
        scoring_factor_offset(5, 6, cfg)


def test_zone_bonus_table_and_application() -> None:
    cfg = DynamicInterceptionConfig()
    succ = np.zeros((10, 10))
    fail = np.zeros((10, 10))
    succ[8, 7], fail[8, 7] = 3, 1
    succ[9, 8] = 20
    fail[8, 9] = 7
    table = zone_bonus_table(succ, fail, cfg)
    assert table[8, 7] == pytest.approx(0.06)
    assert table[9, 8] == pytest.approx(0.15)
    assert table[8, 9] == pytest.approx(-0.15)
    raw = np.array([0.5, 0.95, 0.1, 0.5])
    zo = np.array([8, 9, 8, -1])
    zt = np.array([7, 8, 9, 7])
    np.testing.assert_allclose(apply_zone_bonus(raw, zo, zt, table), [0.56, 1.0, 0.0, 0.5])
    with pytest.raises(ValueError, match="shape"):
        zone_bonus_table(np.zeros((9, 10)), fail, cfg)


@dataclasses.dataclass
class _Stats:
    n_passes: int
    n_successful: int
    zone_successful: np.ndarray
    zone_failed: np.ndarray


def test_dynamic_interception_end_to_end() -> None:
    world = spec_world([(1.5, 1.5)])
    b = spec_pass()
    zs, zf = np.zeros((10, 10)), np.zeros((10, 10))
    plain = RatingContext.build(world)
    bad = RatingContext.build(world, stats=_Stats(100, 20, zs, zf))
    assert plain.scoring_factor_offset == 0.0 and plain.zone_bonus is None
    assert bad.scoring_factor_offset == pytest.approx(-0.3)
    rater = RATERS[PassRating.INTERCEPTION]
    # spec §9.3 table: offset -0.3 → 0.976456 (release), 1.0 without
    assert rater.rate(b, plain)[0] == 1.0
    assert rater.rate(b, bad)[0] == pytest.approx(0.976456, abs=0.01)
    # zone bonus: (0,0) is MIDFIELD (8), (3,0) PEN_AREA_ATTACKER_CENTER (4)
    zf[8, 4] = 5
    punished = RatingContext.build(world, stats=_Stats(100, 70, zs, zf))
    assert rater.rate(b, punished)[0] == pytest.approx(1.0 - 0.15)
    off = RatingConfig(dynamic=DynamicInterceptionConfig(enabled=False))
    assert rater.rate(b, RatingContext.build(world, off, stats=_Stats(100, 20, zs, zf)))[0] == 1.0
    with pytest.raises(ValueError, match="stats"):
        RatingContext.build(world, stats=object())  # type: ignore[arg-type]


# ------------------------------------------------------------------ hysteresis (§9.8)


def test_hysteresis_factors() -> None:
    b = PassBatch.concat([spec_pass(receiver=2), spec_pass(receiver=1)])
    b = dataclasses.replace(b, target=np.array([[3.0, 0.0], [3.003, 0.0]]))
    prev = spec_pass(receiver=2).get(0)
    scores = {r: np.array([0.8, 0.9]) for r in PassRating}
    out = apply_hysteresis(scores, b, prev, HysteresisConfig())
    for r in PassRating:
        np.testing.assert_allclose(out[r], [0.8 * 1.25, 0.9 * 1.15])
    assert out[PassRating.PASSABILITY][1] > 1.0  # not clipped again (spec)
    assert scores[PassRating.PASSABILITY][0] == 0.8  # input untouched
    same = apply_hysteresis(scores, b, None, RatingConfig())
    np.testing.assert_array_equal(same[PassRating.INTERCEPTION], [0.8, 0.9])
    with pytest.raises(ValueError, match="shape"):
        apply_hysteresis({PassRating.PRESSURE: np.zeros(3)}, b, prev)
    with pytest.raises(ValueError, match="previous_selected"):
        apply_hysteresis(scores, b, "pass")  # type: ignore[arg-type]


# ------------------------------------------------------------------ registry, config, inputs


def test_registry_covers_every_rating() -> None:
    assert set(RATERS) == set(PassRating)
    ctx = RatingContext.build(spec_world([(1.5, 0.6)]))
    scores = rate_all(spec_pass(), ctx)
    assert list(scores) == list(PassRating)
    assert all(v.shape == (1,) and v.dtype == np.float64 for v in scores.values())


def test_empty_batch() -> None:
    ctx = RatingContext.build(spec_world([(1.5, 0.6)]))
    scores = rate_all(PassBatch.empty(), ctx)
    assert all(v.shape == (0,) for v in scores.values())


def test_bad_input() -> None:
    world = spec_world([])
    with pytest.raises(ValueError, match="world"):
        RatingContext.build("world")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="config"):
        RatingContext.build(world, InterceptionConfig())  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="ball"):
        RatingContext.build(world, ball=1.0)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="batch"):
        rate_all([1, 2], RatingContext.build(world))  # type: ignore[arg-type]
    with pytest.raises(ValueError, match=r"RatingConfig\.interception"):
        RatingConfig(interception=PassabilityConfig())  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        RatingConfig(unknown=1)  # type: ignore[call-arg]
    with pytest.raises(ValueError, match="slow_vel"):
        InterceptionConfig(slow_vel=0.0)
    with pytest.raises(ValueError, match="rate_combination"):
        InterceptionConfig(rate_combination="smallest")  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="best and worst"):
        PassabilityConfig(best_receiving_speed=0.0)
    with pytest.raises(ValueError, match="target_ratio"):
        DynamicInterceptionConfig(target_ratio=1.5)


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**31 - 1),
    n_ours=st.integers(3, 8),
    n_theirs=st.integers(0, 8),
    div_a=st.booleans(),
)
def test_every_score_is_in_unit_interval_and_deterministic(
    seed: int, n_ours: int, n_theirs: int, div_a: bool
) -> None:
    rng = np.random.default_rng(seed)
    field = Field.div_a() if div_a else Field.div_b()
    world, batch = random_passes(rng, 16, n_ours, n_theirs, field)
    ctx = RatingContext.build(world)
    scores = rate_all(batch, ctx)
    again = rate_all(batch, RatingContext.build(world))
    for rating, values in scores.items():
        assert values.shape == (len(batch),)
        assert np.all(np.isfinite(values)), rating
        assert np.all((values >= 0.0) & (values <= 1.0)), rating
        np.testing.assert_array_equal(values, again[rating])


def test_bad_batches_are_rejected_by_name() -> None:
    ctx = RatingContext.build(spec_world([]))
    b = spec_pass()
    with pytest.raises(ValueError, match=r"batch\.duration"):
        rate_all(_with(b, duration=np.array([np.nan])), ctx)
    with pytest.raises(ValueError, match=r"batch\.source"):
        rate_all(_with(b, source=np.array([[np.inf, 0.0]])), ctx)
    with pytest.raises(ValueError, match=r"batch\.preparation_time"):
        rate_all(_with(b, preparation_time=np.array([-0.1])), ctx)
    with pytest.raises(ValueError, match=r"batch\.receiver"):
        rate_all(_with(b, receiver=np.array([7])), ctx)
