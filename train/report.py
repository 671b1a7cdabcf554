"""Turn evaluation results and training logs into a markdown report with PNG plots.

Usage::

    python -m train.report --results out/eval.json --runs runs/demo --out out/report

Writes ``OUT/report.md`` with

* a table per result file: every agent's metrics as ``mean [95 % CI]``;
* the paired comparisons on identical seeds, with the difference, its interval and the verdict
  (a verdict only where the interval excludes zero);
* ``metrics.png``: the metrics per agent with their 95 % intervals as error bars;
* ``learning_curves.png`` per run directory: the periodic evaluation during training (learned
  vs heuristic return on fixed seeds, with intervals, from ``checkpoints/last.json``), the
  training episode returns and the losses (from the TensorBoard logs in ``tb/``).
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from train.args import parse_args

METRIC_LABELS = {
    "return": "return",
    "pass_success_rate": "pass success rate",
    "pass_attempts_per_episode": "pass attempts / episode",
    "goals_per_episode": "goals / episode",
    "interceptions_per_episode": "interceptions / episode",
    "ball_out_rate": "ball-out rate",
    "possession_time": "possession time [s]",
    "episode_length": "episode length [s]",
}


def _fmt(s: Mapping[str, Any] | None, digits: int = 3) -> str:
    if not s or s.get("mean") is None:
        return "n/a"
    lo, hi = s.get("ci_low"), s.get("ci_high")
    if lo is None or hi is None:
        return f"{s['mean']:.{digits}f}"
    return f"{s['mean']:.{digits}f} [{lo:.{digits}f}, {hi:.{digits}f}]"


def metrics_table(result: Mapping[str, Any]) -> list[str]:
    """Markdown rows: one per agent, one column per metric."""
    names = [m for m in METRIC_LABELS if m in next(iter(result["agents"].values()))["metrics"]]
    lines = [
        "| agent | " + " | ".join(METRIC_LABELS[m] for m in names) + " |",
        "|---|" + "---|" * len(names),
    ]
    for label, data in result["agents"].items():
        lines.append(f"| {label} | " + " | ".join(_fmt(data["metrics"][m]) for m in names) + " |")
    return lines


def comparison_table(result: Mapping[str, Any]) -> list[str]:
    """Markdown rows of the paired comparisons."""
    comps = result.get("comparisons", [])
    if not comps:
        return []
    lines = [
        "| a − b | metric | difference [95 % CI] | verdict |",
        "|---|---|---|---|",
    ]
    for c in comps:
        verdict = c["verdict"] or "no significant difference"
        lines.append(
            f"| {c['a']} − {c['b']} | {METRIC_LABELS.get(c['metric'], c['metric'])} | "
            f"{_fmt(c['difference'])} | {verdict} |"
        )
    return lines


def plot_metrics(result: Mapping[str, Any], path: Path) -> Path:
    """Bar charts of every metric per agent with 95 % error bars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    agents = list(result["agents"])
    names = [m for m in METRIC_LABELS if m in result["agents"][agents[0]]["metrics"]]
    cols = 4
    rows = math.ceil(len(names) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.8 * rows), squeeze=False)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, name in zip(axes.flat, names, strict=False):
        means, lows, highs = [], [], []
        for a in agents:
            s = result["agents"][a]["metrics"][name]
            m = s["mean"] if s["mean"] is not None else math.nan
            lo = s["ci_low"] if s["ci_low"] is not None else m
            hi = s["ci_high"] if s["ci_high"] is not None else m
            means.append(m)
            lows.append(max(m - lo, 0.0) if math.isfinite(m) else 0.0)
            highs.append(max(hi - m, 0.0) if math.isfinite(m) else 0.0)
        x = range(len(agents))
        ax.bar(x, means, yerr=[lows, highs], capsize=4, color=colours[: len(agents)])
        ax.set_xticks(list(x), agents, rotation=20)
        ax.set_title(METRIC_LABELS[name], fontsize=10)
        ax.grid(axis="y", alpha=0.3)
    for ax in list(axes.flat)[len(names) :]:
        ax.axis("off")
    episodes = len(result.get("seeds", [])) or "?"
    fig.suptitle(
        f"{result.get('scenario', '')}: {episodes} episodes per agent, identical seeds; "
        f"error bars 95 % CI"
    )
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def read_scalars(tb_dir: Path) -> dict[str, list[tuple[int, float]]]:
    """All scalar series in a TensorBoard log directory: tag → [(step, value), ...]."""
    if not tb_dir.is_dir():
        return {}
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(tb_dir), size_guidance={"scalars": 0})
    acc.Reload()
    return {
        tag: [(int(e.step), float(e.value)) for e in acc.Scalars(tag)]
        for tag in acc.Tags().get("scalars", [])
    }


def plot_learning_curves(run: Path, path: Path) -> Path | None:
    """Evaluation during training, episode returns and losses of one run directory."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    history = load_history(run)
    scalars = read_scalars(run / "tb")
    if not history and not scalars:
        return None
    fig, axes = plt.subplots(1, 4, figsize=(19, 3.8))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    ax = axes[0]
    if history:
        steps = np.array([h["step"] for h in history])

        def col(rows: list[Any], key: str) -> Any:
            return np.array([r.get(key) if r.get(key) is not None else np.nan for r in rows])

        for i, who in enumerate(("learned", "heuristic")):
            means = col([h[who]["return"] for h in history], "mean")
            style = "-o" if i == 0 else "--"
            ax.plot(steps, means, style, markersize=3, color=colours[i], label=f"{who} return")
        diff = [h["return_difference"]["difference"] for h in history]
        label = "learned − heuristic (paired)"
        ax.plot(steps, col(diff, "mean"), "-s", markersize=3, color=colours[2], label=label)
        band = (col(diff, "ci_low"), col(diff, "ci_high"))
        ax.fill_between(steps, *band, alpha=0.2, color=colours[2])
        ax.axhline(0.0, color="grey", linewidth=0.8)
        ax.set_ylabel("eval return; band: 95 % CI of the difference")
        ax.set_title("evaluation on fixed seeds")
        ax.legend(fontsize=8)
    ax = axes[1]
    series = scalars.get("charts/episodic_return", [])
    if series:
        st, val = np.array(series).T
        ax.plot(st, val, ".", alpha=0.3, markersize=3, label="episodes", color=colours[0])
        window = max(1, min(len(val) // 10, 200))
        if window > 1:
            smooth = np.convolve(val, np.ones(window) / window, mode="valid")
            ax.plot(
                st[window - 1 :], smooth, "-", label=f"running mean ({window})", color=colours[1]
            )
        ax.legend()
    ax.set_title("training episode return (per robot)")
    ax = axes[2]
    if "losses/value_loss" in scalars:
        st, val = np.array(scalars["losses/value_loss"]).T
        ax.plot(st, val, "-o", markersize=2, label="value_loss")
        ax.legend(fontsize=8)
    ax.set_title("value loss")
    ax = axes[3]
    for tag in ("losses/policy_gradient_loss", "losses/entropy_loss", "losses/approx_kl"):
        if tag in scalars:
            st, val = np.array(scalars[tag]).T
            ax.plot(st, val, "-o", markersize=2, label=tag.split("/", 1)[1])
    ax.set_title("policy losses")
    if ax.lines:
        ax.legend(fontsize=8)
    for a in axes:
        a.set_xlabel("timesteps (robot decisions)")
    for a in axes:
        a.grid(alpha=0.3)
    fig.suptitle(f"run {run}")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


class ReportInputError(ValueError):
    """An input file of the report is not what ``train.evaluate`` / ``train.ppo`` write."""


def _read_json(path: Path, what: str) -> Any:
    try:
        return json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ReportInputError(f"{what} {str(path)!r} is not readable JSON ({exc})") from None


def _check_summary(value: Any, where: str) -> None:
    """A ``{"mean", "ci_low", "ci_high"}`` summary: numbers or null."""
    if not isinstance(value, Mapping) or "mean" not in value:
        raise ReportInputError(f"{where} must be an object with mean / ci_low / ci_high")
    for key in ("mean", "ci_low", "ci_high"):
        v = value.get(key)
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))):
            raise ReportInputError(f"{where}.{key} must be a number or null, got {v!r}")


def load_result(path: Path) -> dict[str, Any]:
    """An evaluation result written by ``python -m train.evaluate``, checked for what the report
    reads; :class:`ReportInputError` naming the file and the bad entry otherwise."""
    result = _read_json(path, "--results file")
    where = f"--results file {str(path)!r}"
    if not isinstance(result, dict) or not isinstance(result.get("agents"), dict):
        raise ReportInputError(
            f"{where} is not a train.evaluate result (needs an object with 'agents')"
        )
    if not result["agents"]:
        raise ReportInputError(f"{where} lists no agents")
    for label, data in result["agents"].items():
        metrics = data.get("metrics") if isinstance(data, dict) else None
        if not isinstance(metrics, dict) or not metrics:
            raise ReportInputError(f"{where}: agents.{label} has no 'metrics' object")
        for name, summary in metrics.items():
            _check_summary(summary, f"{where}: agents.{label}.metrics.{name}")
    seeds = result.get("seeds", [])
    if not isinstance(seeds, list):
        raise ReportInputError(f"{where}: 'seeds' must be a list, got {seeds!r}")
    comparisons = result.get("comparisons", [])
    if not isinstance(comparisons, list):
        raise ReportInputError(f"{where}: 'comparisons' must be a list")
    for k, c in enumerate(comparisons):
        if not isinstance(c, dict) or not {"a", "b", "metric", "difference"} <= set(c):
            raise ReportInputError(f"{where}: comparisons[{k}] lacks a / b / metric / difference")
        _check_summary(c["difference"], f"{where}: comparisons[{k}].difference")
    return result


def load_history(run: Path) -> list[dict[str, Any]]:
    """The evaluation history of a training run (``checkpoints/last.json``; ``[]`` without
    one); :class:`ReportInputError` naming the file if it is corrupt."""
    state_file = run / "checkpoints" / "last.json"
    if not state_file.is_file():
        return []
    state = _read_json(state_file, "--runs checkpoint")
    where = f"--runs checkpoint {str(state_file)!r}"
    history = state.get("eval_history", []) if isinstance(state, dict) else None
    if not isinstance(history, list):
        raise ReportInputError(f"{where} is not a train.ppo checkpoint (no 'eval_history' list)")
    for k, h in enumerate(history):
        if not isinstance(h, dict) or not isinstance(h.get("step"), int):
            raise ReportInputError(f"{where}: eval_history[{k}] needs an integer 'step'")
        for side in ("learned", "heuristic"):
            entry = h.get(side)
            if not isinstance(entry, dict):
                raise ReportInputError(f"{where}: eval_history[{k}].{side} is missing")
            for metric in ("return", "pass_success_rate"):
                if metric in entry or metric == "return":
                    _check_summary(entry.get(metric), f"{where}: eval_history[{k}].{side}.{metric}")
        diff = h.get("return_difference")
        if not isinstance(diff, dict):
            raise ReportInputError(f"{where}: eval_history[{k}].return_difference is missing")
        _check_summary(diff.get("difference"), f"{where}: eval_history[{k}].return_difference")
    return history


def eval_history_table(run: Path) -> list[str]:
    history = load_history(run)
    if not history:
        return []
    lines = [
        "| step | learned return | heuristic return | learned − heuristic | learned pass success |",
        "|---|---|---|---|---|",
    ]
    for h in history:
        lines.append(
            f"| {h['step']} | {_fmt(h['learned']['return'])} | {_fmt(h['heuristic']['return'])} | "
            f"{_fmt(h['return_difference']['difference'])} | "
            f"{_fmt(h['learned'].get('pass_success_rate'))} |"
        )
    return lines


@dataclass(frozen=True)
class Args:
    """Write a markdown report (tables and PNG plots) from evaluation JSON files and run logs."""

    results: tuple[Path, ...] = ()
    """evaluation JSON files written by python -m train.evaluate"""
    runs: tuple[Path, ...] = ()
    """training run directories written by python -m train.ppo (for learning curves)"""
    out: Path = Path("out/report")
    """output directory for report.md and the plots"""
    title: str = "ssl-pass report"
    """report title"""

    def validate(self) -> None:
        if not self.results and not self.runs:
            raise ValueError("give at least one --results file or --runs directory")
        for f in self.results:
            if not f.is_file():
                raise ValueError(f"--results file {str(f)!r} does not exist")
        for r in self.runs:
            if not r.is_dir():
                raise ValueError(f"--runs directory {str(r)!r} does not exist")
        if self.out.exists() and not self.out.is_dir():
            raise ValueError(f"--out {str(self.out)!r} is a file; give a directory for the report")
        for f in self.results:
            load_result(f)  # a bad file fails here, as a usage error naming it
        for r in self.runs:
            load_history(r)


def write_report(args: Args) -> Path:
    """Write ``args.out/report.md`` and its plots; returns the markdown path."""
    args.out.mkdir(parents=True, exist_ok=True)
    lines = [f"# {args.title}", ""]
    for i, f in enumerate(args.results):
        result = load_result(f)
        seeds = result.get("seeds", [])
        lines += [
            f"## Evaluation: {result.get('scenario', '?')} ({f})",
            "",
            f"{len(seeds)} episodes per agent on identical seeds "
            f"{seeds[0] if seeds else '?'}..{seeds[-1] if seeds else '?'} (common random numbers); "
            "intervals are 95 % (t for per-episode means, Wilson for rates).",
            "",
            *metrics_table(result),
            "",
        ]
        comp = comparison_table(result)
        if comp:
            lines += ["### Paired comparisons (same seeds)", "", *comp, ""]
        png = plot_metrics(result, args.out / f"metrics_{i}.png" if i else args.out / "metrics.png")
        lines += [f"![metrics]({png.name})", ""]
    for i, run in enumerate(args.runs):
        name = "learning_curves.png" if i == 0 else f"learning_curves_{i}.png"
        png = plot_learning_curves(run, args.out / name)
        lines += [f"## Training run {run}", ""]
        table = eval_history_table(run)
        if table:
            lines += ["Evaluation during training (fixed seeds, learned greedy):", "", *table, ""]
        if png is not None:
            lines += [f"![learning curves]({png.name})", ""]
        else:
            lines += ["(no logs found)", ""]
    path = args.out / "report.md"
    path.write_text("\n".join(lines))
    return path


def main(argv: Sequence[str] | None = None) -> int:
    args = parse_args(Args, argv, prog="python -m train.report")
    path = write_report(args)
    print(f"report written to {path}", file=sys.stdout)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
