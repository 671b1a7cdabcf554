"""Check that a pipeline change keeps its results: save outputs now, compare after.

Runs :meth:`PassPipeline.run` on the benchmark worlds of ``bench/pipeline.py`` (two frames per
world, the second with ``previous`` set so that the hystereses take part) and stores every rated
pass (arrays of :class:`PassBatch`), the (n, 6) scores, the selection and the rejection counts.
``--compare FILE`` re-runs the same worlds and reports, per set-up, in how many frames the pass
set, the selected pass and the rejection counts are identical, and the largest score difference.
Speed work that must not change results (compiled kernels, restructured vector code) should show
identical pass sets and selections, score differences at rounding level (< 1e-9), and the
exit status is 1 otherwise.

Run: ``python bench/pipeline_diff.py --save FILE [--worlds 100]`` before the change and
``python bench/pipeline_diff.py --compare FILE`` after it.
"""

from __future__ import annotations

import argparse
import dataclasses
import pickle
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from pipeline import SETUPS, worlds

from heuristics.pipeline import PassPipeline, PipelineOutput

SCORE_TOLERANCE = 1e-9


def record(out: PipelineOutput) -> dict[str, Any]:
    """The comparable content of one output."""
    batch = {f.name: np.array(getattr(out.batch, f.name)) for f in dataclasses.fields(out.batch)}
    return {
        "batch": batch,
        "scores": np.array(out.score_array),
        "selected": out.selected,
        "phase": out.selected_phase,
        "rejections": dict(out.rejections),
    }


def run_all(n_worlds: int, seed: int) -> dict[str, list[dict[str, Any]]]:
    """{set-up: records of every frame}."""
    result: dict[str, list[dict[str, Any]]] = {}
    for name, (_, _, _, make_config, _) in SETUPS.items():
        pipeline = PassPipeline(make_config())
        frames = []
        for i, world in enumerate(worlds(name, n_worlds, seed)):
            first = pipeline.run(world, rng=np.random.default_rng(1000 + i))
            second = pipeline.run(world, previous=first, rng=np.random.default_rng(2000 + i))
            frames += [record(first), record(second)]
        result[name] = frames
    return result


def same_batch(a: dict[str, Any], b: dict[str, Any]) -> bool:
    if a["batch"].keys() != b["batch"].keys():
        return False
    for key, x in a["batch"].items():
        y = b["batch"][key]
        if x.shape != y.shape:
            return False
        if x.dtype.kind == "f":
            if not np.allclose(x, y, rtol=0.0, atol=SCORE_TOLERANCE):
                return False
        elif not np.array_equal(x, y):
            return False
    return True


def compare(old: dict[str, list[dict[str, Any]]], new: dict[str, list[dict[str, Any]]]) -> bool:
    ok = True
    for name, frames in old.items():
        fresh = new[name]
        n = len(frames)
        batch_same = sel_same = rej_same = 0
        max_diff = 0.0
        for a, b in zip(frames, fresh, strict=True):
            same = same_batch(a, b)
            batch_same += same
            sel_same += a["selected"] == b["selected"] and a["phase"] == b["phase"]
            rej_same += a["rejections"] == b["rejections"]
            if same:
                max_diff = max(
                    max_diff, float(np.max(np.abs(a["scores"] - b["scores"]), initial=0))
                )
        print(
            f"{name}: frames {n}, identical pass sets {batch_same}, identical selections "
            f"{sel_same}, identical rejections {rej_same}, max score difference {max_diff:.3g}"
        )
        ok &= batch_same == n and sel_same == n and rej_same == n and max_diff < SCORE_TOLERANCE
    print("SAME RESULTS" if ok else "RESULTS DIFFER")
    return ok


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--save", type=Path, help="write the outputs to this file")
    group.add_argument("--compare", type=Path, help="compare against outputs saved earlier")
    parser.add_argument("--worlds", type=int, default=100, help="worlds per set-up")
    parser.add_argument("--seed", type=int, default=0, help="seed of the benchmark worlds")
    args = parser.parse_args()
    if args.save is not None:
        data = {"worlds": args.worlds, "seed": args.seed, "frames": run_all(args.worlds, args.seed)}
        args.save.write_bytes(pickle.dumps(data))
        print(f"saved {sum(len(v) for v in data['frames'].values())} frames to {args.save}")
        return 0
    saved = pickle.loads(args.compare.read_bytes())
    return 0 if compare(saved["frames"], run_all(saved["worlds"], saved["seed"])) else 1


if __name__ == "__main__":
    raise SystemExit(main())
