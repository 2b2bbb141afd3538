"""The centauro paper's report from a directory of centauro run logs: Table 1 (obstacle size
errors) from our runs beside the paper's, per scenario the plan sequence, outcome, time and
planning time, and one PNG per run of the wheel heights against the terrain (like Fig. 14)."""

import math
import pathlib
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from legbot.analysis import estimation  # noqa: E402
from legbot.analysis.analyze import analyze  # noqa: E402
from legbot.analysis.frames import frame_positions  # noqa: E402
from legbot.errors import UserError  # noqa: E402
from legbot.recording import channels  # noqa: E402
from legbot.recording.reader import open_log  # noqa: E402

# Table 1 of the paper (simulation column), m
PAPER_TABLE1 = {"depth": {"min": 0.007, "max": 0.053, "avg": 0.026, "std": 0.030},
                "height": {"min": 0.001, "max": 0.010, "avg": 0.005, "std": 0.005}}
PAPER_PLANNING_MS = 1.0
WHEEL_LINKS = ("FL_contact", "FR_contact", "HL_contact", "HR_contact")


def _stats(values):
    if not values:
        return None
    return {"min": min(values), "max": max(values), "avg": statistics.fmean(values),
            "std": statistics.pstdev(values) if len(values) > 1 else 0.0}


def _box_errors(log_path, obstacles):
    """legbot.analysis.estimation errors of every box estimate in the log that matched an obstacle."""
    boxes = [o for o in obstacles if o["type"] == "box"]
    for _, _, estimate in open_log(log_path).messages((channels.ESTIMATES.topic,)):
        found = estimation.errors(estimate, boxes) if "center" in estimate else None
        if found is not None:
            yield found


def terrain_height(obstacles, x, y):
    """Height (m) of the tallest scene box under the point (x, y), 0 on the ground."""
    top = 0.0
    for o in obstacles:
        if o["type"] != "box":
            continue
        c, s = math.cos(o["yaw"]), math.sin(o["yaw"])
        dx, dy = x - o["position"][0], y - o["position"][1]
        if abs(c * dx + s * dy) <= o["size"][0] / 2 and abs(-s * dx + c * dy) <= o["size"][1] / 2:
            top = max(top, o["size"][2])
    return top


def wheel_traces(log_path):
    """Wheel-contact link -> [(t, x, y, z)] in the world, through the log's /tf_static + /tf tree."""
    messages = open_log(log_path).messages([channels.TF_STATIC.topic, channels.TF.topic])
    positions = frame_positions(messages, WHEEL_LINKS)
    traces = {name: [] for name in WHEEL_LINKS}
    for name, (times, xyz) in positions.items():
        traces[name] = [(float(t), *map(float, p)) for t, p in zip(times, xyz)]
    return traces


def plot_wheels(log_path, obstacles, out_png):
    """PNG of each wheel's contact height and the terrain height under it against time."""
    traces = wheel_traces(log_path)
    fig, axes = plt.subplots(len(WHEEL_LINKS), 1, figsize=(8, 8), sharex=True)
    for ax, name in zip(axes, WHEEL_LINKS):
        rows = traces[name]
        if rows:
            ax.plot([r[0] for r in rows], [r[3] for r in rows], label="wheel contact z")
            ax.plot([r[0] for r in rows], [terrain_height(obstacles, r[1], r[2]) for r in rows], "--",
                    label="terrain under it")
        ax.set_ylabel(f"{name.split('_')[0]} z (m)")
    axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("t (s)")
    fig.tight_layout()
    fig.savefig(out_png, dpi=80)
    plt.close(fig)


def write_report(log_dir, out_dir):
    """Analyse every .mcap of ``log_dir`` and write ``out_dir``/report.md and the PNGs."""
    log_dir, out_dir = pathlib.Path(log_dir), pathlib.Path(out_dir)
    paths = sorted(log_dir.glob("*.mcap")) if log_dir.is_dir() else []
    if not paths:
        raise UserError(f"{log_dir}: no .mcap logs in this directory; run the centauro scenarios first")
    out_dir.mkdir(parents=True, exist_ok=True)
    rows, errors = [], {"depth": [], "height": [], "center": []}
    for path in paths:
        report = analyze(path)
        data = report.to_json()
        for found in _box_errors(path, report.obstacles):  # Table 1: absolute errors per estimate
            errors["depth"].append(abs(found["size_x_m"][0]))
            errors["height"].append(abs(found["size_z_m"][0]))
            errors["center"].append(found["center_m"][0])
        plans = data.get("plans", [])
        png = out_dir / f"{path.stem}-wheels.png"
        plot_wheels(path, report.obstacles, png)
        rows.append((report.scenario, path.name, report.status, report.duration_s,
                     " | ".join(" ".join(p["primitives"]) for p in plans) or "-",
                     max((p["planning_ms"] for p in plans), default=float("nan")), png.name))
    lines = ["# CENTAURO reproduction (primitive planning from LiDAR)", "",
             f"{len(paths)} runs from `{log_dir}`.", "", "## Table 1: obstacle size errors (m)", "",
             "| quantity | ours min | max | avg | std | paper (sim) min | max | avg | std |",
             "|---|---|---|---|---|---|---|---|---|"]
    for name in ("depth", "height", "center"):
        ours = _stats(errors[name])
        paper = PAPER_TABLE1.get(name)
        cells = [f"{ours[k]:.3f}" for k in ("min", "max", "avg", "std")] if ours else ["n/a"] * 4
        theirs = [f"{paper[k]:.3f}" for k in ("min", "max", "avg", "std")] if paper else ["within 0.01"] + [""] * 3
        lines.append(f"| {name} | " + " | ".join(cells + theirs) + " |")
    lines += ["", f"{len(errors['depth'])} estimates scored against the nearest true box of /scene.", "",
              "## Runs", "", "| scenario | log | status | sim time (s) | plan sequence | planning (ms, max) | wheels |",
              "|---|---|---|---|---|---|---|"]
    for scenario, name, status, duration, seq, planning, png in rows:
        lines.append(f"| {scenario} | {name} | {status} | {duration:.1f} | {seq} | {planning:.2f} | ![]({png}) |")
    lines += ["", "## Success per scenario", "", "| scenario | runs | reached the goal | fell |", "|---|---|---|---|"]
    for scenario in sorted({row[0] for row in rows}):
        statuses = [row[2] for row in rows if row[0] == scenario]
        lines.append(f"| {scenario} | {len(statuses)} | {sum(s.startswith('goal') for s in statuses)} | "
                     f"{sum(s.startswith('fall') for s in statuses)} |")
    reached = sum(row[2].startswith("goal") for row in rows)
    lines += ["", f"{reached} of {len(rows)} runs reached the goal."]
    lines += ["", f"Paper: every plan correct, planning ~{PAPER_PLANNING_MS:g} ms."]
    report_path = out_dir / "report.md"
    report_path.write_text("\n".join(lines) + "\n")
    return report_path
