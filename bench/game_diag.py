"""Why does the TIGERs team play games badly? Per-pass and per-episode diagnosis on game_6v6.

Blue plays the heuristic (TIGERs) team; yellow is ``--opponents`` (``heuristic``: the TIGERs
team mirrored, ``scripted``: the scripted profiles). Kick-offs alternate by seed parity (even
seed: blue kicks off), episodes are ``--time`` s long. Everything is read from the env's
infos and internals; nothing in the env is changed.

Per blue pass (:class:`bench.pass_failures.PassRecorder` and :func:`~bench.pass_failures.analyse`,
plus the game context): the game state and the must-play reason at the decision, the selector
phase, the kick (STRAIGHT/CHIP), the length and the direction (``dx`` > 0: towards yellow's
goal), the INTERCEPTION score when chosen and re-rated at the kick, the time from decision to
kick, the receiver's distance to its target at the kick and whether it got there, and who ended
the pass (class: success, intercepted_*, out, timeout, ...).

Per episode: the carrier's plays that were forced (``must_play``: our restart, our keeper, held
for ``max_hold_time``) with their direction, every shot (direct-shot score at the decision,
distance to yellow's goal, forced or not), possession changes (the team at the dribbler
changes) with where the ball was, goals.

    PYTHONPATH=$PWD python bench/game_diag.py --opponents heuristic --seeds 0 --episodes 10 \
        --out out/game_diag_heuristic.json [--pictures out/game_diag_img --picture-count 4]

``--pictures DIR`` re-plays the first episodes with rendering on and writes, for the first
``--picture-count`` failed blue passes, a strip of rendered frames (decision, kick, +0.5 s,
end) as PNG.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import Counter
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import ssl_env
from bench.pass_failures import PassRecorder, analyse
from ssl_env.actions import IntentKind, decode_action
from ssl_env.behaviours import TaskKind
from train.stats import wilson_interval


class GameRecorder(PassRecorder):
    """:class:`PassRecorder` plus the game context of each decision and the episode events."""

    def __init__(self, env: Any) -> None:
        super().__init__(env)
        self.forced: list[dict[str, Any]] = []
        self.shots: list[dict[str, Any]] = []
        self.changes: list[dict[str, Any]] = []
        self.fouls: list[dict[str, Any]] = []
        self._context: dict[str, Any] = {}
        self.shot_kicks: list[dict[str, Any]] = []
        self._holder_team: str | None = None
        inner = env._account

        def account(events: list[Any], tally: Any) -> bool:
            gained: bool = inner(events, tally)
            self._possession(events)
            return gained

        env._account = account

    def _before(self, events: list[Any]) -> None:
        super()._before(events)
        env = self.env
        for ev in events:
            if (
                ev.kind == "kick"
                and ev.team == "blue"
                and ev.robot is not None
                and env._ep.tasks[ev.robot].kind is TaskKind.SHOOT
            ):
                goal = np.asarray(env.field.their_goal_center, dtype=float)
                self.shot_kicks.append(
                    {
                        "seed": self.seed,
                        "distance": float(np.hypot(*(goal - np.asarray(ev.position)))),
                        "game_state": env._referee.game_state("blue").name,
                    }
                )

    def _possession(self, events: list[Any]) -> None:
        env = self.env
        for ev in events:
            if ev.kind == "foul":
                self.fouls.append(
                    {
                        "seed": self.seed,
                        "team": ev.team,
                        "foul": str(ev.details.get("foul")),
                        "time": float(env._sim_time - env._ep.start_time),
                        "x": float(ev.position[0]),
                    }
                )
        holder = env._sim.possession
        team = None if holder is None else str(holder[0])
        if team is not None and team != self._holder_team:
            if self._holder_team is not None:
                ball = env._sim.ball_xy()
                restart = any(ev.kind == "game_state" for ev in events)
                self.changes.append(
                    {
                        "seed": self.seed,
                        "time": float(env._sim_time - env._ep.start_time),
                        "to": team,
                        "x": float(ball[0]),
                        "y": float(ball[1]),
                        "restart_frame": restart,
                    }
                )
            self._holder_team = team

    def note_decision(self, actions: Mapping[str, int], infos: Mapping[str, Any]) -> None:
        env = self.env
        d = env._decision
        carrier = d.carrier
        if carrier is not None:
            agent = env.possible_agents[carrier]
            if agent in actions and d.free[carrier]:
                self._note_carrier(carrier, int(actions[agent]))
        super().note_decision(actions, infos)
        if carrier is not None and carrier in self.decisions:
            self.decisions[carrier].update(self._context)

    def _note_carrier(self, carrier: int, action: int) -> None:
        env = self.env
        d = env._decision
        state = d.world.game_state
        held = float(env._sim_time - env._ep.held_since)
        reason = None
        if state.is_our_restart:
            reason = "restart_" + state.name.lower()
        elif carrier == env._blue_keeper:
            reason = "keeper"
        elif held >= env._behaviour.max_hold_time:
            reason = "held_too_long"
        output = d.output
        selected = output.selected
        intent = decode_action(action, d.slots[carrier])
        ball = np.asarray(d.world.ball_pos, dtype=float)
        goal = np.asarray(env.field.their_goal_center, dtype=float)
        threshold = float(env.config.shoot_threshold)
        forced = reason is not None and selected is None and d.shoot_score < threshold
        self._context = {
            "game_state": state.name,
            "must_play": reason,
            "forced": bool(forced),
            "held_for": held,
            "episode_time": float(env._sim_time - env._ep.start_time),
        }
        if forced:
            dx = None
            if intent.kind is IntentKind.PASS:
                target = np.asarray(output.batch.target[int(intent.pass_index)], dtype=float)
                dx = float(target[0] - ball[0])
            self.forced.append(
                {
                    "seed": self.seed,
                    "reason": reason,
                    "action": intent.kind.name,
                    "dx": dx,
                    "ball_x": float(ball[0]),
                    "time": self._context["episode_time"],
                }
            )
        if intent.kind is IntentKind.SHOOT:
            self.shots.append(
                {
                    "seed": self.seed,
                    "time": self._context["episode_time"],
                    "score": float(d.shoot_score),
                    "distance": float(np.hypot(*(goal - ball))),
                    "forced": bool(forced),
                    "must_play": reason,
                    "ball": ball.tolist(),
                }
            )

    def finish_episode(self) -> None:
        super().finish_episode()
        self._holder_team = None


def play(
    opponents: str,
    seeds: Sequence[int],
    episode_time: float,
    render: bool = False,
) -> dict[str, Any]:
    """Play every seed; returns the analysed pass records and the per-episode summaries."""
    env = ssl_env.parallel_env(
        "game_6v6",
        opponents=opponents,
        kickoff_team="alternate",
        max_episode_time=episode_time,
        render_mode="rgb_array" if render else None,
    )
    rec = GameRecorder(env)
    keeper = env._yellow_keeper
    episodes: list[dict[str, Any]] = []
    frames: dict[int, list[Any]] = {}
    start_times: dict[int, float] = {}
    for seed in seeds:
        rec.seed = seed
        if render:
            env.start_recording(6)  # 10 frames per simulated second
        _, infos = env.reset(seed=seed)
        start_times[seed] = float(env._ep.start_time)
        last: Mapping[str, Any] = {}
        while env.agents:
            actions = {a: infos[a]["heuristic_action"] for a in env.agents}
            rec.note_decision(actions, infos)
            _, _, _, _, infos = env.step(actions)
            if infos:
                last = next(iter(infos.values()))
        rec.finish_episode()
        if render:
            frames[seed] = env.stop_recording()
        stats = last.get("stats", {})
        episodes.append(
            {
                "seed": seed,
                "blue_kicks_off": seed % 2 == 0,
                "goals": int(stats.get("goals", 0)),
                "conceded": int(stats.get("conceded", 0)),
                "passes_attempted": int(stats.get("passes_attempted", 0)),
                "passes_completed": int(stats.get("passes_completed", 0)),
                "shots": int(stats.get("shots", 0)),
            }
        )
    passes = [analyse(p, keeper, env.field) for p in rec.passes]
    for p in passes:
        p["length"] = float(np.hypot(*(np.array(p["target"]) - np.array(p["kick_pos"]))))
        p["dx"] = float(p["target"][0] - p["kick_pos"][0])
        p.pop("yellow_min_dist", None)
        p.pop("yellow_start", None)
    return {
        "passes": passes,
        "episodes": episodes,
        "forced": rec.forced,
        "shots": rec.shots,
        "changes": rec.changes,
        "fouls": rec.fouls,
        "shot_kicks": rec.shot_kicks,
        "frames": frames,
        "start_times": start_times,
    }


def _mean(xs: Sequence[float]) -> str:
    return f"{float(np.mean(xs)):.2f}" if len(xs) else "–"


def report(name: str, r: Mapping[str, Any]) -> None:
    """Print the tables the diagnosis in docs/results.md §6 quotes."""
    passes, eps = r["passes"], r["episodes"]
    n_ep = len(eps)
    ok = sum(p["completed"] for p in passes)
    att = sum(e["passes_attempted"] for e in eps)
    comp = sum(e["passes_completed"] for e in eps)
    w = wilson_interval(ok, len(passes)) if passes else None
    goals = sum(e["goals"] for e in eps)
    conc = sum(e["conceded"] for e in eps)
    print(f"\n## yellow = {name}: {n_ep} episodes, blue {goals} : {conc} yellow")
    for side in (True, False):
        es = [e for e in eps if e["blue_kicks_off"] == side]
        if es:
            gd = np.mean([e["goals"] - e["conceded"] for e in es])
            print(f"  blue kicks off={side}: {len(es)} episodes, mean goal difference {gd:+.2f}")
    rate = f"{ok / len(passes):.3f} [{w.ci_low:.3f}, {w.ci_high:.3f}]" if w else "–"
    print(f"blue passes recorded {len(passes)} (env stats {comp}/{att}), completed {ok}: {rate}")
    print(
        "\n| class | n | phase | must_play | kick S/C | length [m] | dx<0 | I decision | "
        "I kick | decision→kick [s] | recv dist at kick [m] |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for cls, c in Counter(p["class"] for p in passes).most_common():
        ps = [p for p in passes if p["class"] == cls]
        phases = Counter(str(p.get("phase")) for p in ps)
        mp = Counter(str(p.get("must_play")) for p in ps)
        chips = sum(p["kick"] == "CHIP" for p in ps)
        back = sum(p["dx"] < 0 for p in ps)
        i_dec = [p["scores"]["interception"] for p in ps if "scores" in p]
        i_kick = [
            p["interception_at_kick"] for p in ps if p.get("interception_at_kick") is not None
        ]
        lag = [p["kick_time"] - p["decision_time"] for p in ps if "decision_time" in p]
        rd = [p["receiver_dist_at_kick"] for p in ps if "receiver_dist_at_kick" in p]
        print(
            f"| {cls} | {c} | {', '.join(f'{k}:{v}' for k, v in phases.most_common())} | "
            f"{', '.join(f'{k}:{v}' for k, v in mp.most_common())} | {c - chips}/{chips} | "
            f"{_mean([p['length'] for p in ps])} | {back} | {_mean(i_dec)} | {_mean(i_kick)} | "
            f"{_mean(lag)} | {_mean(rd)} |"
        )
    by_state = Counter((str(p.get("game_state")), p["completed"]) for p in passes)
    print(
        "passes by game state at the decision (state, completed): "
        + ", ".join(f"{k}:{v}" for k, v in sorted(by_state.items()))
    )
    forced = r["forced"]
    print(f"\nforced plays (must_play with no selected pass and no shot): {len(forced)}")
    for reason, c in Counter(f["reason"] for f in forced).most_common():
        fs = [f for f in forced if f["reason"] == reason]
        acts = Counter(f["action"] for f in fs)
        back = sum(f["dx"] is not None and f["dx"] < 0 for f in fs)
        fwd = sum(f["dx"] is not None and f["dx"] >= 0 for f in fs)
        print(f"  {reason}: {c} ({dict(acts)}), passes backward {back} / forward {fwd}")
    shots = r["shots"]
    print(
        f"\nshots: {len(shots)} ({len(shots) / max(n_ep, 1):.2f} per episode), "
        f"forced {sum(s['forced'] for s in shots)}, "
        f"mean score {_mean([s['score'] for s in shots])}, "
        f"mean distance {_mean([s['distance'] for s in shots])} m"
    )
    if shots:
        far = sum(s["distance"] > 4.0 for s in shots)
        print(f"  from > 4 m: {far}; score < 0.3: {sum(s['score'] < 0.3 for s in shots)}")
    sk = r["shot_kicks"]
    print(
        f"shot kicks (a robot with a SHOOT task kicked): {len(sk)}, from > 4 m: "
        f"{sum(x['distance'] > 4.0 for x in sk)}, at restarts: "
        f"{sum(x['game_state'] != 'RUNNING' for x in sk)}"
    )
    fouls = Counter((f["team"], f["foul"]) for f in r["fouls"])
    print("fouls (team, kind): " + ", ".join(f"{k}:{v}" for k, v in fouls.most_common()))
    ch = r["changes"]
    to_yellow = [c for c in ch if c["to"] == "yellow"]
    print(
        f"\npossession changes: {len(ch)} ({len(ch) / max(n_ep, 1):.1f} per episode), "
        f"to yellow {len(to_yellow)}, of them in blue's half (x < 0) "
        f"{sum(c['x'] < 0 for c in to_yellow)}, at restarts {sum(c['restart_frame'] for c in ch)}"
    )


def pictures(r: Mapping[str, Any], out: Path, count: int) -> list[Path]:
    """PNG strips of rendered frames for the first ``count`` failed blue passes."""
    from PIL import Image

    written: list[Path] = []
    failed = [p for p in r["passes"] if not p["completed"] and p["seed"] in r["frames"]]
    for k, p in enumerate(failed[:count]):
        frames = r["frames"][p["seed"]]
        fps = 10.0
        times = [
            p.get("decision_time", p["kick_time"]),
            p["kick_time"],
            p["kick_time"] + 0.5,
            p["end_time"],
        ]
        # frame j of an episode was drawn at sim time t0 + j / fps (t0: the reset)
        t0 = r["start_times"][p["seed"]]
        idx = [min(len(frames) - 1, max(0, round((t - t0) * fps))) for t in times]
        tiles = [Image.fromarray(frames[j]) for j in idx]
        w, h = tiles[0].size
        strip = Image.new("RGB", (w * 2, h * 2))
        for j, tile in enumerate(tiles):
            strip.paste(tile, ((j % 2) * w, (j // 2) * h))
        path = out / f"fail_{k}_seed{p['seed']}_{p['class']}.png"
        strip.save(path)
        written.append(path)
    return written


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--opponents", nargs="+", default=["heuristic", "scripted"])
    parser.add_argument("--seeds", type=int, default=0, help="first seed")
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--time", type=float, default=60.0, help="episode length [s]")
    parser.add_argument("--out", type=Path, default=None, help="JSON file for the raw records")
    parser.add_argument("--pictures", type=Path, default=None, help="directory for PNG strips")
    parser.add_argument("--picture-count", type=int, default=4)
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be >= 1, got {args.episodes}")
    seeds = range(args.seeds, args.seeds + args.episodes)
    everything: dict[str, Any] = {}
    for name in args.opponents:
        t0 = time.process_time()
        r = play(name, seeds, args.time, render=args.pictures is not None)
        report(name, r)
        print(f"({time.process_time() - t0:.1f} CPU s)")
        if args.pictures is not None:
            args.pictures.mkdir(parents=True, exist_ok=True)
            for path in pictures(r, args.pictures, args.picture_count):
                print(f"picture: {path}")
        everything[name] = {k: v for k, v in r.items() if k != "frames"}
    if args.out is not None:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        args.out.write_text(json.dumps(everything, indent=1, default=str))
        print(f"records: {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
