"""Regression tests of the faults the fuzzing round found (issue 15): scripts and checkpoints."""

from __future__ import annotations

import json
import os
import typing
from pathlib import Path

import numpy as np
import pytest

from agents.learned import (
    CheckpointError,
    LearnedAgent,
    atomic_write,
    build_actor,
    save_checkpoint,
)
from ssl_env.scenarios import OPPONENT_PROFILES
from tests.train.fake_env import FakeParallelEnv
from train import evaluate, ppo, report


@pytest.fixture
def fake_env(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(
        ppo, "env_factory", lambda args, evaluation=False: lambda: FakeParallelEnv(max_steps=5)
    )


def _ppo_args(out: Path, **kw: object) -> ppo.Args:
    base = {
        "timesteps": 128,
        "out": out,
        "n_envs": 2,
        "n_steps": 16,
        "batch_size": 32,
        "eval_every": 0,
        "checkpoint_every": 64,
        "eval_episodes": 2,
        "progress": False,
    }
    base.update(kw)
    return ppo.Args(**base)  # type: ignore[arg-type]


# ----------------------------------------------------------------------------- atomic writes
def test_atomic_write_keeps_the_old_file_when_the_writer_fails(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "f.json"
    atomic_write(path, lambda fh: fh.write(b"old"))
    assert path.read_bytes() == b"old"

    def broken(fh: typing.BinaryIO) -> None:
        fh.write(b"half")
        raise RuntimeError("killed")

    with pytest.raises(RuntimeError):
        atomic_write(path, broken)
    assert path.read_bytes() == b"old"
    assert sorted(p.name for p in path.parent.iterdir()) == ["f.json"]


# ----------------------------------------------------------------------------- weights
def _checkpoint(path: Path, poison: float | None) -> Path:
    import torch

    actor = build_actor(4, 3, [8], "tanh")
    state = actor.state_dict()
    if poison is not None:
        with torch.no_grad():
            state["0.weight"][0, 0] = poison
    meta = {
        "observation_space": {"type": "Box", "shape": [4]},
        "action_space": {"type": "Discrete", "n": 3},
        "network": {"hidden": [8], "activation": "tanh"},
    }
    return save_checkpoint(path, state, meta)


@pytest.mark.parametrize("poison", [float("nan"), float("inf")])
def test_learned_agent_rejects_non_finite_weights(tmp_path: Path, poison: float) -> None:
    good = _checkpoint(tmp_path / "good.pt", None)
    LearnedAgent.load(good)
    bad = _checkpoint(tmp_path / "bad.pt", poison)
    with pytest.raises(CheckpointError, match=r"weight '0.weight' has 1 non-finite"):
        LearnedAgent.load(bad)


# ----------------------------------------------------------------------------- resume
def test_resume_keeps_last_and_previous_and_falls_back(
    tmp_path: Path, fake_env: None, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "run"
    ppo.train(_ppo_args(out))
    ckpt = out / "checkpoints"
    last = json.loads((ckpt / "last.json").read_text())
    previous = json.loads((ckpt / "previous.json").read_text())
    assert last["timesteps"] == 128 and previous["timesteps"] < last["timesteps"]
    assert ppo.verify_checkpoint(out, "previous")["timesteps"] == previous["timesteps"]
    # a corrupt last.zip: resume from previous, with a warning naming the file
    (ckpt / "last.zip").write_bytes(b"garbage")
    resumed = _ppo_args(out, timesteps=192, resume=True)
    resumed.validate()
    assert "falling back to checkpoints/previous" in capsys.readouterr().err
    ppo.train(resumed)
    state = json.loads((ckpt / "last.json").read_text())
    assert state["timesteps"] >= 192
    steps = [h["step"] for h in state["eval_history"]]
    assert steps == sorted(steps)


@pytest.mark.parametrize(
    "damage", ["missing_json", "bad_json", "empty_zip", "json_list", "no_timesteps"]
)
def test_resume_with_both_checkpoints_broken_names_the_files(
    tmp_path: Path, fake_env: None, damage: str
) -> None:
    out = tmp_path / "run"
    ppo.train(_ppo_args(out))
    ckpt = out / "checkpoints"
    for name in ("last", "previous"):
        zip_path, json_path = ckpt / f"{name}.zip", ckpt / f"{name}.json"
        if damage == "missing_json":
            json_path.unlink()
        elif damage == "bad_json":
            json_path.write_text("{not json")
        elif damage == "empty_zip":
            zip_path.write_bytes(b"")
        elif damage == "json_list":
            json_path.write_text("[]")
        else:
            json_path.write_text(json.dumps({"config": {}}))
    with pytest.raises(ValueError, match=r"no checkpoint in .* verifies") as info:
        _ppo_args(out, timesteps=192, resume=True).validate()
    message = str(info.value)
    assert "last." in message and "previous." in message and "another --out" in message


def test_resume_rejects_non_finite_weights_and_falls_back(
    tmp_path: Path, fake_env: None, capsys: pytest.CaptureFixture[str]
) -> None:
    import torch

    out = tmp_path / "run"
    args = _ppo_args(out)
    ppo.train(args)
    ckpt = out / "checkpoints"
    venv = ppo.make_vec_env(args)
    model = ppo.load_model(args, venv, ckpt / "last.zip")
    with torch.no_grad():
        next(iter(model.policy.parameters())).fill_(float("nan"))
    model.save(ckpt / "last.zip")
    state = json.loads((ckpt / "last.json").read_text())
    state["zip_sha256"] = ppo._sha256(ckpt / "last.zip")  # consistent, only the weights are bad
    (ckpt / "last.json").write_text(json.dumps(state))
    resumed = _ppo_args(out, resume=True)
    loaded, chosen = ppo.load_resume_model(resumed, venv)
    assert chosen["timesteps"] == json.loads((ckpt / "previous.json").read_text())["timesteps"]
    assert "non-finite" in capsys.readouterr().err
    assert all(bool(torch.isfinite(p).all()) for p in loaded.policy.parameters())
    venv.close()


# ----------------------------------------------------------------------------- evaluate
def test_evaluate_out_is_checked_and_created_before_any_episode(tmp_path: Path) -> None:
    target = tmp_path / "new" / "deeper" / "eval.json"
    evaluate.check_output_path(target, "--out")
    assert target.parent.is_dir() and not target.exists()
    with pytest.raises(ValueError, match=r"--out .* is a directory"):
        evaluate.check_output_path(tmp_path, "--out")
    blocker = tmp_path / "file"
    blocker.write_text("x")
    with pytest.raises(ValueError, match=r"--out .*cannot create its directory"):
        evaluate.check_output_path(blocker / "eval.json", "--out")


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only directories")
def test_evaluate_out_in_an_unwritable_directory(tmp_path: Path) -> None:
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        with pytest.raises(ValueError, match="not writable"):
            evaluate.check_output_path(locked / "eval.json", "--out")
    finally:
        locked.chmod(0o700)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--seed", "-1"], "--seed must be a non-negative integer"),
        (["--bootstrap-seed", "-2"], "--bootstrap-seed must be a non-negative integer"),
        (["--opponent-profile", "keeper"], "invalid choice: 'keeper'"),
        (["--out", "{tmp}"], "is a directory"),
        (["--out", "{tmp}/file/eval.json"], "cannot create its directory"),
    ],
)
def test_evaluate_usage_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    (tmp_path / "file").write_text("x")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    with pytest.raises(SystemExit) as info:
        evaluate.main(["--episodes", "1", "--quiet", *argv])
    assert info.value.code == 2
    assert message in capsys.readouterr().err


def test_evaluate_opponent_profile_choices_equal_the_envs() -> None:
    choices = typing.get_args(evaluate.FieldProfile)
    assert choices == tuple(p for p in OPPONENT_PROFILES if p != "keeper")
    with pytest.raises(ValueError, match="--opponent-profile must be one of"):
        evaluate.env_overrides("pass_3v2", opponent_profile="keeper")


# ----------------------------------------------------------------------------- report
@pytest.mark.parametrize(
    ("content", "message"),
    [
        ("", "not readable JSON"),
        ("\x00\x01garbage", "not readable JSON"),
        ("{}", "is not a train.evaluate result"),
        ("[1, 2]", "is not a train.evaluate result"),
        ('{"agents": {}}', "lists no agents"),
        (
            '{"agents": {"h": {"metrics": {"return": {"mean": "high"}}}}}',
            r"agents.h.metrics.return.mean must be a number or null, got 'high'",
        ),
        (
            '{"agents": {"h": {"metrics": {"return": {"mean": 1}}}}, "comparisons": [{}]}',
            r"comparisons\[0\] lacks",
        ),
    ],
)
def test_report_bad_results_are_usage_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str, message: str
) -> None:
    bad = tmp_path / "eval.json"
    bad.write_text(content)
    with pytest.raises(ValueError, match=message):
        report.Args(results=(bad,), out=tmp_path / "r").validate()
    with pytest.raises(SystemExit) as info:
        report.main(["--results", str(bad), "--out", str(tmp_path / "r")])
    assert info.value.code == 2
    assert str(bad) in capsys.readouterr().err


@pytest.mark.parametrize(
    "content",
    ["{broken", "[]", '{"eval_history": [{"step": "one"}]}', '{"eval_history": [{"step": 1}]}'],
)
def test_report_corrupt_run_checkpoint_is_a_usage_error(tmp_path: Path, content: str) -> None:
    run = tmp_path / "run"
    (run / "checkpoints").mkdir(parents=True)
    (run / "checkpoints" / "last.json").write_text(content)
    with pytest.raises(ValueError, match=r"--runs checkpoint .*last.json"):
        report.Args(runs=(run,), out=tmp_path / "r").validate()


def test_report_out_an_existing_file_is_a_usage_error(tmp_path: Path) -> None:
    run = tmp_path / "run"
    run.mkdir()
    out = tmp_path / "report.md"
    out.write_text("x")
    with pytest.raises(ValueError, match=r"--out .* is a file"):
        report.Args(runs=(run,), out=out).validate()


def test_report_accepts_a_real_result(tmp_path: Path) -> None:
    rng = np.random.default_rng(0)
    records = [
        {
            "seed": k,
            "return": float(rng.normal()),
            "steps": 3,
            "duration": 2.0,
            "goals": 0,
            "conceded": 0,
            "pass_attempts": 1,
            "pass_completions": 1,
            "interceptions": 0,
            "ball_out": 0,
            "shots": 0,
            "possession_time": 1.0,
        }
        for k in range(5)
    ]
    result = {
        "seeds": list(range(5)),
        "agents": {
            "h": {"metrics": {n: s.to_json() for n, s in evaluate.aggregate(records).items()}}
        },
        "comparisons": [],
    }
    path = tmp_path / "eval.json"
    evaluate.write_json_atomic(path, evaluate._clean(result))
    assert report.load_result(path)["seeds"] == list(range(5))
