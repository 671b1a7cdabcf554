"""Pictures of the models and of the pass pipeline (``python -m heuristics.plots --out DIR``).

Model pictures: a flat and a chip kick (distance and speed over time, chip height over distance
with its touchdowns), a 2-D bang-bang move, and the slow/fast moving-robot circles over time.
Pipeline pictures re-creating the paper's figures: the PRESSURE score over the field for three
ball positions (paper Fig. 3), the INTERCEPTION heat map of straight passes from the ball to
every field position with the slow and fast circles of one opponent at two times (Fig. 6), and a
"pipeline view" of one random world (candidate targets coloured by failed filter or score, the
selected pass and its phase).

Colours follow the paper: our team (the team to move, attacking +x) is yellow, the opponents
blue; scores go from red (0) to green (1).

matplotlib is imported here only (the ``render`` extra); the rest of :mod:`heuristics` does not
need it. Every figure is a function returning a ``matplotlib.figure.Figure``; ``coarse=True``
lowers the grid resolution for fast smoke tests.
"""

from __future__ import annotations

import argparse
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Rectangle
from numpy.typing import NDArray

from heuristics._types import FloatArray
from heuristics.ball import BallParams, ChipBallTrajectory, FlatBallTrajectory
from heuristics.bang_bang import BangBang2D
from heuristics.generation import generation_circles, kick_origins
from heuristics.geometry import BALL_RADIUS, ROBOT_RADIUS, Field
from heuristics.moving_robot import accelerating_robot, stopping_robot
from heuristics.passes import PassBatch, create_passes
from heuristics.pipeline import PassPipeline, PipelineOutput
from heuristics.rating import RATERS, GoalKickConfig, PassRating, RatingConfig, RatingContext
from heuristics.scenes import random_world
from heuristics.selection import SelectionConfig, admissible_counts
from heuristics.world import WorldState

OUR_COLOR = "#f2c200"
THEIR_COLOR = "#2b6cd4"
BALL_COLOR = "#ff7f0e"
SCORE_CMAP = "RdYlGn"


# ------------------------------------------------------------------------------ drawing helpers


def draw_field(ax: Axes, field: Field) -> None:
    """Field lines, penalty areas, goals and centre circle on ``ax`` (metres, equal aspect)."""
    hl, hw = field.half_length, field.half_width
    line: dict[str, Any] = {"color": "white", "lw": 1.2, "zorder": 1}
    ax.add_patch(Rectangle((-hl, -hw), 2 * hl, 2 * hw, fill=False, **line))
    ax.plot([0, 0], [-hw, hw], **line)
    ax.add_patch(Circle((0, 0), field.center_circle_radius, fill=False, **line))
    for sign in (-1.0, 1.0):
        x0 = sign * hl
        x1 = sign * (hl - field.penalty_area_depth)
        y = field.penalty_area_width / 2
        ax.plot([x0, x1, x1, x0], [-y, -y, y, y], **line)
        g = field.goal_width / 2
        xg = sign * (hl + field.goal_depth)
        ax.plot([x0, xg, xg, x0], [-g, -g, g, g], color="0.2", lw=2, zorder=1)
    b = field.boundary_width
    ax.set_xlim(-hl - b, hl + b)
    ax.set_ylim(-hw - b, hw + b)
    ax.set_aspect("equal")
    ax.set_facecolor("#3c8d3c")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")


def draw_robots(ax: Axes, world: WorldState, labels: bool = True) -> None:
    """Both teams (ours yellow, theirs blue) with their row indices, and the ball."""
    for pos, ori, color in (
        (world.our_pos, world.our_orientation, OUR_COLOR),
        (world.their_pos, world.their_orientation, THEIR_COLOR),
    ):
        assert ori is not None
        for i, (p, a) in enumerate(zip(pos, ori, strict=True)):
            ax.add_patch(Circle(tuple(p), ROBOT_RADIUS, color=color, ec="black", lw=0.6, zorder=5))
            ax.plot(
                [p[0], p[0] + ROBOT_RADIUS * np.cos(a)],
                [p[1], p[1] + ROBOT_RADIUS * np.sin(a)],
                color="black",
                lw=0.8,
                zorder=6,
            )
            if labels:
                ax.annotate(
                    str(i), tuple(p), ha="center", va="center", fontsize=6, zorder=7, color="k"
                )
    ax.add_patch(Circle(tuple(world.ball_pos), 2.5 * BALL_RADIUS, color=BALL_COLOR, zorder=8))


def _grid(field: Field, step: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    xs = np.arange(-field.half_length, field.half_length + 1e-9, step)
    ys = np.arange(-field.half_width, field.half_width + 1e-9, step)
    gx, gy = np.meshgrid(xs, ys)
    return xs, ys, np.stack([gx.ravel(), gy.ravel()], axis=-1)


def _simple_batch(source: FloatArray, targets: FloatArray) -> PassBatch:
    """Passes from ``source`` to each target with neutral kick data (for geometric raters)."""
    n = targets.shape[0]
    delta = targets - source
    kick_vel = np.zeros((n, 3))
    kick_vel[:, :2] = delta / np.maximum(np.linalg.norm(delta, axis=1), 1e-9)[:, None] * 4.0
    f = np.ones(n)
    return PassBatch(
        source=np.tile(source, (n, 1)),
        target=targets,
        kick_vel=kick_vel,
        kick_speed=4.0 * f,
        duration=f,
        receiving_speed=2.0 * f,
        shooter=np.zeros(n, dtype=np.int64),
        receiver=np.zeros(n, dtype=np.int64),
        redirect=np.zeros(n, dtype=bool),
        preparation_time=0.0 * f,
        impact_time=0.0 * f,
    )


# ------------------------------------------------------------------------------ model pictures


def flat_ball_figure(coarse: bool = False) -> Figure:
    """Flat kicks: distance and speed over time, sliding and rolling phases marked."""
    params = BallParams()
    fig = Figure(figsize=(9, 3.6), layout="constrained")
    ax_d, ax_v = fig.subplots(1, 2)
    for speed in (2.0, 4.0, 6.2):
        traj = FlatBallTrajectory.from_kick(np.zeros(2), np.array([speed, 0.0]), params)
        t_rest = float(traj.time_at_rest)
        t = np.linspace(0.0, t_rest * 1.05, 60 if coarse else 600)
        dist = np.linalg.norm(traj.pos_at(t), axis=-1)
        vel = np.linalg.norm(traj.vel_at(t), axis=-1)
        (line,) = ax_d.plot(t, dist, label=f"kick {speed:.1f} m/s")
        ax_v.plot(t, vel, color=line.get_color())
        ts = float(traj.t_switch)
        ax_v.plot([ts], [float(np.linalg.norm(traj.vel_at(ts)))], "o", color=line.get_color())
        ax_d.plot([t_rest], [float(np.linalg.norm(traj.final_pos))], "x", color="k")
    ax_d.set(xlabel="time [s]", ylabel="distance [m]", title="Flat kick: distance")
    ax_v.set(xlabel="time [s]", ylabel="speed [m/s]", title="Speed (dot: slide → roll)")
    ax_d.legend()
    for ax in (ax_d, ax_v):
        ax.grid(alpha=0.3)
    fig.suptitle(
        f"Flat ball model: slide {params.acc_slide} m/s², roll {params.acc_roll} m/s² (x: at rest)"
    )
    return fig


def chip_ball_figure(coarse: bool = False) -> Figure:
    """Chip kicks: height over distance with touchdowns; horizontal distance/speed over time."""
    params = BallParams()
    t = np.linspace(0.0, 5.0, 100 if coarse else 1000)
    fig = Figure(figsize=(10, 3.6), layout="constrained")
    ax_h, ax_d = fig.subplots(1, 2, width_ratios=[1.6, 1])
    ax_v = ax_d.twinx()
    for speed in (3.0, 4.5, 5.5):
        v = speed / np.sqrt(2.0)
        traj = ChipBallTrajectory.from_kick(np.zeros(2), np.array([v, 0.0, v]), params)
        pos = traj.pos_at(t)
        (line,) = ax_h.plot(pos[:, 0], pos[:, 2], label=f"kick {speed:.1f} m/s at 45°")
        td = traj.touchdown_locations
        ax_h.plot(td[:, 0], np.zeros(len(td)), "v", color=line.get_color(), ms=5)
        ax_d.plot(t, pos[:, 0], color=line.get_color())
        ax_v.plot(t, np.linalg.norm(traj.vel_at(t)[:, :2], axis=-1), "--", color=line.get_color())
    ax_h.set_xlim(-0.1, 6.5)
    ax_h.axhline(params.max_interceptable_height, color="0.4", lw=0.8, ls=":")
    ax_h.annotate(
        "max. interceptable height", (0.1, params.max_interceptable_height + 0.01), fontsize=7
    )
    ax_h.set(xlabel="distance [m]", ylabel="height [m]", title="Chip: height (▼ touchdowns)")
    ax_h.legend(fontsize=8)
    ax_d.set(xlabel="time [s]", ylabel="distance [m] (solid)", title="Distance and speed")
    ax_v.set_ylabel("horizontal speed [m/s] (dashed)")
    ax_h.grid(alpha=0.3)
    ax_d.grid(alpha=0.3)
    fig.suptitle(
        f"Chip ball model: damping xy {params.chip_damping_xy_first_hop}/"
        f"{params.chip_damping_xy_other_hops}, z {params.chip_damping_z}"
    )
    return fig


def bang_bang_figure(coarse: bool = False) -> Figure:
    """A 2-D bang-bang move with an initial velocity: path with time marks, speed per axis."""
    s0, s1, v0 = np.array([0.0, 0.0]), np.array([2.0, 1.0]), np.array([0.0, 1.5])
    traj = BangBang2D(s0, s1, v0, v_max=2.0, a_max=3.0)
    total = float(traj.total_time)
    t = np.linspace(0.0, total, 50 if coarse else 400)
    pos = traj.position(t)
    vel = traj.velocity(t)
    fig = Figure(figsize=(9, 3.8), layout="constrained")
    ax_p, ax_v = fig.subplots(1, 2)
    ax_p.plot(pos[:, 0], pos[:, 1], color="k")
    marks = np.arange(0.0, total, 0.25)
    mp = traj.position(marks)
    ax_p.plot(mp[:, 0], mp[:, 1], "o", ms=4, color="tab:red", label="every 0.25 s")
    ax_p.plot(*s0, "s", color="tab:blue", label="start (v0 = (0, 1.5) m/s)")
    ax_p.plot(*s1, "*", ms=12, color="tab:green", label="destination")
    ax_p.set(xlabel="x [m]", ylabel="y [m]", title="Path", aspect="equal")
    ax_p.legend(fontsize=8)
    ax_v.plot(t, vel[:, 0], label="v_x")
    ax_v.plot(t, vel[:, 1], label="v_y")
    ax_v.plot(t, np.linalg.norm(vel, axis=-1), "k--", label="|v|")
    ax_v.axhline(2.0, color="0.5", lw=0.8, ls=":")
    ax_v.set(xlabel="time [s]", ylabel="velocity [m/s]", title=f"Velocity (total {total:.2f} s)")
    ax_v.legend(fontsize=8)
    for ax in (ax_p, ax_v):
        ax.grid(alpha=0.3)
    fig.suptitle("Synchronous 2-D bang-bang trajectory (v_max 2 m/s, a_max 3 m/s²)")
    return fig


def moving_robot_figure(coarse: bool = False) -> Figure:
    """Slow (stopping) and fast (accelerating) reachable circles of a moving opponent."""
    cfg = RatingConfig().interception
    pos, vel = np.array([0.0, 0.0]), np.array([1.0, 0.5])
    fast = accelerating_robot(pos, vel, 3.0, 3.5, ROBOT_RADIUS, cfg.fast_reaction_time)
    slow = stopping_robot(
        pos,
        vel,
        cfg.slow_vel,
        cfg.slow_acc,
        cfg.slow_brk,
        ROBOT_RADIUS,
        cfg.slow_reaction_time,
    )
    times = (0.5, 1.0, 1.5)
    fig = Figure(figsize=(9, 4.2), layout="constrained")
    ax, ax_r = fig.subplots(1, 2, width_ratios=[1.4, 1])
    colors = [f"C{i}" for i in range(len(times))]
    for t, color in zip(times, colors, strict=True):
        c_f, r_f = fast.horizon(t)
        c_s, r_s = slow.horizon(t)
        ax.add_patch(Circle(tuple(c_f), float(r_f), fill=False, color=color, lw=1.5))
        ax.add_patch(Circle(tuple(c_s), float(r_s), fill=False, color=color, lw=1.2, ls="--"))
        ax.plot(*c_f, "+", color=color)
        ax.annotate(f"{t:g} s", (c_f[0] + r_f * 0.72, c_f[1] + r_f * 0.72), color=color, fontsize=8)
    ax.add_patch(Circle(tuple(pos), ROBOT_RADIUS, color=THEIR_COLOR))
    ax.arrow(0, 0, vel[0] * 0.5, vel[1] * 0.5, width=0.02, color="k", zorder=5)
    ax.set(xlabel="x [m]", ylabel="y [m]", aspect="equal", title="Circles at horizons")
    ax.set_xlim(-3.0, 5.0)
    ax.set_ylim(-3.5, 4.5)
    ax.plot([], [], "k-", label="fast: accelerating (3 m/s, 3.5 m/s²)")
    ax.plot([], [], "k--", label="slow: stopping (1 m/s, 1 m/s², brake 2.5)")
    ax.legend(fontsize=8, loc="lower right")
    th = np.linspace(0.0, 2.0, 40 if coarse else 200)
    ax_r.plot(th, fast.horizon(th)[1], label="fast radius")
    ax_r.plot(th, slow.horizon(th)[1], "--", label="slow radius")
    ax_r.set(xlabel="horizon t [s]", ylabel="radius [m]", title="Radius over time")
    ax_r.legend(fontsize=8)
    for a in (ax, ax_r):
        a.grid(alpha=0.3)
    fig.suptitle("Moving robots (paper §1.2): opponent at (0, 0) moving with (1, 0.5) m/s")
    return fig


# ------------------------------------------------------------------------------ pipeline pictures


def _lone_world(field: Field, ball: FloatArray) -> WorldState:
    """One own robot at the ball, no opponents."""
    return WorldState(
        field=field,
        ball_pos=ball,
        ball_vel=np.zeros(2),
        our_pos=(ball - np.array([0.1, 0.0]))[None],
        our_vel=np.zeros((1, 2)),
        their_pos=np.zeros((0, 2)),
        their_vel=np.zeros((0, 2)),
        our_keeper=None,
    )


def pressure_figure(coarse: bool = False) -> Figure:
    """PRESSURE over the field for three ball positions (paper Fig. 3)."""
    field = Field.div_a()
    xs, ys, points = _grid(field, 0.3 if coarse else 0.05)
    balls = [np.array([-3.0, -1.0]), np.array([0.0, 0.0]), np.array([3.0, 1.5])]
    fig = Figure(figsize=(15, 4.2), layout="constrained")
    axes = fig.subplots(1, 3)
    image: Any = None
    for ax, ball in zip(axes, balls, strict=True):
        ctx = RatingContext.build(_lone_world(field, ball))
        score = RATERS[PassRating.PRESSURE].rate(_simple_batch(ball, points), ctx)
        draw_field(ax, field)
        image = ax.pcolormesh(
            xs, ys, score.reshape(len(ys), len(xs)), cmap=SCORE_CMAP, vmin=0, vmax=1, zorder=0
        )
        ax.add_patch(Circle(tuple(ball), 0.1, color=BALL_COLOR, ec="k", zorder=8))
        ax.set_title(f"ball at ({ball[0]:g}, {ball[1]:g}) m")
    fig.colorbar(image, ax=list(axes), label="PRESSURE score", shrink=0.9)
    fig.suptitle("Pressure score of a pass to each target (our team attacks +x)")
    return fig


def _passes_from_ball(
    world: WorldState, targets: FloatArray, shooter: int, receiver: int
) -> tuple[PassBatch, NDArray[np.int8]]:
    """Straight kicks (kick type 0, no minimum duration or preparation) from the ball to each
    of ``targets`` (n, 2) [m]: :func:`create_passes`' batch and rejection reasons."""
    n = len(targets)
    return create_passes(
        world,
        np.broadcast_to(world.ball_pos, (n, 2)),
        targets,
        np.full(n, shooter),
        np.full(n, receiver),
        np.zeros(n, dtype=np.int64),
        np.zeros(n),
        np.zeros(n),
    )


def _interception_world() -> WorldState:
    field = Field.div_a()
    return WorldState(
        field=field,
        ball_pos=np.array([-2.0, -1.0]),
        ball_vel=np.zeros(2),
        our_pos=np.array([[-5.5, 0.0], [1.5, 2.0], [-2.1, -1.0]]),
        our_vel=np.zeros((3, 2)),
        their_pos=np.array([[5.6, 0.0], [-0.5, 1.2], [1.0, -1.2], [3.0, 0.5], [0.0, -3.5]]),
        their_vel=np.array([[0.0, 0.0], [0.0, 0.0], [0.5, 0.0], [0.0, 0.0], [0.0, 0.5]]),
        our_orientation=np.array([0.0, -2.5, 0.0]),
        our_keeper=0,
        their_keeper=0,
        ball_handler=2,
    )


def interception_figure(coarse: bool = False) -> Figure:
    """INTERCEPTION of straight passes from the ball to every position (paper Fig. 6).

    Passes are planned without a receiver (no minimum duration, no preparation time). The slow
    (dashed) and fast (solid) circles of opponent 2 are drawn at two times of one pass, with the
    ball positions P1 and P2 at those times.
    """
    world = _interception_world()
    field = world.field
    xs, ys, points = _grid(field, 0.3 if coarse else 0.08)
    n = len(points)
    shooter = 2
    receiver = 1
    batch, reasons = _passes_from_ball(world, points, shooter, receiver)
    ctx = RatingContext.build(world)
    score = np.full(n, np.nan)
    score[reasons == 0] = RATERS[PassRating.INTERCEPTION].rate(batch, ctx)
    fig = Figure(figsize=(11, 7.6), layout="constrained")
    ax = fig.subplots()
    draw_field(ax, field)
    image = ax.pcolormesh(
        xs, ys, score.reshape(len(ys), len(xs)), cmap=SCORE_CMAP, vmin=0, vmax=1, zorder=0
    )
    draw_robots(ax, world)
    # One example pass near opponent 2: of a fan of targets 4 m from the ball, the one whose
    # minimum score against that opponent is closest to 0.5 (as in the paper's figure).
    cfg = ctx.config.interception
    opp = 2
    lim = world.their_limits
    pos, vel = world.their_pos[opp], world.their_vel[opp]
    fast = accelerating_robot(
        pos, vel, lim.v_max, lim.acc_max, ROBOT_RADIUS, cfg.fast_reaction_time
    )
    slow = stopping_robot(
        pos,
        vel,
        cfg.slow_vel,
        cfg.slow_acc,
        cfg.slow_brk,
        ROBOT_RADIUS,
        cfg.slow_reaction_time,
    )
    angles = np.linspace(-0.9, 0.3, 61)
    fan = world.ball_pos + 4.0 * np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    example, _ = _passes_from_ball(world, fan, shooter, receiver)
    flat = FlatBallTrajectory.from_kick(
        np.broadcast_to(world.ball_pos, (len(example), 1, 2)),
        example.kick_vel[:, None, :2],
        ctx.ball,
    )
    tt = np.linspace(0.0, 1.0, 200)[None, :] * example.duration[:, None]
    c_f, r_f = fast.horizon(tt)
    c_s, r_s = slow.horizon(tt)
    ball_t = flat.pos_at(tt)
    s = (np.linalg.norm((c_f + c_s) / 2 - ball_t, axis=-1) - r_s) / np.maximum(r_f - r_s, 1e-9)
    best = int(np.argmin(np.abs(s.min(axis=1) - 0.5)))
    target = example.target[best]
    flat = flat[best, 0]
    t2 = float(tt[best, int(np.argmin(s[best]))])
    t1 = 0.35 * t2
    s_min = float(s[best].min())
    ax.annotate(
        "",
        xy=tuple(target),
        xytext=tuple(world.ball_pos),
        arrowprops={"arrowstyle": "->", "color": "k", "lw": 1.5},
        zorder=9,
    )
    for label, tb, color in (("P1", t1, "white"), ("P2", t2, "black")):
        cf, rf = fast.horizon(tb)
        cs, rs = slow.horizon(tb)
        ax.add_patch(Circle(tuple(cf), float(rf), fill=False, color=color, lw=1.4, zorder=9))
        ax.add_patch(
            Circle(tuple(cs), float(rs), fill=False, color=color, lw=1.2, ls="--", zorder=9)
        )
        p = flat.pos_at(tb)
        ax.plot(*p, "o", color=color, ms=5, zorder=10)
        ax.annotate(
            f"{label} (t = {tb:.2f} s)", tuple(p + 0.12), color=color, fontsize=8, zorder=10
        )
    # Where our receiver 1 could receive a pass: its generation circle (spec §7.3).
    origin = kick_origins(world)[0]
    circle = generation_circles(world, origin, np.array([receiver]))
    cr, rr = circle.centers[0], float(circle.radii[0])
    ax.add_patch(Circle(tuple(cr), rr, fill=False, color="0.85", lw=1.5, ls=":", zorder=9))
    ax.annotate(
        f"robot {receiver} can receive here",
        (cr[0], cr[1] + rr + 0.08),
        ha="center",
        color="black",
        fontsize=8,
        zorder=10,
        bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.7},
    )
    fig.colorbar(image, ax=ax, label="INTERCEPTION score", shrink=0.8)
    ax.set_title(
        "Interception score of a straight pass from the ball to each target; circles of "
        f"opponent {opp} (solid fast, dashed slow) at P1 and P2 (min. score {s_min:.2f} at P2)",
        fontsize=9,
    )
    return fig


def pipeline_view_figure(coarse: bool = False, seed: int = 3) -> Figure:
    """One random 6v6 world through the pipeline: candidates, filters, scores, the choice."""
    world = random_world(np.random.default_rng(seed), Field.div_b(), 6, 6)
    out = PassPipeline().run(world, rng=np.random.default_rng(seed))
    return pipeline_output_figure(out)


def pipeline_output_figure(out: PipelineOutput, selection: SelectionConfig | None = None) -> Figure:
    """Draw a :class:`PipelineOutput`: generation circles, candidate targets (rejected ones by
    the name of the failed filter, passed ones by their best INTERCEPTION score), the selected
    pass and its phase, and how many passes each phase of ``selection`` (default: the paper's
    table) admits, ignoring selection hysteresis."""
    world = out.world
    fig = Figure(figsize=(11, 7.8), layout="constrained")
    ax = fig.subplots()
    draw_field(ax, world.field)
    if out.circles is not None:
        for c, r in zip(out.circles.centers, out.circles.radii, strict=True):
            ax.add_patch(Circle(tuple(c), float(r), fill=False, color="white", ls=":", lw=1.0))
    draw_robots(ax, world)
    rejected: dict[str, list[FloatArray]] = {}
    passed: list[FloatArray] = []
    for robot, targets in out.receiver_targets.items():
        for p, name in zip(targets, out.receiver_target_filters[robot], strict=True):
            if name is None:
                passed.append(p)
            else:
                rejected.setdefault(name, []).append(p)
    markers = ["x", "+", "1", "2", "3", "4", "|", "_", "D", "s", "^", "v"]
    for i, (name, pts) in enumerate(sorted(rejected.items())):
        arr = np.array(pts)
        ax.scatter(
            arr[:, 0],
            arr[:, 1],
            marker=markers[i % len(markers)],
            color=f"C{i % 10}",
            s=30,
            zorder=6,
            label=f"{name} ({len(pts)})",
        )
    image = None
    if len(out.batch):
        inter = out.score(PassRating.INTERCEPTION)
        order = np.argsort(inter)
        image = ax.scatter(
            out.batch.target[order, 0],
            out.batch.target[order, 1],
            c=np.clip(inter[order], 0, 1),
            cmap=SCORE_CMAP,
            vmin=0,
            vmax=1,
            s=np.where(out.batch.is_chip[order], 60, 25),
            marker="o",
            ec="k",
            lw=0.4,
            zorder=7,
        )
    elif passed:
        arr = np.array(passed)
        ax.scatter(arr[:, 0], arr[:, 1], color="white", s=20, zorder=7)
    sel = out.selected_pass
    if sel is not None:
        ax.annotate(
            "",
            xy=sel.target,
            xytext=sel.source,
            arrowprops={"arrowstyle": "-|>", "color": "magenta", "lw": 2.0},
            zorder=9,
        )
    if image is not None:
        fig.colorbar(image, ax=ax, label="INTERCEPTION (large: chip, small: straight)", shrink=0.8)
    if out.kick_origin is not None:
        ax.plot(*out.kick_origin.pos, "s", mfc="none", mec="magenta", ms=9, zorder=9)
    if rejected:
        ax.legend(fontsize=7, loc="upper left", title="rejected by", title_fontsize=7)
    if sel is None:
        choice = "no pass selected"
    else:
        kind = "chip" if sel.is_chip else "straight"
        choice = f"selected: {kind} pass to robot {sel.receiver} in phase '{out.selected_phase}'"
    counts = admissible_counts(out.batch, out.scores, world.game_state, None, selection)
    admitted = ", ".join(f"{name} {n}" for name, n in counts.items())
    ax.set_title(
        f"Pipeline view: {len(out.batch)} rated passes; {choice}\n"
        f"passes admitted per phase: {admitted}\n"
        "ours yellow, theirs blue; dotted: generation circles; square: kick origin",
        fontsize=9,
    )
    return fig


def goal_kick_figure(coarse: bool = False) -> Figure:
    """GOAL_KICK of straight passes from the ball to every position, in the style of Fig. 6:
    the paper's meaning (the chance to score from the target, Decision 5) next to the release's
    formula (the improvement over shooting from the source), both with the pass's own shooter
    and receiver excluded as obstacles. The ball lies in their half with a fairly open view of
    the goal, so the release formula rates most targets near 0 although they are good shooting
    positions."""
    world = WorldState(
        field=Field.div_a(),
        ball_pos=np.array([2.6, -0.6]),
        ball_vel=np.zeros(2),
        our_pos=np.array([[-5.5, 0.0], [2.5, 2.0], [2.51, -0.6]]),
        our_vel=np.zeros((3, 2)),
        their_pos=np.array([[5.7, 0.1], [4.1, 1.4], [3.3, -2.2], [1.8, 1.2]]),
        their_vel=np.zeros((4, 2)),
        our_orientation=np.array([0.0, 0.0, 0.0]),
        our_keeper=0,
        their_keeper=0,
        ball_handler=2,
    )
    field = world.field
    xs, ys, points = _grid(field, 0.3 if coarse else 0.06)
    keep = points[:, 0] > 0.0  # their half: where a goal kick means something
    xs = xs[xs > 0.0]
    n = int(keep.sum())
    batch, reasons = _passes_from_ball(world, points[keep], 2, 1)
    fig = Figure(figsize=(10, 5.6), layout="constrained")
    axes = fig.subplots(1, 2)
    for ax, improvement, title in (
        (axes[0], False, "paper (default): chance to score from the target"),
        (axes[1], True, "release formula: min(relative(s_tgt - s_src, 0, 0.5), s_tgt)"),
    ):
        cfg = RatingConfig(goal_kick=GoalKickConfig(improvement_over_source=improvement))
        score = np.full(n, np.nan)
        score[reasons == 0] = RATERS[PassRating.GOAL_KICK].rate(
            batch, RatingContext.build(world, cfg)
        )
        draw_field(ax, field)
        image = ax.pcolormesh(
            xs,
            ys,
            score.reshape(len(ys), len(xs)),
            cmap=SCORE_CMAP,
            vmin=0,
            vmax=1,
            zorder=0,
        )
        draw_robots(ax, world)
        ax.set_xlim(-0.2, field.half_length + field.boundary_width)
        ax.set_title(f"GOAL_KICK, {title}", fontsize=9)
    fig.colorbar(image, ax=axes, label="GOAL_KICK score", shrink=0.8)
    return fig


FIGURES: dict[str, Callable[[bool], Figure]] = {
    "flat_ball": flat_ball_figure,
    "chip_ball": chip_ball_figure,
    "bang_bang": bang_bang_figure,
    "moving_robot": moving_robot_figure,
    "pressure": pressure_figure,
    "interception": interception_figure,
    "goal_kick": goal_kick_figure,
    "pipeline_view": pipeline_view_figure,
}
"""Figure name → builder (``coarse`` argument); the PNG file is ``<name>.png``."""


def write_all(
    out: str | Path, names: Sequence[str] | None = None, *, coarse: bool = False, dpi: int = 110
) -> list[Path]:
    """Write the named figures (default: all) as PNGs into ``out``; returns the paths."""
    directory = Path(out)
    directory.mkdir(parents=True, exist_ok=True)
    chosen = list(FIGURES) if names is None else list(names)
    unknown = [n for n in chosen if n not in FIGURES]
    if unknown:
        raise ValueError(f"unknown figure(s) {unknown}; accepted: {list(FIGURES)}")
    paths = []
    for name in chosen:
        fig = FIGURES[name](coarse)
        path = directory / f"{name}.png"
        fig.savefig(path, dpi=dpi)
        paths.append(path)
    return paths


def main(argv: Sequence[str] | None = None) -> None:
    """CLI: ``python -m heuristics.plots --out DIR [--only NAME ...] [--coarse]``."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True, help="output directory for the PNG files")
    parser.add_argument("--only", nargs="+", choices=list(FIGURES), help="figures to write")
    parser.add_argument("--coarse", action="store_true", help="low resolution (fast)")
    parser.add_argument("--dpi", type=int, default=110, help="PNG resolution")
    args = parser.parse_args(argv)
    for path in write_all(args.out, args.only, coarse=args.coarse, dpi=args.dpi):
        print(path)


if __name__ == "__main__":
    main()
