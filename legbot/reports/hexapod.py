"""The tactile hexapod paper's report (Fig. 16-18 and 20, sec. 4) from a `legbot sweep` of
scenarios/hexapod/sweep.yaml: Markdown tables and PNG plots, ours beside the paper's."""

import pathlib

import numpy as np

from legbot.analysis import paper_values as paper
from legbot.analysis.aggregate import stats
from legbot.errors import UserError
from legbot.reports.inputs import NUMBER, OPTIONAL_NUMBER, check_fields, check_list, read_json, read_wall_seconds

GAIT, DENSITY, HEIGHT, DISTANCE, ENABLED = ("controller.params.gait", "obstacle_field.density", "height",
                                            "distance", "controller.params.enabled")
CONDITIONS = [(d, h, s) for s in ("1m", "2m") for d in ("low", "high") for h in ("small", "large")]


#: What the report reads of a row that has a result (see _usable), beside the axes.
RESULT_FIELDS = {"log": str, "relative_error": OPTIONAL_NUMBER, "final_error.distance_m": NUMBER,
                 "final_error.dx_m": NUMBER, "final_error.dy_m": NUMBER, "final_error.dyaw_deg": NUMBER}


def load_rows(sweep_dir):
    """The sweep's summary rows (failed runs are counted apart); UserError naming summary.json
    and the row when it is not a summary of scenarios/hexapod/sweep.yaml."""
    path = pathlib.Path(sweep_dir) / "summary.json"
    if not path.exists():
        raise UserError(f"{path}: no sweep summary here; run `legbot sweep` first")
    rows = check_list(path, "the file", read_json(path))
    if not rows:
        raise UserError(f"{path}: expected the runs of a sweep of scenarios/hexapod/sweep.yaml, found none")
    for i, row in enumerate(rows):
        check_fields(path, str(i), row, {})
    missing = [k for k in (GAIT, DENSITY, HEIGHT, DISTANCE, ENABLED) if rows and k not in rows[0]]
    if missing:
        raise UserError(f"{path}: expected a sweep of scenarios/hexapod/sweep.yaml; missing axes {missing}")
    for i, row in enumerate(rows):
        if _usable([row]):
            check_fields(path, str(i), row, RESULT_FIELDS)
    return rows


def _usable(rows):
    """Rows that are results: no error, a final error, and not cut off by Ctrl-C / SIGTERM (an
    interrupted run's distance to the goal is where it was stopped, not where its walk ended)."""
    return [r for r in rows if not r.get("error") and r.get("final_error.distance_m") is not None
            and r.get("status") != "interrupted"]


def _select(rows, **where):
    keys = {"gait": GAIT, "density": DENSITY, "height": HEIGHT, "distance": DISTANCE, "enabled": ENABLED}
    return [r for r in rows if all(r.get(keys[k]) == v for k, v in where.items())]


def _cm(rows, key="final_error.distance_m"):
    return stats([abs(r[key]) * 100 for r in rows])


def _fmt(s):
    return "-" if not s["n"] else f"{s['mean']:.1f} ± {s['std']:.1f} (n={s['n']})"


def condition_table(rows):
    """Fig. 20 as a table: distance error (cm) per condition and gait, with and without."""
    lines = ["| condition | gait | ours, method (cm) | ours, blind (cm) | method / blind | paper, blind mean abs dx, dy (cm) "
             "| paper, method range (cm) |", "|---|---|---|---|---|---|---|"]
    for density, height, distance in CONDITIONS:
        for gait in ("wave", "tripod"):
            cell = dict(density=density, height=height, distance=distance, gait=gait)
            method, blind = _cm(_select(rows, enabled=True, **cell)), _cm(_select(rows, enabled=False, **cell))
            ratio = f"{method['mean'] / blind['mean']:.2f}" if method["n"] and blind["n"] and blind["mean"] else "-"
            ref = paper.HEXAPOD_BASELINE_LOW_1M.get((gait, height)) if (density, distance) == ("low", "1m") else None
            ref_text = f"{ref[0]}, {ref[1]}" if ref else "not reported"
            low, high = paper.HEXAPOD_METHOD_RANGE_CM[distance]
            lines.append(f"| {density} density, {height}, {distance} | {gait} | {_fmt(method)} | {_fmt(blind)} | "
                         f"{ratio} | {ref_text} | {low}-{high} |")
    return "\n".join(lines)


def relative_errors(rows):
    """Mean relative error with the method and blind over the same conditions, and their ratio."""
    method = stats([r["relative_error"] for r in _select(rows, enabled=True)])
    blind = stats([r["relative_error"] for r in _select(rows, enabled=False)])
    ratio = method["mean"] / blind["mean"] if method["n"] and blind["n"] and blind["mean"] else None
    return method, blind, ratio


def wave_wins(rows):
    """(conditions where the wave gait's mean method error beats the tripod's, conditions compared)."""
    wins = compared = 0
    for density, height, distance in CONDITIONS:
        cell = dict(density=density, height=height, distance=distance, enabled=True)
        wave, tripod = _cm(_select(rows, gait="wave", **cell)), _cm(_select(rows, gait="tripod", **cell))
        if wave["n"] and tripod["n"]:
            compared += 1
            wins += wave["mean"] < tripod["mean"]
    return wins, compared


def plot_quadrants(rows, path):
    """Fig. 16-18: end positions (dx, dy) around the goal with the heading change as an arrow."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 5), sharex=True, sharey=True)
    for ax, gait in zip(axes, ("wave", "tripod")):
        for enabled, colour, label in ((False, "tab:red", "blind"), (True, "tab:blue", "method")):
            chosen = _select(rows, gait=gait, enabled=enabled)
            if not chosen:
                continue
            dx = np.array([r["final_error.dx_m"] for r in chosen]) * 100
            dy = np.array([r["final_error.dy_m"] for r in chosen]) * 100
            yaw = np.radians([r["final_error.dyaw_deg"] for r in chosen])
            ax.quiver(dx, dy, np.cos(yaw), np.sin(yaw), color=colour, angles="xy", scale=25, width=0.004,
                      label=f"{label} (n={len(chosen)})")
        ax.axhline(0, color="k", lw=0.8)
        ax.axvline(0, color="k", lw=0.8)
        ax.set_title(f"{gait} gait: end positions relative to the goal")
        ax.set_xlabel("dx along the start heading (cm)")
        ax.set_aspect("equal", adjustable="box")
        if ax.get_legend_handles_labels()[0]:  # a sweep without this gait's runs has nothing to label
            ax.legend(loc="upper left")
    axes[0].set_ylabel("dy to the left (cm)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_conditions(rows, path):
    """Fig. 20: bars of the mean distance error per condition, wave vs tripod, method vs blind."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(12, 4.5))
    x = np.arange(len(CONDITIONS))
    bars = (("wave", True, -0.3, "tab:blue"), ("tripod", True, -0.1, "tab:orange"),
            ("wave", False, 0.1, "lightsteelblue"), ("tripod", False, 0.3, "navajowhite"))
    for gait, enabled, offset, colour in bars:
        means = [_cm(_select(rows, gait=gait, enabled=enabled, density=d, height=h, distance=s))["mean"] or 0
                 for d, h, s in CONDITIONS]
        ax.bar(x + offset, means, 0.2, color=colour, label=f"{gait}, {'method' if enabled else 'blind'}")
    ax.set_xticks(x, [f"{d}\n{h}\n{s}" for d, h, s in CONDITIONS])
    ax.set_ylabel("distance error at the goal (cm)")
    ax.legend(ncol=4)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def model_table(rows):
    """The analytical error model (eqs 8-14) beside the measured error, method runs."""
    from legbot.analysis.error_model import predict_error

    lines = ["| condition | gait | runs | measured abs dx (cm) | predicted abs dx (cm) | mean abs difference dx (cm) "
             "| measured abs dy (cm) | predicted abs dy (cm) |", "|---|---|---|---|---|---|---|---|"]
    for density, height, distance in CONDITIONS:
        for gait in ("wave", "tripod"):
            chosen = _select(rows, enabled=True, gait=gait, density=density, height=height, distance=distance)
            if not chosen:
                continue
            predicted = [predict_error(r["log"]) for r in chosen]
            dx = [r["final_error.dx_m"] * 100 for r in chosen]
            dy = [r["final_error.dy_m"] * 100 for r in chosen]
            pdx = [p["dx_m"] * 100 for p in predicted]
            pdy = [p["dy_m"] * 100 for p in predicted]
            diff = float(np.mean(np.abs(np.array(dx) - np.array(pdx))))
            lines.append(f"| {density}, {height}, {distance} | {gait} | {len(chosen)} | {np.mean(np.abs(dx)):.1f} | "
                         f"{np.mean(np.abs(pdx)):.1f} | {diff:.1f} | {np.mean(np.abs(dy)):.1f} | "
                         f"{np.mean(np.abs(pdy)):.1f} |")
    return "\n".join(lines)


def write_report(sweep_dir, out_dir):
    """Write report.md, conditions.png and quadrants.png into ``out_dir``; returns report.md's path."""
    sweep_dir, out_dir = pathlib.Path(sweep_dir), pathlib.Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    all_rows = load_rows(sweep_dir)
    wall = read_wall_seconds(sweep_dir)  # every input checked before a plot is written
    wall_text = f"{wall} s wall time for the sweep on this machine" if wall is not None else "wall time not recorded"
    rows = _usable(all_rows)
    method, blind, ratio = relative_errors(rows)
    wins, compared = wave_wins(rows)
    plot_conditions(rows, out_dir / "conditions.png")
    plot_quadrants(rows, out_dir / "quadrants.png")
    statuses = {}
    for row in all_rows:
        key = "error" if row.get("error") else row.get("status", "?")
        statuses[key] = statuses.get(key, 0) + 1
    ratio_text = f"{ratio:.2f}" if ratio is not None else "-"
    text = f"""# Tactile hexapod paper, reproduced

Sweep: `{sweep_dir}`: {len(all_rows)} runs ({', '.join(f'{k} {v}' for k, v in sorted(statuses.items()))}); {wall_text}.
Open-loop walks with the `tactile` controller (method) and the same gait blind (`enabled: false`).

## Relative error (|error| / distance), all conditions

| | ours | paper |
|---|---|---|
| with the method | {_rate(method)} | ~{paper.HEXAPOD_RELATIVE_ERROR['method']:.0%} |
| blind | {_rate(blind)} | ~{paper.HEXAPOD_RELATIVE_ERROR['baseline']:.0%} |
| method / blind | {ratio_text} | {paper.HEXAPOD_RELATIVE_ERROR['method'] / paper.HEXAPOD_RELATIVE_ERROR['baseline']:.2f} |

Wave beats tripod (method, mean distance error) in {wins} of {compared} conditions; paper:
{paper.HEXAPOD_WAVE_WINS[0]} of {paper.HEXAPOD_WAVE_WINS[1]}.

## Distance error per condition (Fig. 20)

The paper gives per-condition numbers only for the blind runs on low-density terrain at 1 m
(Fig. 16, mean absolute dx, dy) and the range of the method's errors per distance (Fig. 20).

{condition_table(rows)}

![conditions](conditions.png)

## End positions (Fig. 16-18)

![quadrants](quadrants.png)

## Analytical error model (eqs 8-14) against the measured error

{model_table(rows)}
"""
    learned = sweep_dir / "learned" / "report.md"
    if learned.exists():
        text += "\n## Learned longitudinal-error predictor\n\n" + learned.read_text()
    path = out_dir / "report.md"
    path.write_text(text)
    return path


def _rate(s):
    return "-" if not s["n"] else f"{s['mean']:.1%} ± {s['std']:.1%} (n={s['n']})"
