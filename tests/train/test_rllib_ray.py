"""train.rllib on a real Ray (slow tier): training, the export round trip through train.evaluate,
resume, a corrupt checkpoint, env-runner fault tolerance and a two-node cluster on this machine.

Each test starts its own Ray (local, or a ``ray.cluster_utils.Cluster``) and shuts it down.
Batches are tiny (64 env steps) so an iteration takes seconds; nothing here measures learning.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from train import rllib

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(
        not rllib.ray_available(), reason="ray[rllib] is not installed (pip install -e '.[rllib]')"
    ),
    # Ray and RLlib emit deprecation and resource warnings of their own.
    pytest.mark.filterwarnings("ignore::DeprecationWarning"),
    pytest.mark.filterwarnings("ignore::ResourceWarning"),
    pytest.mark.filterwarnings("ignore::UserWarning"),
    pytest.mark.filterwarnings("ignore::FutureWarning"),
    pytest.mark.filterwarnings("ignore::pytest.PytestUnraisableExceptionWarning"),
]

ROOT = Path(__file__).resolve().parents[2]
SMALL: dict[str, Any] = {
    "scenario": "pass_3v2",
    "train_batch": 64,
    "minibatch_size": 32,
    "num_epochs": 1,
    "num_cpus": 2,
    "env_override": ("max_episode_time=4.0",),
}


def _args(out: Path, **kw: Any) -> rllib.Args:
    return rllib.Args(out=out, **{**SMALL, **kw})


def _runner_pids(algo: Any) -> list[int]:
    return list(
        algo.env_runner_group.foreach_env_runner(lambda w: os.getpid(), local_env_runner=False)
    )


def test_train_export_evaluate_resume_and_a_corrupt_checkpoint(tmp_path: Path) -> None:
    import torch

    from agents import LearnedAgent

    out = tmp_path / "run"
    first = _args(
        out,
        iterations=1,
        num_env_runners=1,
        init_from="heuristic",
        heuristic_hint=True,
        bc_steps=300,
        bc_epochs=200,
        bc_lr=3e-3,
    )
    first.validate()
    result = rllib.train(first)
    assert result["iteration"] == 1 and result["agent_steps"] >= 3 * 64
    config = json.loads((out / "config.json").read_text())
    # With the hint as input, cloning the heuristic is easy: it must (nearly) match it.
    assert config["behaviour_cloning"]["accuracy"] > 0.9
    marker = rllib.read_marker(out / "checkpoints" / "last")
    assert marker["iteration"] == 1
    agent = LearnedAgent.load(out / "policy.pt")
    assert agent.uses_hint and agent.metadata["algorithm"] == "RLlib PPO"
    assert agent.metadata["timesteps"] == result["agent_steps"]

    # The exported file is what train.evaluate reads, paired with the heuristic on the same seeds.
    ev = subprocess.run(
        [
            sys.executable,
            "-m",
            "train.evaluate",
            "--agent",
            str(out / "policy.pt"),
            "heuristic",
            "--scenario",
            "pass_3v2",
            "--episodes",
            "2",
            "--seed",
            "5000",
            "--out",
            str(tmp_path / "eval.json"),
            "--env-override",
            "max_episode_time=4.0",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert ev.returncode == 0, ev.stderr[-2000:]
    evaluation = json.loads((tmp_path / "eval.json").read_text())
    assert len(evaluation["agents"]) == 2, evaluation.keys()

    # Resume: continues at iteration 2 from the checkpoint's weights.
    before = torch.load(out / "policy.pt", weights_only=True)["state_dict"]
    resumed = _args(
        out,
        iterations=2,
        num_env_runners=1,
        resume=True,
        init_from="heuristic",
        heuristic_hint=True,
    )
    resumed.validate()
    result2 = rllib.train(resumed)
    assert result2["iteration"] == 2 and result2["agent_steps"] > result["agent_steps"]
    assert rllib.read_marker(out / "checkpoints" / "previous")["iteration"] == 1
    after = torch.load(out / "policy.pt", weights_only=True)["state_dict"]
    assert any(not torch.equal(before[k], after[k]) for k in before)  # it trained on
    lines = (out / "progress.jsonl").read_text().splitlines()
    assert [json.loads(x)["iteration"] for x in lines] == [1, 2]

    # A corrupt checkpoint: a named error, and the checkpoint is left as it is.
    last = out / "checkpoints" / "last"
    victims = sorted(
        p for p in last.rglob("*") if p.is_file() and p.name != rllib.CHECKPOINT_MARKER
    )
    assert victims
    for p in victims:
        p.write_bytes(b"garbage")
    snapshot = {p: p.read_bytes() for p in last.rglob("*") if p.is_file()}
    with pytest.raises(rllib.RLlibCheckpointError, match="is corrupt or does not fit"):
        rllib.train(
            _args(
                out,
                iterations=3,
                num_env_runners=1,
                resume=True,
                init_from="heuristic",
                heuristic_hint=True,
            )
        )
    assert {p: p.read_bytes() for p in last.rglob("*") if p.is_file()} == snapshot
    assert rllib.read_marker(out / "checkpoints" / "previous")["iteration"] == 1


def test_a_dead_env_runner_is_restarted_and_the_run_goes_on(tmp_path: Path) -> None:
    killed: list[int] = []

    def kill_one(algo: Any, record: dict[str, Any]) -> None:
        if record["iteration"] == 1:
            pid = _runner_pids(algo)[0]
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)
            time.sleep(1.0)

    seen: list[list[int]] = []

    def watch(algo: Any, record: dict[str, Any]) -> None:
        kill_one(algo, record)
        if record["iteration"] == 3:
            seen.append(_runner_pids(algo))

    result = rllib.train(
        _args(tmp_path / "run", iterations=3, num_env_runners=1), on_iteration=watch
    )
    assert killed and result["iteration"] == 3
    assert seen and killed[0] not in seen[0]  # a new env runner process took over
    assert rllib.read_marker(tmp_path / "run" / "checkpoints" / "last")["iteration"] == 3


def test_a_dead_env_runner_without_restarts_is_a_named_error_keeping_the_checkpoint(
    tmp_path: Path,
) -> None:
    def kill(algo: Any, record: dict[str, Any]) -> None:
        if record["iteration"] == 1:
            os.kill(_runner_pids(algo)[0], signal.SIGKILL)
            time.sleep(1.0)

    out = tmp_path / "run"
    args = _args(
        out, iterations=3, num_env_runners=1, checkpoint_every=1, restart_env_runners=False
    )
    with pytest.raises(rllib.RLlibRunError, match=r"iteration 2 failed .*last good checkpoint"):
        rllib.train(args, on_iteration=kill)
    assert rllib.read_marker(out / "checkpoints" / "last")["iteration"] == 1
    from agents import LearnedAgent

    LearnedAgent.load(out / "policy.pt")  # the exported policy of iteration 1 is intact


def test_two_node_cluster_trains_with_env_runners_on_both_nodes(tmp_path: Path) -> None:
    import ray
    from ray.cluster_utils import Cluster

    cluster = Cluster(
        initialize_head=True,
        head_node_args={
            "num_cpus": 1,
            "object_store_memory": 100 * 1024**2,
            "include_dashboard": False,
        },
    )
    try:
        cluster.add_node(num_cpus=1, object_store_memory=100 * 1024**2)
        cluster.wait_for_nodes()
        nodes: list[set[str]] = []

        def where(algo: Any, record: dict[str, Any]) -> None:
            ids = algo.env_runner_group.foreach_env_runner(
                lambda w: ray.get_runtime_context().get_node_id(), local_env_runner=False
            )
            nodes.append(set(ids))

        args = _args(tmp_path / "run", iterations=1, num_env_runners=2, address=cluster.address)
        args.validate()
        result = rllib.train(args, on_iteration=where)
        assert result["iteration"] == 1
        # One CPU per node and one per env runner: the two runners sit on two different nodes.
        assert len(nodes[0]) == 2
    finally:
        if ray.is_initialized():
            ray.shutdown()
        cluster.shutdown()
    assert (tmp_path / "run" / "policy.pt").is_file()


def test_the_rllib_example_runs() -> None:
    run = subprocess.run(
        [sys.executable, "examples/rllib_ppo.py", "--iterations", "1", "--batch", "128"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert run.returncode == 0, run.stderr[-3000:]
    assert "iteration 1: 128 env steps" in run.stdout
    assert "greedy episode return:" in run.stdout
