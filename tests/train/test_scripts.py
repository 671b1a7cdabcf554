"""Smoke runs of every script as a subprocess on the real simulator, with tiny budgets.

train → resume → evaluate (learned, heuristic, random on the same seeds) → report, plus the
ways a user can get it wrong (bad arguments, missing/corrupt checkpoint, wrong scenario).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TINY = [
    "--n-envs", "1", "--n-steps", "8", "--batch-size", "24", "--n-epochs", "1",
    "--eval-episodes", "1", "--no-progress", "--env-override", "max_episode_time=3.0",
]  # fmt: skip


def _run(*args: str, check: bool = True) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(ROOT)}
    proc = subprocess.run(
        [sys.executable, "-m", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=600,
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"{args} failed ({proc.returncode}):\n{proc.stdout}\n{proc.stderr}")
    return proc


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("run") / "run"
    _run(
        "train.ppo", "--scenario", "pass_3v2", "--timesteps", "24", "--out", str(out),
        "--seed", "1", "--init-from", "heuristic", "--bc-steps", "24", "--bc-epochs", "2",
        "--eval-every", "0", "--checkpoint-every", "24", *TINY,
    )  # fmt: skip
    return out


def test_train_writes_policy_checkpoint_and_logs(trained: Path) -> None:
    state = json.loads((trained / "checkpoints" / "last.json").read_text())
    assert state["timesteps"] >= 24
    assert state["config"]["scenario"] == "pass_3v2"
    assert {"torch", "stable_baselines3", "numpy"} <= set(state["versions"])
    assert (trained / "policy.pt").is_file() and (trained / "checkpoints" / "last.zip").is_file()
    assert list((trained / "tb").iterdir())


def test_resume_continues(trained: Path, tmp_path: Path) -> None:
    import shutil

    run = tmp_path / "run"
    shutil.copytree(trained, run)
    _run(
        "train.ppo", "--scenario", "pass_3v2", "--timesteps", "48", "--out", str(run),
        "--seed", "1", "--init-from", "heuristic", "--bc-steps", "24", "--bc-epochs", "2",
        "--eval-every", "0", "--checkpoint-every", "24", "--resume", *TINY,
    )  # fmt: skip
    state = json.loads((run / "checkpoints" / "last.json").read_text())
    assert state["timesteps"] >= 48
    assert [h["step"] for h in state["eval_history"]][-1] == state["timesteps"]


def test_evaluate_and_report(trained: Path, tmp_path: Path) -> None:
    out = tmp_path / "eval.json"
    proc = _run(
        "train.evaluate", "--agent", str(trained / "policy.pt"), "heuristic", "random",
        "--scenario", "pass_3v2", "--episodes", "2", "--seed", "5", "--out", str(out),
        "--env-override", "max_episode_time=3.0", "--quiet",
    )  # fmt: skip
    assert f"wrote {out}" in proc.stdout
    result = json.loads(out.read_text())
    for name in (
        "pass_success_rate", "pass_attempts_per_episode", "goals_per_episode",
        "interceptions_per_episode", "ball_out_rate", "possession_time", "return",
    ):  # fmt: skip
        assert set(result["metrics"][name]) >= {"mean", "ci_low", "ci_high"}
    assert len(result["episodes"]) == 2 and [e["seed"] for e in result["episodes"]] == [5, 6]
    assert set(result["agents"]) == {"learned", "heuristic", "random"}
    assert result["args"]["episodes"] == 2
    assert len(result["comparisons"]) == 3 * 10  # 3 pairs x 10 metrics
    rep = tmp_path / "report"
    proc = _run("train.report", "--results", str(out), "--runs", str(trained), "--out", str(rep))
    assert "report.md" in proc.stdout
    assert (rep / "metrics.png").is_file() and (rep / "learning_curves.png").is_file()


def test_bad_inputs_fail_with_clear_errors(trained: Path, tmp_path: Path) -> None:
    proc = _run("train.ppo", "--timesteps", "0", "--out", str(tmp_path / "x"), check=False)
    assert proc.returncode == 2 and "--timesteps must be >= 1" in proc.stderr
    assert not (tmp_path / "x").exists()
    proc = _run("train.ppo", "--scenario", "nope", "--out", str(tmp_path / "x"), check=False)
    assert proc.returncode == 2 and "unknown" in proc.stderr
    proc = _run("train.evaluate", "--agent", str(tmp_path / "missing.pt"), check=False)
    assert proc.returncode == 2 and "checkpoint file" in proc.stderr
    corrupt = tmp_path / "corrupt.pt"
    corrupt.write_bytes(b"garbage" * 100)
    proc = _run(
        "train.evaluate", "--agent", str(corrupt), "--episodes", "1", "--out",
        str(tmp_path / "e.json"), check=False,
    )  # fmt: skip
    assert proc.returncode == 2 and "corrupt" in proc.stderr
    # A pass_3v2 policy on a scenario with other team sizes: the space mismatch is named.
    proc = _run(
        "train.evaluate", "--agent", str(trained / "policy.pt"), "--scenario", "attack_4v3",
        "--episodes", "1", "--out", str(tmp_path / "e.json"), check=False,
    )  # fmt: skip
    assert proc.returncode == 2 and "trained on scenario 'pass_3v2'" in proc.stderr
    proc = _run(
        "train.evaluate", "--agent", str(trained / "policy.pt"), "--scenario", "attack_4v3",
        "--allow-scenario-mismatch", "--episodes", "1", "--out", str(tmp_path / "e.json"),
        check=False,
    )  # fmt: skip
    assert proc.returncode == 2 and "observation space mismatch" in proc.stderr
    assert not (tmp_path / "e.json").exists()


def test_help_lists_the_field_docs() -> None:
    proc = _run("train.ppo", "--help")
    assert "--init-from {none,heuristic}" in proc.stdout and "behaviour cloning" in proc.stdout
    proc = _run("train.evaluate", "--help")
    assert "--opponent-profile" in proc.stdout and "--no-dynamic-scoring" in proc.stdout
    assert "--persist-statistics" in proc.stdout


@pytest.mark.slow
def test_kill_then_resume(tmp_path: Path) -> None:
    import time

    out = tmp_path / "run"
    cmd = [
        sys.executable, "-m", "train.ppo", "--timesteps", "480", "--out", str(out),
        "--checkpoint-every", "24", "--eval-every", "0", *TINY,
    ]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    proc = subprocess.Popen(
        cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    state_file = out / "checkpoints" / "last.json"
    deadline = time.time() + 300
    try:
        while time.time() < deadline:
            if state_file.is_file() and json.loads(state_file.read_text())["timesteps"] >= 24:
                break
            time.sleep(0.5)
    finally:
        proc.kill()  # SIGKILL: no cleanup handlers run
        proc.wait()
    killed_at = json.loads(state_file.read_text())["timesteps"]
    assert 24 <= killed_at < 480
    _run("train.ppo", "--timesteps", "480", "--out", str(out), "--checkpoint-every", "24",
         "--eval-every", "0", "--resume", *TINY)  # fmt: skip
    assert json.loads(state_file.read_text())["timesteps"] >= 480
    from agents import LearnedAgent

    assert LearnedAgent.load(out / "policy.pt").metadata["timesteps"] >= 480


def test_demo_end_to_end(tmp_path: Path) -> None:
    out = tmp_path / "demo"
    proc = _run(
        "train.demo", "--timesteps", "24", "--bc-steps", "24", "--bc-epochs", "2",
        "--episodes", "2", "--n-envs", "1", "--n-steps", "8", "--train-eval-episodes", "1",
        "--out", str(out), "--no-progress",
    )  # fmt: skip
    last = proc.stdout.strip().splitlines()[-1]
    assert last == f"report: {out / 'report' / 'report.md'}"
    text = (out / "report" / "report.md").read_text()
    assert "| learned |" in text and "| heuristic |" in text and "| random |" in text
    assert (out / "report" / "metrics.png").is_file()
