"""bench/pass_failures.py: the pass records reproduce the env's counters and classes make sense."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

_PATH = Path(__file__).resolve().parents[2] / "bench" / "pass_failures.py"


@pytest.fixture(scope="module")
def pf() -> ModuleType:
    spec = importlib.util.spec_from_file_location("pass_failures", _PATH)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["pass_failures"] = module
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("agent", ["heuristic", "random"])
def test_records_match_the_env_counters(pf: ModuleType, agent: str) -> None:
    result = pf.play(agent, range(5000, 5004))
    records = result.records
    assert result.attempted > 0
    assert len(records) == result.attempted
    assert sum(r["completed"] for r in records) == result.completed
    for r in records:
        assert r["class"] in {
            "success",
            "wrong_receiver",
            "redirect",
            "completed_then_lost",
            "intercepted_keeper",
            "intercepted_defender",
            "intercepted_keeper_after_receiver_touch",
            "intercepted_defender_after_receiver_touch",
            "goal",
            "out",
            "timeout",
            "timeout_after_receiver_touch",
            "episode_end",
        }
        assert r["end_time"] >= r["kick_time"]
        assert 0.0 <= r["interception_at_kick"] <= 1.0
        if r["class"].startswith("intercepted"):
            assert r["interceptor_role"] in r["roles"]
            assert 0.0 < r["interceptor_dt"] <= r["end_time"] - r["kick_time"] + 1e-9
    if agent == "heuristic":  # it plays the selector's pass unless it must play
        assert sum(r["selected"] for r in records) >= 0.8 * len(records)


def test_bad_agent_name(pf: ModuleType) -> None:
    with pytest.raises(ValueError, match="heuristic"):
        pf.play("nobody", range(1))
