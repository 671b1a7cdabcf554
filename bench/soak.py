"""Soak: random masked actions on every scenario, invariants checked every physics frame.

Each job plays episodes of one scenario with :class:`agents.RandomAgent` (one uniformly random
allowed action per robot and decision step, event decision mode as configured by the preset)
until its share of ``--frames`` physics frames is used. Episode ``e`` of a job is
``env.reset(seed=s)`` with the action generator ``default_rng(s)``, ``s = job seed + e``, so a
violation is replayed with ``--replay SCENARIO SEED``. The jobs' seeds follow from ``--seed``
only (never from ``--processes``): the same command gives the same counts.

Invariants (``INVARIANTS``), after every physics frame unless said otherwise:

* ``obs_space``: every observation is inside its space and finite (every decision step);
* ``mask_empty``: every action mask allows at least one action (every decision step);
* ``reward``: every reward is finite (every decision step);
* ``not_finite``: ball and robot states are finite;
* ``ball_speed``: the ball's speed is at most :data:`MAX_BALL_SPEED`;
* ``robot_overlap``: no two robots overlap by more than :data:`TOLERANCE` (the robot shape is
  the circle cut flat at the dribbler, checked geometrically, independent of the contact
  solver);
* ``ball_in_robot``: a ball low enough to touch robots (``z <= max_interceptable_height``)
  never overlaps a robot by more than :data:`TOLERANCE`;
* ``ball_stuck``: the ball never lies at rest (< 1 cm/s, on the ground, not held) touching or
  inside a robot for more than :data:`STUCK_TIME` without a capture or kick;
* ``ball_outside``: the ball is inside the walls every frame, and inside the field lines (or in
  a goal) at every decision step of an episode that goes on.

Usage (from the repository root)::

    .venv/bin/python bench/soak.py --frames 200000 --processes 2 --seed 0
    .venv/bin/python bench/soak.py --replay attack_4v3 163

It prints, per scenario, the frames, episodes and decision steps played, then per invariant the
count of violating frames and the first reproducing scenario / seed / decision step / frame.
``--json PATH`` writes the same as JSON. Exit code 0 if there were no violations, 1 otherwise.
"""

from __future__ import annotations

import argparse
import functools
import json
import math
import multiprocessing
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import ssl_env
from agents import RandomAgent
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS

TOLERANCE = 0.01
"""Overlap allowed [m] between robots and between the ball and a robot (1 cm)."""
MAX_BALL_SPEED = 10.0
"""Plausible ball speed bound [m/s]: the 6.5 m/s kick limit with its noise, plus a robot's
push (≤ 3 m/s) with restitution."""
STUCK_TIME = 2.0
"""Longest the ball may rest at a robot without a capture [s]."""
TOUCHING = 0.005
"""A ball this close [m] to a robot's shape counts as touching it (for ``ball_stuck``)."""

INVARIANTS = (
    "obs_space",
    "mask_empty",
    "reward",
    "not_finite",
    "ball_speed",
    "robot_overlap",
    "ball_in_robot",
    "ball_stuck",
    "ball_outside",
)

NOISY = "pass_3v2_noisy"
"""The extra job: pass_3v2 with observation noise and latency."""
JOBS: Mapping[str, tuple[str, dict[str, Any], float]] = {
    # name: (scenario, overrides, share of the frames)
    "pass_3v2": ("pass_3v2", {}, 0.15),
    "keepaway_3v2": ("keepaway_3v2", {}, 0.15),
    "attack_4v3": ("attack_4v3", {}, 0.15),
    "freekick_4v4": ("freekick_4v4", {}, 0.15),
    "game_6v6": ("game_6v6", {}, 0.15),
    "game_11v11": ("game_11v11", {}, 0.1),
    NOISY: (
        "pass_3v2",
        {
            "obs_noise_position": 0.01,
            "obs_noise_velocity": 0.1,
            "obs_noise_angle": 0.02,
            "obs_latency": 0.05,
        },
        0.15,
    ),
}
CHUNK_FRAMES = 5_000
"""Frames per job chunk (the unit of work of a process; fixed, so results do not depend on
the number of processes)."""


# ----------------------------------------------------------------------------- geometry
def robot_ball_overlap(
    robot_pos: np.ndarray,
    orientation: np.ndarray,
    ball: np.ndarray,
    center_to_dribbler: float | np.ndarray,
) -> np.ndarray:
    """(n,) how deep [m] the ball (centre ``ball`` (2,)) reaches into each robot's shape.

    The shape is the circle of radius ROBOT_RADIUS cut by the dribbler chord at
    ``center_to_dribbler`` (scalar or (n,)); exact distance to that convex set. Negative values
    are the gap between ball and shape.
    """
    rel = ball - robot_pos
    c, s = np.cos(orientation), np.sin(orientation)
    x = c * rel[:, 0] + s * rel[:, 1]  # along the robot's heading
    y = -s * rel[:, 0] + c * rel[:, 1]
    r = np.hypot(x, y)
    d = center_to_dribbler
    h = np.sqrt(ROBOT_RADIUS**2 - d**2)
    inside = (r <= ROBOT_RADIUS) & (x <= d)
    inside_sdf = np.maximum(r - ROBOT_RADIUS, x - d)
    front = (x >= d) & (np.abs(y) <= h)
    on_arc = (x * h <= d * np.abs(y)) & ~front  # direction hits the arc, not the chord
    corner = np.hypot(x - d, np.abs(y) - h)
    outside = np.where(front, x - d, np.where(on_arc, r - ROBOT_RADIUS, corner))
    distance = np.where(inside, inside_sdf, outside)
    out: np.ndarray = BALL_RADIUS - distance
    return out


@functools.cache
def _boundary_samples(d: float, n_arc: int = 40, n_chord: int = 8) -> np.ndarray:
    """(k, 2) points on the outline of a robot (circle cut at ``d``), robot frame."""
    cut = np.arccos(d / ROBOT_RADIUS)
    a = np.linspace(cut, 2 * np.pi - cut, n_arc)
    h = np.sqrt(ROBOT_RADIUS**2 - d**2)
    arc = ROBOT_RADIUS * np.column_stack([np.cos(a), np.sin(a)])
    chord = np.column_stack([np.full(n_chord, d), np.linspace(-h, h, n_chord)])
    return np.concatenate([arc, chord])


def robot_robot_overlap(pos: np.ndarray, ori: np.ndarray, d: np.ndarray) -> float:
    """Deepest overlap [m] between any two robots (outlines sampled every ~1.3 cm; inside a
    robot the signed distance max(|p| - R, x - d) is exact). 0 if no two robots are closer
    than 2 R."""
    diff = pos[:, None, :] - pos[None, :, :]
    close = (diff[..., 0] ** 2 + diff[..., 1] ** 2) < (2 * ROBOT_RADIUS) ** 2
    np.fill_diagonal(close, False)
    deepest = 0.0
    for i, j in zip(*np.nonzero(close), strict=True):
        c, s = np.cos(ori[i]), np.sin(ori[i])
        world = pos[i] + _boundary_samples(float(d[i])) @ np.array([[c, s], [-s, c]])
        rel = world - pos[j]
        cj, sj = np.cos(ori[j]), np.sin(ori[j])
        x = cj * rel[:, 0] + sj * rel[:, 1]
        y = -sj * rel[:, 0] + cj * rel[:, 1]
        sdf = np.maximum(np.hypot(x, y) - ROBOT_RADIUS, x - d[j])
        deepest = max(deepest, float(-sdf.min()))
    return deepest


# ----------------------------------------------------------------------------- checking
@dataclass
class Tally:
    """Counts of one run (or a merge of runs)."""

    frames: dict[str, int] = field(default_factory=dict)
    episodes: dict[str, int] = field(default_factory=dict)
    steps: dict[str, int] = field(default_factory=dict)
    violations: dict[str, int] = field(default_factory=lambda: dict.fromkeys(INVARIANTS, 0))
    first: dict[str, dict[str, Any]] = field(default_factory=dict)
    """invariant → where it first happened (job, scenario, seed, step, frame, detail)."""

    def merge(self, other: Tally) -> None:
        for mine, theirs in (
            (self.frames, other.frames),
            (self.episodes, other.episodes),
            (self.steps, other.steps),
            (self.violations, other.violations),
        ):
            for key, value in theirs.items():
                mine[key] = mine.get(key, 0) + value
        for key, where in other.first.items():
            self.first.setdefault(key, where)

    @property
    def total_frames(self) -> int:
        return sum(self.frames.values())

    @property
    def total_violations(self) -> int:
        return sum(self.violations.values())

    def as_dict(self) -> dict[str, Any]:
        return {
            "frames": self.frames,
            "episodes": self.episodes,
            "decision_steps": self.steps,
            "total_frames": self.total_frames,
            "violations": self.violations,
            "first": self.first,
        }


class EpisodeChecker:
    """Wraps one env's simulator so that every physics frame is checked (see module doc)."""

    def __init__(self, env: Any, job: str, seed: int, tally: Tally) -> None:
        self.env = env
        self.job = job
        self.seed = seed
        self.tally = tally
        self.step = 0
        self.frame = 0
        self.stuck_frames = 0
        sim = env._sim  # the soak inspects the simulator directly
        cfg = sim.config
        self.sim = sim
        self.n_blue = env.config.n_blue
        self.d = np.where(
            np.arange(env.config.n_blue + env.config.n_yellow) < env.config.n_blue,
            cfg.blue_limits.center_to_dribbler,
            cfg.yellow_limits.center_to_dribbler,
        )
        self.low = cfg.ball.max_interceptable_height
        self.walls = env.field.rect_with_boundary.with_margin(-BALL_RADIUS + 1e-3)
        self.stuck_limit = round(STUCK_TIME / cfg.frame_dt)
        original: Callable[[np.random.Generator], list[Any]] = type(sim).step

        def checked_step(rng: np.random.Generator) -> list[Any]:
            events = original(sim, rng)
            self.frame += 1
            self.check_frame(events)
            return events

        sim.step = checked_step

    def violate(self, name: str, detail: str) -> None:
        self.tally.violations[name] += 1
        self.tally.first.setdefault(
            name,
            {
                "job": self.job,
                "scenario": self.env.config.name,
                "seed": self.seed,
                "step": self.step,
                "frame": self.frame,
                "time": round(float(self.sim.time), 4),
                "detail": detail,
            },
        )

    def check_frame(self, events: Sequence[Any]) -> None:
        sim = self.sim
        ball3 = sim.ball_pos3
        vel3 = sim.ball_vel3
        pos = np.concatenate([sim.robot_pos("blue"), sim.robot_pos("yellow")])
        ori = np.concatenate([sim.robot_orientation("blue"), sim.robot_orientation("yellow")])
        if not (np.all(np.isfinite(ball3)) and np.all(np.isfinite(vel3))) or not (
            np.all(np.isfinite(pos)) and np.all(np.isfinite(ori))
        ):
            self.violate("not_finite", f"ball {ball3} {vel3}")
            return
        speed = float(np.linalg.norm(vel3))
        if speed > MAX_BALL_SPEED:
            self.violate("ball_speed", f"{speed:.2f} m/s")
        if not bool(self.walls.contains(ball3[:2])):
            self.violate("ball_outside", f"outside the walls at {ball3[:2]}")
        if pos.shape[0] > 1:
            depth = robot_robot_overlap(pos, ori, self.d)
            if depth > TOLERANCE:
                self.violate("robot_overlap", f"{depth:.4f} m")
        held = sim.possession is not None
        touching = False
        if pos.shape[0] and ball3[2] <= self.low:
            over = robot_ball_overlap(pos, ori, ball3[:2], self.d)
            deepest = float(over.max())
            if deepest > TOLERANCE:
                g = int(over.argmax())
                self.violate("ball_in_robot", f"{deepest:.4f} m inside robot {g} at {ball3}")
            touching = deepest > -TOUCHING
        at_rest = ball3[2] == 0.0 and speed < 0.01 and not held
        if at_rest and touching and not any(e.kind in ("capture", "kick") for e in events):
            self.stuck_frames += 1
            if self.stuck_frames == self.stuck_limit + 1:
                self.violate("ball_stuck", f"at rest at a robot for > {STUCK_TIME} s at {ball3}")
        else:
            self.stuck_frames = 0

    def check_step(
        self,
        observations: Mapping[str, Any],
        rewards: Mapping[str, float],
        done: bool,
    ) -> None:
        env = self.env
        for agent, obs in observations.items():
            if not env.observation_space(agent).contains(obs) or not np.all(
                np.isfinite(obs["observation"])
            ):
                self.violate("obs_space", f"observation of {agent}")
            if not np.any(obs["action_mask"]):
                self.violate("mask_empty", f"mask of {agent}")
        if not all(math.isfinite(float(r)) for r in rewards.values()):
            self.violate("reward", f"{dict(rewards)}")
        if not done:
            ball = self.sim.ball_pos3[:2]
            fld = env.field
            in_goal = abs(ball[0]) > fld.half_length and abs(ball[1]) < fld.goal_width / 2
            inside = abs(ball[0]) <= fld.half_length + BALL_RADIUS and abs(ball[1]) <= (
                fld.half_width + BALL_RADIUS
            )
            if not inside and not in_goal:
                self.violate("ball_outside", f"episode goes on with the ball out at {ball}")


def play_episode(env: Any, job: str, seed: int, tally: Tally, max_frames: int) -> int:
    """One episode from ``seed`` (reset and actions), checked; returns its physics frames
    (it stops early, as truncated, after ``max_frames``)."""
    observations, _ = env.reset(seed=seed)
    agent = RandomAgent(rng=np.random.default_rng(seed))
    checker = EpisodeChecker(env, job, seed, tally)
    checker.check_step(observations, {}, False)
    try:
        while env.agents and checker.frame < max_frames:
            checker.step += 1
            actions = {a: agent.act(observations[a]) for a in env.agents}
            observations, rewards, _, _, _ = env.step(actions)
            done = not env.agents
            checker.check_step(observations, rewards, done)
    finally:
        del env._sim.step  # back to the class's method
    tally.steps[job] = tally.steps.get(job, 0) + checker.step
    return checker.frame


def run_chunk(task: tuple[str, int, int]) -> Tally:
    """Play job ``name`` from episode seed ``first_seed`` for about ``frames`` frames."""
    name, first_seed, frames = task
    scenario, overrides, _ = JOBS[name]
    env = ssl_env.parallel_env(scenario, **overrides)
    tally = Tally()
    done = 0
    seed = first_seed
    episodes = 0
    while done < frames:
        done += play_episode(env, name, seed, tally, frames - done)
        seed += 1
        episodes += 1
    tally.frames[name] = done
    tally.episodes[name] = episodes
    return tally


def plan(total_frames: int, seed: int, jobs: Sequence[str]) -> list[tuple[str, int, int]]:
    """The chunks (job, first episode seed, frames) of a run; independent of the processes.

    Chunk ``k`` of the job at position ``i`` in :data:`JOBS` seeds its episodes from
    ``seed * 10**9 + i * 10**7 + k * 10**4`` on (a chunk plays fewer than 10**4 episodes)."""
    if seed < 0:
        raise ValueError(f"--seed must be >= 0, got {seed}")
    shares = {j: JOBS[j][2] for j in jobs}
    norm = sum(shares.values())
    per_job: list[list[tuple[str, int, int]]] = []
    for index, job in enumerate(JOBS):
        if job not in shares:
            continue
        frames = max(1, round(total_frames * shares[job] / norm))
        chunks = []
        k = 0
        while frames > 0:
            n = min(CHUNK_FRAMES, frames)
            chunks.append((job, seed * 10**9 + index * 10**7 + k * 10**4, n))
            frames -= n
            k += 1
        per_job.append(chunks)
    # round robin over the jobs, so that a run stopped early has covered every job alike
    longest = max(len(c) for c in per_job)
    return [c[k] for k in range(longest) for c in per_job if k < len(c)]


def soak(
    total_frames: int,
    seed: int = 0,
    processes: int = 1,
    jobs: Sequence[str] | None = None,
    verbose: bool = False,
) -> Tally:
    """Run the soak (module doc) with ``total_frames`` physics frames over ``jobs`` (default
    all of :data:`JOBS`) in ``processes`` worker processes; returns the merged tally.
    ``verbose`` prints a line per finished chunk."""
    if total_frames < 1:
        raise ValueError(f"--frames must be >= 1, got {total_frames}")
    if processes < 1:
        raise ValueError(f"--processes must be >= 1, got {processes}")
    names = list(JOBS) if jobs is None else list(jobs)
    unknown = sorted(set(names) - set(JOBS))
    if unknown:
        raise ValueError(f"unknown job(s) {unknown}; accepted: {list(JOBS)}")
    tasks = plan(total_frames, seed, names)
    tally = Tally()
    start = time.perf_counter()

    def progress(done: int, result: Tally) -> None:
        if verbose:
            print(
                f"[{time.perf_counter() - start:7.0f} s] chunk {done}/{len(tasks)} "
                f"{tasks[done - 1][0]}: {result.total_frames} frames, "
                f"{result.total_violations} violations {sorted(result.first)}",
                flush=True,
            )

    if processes == 1:
        results = []
        for task in tasks:
            results.append(run_chunk(task))
            progress(len(results), results[-1])
    else:
        with multiprocessing.get_context("spawn").Pool(processes) as pool:
            results = []
            for result in pool.imap(run_chunk, tasks, chunksize=1):
                results.append(result)
                progress(len(results), result)
    for result in results:  # in task order: the first violations do not depend on timing
        tally.merge(result)
    return tally


def replay(job: str, seed: int) -> Tally:
    """Play the one episode ``seed`` of ``job`` (a name in :data:`JOBS`), checked."""
    if job not in JOBS:
        raise ValueError(f"unknown job {job!r}; accepted: {list(JOBS)}")
    scenario, overrides, _ = JOBS[job]
    env = ssl_env.parallel_env(scenario, **overrides)
    tally = Tally()
    tally.frames[job] = play_episode(env, job, seed, tally, 10**9)
    tally.episodes[job] = 1
    return tally


def report(tally: Tally, seconds: float) -> str:
    lines = [f"{'job':<16} {'frames':>10} {'episodes':>9} {'steps':>9}"]
    for job in tally.frames:
        lines.append(
            f"{job:<16} {tally.frames[job]:>10} {tally.episodes.get(job, 0):>9} "
            f"{tally.steps.get(job, 0):>9}"
        )
    game_h = tally.total_frames / 60.0 / 3600.0
    lines.append(
        f"total {tally.total_frames} frames ({game_h:.2f} h of game time) in {seconds:.0f} s"
    )
    for name in INVARIANTS:
        count = tally.violations[name]
        where = tally.first.get(name)
        lines.append(f"{name:<14} {count:>8}" + (f"  first: {where}" if where else ""))
    lines.append(f"violations: {tally.total_violations}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--frames", type=int, default=50_000, help="physics frames in total")
    parser.add_argument("--seed", type=int, default=0, help="run seed (>= 0)")
    parser.add_argument("--processes", type=int, default=1, help="worker processes")
    parser.add_argument("--jobs", nargs="+", default=None, help=f"subset of {list(JOBS)}")
    parser.add_argument(
        "--replay", nargs=2, metavar=("JOB", "SEED"), help="replay one episode of a job"
    )
    parser.add_argument("--json", type=Path, default=None, help="write the tally as JSON here")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    try:
        if args.replay:
            tally = replay(args.replay[0], int(args.replay[1]))
        else:
            tally = soak(args.frames, args.seed, args.processes, args.jobs, verbose=True)
    except ValueError as exc:
        parser.error(str(exc))
    seconds = time.perf_counter() - start
    print(report(tally, seconds))
    if args.json is not None:
        data = tally.as_dict() | {"seconds": round(seconds, 1), "argv": list(argv or sys.argv)}
        args.json.write_text(json.dumps(data, indent=2, default=str))
    return 0 if tally.total_violations == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main())
