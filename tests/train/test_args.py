"""Dataclass → argparse: docs become help, types convert, validation runs before work."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import pytest

from train.args import field_docs, make_parser, parse_args


@dataclass(frozen=True)
class _Args:
    """Demo arguments."""

    scenario: str
    """name of the scenario preset"""
    timesteps: int = 100
    """total environment steps
    (spanning two lines)"""
    lr: float = 3e-4
    """learning rate"""
    out: Path = Path("runs/x")
    """output directory"""
    seed: int | None = None
    """seed, or none for fresh entropy"""
    resume: bool = False
    """continue from the last checkpoint"""
    init_from: Literal["none", "heuristic"] = "none"
    """warm start"""
    agent: tuple[str, ...] = ("heuristic",)
    """agents to evaluate"""

    def validate(self) -> None:
        if self.timesteps < 1:
            raise ValueError(f"--timesteps must be >= 1, got {self.timesteps}")


def test_field_docs_are_collected() -> None:
    docs = field_docs(_Args)
    assert docs["scenario"] == "name of the scenario preset"
    assert docs["timesteps"] == "total environment steps (spanning two lines)"
    assert set(docs) == {
        "scenario",
        "timesteps",
        "lr",
        "out",
        "seed",
        "resume",
        "init_from",
        "agent",
    }


def test_help_shows_docs_and_defaults(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", "200")  # argparse wraps help to the terminal width
    text = make_parser(_Args).format_help()
    assert "--init-from {none,heuristic}" in text
    assert "total environment steps (spanning two lines)" in text
    assert "--resume, --no-resume" in text
    assert "default: 100" in text


def test_parse_converts_types() -> None:
    a = parse_args(
        _Args,
        [
            "--scenario",
            "s",
            "--timesteps",
            "5",
            "--seed",
            "3",
            "--resume",
            "--out",
            "o",
            "--agent",
            "heuristic",
            "random",
            "--init-from",
            "heuristic",
        ],
    )
    assert a == _Args("s", 5, 3e-4, Path("o"), 3, True, "heuristic", ("heuristic", "random"))
    assert parse_args(_Args, ["--scenario", "s"]).seed is None


def test_invalid_values_are_usage_errors(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        parse_args(_Args, ["--scenario", "s", "--timesteps", "0"])
    assert exc.value.code == 2
    assert "--timesteps must be >= 1, got 0" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        parse_args(_Args, ["--scenario", "s", "--init-from", "nope"])
    with pytest.raises(SystemExit):
        parse_args(_Args, [])  # --scenario is required
    with pytest.raises(SystemExit):
        parse_args(_Args, ["--scenario", "s", "--timesteps", "1.5"])
