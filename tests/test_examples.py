"""The examples/ scripts run end to end on a small budget (slow tier), so they cannot rot.

TorchRL and Tianshou are in the ``ecosystem`` extra, not in ``all``: their examples skip without
them (``.ci/run`` runs them in the venv that has the extra)."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

EXAMPLES = {
    "sb3": ("sb3_maskable_ppo.py", ["--timesteps", "128", "--n-envs", "2"], "sb3_contrib"),
    "cleanrl": (
        "cleanrl_ppo.py",
        ["--total-timesteps", "128", "--num-envs", "2", "--num-steps", "64"],
        "torch",
    ),
    "torchrl": (
        "torchrl_ppo.py",
        ["--rollout-steps", "16", "--frames", "128", "--frames-per-batch", "64"],
        "torchrl",
    ),
    "tianshou": ("tianshou_dqn.py", ["--steps", "128"], "tianshou"),
}
EXPECT = {
    "sb3": "greedy episode:",
    "cleanrl": "done: 128 decisions",
    "torchrl": "PPO batch 2: 128/128 decisions",
    "tianshou": "trained: 128 decisions",
}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_example_runs(name: str, tmp_path: Path) -> None:
    script, args, needs = EXAMPLES[name]
    if importlib.util.find_spec(needs) is None:
        pytest.skip(f"{needs} is not installed (the {name} example needs the ecosystem extra)")
    if name == "sb3":
        args = [*args, "--out", str(tmp_path / "sb3")]
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(ROOT)}
    proc = subprocess.run(
        [sys.executable, str(ROOT / "examples" / script), *args],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=1500,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert EXPECT[name] in proc.stdout, proc.stdout[-2000:]
    if name == "sb3":
        assert (tmp_path / "sb3" / "model.zip").is_file()


TESTED_ELSEWHERE = {"rllib_ppo.py": ROOT / "tests" / "train" / "test_rllib_ray.py"}
"""Examples run by another test file (it needs that file's Ray set-up)."""


def test_every_example_is_tested() -> None:
    scripts = {p.name for p in (ROOT / "examples").glob("*.py")}
    assert scripts == {s for s, _, _ in EXAMPLES.values()} | set(TESTED_ELSEWHERE)
    for script, test_file in TESTED_ELSEWHERE.items():
        assert f"examples/{script}" in test_file.read_text(), (script, test_file)
