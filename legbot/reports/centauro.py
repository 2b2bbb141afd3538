"""The centauro paper's report from a directory of centauro run logs: Table 1 (obstacle size
errors) from our runs beside the paper's, per scenario the plan sequence, outcome, time and
planning time, whether every paper obstacle got the paper's crossing, and one PNG per run of
the wheel heights against the terrain (like Fig. 14)."""

import math
import pathlib
import statistics

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from legbot.analysis import estimation  # noqa: E402
from legbot.analysis.analyze import analyze  # noqa: E402
from legbot.analysis.frames import frame_positions  # noqa: E402
from legbot.analysis.plans import crossings  # noqa: E402
from legbot.recording import channels  # noqa: E402
from legbot.recording.reader import open_log  # noqa: E402
from legbot.reports.inputs import logs_of  # noqa: E402

# Table 1 of the paper (simulation column), m
PAPER_TABLE1 = {"depth": {"min": 0.007, "max": 0.053, "avg": 0.026, "std": 0.030},
                "height": {"min": 0.001, "max": 0.010, "avg": 0.005, "std": 0.005}}
PAPER_PLANNING_MS = 1.0
WHEEL_LINKS = ("FL_contact", "FR_contact", "HL_contact", "HR_contact")
# The paper's obstacles (sec. 3: depth x width x height, m) and how each is crossed, the first
# crossing whose primitives are not disabled: A stepped over (stepped on and down without
# StepOver), B stepped on, C stepped on with all four wheels, D driven around
PAPER_OBSTACLES = {"A": ((0.20, 1.0, 0.15), ("StepOver", "StepOn")), "B": ((0.40, 1.0, 0.15), ("StepOn",)),
                   "C": ((1.50, 0.8, 0.15), ("StepOn all four",)), "D": ((0.15, 0.45, 0.19), ("DriveAround",))}
# a scene box is a paper obstacle when its size is this close (depth, width, height; m): the
# width's bound lets a wider bar count as A or B
PAPER_SIZE_TOLERANCE_M = (0.03, 0.25, 0.02)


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


def paper_label(obstacle):
    """The paper's name (A-D) of a /scene box of that size, or None."""
    for label, (size, _) in PAPER_OBSTACLES.items():
        if all(abs(a - b) <= tol for a, b, tol in zip(obstacle["size"], size, PAPER_SIZE_TOLERANCE_M)):
            return label
    return None


def plan_problems(found, obstacles, disabled=()):
    """Why the plans ``found`` (legbot.analysis.plans.plans) of a run differ from the paper's
    with the primitives ``disabled``: one phrase per paper obstacle of ``obstacles`` (/scene
    dicts) without a plan or with a plan that crosses it otherwise than PAPER_OBSTACLES says,
    and per plan for no obstacle of the scene; [] when every plan is the paper's."""
    per_box, unmatched = crossings(found, obstacles)
    problems = []
    for box, done in per_box:
        label = paper_label(box)
        if label is None:
            continue
        expected = next((c for c in PAPER_OBSTACLES[label][1] if c.split()[0] not in disabled), None)
        where = f"{label} at ({box['position'][0]:.2f}, {box['position'][1]:.2f})"
        if not done:
            problems.append(f"{where} not planned")
        elif any(c != expected for c in done):
            problems.append(f"{where}: {', '.join(done)}, expected {expected}")
    problems += [f"a plan at ({u['center_xy'][0]:.2f}, {u['center_xy'][1]:.2f}) for no obstacle" for u in unmatched]
    return problems


def disabled_primitives(log_path):
    """The controller's disabled_primitives in the scenario a log was run from."""
    params = (open_log(log_path).scenario().get("controller") or {}).get("params") or {}
    return tuple(params.get("disabled_primitives") or ())


def write_report(log_dir, out_dir):
    """Analyse every .mcap of ``log_dir`` and write ``out_dir``/report.md and the PNGs."""
    log_dir, out_dir = pathlib.Path(log_dir), pathlib.Path(out_dir)
    paths = logs_of(log_dir, lambda scenario: (scenario.get("controller") or {}).get("name") == "centauro",
                    "controller centauro", "run the centauro scenarios first")
    out_dir.mkdir(parents=True, exist_ok=True)
    rows, errors = [], {"depth": [], "height": [], "center": []}
    for path in paths:
        report = analyze(path)
        data = report.to_json()
        for found in _box_errors(path, report.obstacles):  # Table 1: absolute errors per estimate
            errors["depth"].append(abs(found["size_x_m"][0]))
            errors["height"].append(abs(found["size_z_m"][0]))
            errors["center"].append(found["center_m"][0])
        plans = data.get("plans") or []
        png = out_dir / f"{path.stem}-wheels.png"
        plot_wheels(path, report.obstacles, png)
        problems = plan_problems(plans, report.obstacles, disabled_primitives(path))
        rows.append((report.scenario, path.name, report.status, report.duration_s,
                     " | ".join(" ".join(p["primitives"]) for p in plans) or "-",
                     max((p["planning_ms"] for p in plans), default=float("nan")),
                     "; ".join(problems) or "yes", png.name))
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
              "## Runs", "", "Paper's plans: every obstacle of the paper's sizes (A-D, sec. 3) planned, each plan the "
              "paper's crossing of it (A step over, or step on and down without StepOver; B step on; C step on "
              "with all four wheels; D drive around), and no plan for an obstacle that is not there.", "",
              "| scenario | log | status | sim time (s) | plan sequence | planning (ms, max) | paper's plans | wheels |",
              "|---|---|---|---|---|---|---|---|"]
    for scenario, name, status, duration, seq, planning, verdict, png in rows:
        lines.append(f"| {scenario} | {name} | {status} | {duration:.1f} | {seq} | {planning:.2f} | {verdict} | "
                     f"![]({png}) |")
    lines += ["", "## Success per scenario", "",
              "| scenario | runs | reached the goal | fell | paper's plans | goal with the paper's plans |",
              "|---|---|---|---|---|---|"]
    for scenario in sorted({row[0] for row in rows}):
        mine = [row for row in rows if row[0] == scenario]
        lines.append(f"| {scenario} | {len(mine)} | {sum(r[2].startswith('goal') for r in mine)} | "
                     f"{sum(r[2].startswith('fall') for r in mine)} | {sum(r[6] == 'yes' for r in mine)} | "
                     f"{sum(r[2].startswith('goal') and r[6] == 'yes' for r in mine)} |")
    reached = sum(row[2].startswith("goal") for row in rows)
    as_paper = sum(row[2].startswith("goal") and row[6] == "yes" for row in rows)
    lines += ["", f"{reached} of {len(rows)} runs reached the goal, {as_paper} of them with the paper's plans."]
    lines += ["", f"Paper: every plan correct, planning ~{PAPER_PLANNING_MS:g} ms."]
    report_path = out_dir / "report.md"
    report_path.write_text("\n".join(lines) + "\n")
    return report_path
