"""PNG of a run: the xy path with start, goal, obstacle footprints in their scenario colours
and the decisions marked where they were taken, and yaw over time."""

import contextlib
import math
import os

import matplotlib
import matplotlib.patches as patches
import matplotlib.pyplot as plt
from matplotlib.backend_bases import FigureCanvasBase
import numpy as np

from legbot.analysis.analyze import analyze
from legbot.analysis.decisions import collapse
from legbot.analysis.gait_plot import draw_gait_diagram
from legbot.errors import UserError
from legbot.yamlio import file_problem

matplotlib.use("Agg")


def check_plot_path(png_path):
    """A UserError naming --plot ``png_path`` when matplotlib has no writer for its extension or
    the file cannot be created there; checked before a log is analysed, so a bad path is not
    found only after the metrics are printed. The file is left as it was."""
    formats = sorted(FigureCanvasBase.get_supported_filetypes())
    suffix = png_path.suffix.lower().removeprefix(".")
    if suffix not in formats:  # no extension: matplotlib would write png_path + ".png", not png_path
        found = f".{suffix}" if suffix else "none"
        raise UserError(f"--plot {png_path}: expected an image extension ({', '.join(formats)}), found {found}")
    existed = os.path.lexists(png_path)
    problem = file_problem(png_path) if existed else None
    if problem is not None:  # a FIFO would block the open below, a device swallow the plot
        raise UserError(f"--plot {png_path}: {problem}")
    with _writing(png_path):
        open(png_path, "ab").close()  # appends nothing: an existing plot is not truncated
    if not existed:
        os.unlink(png_path)


@contextlib.contextmanager
def _writing(path):
    """Turn an OSError while writing plot ``path`` into a UserError naming it."""
    try:
        yield
    except OSError as exc:
        raise UserError(f"--plot {path}: cannot write the file: {exc.strerror or exc}") from None


def _footprint(obstacle):
    """A matplotlib patch of an obstacle's ground footprint (world xy, m)."""
    x, y = obstacle["position"][:2]
    sx, sy = obstacle["size"][:2]
    yaw_deg = math.degrees(obstacle["yaw"])
    style = {"facecolor": tuple(obstacle.get("color", (0.55, 0.45, 0.35, 0.9)))[:3], "edgecolor": "black",
             "alpha": 0.6}
    if obstacle["type"] == "box":
        return patches.Rectangle((x - sx / 2, y - sy / 2), sx, sy, angle=yaw_deg,
                                 rotation_point="center", **style)
    return patches.Ellipse((x, y), sx, sy, angle=yaw_deg, **style)


def _mark_decisions(ax, traj, runs):
    """A dot where the body was at each decision-timeline entry, labelled with its action
    (or kind) and count."""
    if not runs:
        return
    times = np.array([run.t for run in runs])
    x = np.interp(times, traj.t, traj.xy[:, 0])
    y = np.interp(times, traj.t, traj.xy[:, 1])
    ax.plot(x, y, "o", color="tab:orange", markersize=4, label="decisions")
    for run, xi, yi in zip(runs, x, y):
        text = (run.label or run.kind) + (f"x{run.count}" if run.count > 1 else "")
        ax.annotate(text, (xi, yi), textcoords="offset points", xytext=(3, 4), fontsize=7, color="tab:orange")


def plot_analysis(analysis, png_path):
    """Write a PNG of ``analysis`` to ``png_path``: left the xy path in the world frame (m)
    with start, goal tolerance circle and obstacle footprints; right yaw (deg) over time (s);
    below them the gait diagram when the log has foot contacts."""
    traj = analysis.trajectory
    gaits = analysis.legged.get("gaits")
    if gaits:
        fig, axes = plt.subplot_mosaic([["xy", "yaw"], ["gait", "gait"]], figsize=(12, 8),
                                       gridspec_kw={"width_ratios": [3, 2], "height_ratios": [5, 3]})
        ax_xy, ax_yaw = axes["xy"], axes["yaw"]
        draw_gait_diagram(axes["gait"], gaits)
    else:
        fig, (ax_xy, ax_yaw) = plt.subplots(1, 2, figsize=(12, 5),
                                            gridspec_kw={"width_ratios": [3, 2]})
    for obstacle in analysis.obstacles:
        ax_xy.add_patch(_footprint(obstacle))
    ax_xy.plot(traj.xy[:, 0], traj.xy[:, 1], color="tab:blue", label="path")
    _mark_decisions(ax_xy, traj, collapse(analysis.decisions))
    ax_xy.plot(*traj.xy[0], "o", color="tab:blue", label="start")
    ax_xy.plot(*traj.xy[-1], "x", color="tab:red", label="end")
    if analysis.goal is not None:
        goal = analysis.goal
        ax_xy.add_patch(patches.Circle((goal["x_m"], goal["y_m"]), goal["tolerance_m"],
                                       fill=False, edgecolor="tab:green", label="goal tolerance"))
        ax_xy.plot(goal["x_m"], goal["y_m"], "+", color="tab:green", label="goal")
    ax_xy.set_aspect("equal", adjustable="datalim")
    ax_xy.autoscale_view()
    ax_xy.set_xlabel("x (m)")
    ax_xy.set_ylabel("y (m)")
    ax_xy.set_title(f"{analysis.scenario} seed {analysis.seed}: {analysis.status}")
    ax_xy.grid(True, alpha=0.3)
    ax_xy.legend(loc="best", fontsize="small")
    ax_yaw.plot(traj.t, np.degrees(np.unwrap(traj.yaw)), color="tab:purple")
    ax_yaw.set_xlabel("simulation time (s)")
    ax_yaw.set_ylabel("yaw (deg, counter-clockwise)")
    ax_yaw.grid(True, alpha=0.3)
    fig.tight_layout()
    try:
        with _writing(png_path):  # e.g. the disk filled up since check_plot_path
            fig.savefig(png_path, dpi=100)
    finally:
        plt.close(fig)


def plot_run(log_path, png_path):
    """Analyse the log at ``log_path`` and write its PNG (see plot_analysis) to ``png_path``."""
    plot_analysis(analyze(log_path), png_path)
