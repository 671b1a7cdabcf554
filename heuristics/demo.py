"""Print the models' key figures and write a picture (``python -m heuristics.demo``).

A quick look at the physical models the pass pipeline stands on: flat and chip ball kicks,
a bang-bang move and the moving-robot circles, with one PNG of the ball trajectories.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from heuristics.ball import (
    BallParams,
    ChipBallTrajectory,
    FlatBallTrajectory,
    chip_kick_speed_for_touchdown,
    flat_kick_speed_for_dist,
)
from heuristics.bang_bang import BangBang2D
from heuristics.moving_robot import accelerating_robot, stopping_robot


def key_figures() -> list[str]:
    """Human-readable lines with the models' key numbers (SI units)."""
    params = BallParams()
    lines = []
    for speed in (2.0, 4.0, 6.2):
        flat = FlatBallTrajectory.from_kick(np.zeros(2), np.array([speed, 0.0]), params)
        lines.append(
            f"flat kick {speed:.1f} m/s: slides {float(flat.t_switch):.3f} s, rests after "
            f"{float(flat.time_at_rest):.2f} s at {float(flat.final_pos[0]):.2f} m, "
            f"reaches 3 m after {float(flat.time_by_dist(3.0)):.3f} s"
        )
    v = float(flat_kick_speed_for_dist(3.0, 3.2, params))
    lines.append(f"straight kick speed to arrive at 3 m with 3.2 m/s: {v:.4f} m/s")
    v_chip = float(chip_kick_speed_for_touchdown(3.0, 6, np.pi / 4, params))
    lines.append(f"chip kick speed for the 7th touchdown at 3 m: {v_chip:.4f} m/s")
    chip = ChipBallTrajectory.from_kick(
        np.zeros(2), np.array([4 / np.sqrt(2), 0, 4 / np.sqrt(2)]), params
    )
    touchdowns = ", ".join(f"{x:.3f}" for x in np.asarray(chip.touchdown_locations)[:, 0][:4])
    lines.append(f"chip 4 m/s at 45°: touchdowns at x = {touchdowns} m ...")
    bb = BangBang2D(np.zeros(2), np.array([1.0, 2.0]), np.zeros(2), 2.0, 3.0)
    lines.append(f"bang-bang (0,0)->(1,2) m, v 2 m/s, a 3 m/s²: {bb.total_time:.4f} s")
    fast = accelerating_robot(np.zeros(2), np.zeros(2), 3.0, 3.0, 0.1415, 0.0)
    slow = stopping_robot(np.zeros(2), np.zeros(2), 1.0, 1.0, 2.5, 0.1415, 0.08)
    for t in (0.5, 1.0):
        _, rf = fast.horizon(t)
        _, rs = slow.horizon(t)
        lines.append(
            f"opponent at rest, t = {t} s: fast circle r = {float(rf):.4f} m, "
            f"slow circle r = {float(rs):.4f} m"
        )
    return lines


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="out/demo", help="folder for the picture")
    args = parser.parse_args(argv)
    for line in key_figures():
        print(line)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    params = BallParams()
    t = np.linspace(0, 4, 400)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    for speed in (2.0, 4.0, 6.2):
        flat = FlatBallTrajectory.from_kick(np.zeros(2), np.array([speed, 0.0]), params)
        ax[0].plot(t, flat.pos_at(t)[:, 0], label=f"flat {speed} m/s")
    chip = ChipBallTrajectory.from_kick(
        np.zeros(2), np.array([4 / np.sqrt(2), 0, 4 / np.sqrt(2)]), params
    )
    p = chip.pos_at(t)
    ax[0].plot(t, p[:, 0], "--", label="chip 4 m/s")
    ax[0].set(xlabel="time [s]", ylabel="distance [m]", title="ball distance over time")
    ax[0].legend()
    ax[1].plot(p[:, 0], p[:, 2])
    ax[1].set(xlabel="distance [m]", ylabel="height [m]", title="chip 4 m/s at 45°")
    fig.tight_layout()
    path = out / "ball_models.png"
    fig.savefig(path, dpi=100)
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
