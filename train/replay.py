"""A learned policy on a recorded game: ``python -m train.replay LOG --agent PT --team T --out D``.

The same run and outputs as :mod:`ssl_env.replay` (``passes.csv``/``.json``,
``tracked_passes.json``, ``summary.json``, pictures), with the pass chosen by a policy checkpoint
(:class:`agents.LearnedAgent`, as written by ``train.ppo``) instead of the phase selector, plus
``agent.json``: how often the policy passed, shot or held, how often it agreed with the phase
selector, and why it could not decide on the frames where it did not.

At each pipeline run, the robot at the ball decides: :attr:`WorldState.shooter` when the ball is
within :data:`CARRIER_DISTANCE` of its centre. Its observation is built by the env's own
:func:`ssl_env.decision.decide` from the log's world and the pipeline's output, in the layout of
the scenario the policy was trained on (team sizes, K, shoot threshold; the field from the log).
The policy's action is then decoded like the env does: a slot is the slot's pass, ``shoot`` and
``hold`` are "no pass this frame". What a log cannot give is filled in as documented:

* every robot counts as free (no tasks: the log does not say what robots are doing), there is no
  ongoing pass, and who has the ball follows from the distance above;
* the observation's "time left" is ``--time-left`` (default 0.5: a league game is not a
  scenario episode);
* the carrier's holding time counts from the frame it got the ball (``must_play`` after
  ``BehaviourConfig.max_hold_time``, as in the env).

Where the policy cannot decide, the phase selector's pass stands (so the tracker sees the same
kind of play) and ``agent.json`` counts the reason: ``no_carrier`` (nobody at the ball) and
``team_size`` (the log's team sizes differ from the policy's scenario: a policy trained 3 v 2 has
no observation for 6 v 6; train on ``game_6v6``/``game_11v11`` for league logs).
"""

from __future__ import annotations

import argparse
import json
import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ssl_env.replay import build_parser, config_from_args, print_summary, replay

if TYPE_CHECKING:
    from agents.learned import LearnedAgent
    from heuristics.geometry import Field
    from heuristics.pipeline import PipelineOutput
    from heuristics.selection import SelectionConfig
    from heuristics.world import WorldState
    from ssl_env.observations import ObservationLayout
    from ssl_env.scenarios import ScenarioConfig

CARRIER_DISTANCE = 0.15
"""Ball within this distance [m] of a robot's centre: that robot has it (robot radius 0.09 m,
ball radius 0.0215 m, plus the dribbler's reach and vision noise)."""


@dataclass
class AgentChooser:
    """A :data:`ssl_env.replay.Chooser` that asks a learned policy (module docstring).

    Args:
        agent: the policy.
        config: the scenario the policy was trained on (its sizes and thresholds).
        time_left: the observation's time-left fraction, in [0, 1].
    """

    agent: LearnedAgent
    config: ScenarioConfig
    time_left: float = 0.5
    counts: Counter[str] = field(default_factory=Counter)
    decisions: list[dict[str, Any]] = field(default_factory=list)
    _layouts: dict[Field, ObservationLayout] = field(default_factory=dict)
    _carrier: int | None = None
    _carrier_since: float = 0.0
    _previous_pass: Any = None

    def __post_init__(self) -> None:
        if not (math.isfinite(self.time_left) and 0.0 <= self.time_left <= 1.0):
            raise ValueError(f"time_left must be a fraction in [0, 1], got {self.time_left!r}")
        want = self.config.n_candidates + 2
        if self.agent.n_actions != want:
            raise ValueError(
                f"the policy has {self.agent.n_actions} actions, its scenario "
                f"({self.agent.scenario!r}, K = {self.config.n_candidates}) has {want}"
            )

    def selection(self) -> SelectionConfig:
        """The phase selector's parameters (the pipeline's defaults, as :func:`replay` runs it)."""
        from heuristics.pipeline import PipelineConfig

        return PipelineConfig().selection

    def layout(self, field_: Field) -> ObservationLayout:
        """The observation layout of the policy's scenario on the log's field."""
        from ssl_env.observations import ObservationLayout

        if field_ not in self._layouts:
            cfg = self.config
            layout = ObservationLayout(cfg.n_blue, cfg.n_yellow, cfg.n_candidates, field_)
            width = int(self.agent.metadata["observation_space"]["shape"][0])
            if layout.size != width:
                raise ValueError(
                    f"the policy's observation has {width} values, the per-robot observation of "
                    f"its scenario {self.agent.scenario!r} has {layout.size}: only policies on "
                    "the per-robot observation (train.ppo --env parallel or pass_select) can "
                    "replay a log"
                )
            self._layouts[field_] = layout
        return self._layouts[field_]

    def carrier(self, world: WorldState) -> int | None:
        """Our robot at the ball, or ``None``."""
        if world.n_ours == 0:
            return None
        shooter = world.shooter
        if shooter is None:
            return None
        d = float(np.hypot(*(world.our_pos[shooter] - world.ball_pos)))
        return shooter if d <= CARRIER_DISTANCE else None

    def __call__(self, world: WorldState, out: PipelineOutput) -> int | None:
        from ssl_env.behaviours import BehaviourConfig, Task, TaskKind
        from ssl_env.decision import decide

        carrier = self.carrier(world)
        if carrier != self._carrier:
            self._carrier, self._carrier_since = carrier, world.time
        cfg = self.config
        if world.n_ours != cfg.n_blue or world.n_theirs != cfg.n_yellow:
            self.counts["team_size"] += 1
            return out.selected
        if carrier is None:
            self.counts["no_carrier"] += 1
            return out.selected
        layout = self.layout(world.field)
        tasks = [Task(TaskKind.POSITION) for _ in range(world.n_ours)]
        decision = decide(
            out,
            world,
            carrier,
            tasks,
            config=cfg,
            layout=layout,
            behaviour=BehaviourConfig(shoot_threshold=cfg.shoot_threshold),
            selection=self.selection(),
            previous_selected=self._previous_pass,
            our_keeper=world.our_keeper,
            their_keeper=world.their_keeper,
            holder=("blue", carrier),
            control=None,
            receiver=-1,
            elapsed=(1.0 - self.time_left) * cfg.max_episode_time,
            held_for=world.time - self._carrier_since,
        )
        self._previous_pass = decision.selected_pass
        obs = {
            "observation": decision.observations[carrier],
            "action_mask": decision.masks[carrier],
        }
        heuristic = int(decision.heuristic[carrier])
        action = self.agent.act(obs, {"heuristic_action": heuristic})
        k = cfg.n_candidates
        slots = decision.slots[carrier]
        index: int | None = None
        if action < k:
            index = int(slots.pass_index[action])
            kind = "pass"
        else:
            kind = "shoot" if action == k else "hold"
        self.counts[f"agent_{kind}"] += 1
        self.counts["agrees_with_heuristic"] += int(action == heuristic)
        self.counts["decisions"] += 1
        self.decisions.append(
            {
                "time": world.time,
                "action": int(action),
                "kind": kind,
                "heuristic": heuristic,
                "pass_index": index,
                "selector_index": out.selected,
                "our_restart": bool(world.game_state.is_our_restart),
                "held_for": world.time - self._carrier_since,
            }
        )
        return index

    def summary(self) -> dict[str, Any]:
        """JSON-friendly counts (written as ``agent.json``)."""
        n = self.counts["decisions"]
        return {
            "scenario": self.agent.scenario,
            "decisions": n,
            "passes": self.counts["agent_pass"],
            "shots": self.counts["agent_shoot"],
            "holds": self.counts["agent_hold"],
            "agreement_with_heuristic": self.counts["agrees_with_heuristic"] / n if n else None,
            "not_decided": {
                "no_carrier": self.counts["no_carrier"],
                "team_size": self.counts["team_size"],
            },
            "time_left": self.time_left,
        }


def scenario_of(agent: LearnedAgent) -> ScenarioConfig:
    """The scenario config a checkpoint was trained on (its name and overrides)."""
    from ssl_env.scenarios import make_config

    name = agent.scenario
    if name is None:
        raise ValueError("the checkpoint does not name its scenario (metadata 'scenario')")
    overrides = dict(agent.metadata.get("env_overrides") or {})
    return make_config(name, **overrides)


def build_agent_parser() -> argparse.ArgumentParser:
    """:func:`ssl_env.replay.build_parser` plus the policy options."""
    parser = build_parser()
    parser.prog = "python -m train.replay"
    parser.description = "Replay a league log with a learned policy choosing the passes."
    parser.add_argument("--agent", type=Path, required=True, help="policy checkpoint (.pt)")
    parser.add_argument(
        "--time-left", type=float, default=0.5, help="observation's time-left fraction [0, 1]"
    )
    parser.add_argument(
        "--sample", action="store_true", help="sample actions (default: greedy), seeded by --seed"
    )
    return parser


def main(argv: Sequence[str] | None = None) -> None:
    """CLI entry point."""
    from agents.learned import CheckpointError, LearnedAgent

    args = build_agent_parser().parse_args(argv)
    try:
        config = config_from_args(args)
        if not args.agent.is_file():
            raise FileNotFoundError(f"--agent: no checkpoint at {str(args.agent)!r}")
        agent = LearnedAgent.load(args.agent, deterministic=not args.sample, seed=args.seed)
        chooser = AgentChooser(agent, scenario_of(agent), time_left=args.time_left)
        args.out.mkdir(parents=True, exist_ok=True)  # fail on a bad --out before the long run
        result = replay(args.log, config, args.out, chooser=chooser)
    except (ValueError, FileNotFoundError, CheckpointError, OSError) as exc:
        raise SystemExit(f"error: {exc}") from exc
    (args.out / "agent.json").write_text(json.dumps(chooser.summary(), indent=2))
    print_summary(result, args.out)
    s = chooser.summary()
    print(
        f"policy: {s['decisions']} decisions ({s['passes']} passes, {s['shots']} shots, "
        f"{s['holds']} holds), agreement with the phase selector "
        f"{s['agreement_with_heuristic']}; not decided: {s['not_decided']}"
    )


if __name__ == "__main__":
    main()
