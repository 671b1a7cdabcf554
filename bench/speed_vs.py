"""Decision speed of this tree against another revision, measured in one run (issue 12).

Usage::

    python bench/speed_vs.py                       # against 964f9a5, 3 rounds
    python bench/speed_vs.py 964f9a5 --rounds 5 --json speed.json
    python bench/speed_vs.py --old-tree /path/to/checkout --quick

The old revision is checked out with ``git worktree add --detach`` into
``$TMPDIR/ssl_pass_speed_vs/<rev>`` (reused when it is already there; ``--old-tree`` takes a
checkout you have). Every measurement is a fresh subprocess with ``PYTHONPATH`` and the working
directory set to its tree (so each imports its own ``heuristics``, ``ssl_env``, ``train``),
one BLAS / torch thread, an untimed warm-up first (numba's cache, torch). Per round every
measurement runs once on each tree, the order old/new alternating between rounds, so a change of
the machine's load hits both alike; the table shows the medians and the ratio new / old.

Measurements (only options both trees have):

* ``pass_3v2 event`` / ``pass_3v2 fixed`` / ``game_11v11 fixed``: decision steps per second of
  the subprocess's CPU time (``time.process_time``), the heuristic team playing
  (``info[agent]["heuristic_action"]``), reset at each episode's end.
* ``physics 11v11`` / ``physics 6v6``: raw frames per CPU second of each tree's
  ``bench/env_physics.py`` (random commands).
* ``train.ppo 1 process``: robot decisions per second of wall time of ``model.learn`` (rollouts
  and updates, MaskablePPO, 2 env copies stepped in the process, ``n_steps`` 128, batch 128,
  4 epochs, pass_3v2); ``train.ppo 2 workers``: the same with ``vec="subproc"`` (one worker
  process per copy) where the tree has it. Its ratio is against the *old single-process*
  figure (issue 12's target: >= 4x on 2 cores). Wall time, so it depends on the machine's load
  more than the others; the load (``os.getloadavg``) is printed.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
DEFAULT_REV = "964f9a5"

_ENV = """
import json, sys, time
import ssl_env
scenario, decision, steps, warm = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
env = ssl_env.parallel_env(scenario, decision=decision)
_, infos = env.reset(seed=0)
for k in range(warm + steps):
    if k == warm:
        start = time.process_time()
    _, _, _, _, infos = env.step({a: infos[a]["heuristic_action"] for a in env.agents})
    if not env.agents:
        _, infos = env.reset()
print(json.dumps({"rate": steps / (time.process_time() - start)}))
"""

_PHYSICS = """
import json, sys
sys.path.insert(0, "bench")
import env_physics
from heuristics.geometry import Field
frames = int(sys.argv[1])
field, n = (Field.div_a(), 11) if sys.argv[2] == "11" else (Field.div_b(), 6)
cpu, _ = env_physics.frames_per_second(field, n, frames, 0)
print(json.dumps({"rate": cpu}))
"""

_PPO = """
import dataclasses, json, sys, tempfile, time
from pathlib import Path
from train import ppo
vec, steps = sys.argv[1], int(sys.argv[2])
fields = {f.name for f in dataclasses.fields(ppo.Args)}
extra = {"vec": vec} if "vec" in fields else {}
if not extra and vec != "dummy":  # a tree without --vec steps its copies in the process only
    print(json.dumps({"rate": None}))
    raise SystemExit(0)
args = ppo.Args(scenario="pass_3v2", out=Path(tempfile.mkdtemp()), n_envs=2, n_steps=128,
                batch_size=128, n_epochs=4, progress=False, **extra)
venv = ppo.make_vec_env(args)
model = ppo.make_model(args, venv)
model.learn(total_timesteps=venv.num_envs * args.n_steps, reset_num_timesteps=False)
n0, start = model.num_timesteps, time.perf_counter()
model.learn(total_timesteps=steps, reset_num_timesteps=False)
rate = (model.num_timesteps - n0) / (time.perf_counter() - start)
venv.close()
print(json.dumps({"rate": rate}))
"""

# (name, script, argv normal, argv --quick, target ratio, ratio against)
CASES: tuple[tuple[str, str, list[str], list[str], float, str], ...] = (
    (
        "pass_3v2 event [steps/CPU s]",
        _ENV,
        ["pass_3v2", "event", "150", "5"],
        ["pass_3v2", "event", "40", "3"],
        3.0,
        "same",
    ),
    (
        "pass_3v2 fixed [steps/CPU s]",
        _ENV,
        ["pass_3v2", "fixed", "400", "20"],
        ["pass_3v2", "fixed", "100", "10"],
        2.0,
        "same",
    ),
    (
        "game_11v11 fixed [steps/CPU s]",
        _ENV,
        ["game_11v11", "fixed", "200", "10"],
        ["game_11v11", "fixed", "50", "5"],
        2.0,
        "same",
    ),
    ("physics 11v11 [frames/CPU s]", _PHYSICS, ["2000", "11"], ["500", "11"], 1.5, "same"),
    ("physics 6v6 [frames/CPU s]", _PHYSICS, ["2000", "6"], ["500", "6"], 1.5, "same"),
    (
        "train.ppo 1 process [decisions/wall s]",
        _PPO,
        ["dummy", "1024"],
        ["dummy", "512"],
        float("nan"),
        "same",
    ),
    (
        "train.ppo 2 workers [decisions/wall s]",
        _PPO,
        ["subproc", "1024"],
        ["subproc", "512"],
        4.0,
        "train.ppo 1 process [decisions/wall s]",
    ),
)
"""The measurements; "ratio against" names the old figure the new one is divided by."""


def resolve(rev: str) -> str:
    """The full commit hash of ``rev`` in this repository."""
    out = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--verify", f"{rev}^{{commit}}"],
        check=True,
        capture_output=True,
        text=True,
    )
    return out.stdout.strip()


def old_tree(rev: str) -> Path:
    """A checkout of ``rev``: reused if ``$TMPDIR/ssl_pass_speed_vs/<rev>`` is one, else made
    with ``git worktree add --detach``."""
    commit = resolve(rev)
    path = Path(tempfile.gettempdir()) / "ssl_pass_speed_vs" / commit[:12]
    if path.exists():
        head = subprocess.run(
            ["git", "-C", str(path), "rev-parse", "HEAD"], capture_output=True, text=True
        ).stdout.strip()
        if head != commit:
            raise SystemExit(f"{path} exists but is not a checkout of {commit}; remove it")
        return path
    path.parent.mkdir(parents=True, exist_ok=True)
    subprocess.run(
        ["git", "-C", str(ROOT), "worktree", "add", "--detach", str(path), commit],
        check=True,
        capture_output=True,
    )
    return path


def measure(tree: Path, script: str, argv: list[str]) -> float | None:
    """Run ``script`` in a subprocess on ``tree``; its reported rate (None: not available)."""
    env = dict(os.environ)
    env.update(
        PYTHONPATH=str(tree), OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1"
    )
    env.pop("PYTHONHASHSEED", None)
    out = subprocess.run(
        [sys.executable, "-c", script, *argv],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
    )
    if out.returncode != 0:
        raise RuntimeError(f"measurement failed in {tree}: {' '.join(argv)}\n{out.stderr[-3000:]}")
    rate = json.loads(out.stdout.strip().splitlines()[-1])["rate"]
    return None if rate is None else float(rate)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("rev", nargs="?", default=DEFAULT_REV, help="old revision")
    parser.add_argument("--old-tree", type=Path, help="a checkout of the old revision to use")
    parser.add_argument("--rounds", type=int, default=3, help="old/new alternations")
    parser.add_argument("--quick", action="store_true", help="short runs (a smoke test)")
    parser.add_argument("--only", nargs="*", help="run only cases whose name starts so")
    parser.add_argument("--json", type=Path, help="write the figures here")
    args = parser.parse_args(argv)
    if args.rounds < 1:
        parser.error("--rounds must be >= 1")
    old = args.old_tree.resolve() if args.old_tree else old_tree(args.rev)
    trees = {"old": old, "new": ROOT}
    cases = [c for c in CASES if not args.only or any(c[0].startswith(o) for o in args.only)]
    rates: dict[str, dict[str, list[float]]] = {c[0]: {"old": [], "new": []} for c in cases}
    loads = [os.getloadavg()[0]]
    start = time.perf_counter()
    for r in range(args.rounds):
        order = ("old", "new") if r % 2 == 0 else ("new", "old")
        for name, script, normal, quick, _, _ in cases:
            for which in order:
                rate = measure(trees[which], script, quick if args.quick else normal)
                if rate is not None:
                    rates[name][which].append(rate)
            loads.append(os.getloadavg()[0])
            print(f"round {r + 1}: {name} done ({time.perf_counter() - start:.0f} s)", flush=True)
    rows: list[dict[str, Any]] = []
    for name, _, _, _, target, against in cases:
        new = statistics.median(rates[name]["new"]) if rates[name]["new"] else None
        old_rates = (
            rates.get(against, rates[name])["old"] if against != "same" else rates[name]["old"]
        )
        base = statistics.median(old_rates) if old_rates else None
        own_old = statistics.median(rates[name]["old"]) if rates[name]["old"] else None
        ratio = None if new is None or base is None else new / base
        rows.append(
            {
                "case": name,
                "old": own_old,
                "new": new,
                "ratio": ratio,
                "target": target,
                "ratio_against": "old" if against == "same" else f"old {against}",
                "old_runs": rates[name]["old"],
                "new_runs": rates[name]["new"],
            }
        )
    new_head = subprocess.run(
        ["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    old_head = subprocess.run(
        ["git", "-C", str(old), "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    print(
        f"\nold {old_head} ({old}) vs new {new_head} ({ROOT}); {args.rounds} rounds; "
        f"load average (1 min) {min(loads):.1f}-{max(loads):.1f} on {os.cpu_count()} cores"
    )
    print(f"{'case':42s} {'old':>10s} {'new':>10s} {'ratio':>7s} {'target':>7s}")
    for row in rows:

        def fmt(x: float | None) -> str:
            return "-" if x is None else f"{x:,.1f}"

        ratio = "-" if row["ratio"] is None else f"{row['ratio']:.2f}x"
        target = "" if row["target"] != row["target"] else f">={row['target']:.1f}x"
        note = "" if row["ratio_against"] == "old" else "  (vs old 1 process)"
        print(
            f"{row['case']:42s} {fmt(row['old']):>10s} {fmt(row['new']):>10s} "
            f"{ratio:>7s} {target:>7s}{note}"
        )
    if args.json:
        args.json.write_text(
            json.dumps(
                {
                    "old": old_head,
                    "new": new_head,
                    "rounds": args.rounds,
                    "load": loads,
                    "rows": rows,
                },
                indent=1,
                default=lambda x: None,
            )
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
