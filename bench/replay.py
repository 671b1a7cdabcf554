"""Replay speed on a generated 10-minute game log (issue 17: < 3 minutes on one core).

Usage::

    python bench/replay.py                      # 600 s, 11v11 Division A, pipeline every frame
    python bench/replay.py --seconds 60 --n 6   # shorter, 6v6

Writes a synthetic league log (:func:`ssl_env.league.synthetic.write_synthetic_log`: 60 Hz
detection frames of one camera, geometry every second, referee ten times a second; 36,000
detection frames for 600 s) to a temporary directory, then runs :func:`ssl_env.replay.replay`
on it with the pipeline on every frame (no pictures, no progress bar) and prints the wall and
process CPU time of the replay alone (log writing excluded), frames per second, and the share of
the adapter (parsing, filters, world building) measured by a second pass through the adapter
only. One process, numpy single-threaded; the kernels are compiled (or loaded) before timing.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from ssl_env.league.log import LogReader
from ssl_env.league.synthetic import write_synthetic_log
from ssl_env.league.vision import VisionAdapter
from ssl_env.replay import ReplayConfig, replay


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seconds", type=float, default=600.0, help="game length [s]")
    parser.add_argument("--n", type=int, default=11, help="robots per team")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, default=None, help="also write the figures here")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "game.log.gz"
        frames = write_synthetic_log(log, args.seconds, seed=args.seed, n_per_team=args.n)
        size = log.stat().st_size
        # warm-up: compile or load the numba kernels outside the timing
        replay(log, ReplayConfig(pictures=False, progress=False, max_frames=60))
        w0, c0 = time.perf_counter(), time.process_time()
        result = replay(log, ReplayConfig(pictures=False, progress=False))
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
        a0 = time.process_time()
        adapter = VisionAdapter()
        for record in LogReader(log):
            if adapter.feed(record):
                adapter.world()
        adapter_cpu = time.process_time() - a0
    figures = {
        "seconds_of_game": args.seconds,
        "robots_per_team": args.n,
        "detection_frames": frames,
        "log_bytes_gz": size,
        "pipeline_runs": result.pipeline_runs,
        "selected": result.selected,
        "wall_s": round(wall, 2),
        "cpu_s": round(cpu, 2),
        "frames_per_cpu_s": round(result.pipeline_runs / cpu, 1),
        "adapter_cpu_s": round(adapter_cpu, 2),
        "target_s": 180.0,
        "met": cpu < 180.0 and wall < 180.0,
    }
    print(json.dumps(figures, indent=1))
    if args.json is not None:
        args.json.write_text(json.dumps(figures, indent=1))


if __name__ == "__main__":
    main()
