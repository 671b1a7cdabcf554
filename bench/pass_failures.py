"""Why do passes fail? Play a team on pass_3v2 and classify every pass it kicks.

For each agent (``heuristic``, ``random``) the script plays the given seeds and records, for
every pass kicked (a ``kick`` event of a robot executing a pass task), the decision that chose it
(phase, whether it was the selector's pass, its six scores, kick type, receive mode, planned
duration / speeds / preparation time), its INTERCEPTION score re-rated on the world of the frame
before the kick (``interception_at_kick``, no preparation left), and what the ball and robots did
until the pass ended: who touched the ball first, when, where and with which profile, how fast
the ball was, where the receiver was when the ball arrived and how it faced, when it reached its
target. Every pass gets one *class*:

* completed (as ``info["stats"]`` counts them: a teammate other than the kicker gets the ball):
  ``success`` (the intended receiver), ``wrong_receiver``, ``redirect`` (one-touch by the
  receiver), ``completed_then_lost``;
* failed: ``intercepted_keeper`` / ``intercepted_defender`` (first opponent touch; suffix
  ``_after_receiver_touch`` when the ball bounced off the receiver first), ``goal``, ``out``
  (ball out of the field or the region), ``timeout`` / ``timeout_after_receiver_touch`` (the
  ball stopped with nobody on it), ``episode_end`` (still rolling at the time limit: its
  outcome is unknown, yet the env counts it as a failed attempt).

    .venv/bin/python bench/pass_failures.py --seeds 5000 --episodes 300 --out out/pass_failures.json

Prints a table per agent and the rate with a Wilson interval; the raw records go to ``--out``.
``--markers {none,roles,all}`` flags opponents as reacting during our preparation (see
:func:`flag_markers`); ``--skill KEY=VALUE`` sets our robots' default ``SkillConfig`` fields
(A/B of a skill change).

Findings (2026-12-13, seeds 5000-5299): heuristic 0.826 [0.795, 0.853] of 661 passes, random
0.842 [0.817, 0.864] of 929. 84 % of the heuristic's 115 failures are interceptions by the
field defender, none by the keeper; the intercepted passes were rated 0.79 when chosen and 0.29
at the kick 0.1-0.3 s later, because the scripted opponents react during our preparation and
the rater assumes that only of man-to-man markers, of which the env flags none. With
``--markers all``: heuristic 0.898 [0.878, 0.916], random 0.859 [0.836, 0.879].
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import ssl_env
from agents import HeuristicAgent, RandomAgent
from heuristics.passes import Pass, PassBatch, ReceiveMode
from heuristics.pipeline import RATING_ORDER
from heuristics.rating.context import RatingContext
from heuristics.rating.interception import interception_scores
from ssl_env import skills
from ssl_env.actions import IntentKind, decode_action
from ssl_env.behaviours import TaskKind
from train.stats import wilson_interval

RATING_NAMES = tuple(r.name.lower() for r in RATING_ORDER)


class PassRecorder:
    """Hooks into one env instance (wraps its ``_account``) and records passes frame by frame.

    Only reads the env's state; nothing is changed. Records are plain dicts (see module docs).
    """

    def __init__(self, env: Any) -> None:
        self.env = env
        self.passes: list[dict[str, Any]] = []
        self.decisions: dict[int, dict[str, Any]] = {}
        self._current: dict[str, Any] | None = None
        self._world: Any = None
        original = env._account

        def account(events: list[Any], tally: Any) -> bool:
            self._before(events)
            gained: bool = original(events, tally)
            self._after(events)
            self._world = self._snapshot()
            return gained

        env._account = account

    # --------------------------------------------------------------- decisions
    def note_decision(self, actions: Mapping[str, int], infos: Mapping[str, Any]) -> None:
        """Before ``env.step(actions)``: remember the pass each carrier chose (with its scores)."""
        env = self.env
        d = env._decision
        output = d.output
        for agent, action in actions.items():
            i = env.possible_agents.index(agent)
            if d.carrier != i or not d.free[i]:
                continue
            intent = decode_action(int(action), d.slots[i])
            if intent.kind is not IntentKind.PASS or output is None:
                continue
            p = int(intent.pass_index)
            batch = output.batch
            scores = np.asarray(output.score_array)[p]
            self.decisions[i] = {
                "decision_time": float(env._sim_time),
                "pass_index": p,
                "selected": output.selected is not None and p == int(output.selected),
                "phase": output.selected_phase if p == output.selected else None,
                "n_candidates": len(batch),
                "scores": {n: float(s) for n, s in zip(RATING_NAMES, scores, strict=True)},
                "redirect": bool(batch.redirect[p]),
                "planned_source": [float(v) for v in batch.source[p]],
            }

    def _snapshot(self) -> Any:
        env = self.env
        sim, referee = env._sim, env._referee
        return sim.world_state(
            "blue",
            referee.game_state("blue"),
            our_keeper=env._blue_keeper,
            their_keeper=env._yellow_keeper,
        )

    def _rerate(self, plan: Pass, shooter: int) -> float | None:
        """INTERCEPTION of the planned pass rated on the world of the frame before the kick
        (no preparation time left): what the rater would have said at the kick."""
        world = self._world
        if world is None:
            return None
        world = world.replace(ball_handler=shooter)
        cfg = self.env._pipeline.config
        ctx = RatingContext.build(world, cfg.rating, None, ball=cfg.ball)
        batch = PassBatch.from_passes([dataclasses.replace(plan, preparation_time=0.0)])
        return float(interception_scores(batch, ctx)[0])

    # --------------------------------------------------------------- frames
    def _before(self, events: list[Any]) -> None:
        env = self.env
        for ev in events:
            if ev.kind == "kick" and ev.team == "blue" and ev.robot is not None:
                task = env._ep.tasks[ev.robot]
                if task.kind is TaskKind.PASS:
                    self._open(ev, task)

    def _open(self, ev: Any, task: Any) -> None:
        env = self.env
        plan = env._ep.ledger.plans.get(ev.robot)
        decision = self.decisions.pop(ev.robot, {})
        rec: dict[str, Any] = {
            "seed": self.seed,
            "kick_time": float(ev.time),
            "shooter": int(ev.robot),
            "receiver": int(task.receiver),
            "target": [float(task.target[0]), float(task.target[1])],
            "kick": task.kick.name,
            "commanded_speed": float(task.speed),
            "actual_speed": float(ev.details.get("speed", float("nan"))),
            "kick_direction_error": None,
            "kick_pos": [float(ev.position[0]), float(ev.position[1])],
            **decision,
            "frames": [],
            "touches": [],
        }
        if plan is not None:
            rec.update(
                duration=float(plan.duration),
                receiving_speed=float(plan.receiving_speed),
                plan_kick_speed=float(plan.kick_speed),
                receive_mode=ReceiveMode(plan.receive_mode).name,
                preparation_time=float(plan.preparation_time),
                source=[float(plan.source[0]), float(plan.source[1])],
            )
            want = math.atan2(plan.target[1] - ev.position[1], plan.target[0] - ev.position[0])
            got = float(ev.details.get("direction", want))
            rec["kick_direction_error"] = math.remainder(got - want, 2 * math.pi)
            rec["interception_at_kick"] = self._rerate(plan, int(ev.robot))
        rec["roles"] = list(env._ep.opponents.roles)
        sim = env._sim
        rec["receiver_start"] = [float(v) for v in sim.robot_pos("blue")[task.receiver]]
        rec["yellow_start"] = sim.robot_pos("yellow").tolist()
        self._current = rec

    def _after(self, events: list[Any]) -> None:
        rec = self._current
        if rec is None:
            return
        env = self.env
        sim = env._sim
        t = float(sim.time)
        for ev in events:
            if ev.kind in ("touch", "capture", "pass_received", "interception") and ev.team:
                own_kick = ev.kind == "touch" and ev.team == "blue" and ev.robot == rec["shooter"]
                if own_kick and t - rec["kick_time"] < 0.1:
                    continue  # the kicker's own contact while the ball leaves the dribbler
                rec["touches"].append(
                    {
                        "kind": ev.kind,
                        "team": ev.team,
                        "robot": ev.robot,
                        "time": float(ev.time),
                        "pos": [float(ev.position[0]), float(ev.position[1])],
                        "redirect": bool(ev.details.get("redirect", False)),
                    }
                )
        r = rec["receiver"]
        rec["frames"].append(
            {
                "t": t,
                "ball": sim.ball_pos3.tolist(),
                "ball_vel": sim.ball_vel3.tolist(),
                "receiver": sim.robot_pos("blue")[r].tolist(),
                "receiver_theta": float(sim.robot_orientation("blue")[r]),
                "yellow": sim.robot_pos("yellow").tolist(),
            }
        )
        if env._ep.ledger.ongoing is None or env._ep.ledger.terminal:
            self._close()

    def _close(self) -> None:
        rec, self._current = self._current, None
        if rec is None:
            return
        env = self.env
        rec["end_time"] = float(env._sim.time)
        rec["end_reason"] = env._ep.ledger.end_reason
        self.passes.append(rec)

    def finish_episode(self) -> None:
        """After the episode: a pass still in flight ends as ``episode_end``."""
        if self._current is not None:
            self._current["still_live"] = True
            self._close()
        self.decisions.clear()

    seed: int = -1


# ------------------------------------------------------------------------------- analysis
def _first(touches: Sequence[Mapping[str, Any]], pred: Any) -> Mapping[str, Any] | None:
    return next((x for x in touches if pred(x)), None)


def analyse(rec: dict[str, Any], keeper: int | None, field: Any) -> dict[str, Any]:
    """Derived facts and the class of one recorded pass (module docs)."""
    frames = rec.pop("frames")
    touches = rec["touches"]
    r = rec["receiver"]
    target = np.array(rec["target"])
    ts = np.array([f["t"] for f in frames]) if frames else np.zeros(0)
    ball = np.array([f["ball"] for f in frames]).reshape(-1, 3)
    bvel = np.array([f["ball_vel"] for f in frames]).reshape(-1, 3)
    recv = np.array([f["receiver"] for f in frames]).reshape(-1, 2)
    yellow = np.array([f["yellow"] for f in frames]) if frames else np.zeros((0, 0, 2))
    out: dict[str, Any] = {}
    kick_t = rec["kick_time"]
    duration = rec.get("duration")
    # receiver arrival at the target (first frame within 0.1 m) vs the planned ball arrival
    if len(ts):
        d_recv = np.hypot(*(recv - target).T)
        near = np.flatnonzero(d_recv < 0.1)
        out["receiver_at_target_dt"] = float(ts[near[0]] - kick_t) if near.size else None
        out["receiver_dist_at_kick"] = float(np.hypot(*(np.array(rec["receiver_start"]) - target)))
        if duration is not None:
            k = int(np.argmin(np.abs(ts - (kick_t + duration))))
            out["receiver_dist_at_eta"] = (
                float(d_recv[k]) if abs(ts[k] - kick_t - duration) < 0.05 else None
            )
        # the ball's closest approach to the receiver and its speed there
        d_ball = np.hypot(*(ball[:, :2] - recv).T)
        k = int(np.argmin(d_ball))
        out["ball_receiver_min_dist"] = float(d_ball[k])
        out["ball_speed_at_receiver"] = float(np.hypot(*bvel[k, :2]))
        out["ball_z_at_receiver"] = float(ball[k, 2])
        out["ball_at_receiver_dt"] = float(ts[k] - kick_t)
        heading = math.atan2(ball[k, 1] - recv[k, 1], ball[k, 0] - recv[k, 0])
        out["receiver_facing_error"] = abs(
            math.remainder(frames[k]["receiver_theta"] - heading, 2 * math.pi)
        )
        # ball distance to the target line end: how far it is from target when it stops
        out["ball_end"] = ball[-1, :2].tolist()
        out["ball_end_to_target"] = float(np.hypot(*(ball[-1, :2] - target)))
        if yellow.size:
            dy = np.hypot(*(ball[:, None, :2] - yellow).transpose(2, 0, 1))
            out["yellow_min_dist"] = dy.min(axis=0).tolist()
    opp = _first(touches, lambda x: x["team"] == "yellow")
    mate = _first(
        touches, lambda x: x["team"] == "blue" and x["kind"] in ("capture", "pass_received")
    )
    recv_touch = _first(touches, lambda x: x["team"] == "blue" and x["robot"] == r)
    if opp is not None:
        who = "keeper" if keeper is not None and opp["robot"] == keeper else "defender"
        cls = f"intercepted_{who}"
        if recv_touch is not None and recv_touch["time"] < opp["time"]:
            cls += "_after_receiver_touch"
        out["interceptor_dt"] = float(opp["time"] - kick_t)
        out["interceptor_role"] = rec["roles"][opp["robot"]]
        out["interceptor_dist_at_kick"] = float(
            np.hypot(*(np.array(rec["yellow_start"][opp["robot"]]) - np.array(opp["pos"])))
        )
        out["interception_pos"] = opp["pos"]
        p = np.array(opp["pos"])[None]
        out["interception_in_penalty_area"] = bool(field.in_their_penalty_area(p)[0])
        if len(ts):
            k = int(np.argmin(np.abs(ts - opp["time"])))
            out["receiver_to_target_at_interception"] = float(np.hypot(*(recv[k] - target)))
            out["receiver_to_ball_at_interception"] = float(np.hypot(*(recv[k] - ball[k, :2])))
            out["ball_speed_at_interception"] = float(np.hypot(*bvel[k, :2]))
            span = float(np.hypot(*(target - np.array(rec["kick_pos"]))))
            along = float(np.hypot(*(np.array(opp["pos"]) - np.array(rec["kick_pos"]))))
            out["interception_fraction"] = along / max(span, 1e-9)
        if mate is not None and mate["time"] < opp["time"]:
            cls = "completed_then_lost"
    elif mate is not None:
        if mate["kind"] == "pass_received" and mate.get("redirect"):
            cls = "redirect"
        elif mate["robot"] != r:
            cls = "wrong_receiver"
        else:
            cls = "success"
    elif rec.get("end_reason") in ("goal",):
        cls = "goal"
    elif rec.get("end_reason") in ("ball_out", "left_region"):
        cls = "out"
    elif rec.get("still_live"):
        cls = "episode_end"
    else:
        cls = "timeout"
    if cls == "timeout" and recv_touch is not None:
        cls = "timeout_after_receiver_touch"
    out["class"] = cls
    out["completed"] = cls in ("success", "wrong_receiver", "redirect", "completed_then_lost")
    out["receiver_touched"] = recv_touch is not None
    if recv_touch is not None:
        out["receiver_touch_kind"] = recv_touch["kind"]
    return {**rec, **out}


# ------------------------------------------------------------------------------- playing
def flag_markers(env: Any, which: str) -> None:
    """Experiment: tell the pass pipeline which opponents react during our preparation.

    The env hands the pipeline ``their_markers`` all ``False`` (nobody is classified as a
    man-to-man marker), so the INTERCEPTION rater assumes every opponent keeps its velocity
    during our preparation time (spec §9.3). ``which``: ``"none"`` (the env as it is),
    ``"roles"`` (robots playing the ``marker`` profile), ``"all"`` (every opponent but the
    keeper: the scripted interceptor, marker and zone profiles all react at once). Wraps the
    env's pipeline instance; nothing else changes.
    """
    if which == "none":
        return
    pipeline = env._pipeline
    original = pipeline.run

    def run(world: Any, *args: Any, **kwargs: Any) -> Any:
        roles = env._ep.opponents.roles
        if which == "roles":
            mask = np.array([r == "marker" for r in roles])
        else:
            mask = np.array([r != "keeper" for r in roles])
        return original(world.replace(their_markers=mask), *args, **kwargs)

    pipeline.run = run


@dataclasses.dataclass
class PlayResult:
    """Analysed pass records of one agent and the env's own pass counters (``info["stats"]``,
    summed over the episodes), which the records must reproduce."""

    records: list[dict[str, Any]]
    attempted: int
    completed: int


def play(
    agent_name: str, seeds: Sequence[int], markers: str = "none", **overrides: Any
) -> PlayResult:
    """Play ``agent_name`` (``heuristic`` or ``random``) on pass_3v2 with every seed."""
    if agent_name not in ("heuristic", "random"):
        raise ValueError(f"agent must be 'heuristic' or 'random', got {agent_name!r}")
    env = ssl_env.parallel_env("pass_3v2", **overrides)
    flag_markers(env, markers)
    recorder = PassRecorder(env)
    n_actions = int(env.config.n_actions)
    agent: Any = (
        HeuristicAgent.for_env(env) if agent_name == "heuristic" else RandomAgent(n_actions)
    )
    keeper = env._yellow_keeper
    records: list[dict[str, Any]] = []
    attempts = completed = 0
    for seed in seeds:
        if isinstance(agent, RandomAgent):
            agent.reseed(seed)
        recorder.seed = seed
        obs, infos = env.reset(seed=seed)
        last_info: Mapping[str, Any] = {}
        while env.agents:
            actions = {a: agent.act(obs[a], infos[a]) for a in env.agents}
            recorder.note_decision(actions, infos)
            obs, _, _, _, infos = env.step(actions)
            if infos:
                last_info = next(iter(infos.values()))
        recorder.finish_episode()
        attempts += int(last_info["stats"]["passes_attempted"])
        completed += int(last_info["stats"]["passes_completed"])
    for rec in recorder.passes:
        records.append(analyse(rec, keeper, env.field))
    n_ok = sum(r["completed"] for r in records)
    if (n_ok, len(records)) != (completed, attempts):
        print(
            f"[{agent_name}] note: recorder {n_ok}/{len(records)} vs env stats "
            f"{completed}/{attempts}",
            file=sys.stderr,
        )
    return PlayResult(records, attempts, completed)


def _fmt(x: float | None, spec: str = ".2f") -> str:
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def report(name: str, records: list[dict[str, Any]], n_episodes: int) -> None:
    """Print the class table and a few per-class means."""
    n = len(records)
    ok = sum(r["completed"] for r in records)
    w = wilson_interval(ok, n) if n else None
    rate = f"{ok / n:.3f} [{w.ci_low:.3f}, {w.ci_high:.3f}]" if w is not None else "–"
    print(f"\n## {name}: {n} passes in {n_episodes} episodes, completed {ok} → {rate}")
    counts = Counter(r["class"] for r in records)
    print(
        "| class | n | share | kick S/C | redirect | phase (selected) | mean I score | "
        "ball speed at recv | recv at target − ETA [s] |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for cls, c in counts.most_common():
        rs = [r for r in records if r["class"] == cls]
        chips = sum(r["kick"] == "CHIP" for r in rs)
        redir = sum(bool(r.get("redirect")) for r in rs)
        phases = Counter(str(r.get("phase")) for r in rs)
        inter = [r["scores"]["interception"] for r in rs if "scores" in r]
        speed = [r["ball_speed_at_receiver"] for r in rs if "ball_speed_at_receiver" in r]
        late = [
            r["receiver_at_target_dt"] - r["duration"]
            for r in rs
            if r.get("receiver_at_target_dt") is not None and r.get("duration") is not None
        ]
        print(
            f"| {cls} | {c} | {c / n:.3f} | {c - chips}/{chips} | {redir} | "
            f"{', '.join(f'{k}:{v}' for k, v in phases.most_common())} | "
            f"{_fmt(float(np.mean(inter)) if inter else None)} | "
            f"{_fmt(float(np.mean(speed)) if speed else None)} | "
            f"{_fmt(float(np.median(late)) if late else None)} (n={len(late)}) |"
        )


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--seeds", type=int, default=5000, help="first seed")
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--agents", nargs="+", default=["heuristic", "random"])
    parser.add_argument("--out", type=Path, default=None, help="JSON file for the raw records")
    parser.add_argument(
        "--markers",
        choices=("none", "roles", "all"),
        default="none",
        help="experiment: opponents flagged as reacting during our preparation (flag_markers)",
    )
    parser.add_argument(
        "--skill",
        nargs="*",
        default=[],
        help="A/B experiment: default SkillConfig fields KEY=VALUE for our robots' skills "
        "(e.g. receive_area_margin=0.1, the value before the fix)",
    )
    parser.add_argument(
        "--override", nargs="*", default=[], help="scenario overrides KEY=VALUE (JSON values)"
    )
    args = parser.parse_args(argv)
    overrides = {k: json.loads(v) for k, v in (o.split("=", 1) for o in args.override)}
    if args.skill:
        values = {k: float(v) for k, v in (o.split("=", 1) for o in args.skill)}
        # every skill call without an explicit config reads this module default
        skills._DEFAULT = skills.SkillConfig(**values)
    seeds = range(args.seeds, args.seeds + args.episodes)
    everything: dict[str, list[dict[str, Any]]] = {}
    for name in args.agents:
        t0 = time.perf_counter()
        records = play(name, seeds, args.markers, **overrides).records
        report(name, records, len(seeds))
        print(f"({time.perf_counter() - t0:.1f} s)")
        everything[name] = records
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(everything, indent=1, default=str))
        print(f"records: {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
