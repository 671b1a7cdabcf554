"""Run the pass pipeline on a recorded game: ``python -m ssl_env.replay LOG --team blue --out DIR``.

Reads a league log (``.log`` or ``.log.gz``, streaming), turns vision and referee messages into
our team's :class:`~heuristics.world.WorldState` (:class:`~ssl_env.league.vision.VisionAdapter`),
runs :class:`~heuristics.pipeline.PassPipeline` on every detection frame (``--rate HZ``: at most
that many per second of game time), feeds the selected pass to the pass tracker, and writes to
``DIR``:

* ``passes.csv`` / ``passes.json``: one row per frame with a selected pass: world time [s],
  frame, phase, shooter and receiver **robot ids**, source and target [m, our attacking frame],
  kick, kick speed [m/s], duration [s], receive mode and the six ratings;
* ``tracked_passes.json``: the passes the tracker saw played, with their outcomes;
* ``summary.json``: frames, worlds, selected passes, tracker statistics, the field used (from the
  geometry, or the fallback ``--field`` and ``"geometry": "missing"``) and every count of bad
  input (the reader's and the adapter's, names in :mod:`ssl_env.league.vision`);
* pictures (``matplotlib``, the ``render`` extra): ``view_<t>s.png``, the pipeline view at each
  ``--view-at`` time, and ``targets_heatmap.png``, where the selected targets lay over the game.

A learned policy instead of the phase selector: ``python -m train.replay LOG --agent PATH ...``
(same outputs; it passes a chooser to :func:`replay`, since ``ssl_env`` must not import agents).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from heuristics.geometry import Field
from heuristics.pipeline import PassPipeline, PipelineConfig, PipelineOutput
from heuristics.rating import PassRating
from heuristics.tracking import PassStatistics, PassTracker, TrackingConfig
from heuristics.world import WorldState

Chooser = Callable[[WorldState, PipelineOutput], int | None]
"""Picks a pass: ``(world, output) -> index into output.passes`` or ``None`` (no pass)."""

RATING_COLUMNS = tuple(r.value for r in PassRating)


def fallback_field(name: str) -> Field:
    """``div_a``, ``div_b`` or the field of a scenario in :data:`ssl_env.SCENARIOS`."""
    if name in ("div_a", "div_b"):
        return Field.from_name(name)
    from ssl_env.scenarios import SCENARIOS

    if name in SCENARIOS:
        geometry: Field = SCENARIOS[name].field_geometry
        return geometry
    raise ValueError(f"unknown field {name!r}; accepted: div_a, div_b or a scenario name")


@dataclass(frozen=True)
class ReplayConfig:
    """Options of :func:`replay` (the CLI's flags).

    Attributes:
        team: our colour, ``"blue"`` or ``"yellow"``.
        side: the half we defend when the referee does not say: ``auto``, ``negative``,
            ``positive``.
        field: fallback field name (``div_a``, ``div_b`` or a scenario) until a geometry arrives.
        rate: pipeline runs per second of game time at most; ``None``: every detection frame.
        view_at: world times [s] of the pipeline-view pictures.
        pictures: write the pictures.
        max_frames: stop after this many worlds (``None``: the whole log).
        seed: seed of the pipeline's random generator.
        progress: show a tqdm progress bar.
    """

    team: str = "blue"
    side: str = "auto"
    field: str = "div_a"
    rate: float | None = None
    view_at: tuple[float, ...] = ()
    pictures: bool = True
    max_frames: int | None = None
    seed: int = 0
    progress: bool = True

    def __post_init__(self) -> None:
        if self.rate is not None and not (math.isfinite(self.rate) and self.rate > 0):
            raise ValueError(f"rate must be a positive number of Hz or None, got {self.rate!r}")
        if self.max_frames is not None and self.max_frames < 1:
            raise ValueError(f"max_frames must be >= 1 or None, got {self.max_frames!r}")
        fallback_field(self.field)


@dataclass
class ReplayResult:
    """What :func:`replay` found (also written as ``summary.json``)."""

    frames: int = 0
    worlds: int = 0
    pipeline_runs: int = 0
    selected: int = 0
    rows: list[dict[str, Any]] = field(default_factory=list)
    tracked: list[dict[str, Any]] = field(default_factory=list)
    issues: Counter[str] = field(default_factory=Counter)
    counts: Counter[str] = field(default_factory=Counter)
    statistics: PassStatistics = field(default_factory=PassStatistics)
    field_source: str = "missing"
    field_used: dict[str, Any] = field(default_factory=dict)
    seconds: float = 0.0
    pictures: list[str] = field(default_factory=list)
    targets: list[tuple[float, float]] = field(default_factory=list)

    def summary(self) -> dict[str, Any]:
        """JSON-friendly summary."""
        return {
            "detection_frames": self.frames,
            "worlds": self.worlds,
            "pipeline_runs": self.pipeline_runs,
            "selected_passes": self.selected,
            "tracked_passes": len(self.tracked),
            "tracked_outcomes": Counter(t["outcome"] for t in self.tracked),
            "pass_statistics": self.statistics.to_dict(),
            "geometry": self.field_source,
            "field": self.field_used,
            "bad_input": dict(sorted(self.issues.items())),
            "received": dict(sorted(self.counts.items())),
            "wall_seconds": self.seconds,
            "pictures": self.pictures,
        }


def pass_row(
    world: WorldState, out: PipelineOutput, index: int, frame: int, ids: Any
) -> dict[str, Any]:
    """One output row for pass ``index`` of ``out`` (columns of ``passes.csv``); ``ids (n,)``
    maps our rows to robot ids."""
    # the batch arrays, not out.passes: building every RatedPass costs more than the pipeline
    p = out.batch.get(index)
    row: dict[str, Any] = {
        "time": round(world.time, 6),
        "frame": frame,
        "phase": out.selected_phase if index == out.selected else "chooser",
        "shooter_id": int(ids[p.shooter]),
        "receiver_id": int(ids[p.receiver]),
        "source_x": p.source[0],
        "source_y": p.source[1],
        "target_x": p.target[0],
        "target_y": p.target[1],
        "kick": p.kick.name,
        "kick_speed": p.kick_speed,
        "duration": p.duration,
        "receive_mode": p.receive_mode.name,
    }
    for rating in PassRating:
        row[rating.value] = float(out.score(rating)[index])
    return row


def replay(
    path: str | Path,
    config: ReplayConfig | None = None,
    out_dir: str | Path | None = None,
    chooser: Chooser | None = None,
    pipeline_config: PipelineConfig | None = None,
) -> ReplayResult:
    """Replay a log through the adapter, the pipeline and the tracker (module docstring).

    Args:
        path: the log.
        config: options (default :class:`ReplayConfig`).
        out_dir: where to write the outputs (``None``: nothing is written).
        chooser: picks the pass instead of the phase selector (e.g. a learned policy).
        pipeline_config: pipeline parameters (default: the paper's).
    """
    from ssl_env.league.log import LogReader
    from ssl_env.league.vision import AdapterConfig, VisionAdapter

    cfg = ReplayConfig() if config is None else config
    fallback = fallback_field(cfg.field)
    adapter = VisionAdapter(AdapterConfig(team=cfg.team, side=cfg.side, field=fallback))
    reader = LogReader(path)
    pipeline = PassPipeline(pipeline_config)
    rng = np.random.default_rng(cfg.seed)
    result = ReplayResult()
    tracker: PassTracker | None = None
    tracker_field: Field | None = None
    previous: PipelineOutput | None = None
    previous_ids: tuple[Any, Any] | None = None
    views = sorted(cfg.view_at)
    view_outputs: list[tuple[float, PipelineOutput]] = []
    period = None if cfg.rate is None else 1.0 / cfg.rate
    last_run = -math.inf
    bar = _progress(reader.size, cfg.progress)
    start = time.perf_counter()
    try:
        for record in reader:
            if bar is not None:
                bar.update(reader.position - bar.n)
            if not adapter.feed(record):
                continue
            result.frames += 1
            world = adapter.world()
            if world is None:
                continue
            result.worlds += 1
            if period is not None and world.time - last_run < period * 0.9:
                continue
            last_run = world.time
            if tracker is None or tracker_field != world.field:
                tracker = PassTracker(
                    world.field, TrackingConfig(), adapter.ball_params, result.statistics
                )
                tracker_field = world.field
            ids = (adapter.our_ids.copy(), adapter.their_ids.copy())
            same_ids = previous_ids is not None and all(
                np.array_equal(a, b) for a, b in zip(ids, previous_ids, strict=True)
            )
            out = pipeline.run(world, previous=previous if same_ids else None, rng=rng)
            previous, previous_ids = out, ids
            result.pipeline_runs += 1
            index = out.selected if chooser is None else chooser(world, out)
            planned = None
            if index is not None:
                result.selected += 1
                row = pass_row(world, out, index, result.frames - 1, ids[0])
                result.rows.append(row)
                result.targets.append((row["target_x"], row["target_y"]))
                planned = out.batch.get(index)
            for tracked in tracker.update(world, planned):
                d = tracked.to_dict()
                d["shooter_id"] = int(ids[0][tracked.pass_.shooter])
                d["receiver_id"] = int(ids[0][tracked.pass_.receiver])
                result.tracked.append(d)
            while views and world.time >= views[0]:
                view_outputs.append((views.pop(0), out))
            if cfg.max_frames is not None and result.worlds >= cfg.max_frames:
                break
    finally:
        if bar is not None:
            bar.close()
        reader.close()
    result.seconds = time.perf_counter() - start
    result.issues = reader.issues + adapter.issues
    result.counts = adapter.counts
    result.field_source = "geometry" if adapter.geometry_received else f"missing: used {cfg.field}"
    f = adapter.field
    result.field_used = {
        "length": f.length,
        "width": f.width,
        "goal_width": f.goal_width,
        "penalty_area_depth": f.penalty_area_depth,
        "penalty_area_width": f.penalty_area_width,
    }
    if out_dir is not None:
        _write(Path(out_dir), result, view_outputs, adapter.field, cfg.pictures, cfg.team)
    return result


def _progress(total: int, enabled: bool) -> Any:
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="B", unit_scale=True, desc="replay", mininterval=1.0)


def _write(
    out: Path,
    result: ReplayResult,
    views: list[tuple[float, PipelineOutput]],
    field_: Field,
    pictures: bool,
    team: str,
) -> None:
    out.mkdir(parents=True, exist_ok=True)
    columns = list(_row_columns())
    with (out / "passes.csv").open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns)
        writer.writeheader()
        writer.writerows(result.rows)
    (out / "passes.json").write_text(json.dumps(result.rows))
    (out / "tracked_passes.json").write_text(json.dumps(result.tracked, indent=1))
    if pictures:
        result.pictures = _pictures(out, result, views, field_, team)
    (out / "summary.json").write_text(json.dumps(result.summary(), indent=2))


def _row_columns() -> tuple[str, ...]:
    return (
        "time",
        "frame",
        "phase",
        "shooter_id",
        "receiver_id",
        "source_x",
        "source_y",
        "target_x",
        "target_y",
        "kick",
        "kick_speed",
        "duration",
        "receive_mode",
        *RATING_COLUMNS,
    )


def _pictures(
    out: Path,
    result: ReplayResult,
    views: list[tuple[float, PipelineOutput]],
    field_: Field,
    team: str,
) -> list[str]:
    try:
        from matplotlib.figure import Figure

        from heuristics.plots import draw_field, pipeline_output_figure
    except ImportError as exc:  # pragma: no cover - depends on the install
        raise SystemExit("pictures need matplotlib (pip install 'ssl-pass[render]')") from exc
    written = []
    for t, output in views:
        fig = pipeline_output_figure(output)
        fig.suptitle(
            f"pipeline view at t = {output.world.time:.2f} s (asked {t:g} s); our team ({team}) "
            "is drawn yellow and attacks +x"
        )
        name = f"view_{t:g}s.png"
        fig.savefig(out / name, dpi=80)
        written.append(name)
    fig = Figure(figsize=(11, 7.8), layout="constrained")
    ax = fig.subplots()
    draw_field(ax, field_)
    if result.targets:
        xy = np.asarray(result.targets)
        hx, hy = field_.length / 2, field_.width / 2
        counts, xe, ye = np.histogram2d(
            xy[:, 0], xy[:, 1], bins=(48, 36), range=((-hx, hx), (-hy, hy))
        )
        masked = np.ma.masked_equal(counts.T, 0)
        mesh = ax.pcolormesh(xe, ye, masked, cmap="magma", alpha=0.85, zorder=3)
        fig.colorbar(mesh, ax=ax, label="frames with the target in this cell")
    ax.set_title(
        f"selected pass targets over the game ({len(result.targets)} frames; we attack +x)"
    )
    fig.savefig(out / "targets_heatmap.png", dpi=80)
    written.append("targets_heatmap.png")
    return written


def build_parser() -> argparse.ArgumentParser:
    """The CLI's argument parser (shared with ``train.replay``)."""
    parser = argparse.ArgumentParser(
        prog="python -m ssl_env.replay",
        description="Run the pass pipeline on every frame of a league log (.log / .log.gz).",
    )
    parser.add_argument("log", type=Path, help="the log file")
    parser.add_argument("--team", choices=("blue", "yellow"), required=True, help="our colour")
    parser.add_argument("--out", type=Path, required=True, help="output directory")
    parser.add_argument(
        "--side",
        choices=("auto", "negative", "positive"),
        default="auto",
        help="half we defend when the referee does not say (default: the referee's, else -x)",
    )
    parser.add_argument(
        "--field",
        default="div_a",
        help="field until a geometry packet arrives: div_a, div_b or a scenario name",
    )
    parser.add_argument("--rate", type=float, default=None, help="pipeline runs per second")
    parser.add_argument(
        "--view-at",
        default="",
        help="comma-separated world times [s] of pipeline-view pictures, e.g. 10,60.5",
    )
    parser.add_argument("--max-frames", type=int, default=None, help="stop after N worlds")
    parser.add_argument("--seed", type=int, default=0, help="seed of the pipeline's generator")
    parser.add_argument("--no-pictures", action="store_true", help="skip the pictures")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser


def config_from_args(args: argparse.Namespace) -> ReplayConfig:
    """The :class:`ReplayConfig` of parsed CLI arguments."""
    try:
        views = tuple(float(v) for v in args.view_at.split(",") if v.strip())
    except ValueError as exc:
        raise SystemExit(
            f"--view-at must be comma-separated numbers, got {args.view_at!r}"
        ) from exc
    return ReplayConfig(
        team=args.team,
        side=args.side,
        field=args.field,
        rate=args.rate,
        view_at=views,
        pictures=not args.no_pictures,
        max_frames=args.max_frames,
        seed=args.seed,
        progress=not args.no_progress,
    )


def print_summary(result: ReplayResult, out: Path) -> None:
    """One paragraph on stdout."""
    s = result.summary()
    print(
        f"{s['worlds']} worlds, {s['pipeline_runs']} pipeline runs, {s['selected_passes']} "
        f"frames with a selected pass, {s['tracked_passes']} passes tracked "
        f"({dict(s['tracked_outcomes'])}); geometry: {s['geometry']}; bad input: "
        f"{s['bad_input'] or 'none'}; {s['wall_seconds']:.1f} s; outputs in {out}"
    )


def main(argv: Sequence[str] | None = None) -> None:
    """CLI entry point."""
    args = build_parser().parse_args(argv)
    try:
        config = config_from_args(args)
        result = replay(args.log, config, args.out)
    except (ValueError, FileNotFoundError) as exc:
        raise SystemExit(f"error: {exc}") from exc
    print_summary(result, args.out)


if __name__ == "__main__":
    main()
