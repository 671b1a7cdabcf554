"""Digests of seeded episodes: check that a refactor leaves the env's behaviour bit-identical.

Usage::

    python bench/episode_digest.py --save /tmp/before.json      # on the unchanged code
    python bench/episode_digest.py --compare /tmp/before.json   # after the change; exit 1 on a diff
    python bench/episode_digest.py --compare /tmp/before.json --set replan_hz=0  # with overrides

For every scenario, both decision modes and a few seeds it plays one episode (at most
``--steps`` decision steps) with the heuristic team, and with masked random actions drawn from a
generator seeded like the episode, and hashes every observation, reward, termination,
truncation and info of every step (floats by their bits, arrays by their bytes, dataclasses by
their fields). Not a test pinned to hashes: other work changes the dynamics at rounding level on
purpose; this compares one tree against another on the same machine.
"""

from __future__ import annotations

import argparse
import dataclasses
import enum
import hashlib
import json
import sys
from typing import Any

import numpy as np

import ssl_env
from ssl_env.scenarios import SCENARIOS


def _feed(h: Any, value: Any) -> None:
    """Feed a canonical byte form of ``value`` to the hash ``h``."""
    if value is None or isinstance(value, (bool, str, int)):
        h.update(f"{type(value).__name__}:{value!r};".encode())
    elif isinstance(value, float):
        h.update(f"f:{value.hex()};".encode())
    elif isinstance(value, enum.Enum):
        h.update(f"e:{type(value).__name__}.{value.name};".encode())
    elif isinstance(value, np.ndarray):
        h.update(f"a:{value.dtype}{value.shape};".encode())
        h.update(np.ascontiguousarray(value).tobytes())
    elif isinstance(value, np.generic):
        _feed(h, value.item())
    elif isinstance(value, dict):
        h.update(b"{")
        for key in sorted(value, key=str):
            _feed(h, key)
            _feed(h, value[key])
        h.update(b"}")
    elif isinstance(value, (list, tuple)):
        h.update(b"[")
        for item in value:
            _feed(h, item)
        h.update(b"]")
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        h.update(f"d:{type(value).__name__}(".encode())
        for field in dataclasses.fields(value):
            _feed(h, field.name)
            _feed(h, getattr(value, field.name))
        h.update(b")")
    else:
        raise TypeError(f"cannot digest {type(value).__name__}")


def episode_digest(
    scenario: str,
    decision: str,
    seed: int,
    policy: str,
    steps: int,
    overrides: dict[str, Any] | None = None,
) -> str:
    """Hex digest of one seeded episode (``policy``: ``heuristic`` or ``random``; ``overrides``:
    extra scenario overrides)."""
    env = ssl_env.parallel_env(scenario, decision=decision, **(overrides or {}))
    rng = np.random.default_rng(seed + 1000)
    h = hashlib.sha256()
    # two episodes on one env: the second one starts from the first one's leftovers
    for episode_seed, n in ((seed, steps), (seed + 100, steps // 2)):
        _play(env, episode_seed, n, policy, rng, h)
    _feed(h, (env.physics_frames, env.decision_count))
    _feed(h, env.pass_statistics)
    return h.hexdigest()


def _play(env: Any, seed: int, steps: int, policy: str, rng: np.random.Generator, h: Any) -> None:
    obs, infos = env.reset(seed=seed)
    _feed(h, (obs, infos))
    for _ in range(steps):
        if not env.agents:
            break
        actions = {}
        for a in env.agents:
            if policy == "heuristic":
                actions[a] = infos[a]["heuristic_action"]
            else:
                valid = np.flatnonzero(infos[a]["action_mask"])
                actions[a] = int(rng.choice(valid))
        out = env.step(actions)
        obs, infos = out[0], out[4]
        _feed(h, out)


def all_digests(seeds: int, steps: int, overrides: dict[str, Any] | None = None) -> dict[str, str]:
    """Digests keyed ``scenario/decision/policy/seed``."""
    result = {}
    for scenario in SCENARIOS:
        n_steps = steps // 4 if scenario == "game_11v11" else steps
        for decision in ("event", "fixed"):
            for policy in ("heuristic", "random"):
                for seed in range(seeds):
                    key = f"{scenario}/{decision}/{policy}/{seed}"
                    result[key] = episode_digest(
                        scenario, decision, seed, policy, n_steps, overrides
                    )
                    print(key, result[key][:16], flush=True)
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--save", metavar="FILE")
    group.add_argument("--compare", metavar="FILE")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--steps", type=int, default=60, help="decision steps per episode (cap)")
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="scenario override for every episode (VALUE parsed as JSON), e.g. replan_hz=0",
    )
    args = parser.parse_args(argv)
    overrides = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            parser.error(f"--set expects KEY=VALUE, got {item!r}")
        try:
            overrides[key] = json.loads(value)
        except json.JSONDecodeError:
            overrides[key] = value
    digests = all_digests(args.seeds, args.steps, overrides)
    if args.save:
        with open(args.save, "w") as f:
            json.dump({"seeds": args.seeds, "steps": args.steps, "digests": digests}, f, indent=1)
        return 0
    with open(args.compare) as f:
        saved = json.load(f)
    if (saved["seeds"], saved["steps"]) != (args.seeds, args.steps):
        print("warning: saved with other --seeds/--steps", file=sys.stderr)
    diff = [k for k in saved["digests"] if digests.get(k) != saved["digests"][k]]
    for k in diff:
        print("DIFFERS:", k)
    print(f"{len(saved['digests']) - len(diff)} / {len(saved['digests'])} episodes identical")
    return 1 if diff else 0


if __name__ == "__main__":
    sys.exit(main())
