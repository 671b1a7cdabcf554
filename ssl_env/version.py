"""The environment's version: one constant; every id is derived from it.

Gymnasium / PettingZoo convention: a change of behaviour (anything that changes seeded
episodes: dynamics, rewards, observations, starts, episode ends) bumps :data:`ENV_VERSION`
(``ssl_pass_vN``, ``ssl_env/PassSelect(Flat)-vN`` derive from it), and the history below gets an
entry. Old ids stay registered only if they still behave as before.

Version history
---------------
* v3 (December 2026), behaviour changes against v2 (commit ae06de2), issue 14 (the TIGERs team
  as a real team; ``games2``): (1) in games (positions following the ball) our supporters move
  ``BehaviourConfig.attack_shift`` (2.5 m) ahead while we have the ball, and the field players'
  positioning targets stay in front of their own penalty area (``defence_line_margin``, and
  while we have the ball ``support_line_depth`` = 1.8 m: out of the pipeline's no-pass zone)
  and never beyond the opponents' area front line (``assignment.defence_line``); (2) at our
  kick-off / free kick the taker holds the ball up to ``restart_wait`` (1 s) when no pass is
  selected and no shot is on, and holds it without turning (the turn made double touches);
  (3) a forced play (``must_play``) passes to the most forward candidate with INTERCEPTION
  >= ``forced_pass_safety`` (0.7), else to the safest (slot 0, as before); (4) with
  ``opponents="heuristic"`` / ``"heuristic_attack"`` / ``"agents"`` yellow re-plans its
  prepared passes at ``replan_hz`` and rates with its own robots' commanded targets
  (``our_targets``), as blue; its robots have blue's limits (``RobotLimits()``, not the
  scripted opponents' ``RobotLimits.theirs()``), and blue's pipeline sees no man markers when
  the TIGERs team defends for yellow. (1) changes the game scenarios (positions follow the
  ball only there); (2) and (3) any scenario with our restarts or forced plays (a keeper with
  the ball, a 3 s hold), i.e. possibly every scenario (not checked with
  ``bench/episode_digest.py`` for lack of time); (4) only the two-team modes; (5) a reset
  forgets the last episode's decision, so every reset plays as from a fresh env (its carrier
  steered the warm-up's positions; an env reset twice with one seed could differ).
* v2 (December 2026), behaviour changes against v1 (commit 6dffb65): (1) the pass being prepared
  is re-planned at ``replan_hz`` (default 20 Hz): same receiver, target and kick moved to the
  best pass to it, ``pass_aborted`` event (numeric info ``events_pass_aborted``) when none
  passes its phase any more; ``replan_hz=0`` restores v1's blind execution (issue 13 §2);
  (2) own robots with a known commanded target (``WorldState.our_targets``, filled by the env
  from our skill commands) are rated on their bang-bang trajectories in INTERCEPTION and in the
  GOAL_KICK / REDIRECT obstacles (issue 13 §1); (3) ``PhysicsConfig.adaptive_solver=True``:
  robots that can touch nothing in a frame move outside the pymunk solver, frames without any
  possible contact solve with 1 iteration instead of 40 (the same motion to about 1e-14 m,
  which can still flip a decision at an exact tie; ``adaptive_solver=False`` is v1's solver)
  (issue 12); (4) a kick-off or free kick nobody takes within ``RulesConfig.restart_timeout``
  (10 s) is released (issue 14); (5) at our kick-off / free kick a kicker facing more than
  ``SkillConfig.restart_turn_tolerance`` (0.3 rad) away from its target goes round behind the
  ball instead of turning with it (the turn put the ball in play and made the kick a double
  touch; changes freekick_4v4, game_6v6, game_11v11, for both teams). New options, default
  episodes otherwise unchanged:
  ``opponents="heuristic"|"heuristic_attack"`` (yellow plays the TIGERs team),
  ``opponents="agents"`` (yellow robots as PettingZoo agents ``yellow_0 ...``, zero-sum reward
  via ``yellow_reward_scale``),
  ``kickoff_team`` (issue 14). Bounds: ``replan_hz`` is 0 or 60 / k for a whole k.
* v1 (December 2026), behaviour changes against the last v0 state (commit 8339880):
  (1) the phase selector as the paper runs it (docs/decisions.md): GOAL_KICK is the chance to
  score from the target, opponents next to the ball always block approach angles, the paper
  preset's redirect angles are 50° / 70°; the pass tracker's early average target ignores the
  current pass's hysteresis bonus (issue 13); (2) a ball passes over robots only while above
  them: one coming down onto or beside a robot lands outside it, a free ball deeper than 1 cm
  in a robot is pushed out at the frame's end, and at a kick-off each team stands on its own
  spots whatever the team sizes (issue 15); (3) the model core (issue 11) changes results at
  rounding level only (observations within 3e-14 on the episodes checked). New options, default
  episodes unchanged: opponent profile ``anticipating`` and ``opponent_preset="strong"``
  (issue 14); ``infos="numeric"``, ``state_space``, ``UnknownOverrideError``, 0-d tensor
  actions, the AEC env's per-step action checks (issue 10); ``frame_listeners`` (issue 17).
  Bounds that reject configs v0 accepted: ``opponent_speed`` in [0.05, 1.5], reward weights
  real numbers, one keeper per team, robot limits >= 0.1. The v0 ids are not registered any
  more, because "v0" named nine different behaviours.
* v0 (development, superseded): the initial release, then eight behaviour changes made
  without a version bump, in this order: (1) pass statistics from the pass tracker
  (``statistics_source``), ``info["pass_events"]`` / ``["tracked_passes"]``, ground-truth
  success by spec §11 (issue 6); (2) REDIRECT passes redirected one-touch at their goal (was:
  stopped); (3) reward component ``time_elapsed``, weight -0.05 in the attack scenarios;
  (4) keepaway_3v2 without shoot action and with in-region candidates only; (5)
  ``opponent_profile=NAME``; (6) observation noise and latency overrides, profile stage
  ``tracking``, ``env.clock``; (7) ``pass_completed`` weight 0.1 -> 0.02 in the attack
  scenarios (the bonus could be farmed); (8) ``opponent_markers``, default ``"reacting"`` (the
  heuristic's passes no longer lose 0.13 of their interception score between decision and
  kick on pass_3v2, ``bench/pass_failures.py``).
"""

from __future__ import annotations

ENV_VERSION = 3
"""Version of the environment's behaviour."""
ENV_NAME = f"ssl_pass_v{ENV_VERSION}"
"""PettingZoo name (``metadata["name"]``)."""
GYM_ID = f"ssl_env/PassSelect-v{ENV_VERSION}"
"""Gymnasium id of the single-agent env (Dict observation with action mask)."""
GYM_FLAT_ID = f"ssl_env/PassSelectFlat-v{ENV_VERSION}"
"""Gymnasium id of the single-agent env with one flat Box observation."""

__all__ = ["ENV_NAME", "ENV_VERSION", "GYM_FLAT_ID", "GYM_ID"]
