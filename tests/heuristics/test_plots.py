"""Smoke tests of the pictures (coarse grids, so they stay fast)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("matplotlib")

from heuristics import plots

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_every_figure_is_written_as_png(tmp_path: Path) -> None:
    paths = plots.write_all(tmp_path, coarse=True, dpi=40)
    assert [p.stem for p in paths] == list(plots.FIGURES)
    for path in paths:
        data = path.read_bytes()
        assert data.startswith(PNG_MAGIC), path
        assert len(data) > 2000, f"{path.name} looks empty"


def test_cli_writes_the_chosen_figures(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    plots.main(["--out", str(tmp_path / "img"), "--only", "pressure", "bang_bang", "--coarse"])
    assert sorted(p.name for p in (tmp_path / "img").iterdir()) == ["bang_bang.png", "pressure.png"]
    assert "pressure.png" in capsys.readouterr().out


def test_unknown_figure_is_rejected(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="unknown figure"):
        plots.write_all(tmp_path, ["fig7"])


def test_heuristics_does_not_import_matplotlib() -> None:
    code = (
        "import sys, heuristics.pipeline, heuristics.selection, heuristics.scenes; "
        "assert 'matplotlib' not in sys.modules, 'matplotlib imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
