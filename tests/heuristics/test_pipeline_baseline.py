"""The pipeline against outputs stored before the model core was introduced (issue 11 §2).

``data/pipeline_baseline.pkl.gz`` holds ``bench/pipeline_diff.py --save --worlds 3`` of commit
8339880 (18 frames: 3 worlds of each benchmark set-up, two frames each, the second with the
first as ``previous``). Pass sets, selections and rejection counts must be identical, scores
and pass arrays within 1e-9 (``pipeline_diff.SCORE_TOLERANCE``).
"""

from __future__ import annotations

import gzip
import pickle
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DATA = Path(__file__).resolve().parent / "data" / "pipeline_baseline.pkl.gz"


def test_pipeline_outputs_match_the_stored_baseline(capsys: pytest.CaptureFixture[str]) -> None:
    sys.path.insert(0, str(ROOT / "bench"))
    try:
        import pipeline_diff
    finally:
        sys.path.remove(str(ROOT / "bench"))
    saved = pickle.loads(gzip.decompress(DATA.read_bytes()))
    assert saved["worlds"] == 3
    fresh = pipeline_diff.run_all(saved["worlds"], saved["seed"])
    ok = pipeline_diff.compare(saved["frames"], fresh)
    report = capsys.readouterr().out
    assert ok, report
    assert sum(len(v) for v in saved["frames"].values()) == 18
