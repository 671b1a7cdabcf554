"""The pipeline against stored outputs (issue 11 §2).

``data/pipeline_baseline.pkl.gz`` holds ``bench/pipeline_diff.py --save --worlds 3`` (18 frames:
3 worlds of each benchmark set-up, two frames each, the second with the first as ``previous``).
Pass sets, selections and rejection counts must be identical, scores and pass arrays within 1e-9
(``pipeline_diff.SCORE_TOLERANCE``). History of the stored outputs:

* commit 8339880, before the model core; the core (merge a30360e) reproduced it (identical pass
  sets, selections, rejections on all 600 frames of ``--worlds 100``, scores within 3e-12);
* re-saved at merge bbcdbbd for the intended rule changes of issue 13 (docs/decisions.md:
  GOAL_KICK = chance from the target, opponents always block approach angles, 50° / 70°
  redirect angles), which changed 1 of 18 pass sets, 3 of 18 selections and scores by up to 0.47
  against the 8339880 outputs (each rule has its own crafted-world tests).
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
