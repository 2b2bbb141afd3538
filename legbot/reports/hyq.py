"""The hyq paper's report (sec. VII) from a directory of hyq run logs (a `legbot sweep` output).

Per experiment (pallet, four bars, single bar) and mode (vision, blind): whether each trial
reached the goal, its mean and lowest trunk velocity, and its frontal-foot, shin and body
collisions (legbot.analysis.collisions); the trunk velocity against distance with and without
vision (like Fig. 10); each leg's foothold reactions over time in a vision run (like Fig. 11);
the classifier's held-out accuracy; the paper's statements beside our numbers.
"""

import json
import pathlib

import numpy as np

from legbot.analysis.analyze import analyze
from legbot.perception.foothold import WEIGHTS_PATH
from legbot.recording import channels
from legbot.recording.reader import open_log
from legbot.reports.inputs import logs_of

PAPER = {
    "pallet": "With vision the trunk velocity stays stable; blind, it drops below zero and the robot sometimes "
              "gets stuck (Fig. 10 top, 0.5 m/s).",
    "bars": "With vision frontal collisions are eliminated and shin collisions significantly reduced; blind, the "
            "velocity drops to negative values (Fig. 10 bottom, 0.25 m/s).",
    "single-bar": "With vision all four legs react (LF, RF forward; LH back then forward; RH forward) and the "
                  "velocity is kept; blind, both front legs collide and the velocity drops to 0 (Fig. 11).",
}


def _experiment(name):
    for key in ("single-bar", "pallet", "bars"):
        if key in name:
            return key
    return name


def load_trial(path):
    """One run's summary: experiment, vision, seed, status, velocities, collisions, reactions."""
    run = analyze(path)
    log = open_log(path)
    scenario = log.scenario()
    params = scenario.get("controller", {}).get("params", {})
    reactions = []
    for _, t, decision in log.messages([channels.DECISIONS.topic]):
        if decision.get("kind") == "foothold":
            reactions.append((t, decision["leg"], decision["class"], decision["offset_xy_m"][0]))
    profile = run.velocity_profile or {}
    yaw = float(run.trajectory.yaw[0])
    progress = float((run.trajectory.xy[-1] - run.trajectory.xy[0]) @ [np.cos(yaw), np.sin(yaw)])
    return {"path": str(path), "experiment": _experiment(run.scenario), "vision": bool(params.get("vision", True)),
            "command_mps": params.get("velocity_mps"), "seed": run.seed, "status": run.status,
            "mean_speed_mps": progress / run.duration_s if run.duration_s > 0 else None, "min_velocity_mps": profile.get("min_velocity_mps"),
            "profile": profile, "collisions": (run.collisions or {}).get("counts", {}), "reactions": reactions}


def _plot_profiles(trials, experiment, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3))
    for trial in trials:
        profile = trial["profile"]
        ax.plot(profile["distance_m"], profile["velocity_mps"], color="tab:blue" if trial["vision"] else "tab:red",
                alpha=0.6, label="vision" if trial["vision"] else "blind")
    handles, labels = ax.get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    ax.legend(unique.values(), unique.keys())
    ax.set_xlabel("distance walked (m)")
    ax.set_ylabel("trunk velocity (m/s)")
    ax.set_title(f"{experiment}: trunk velocity against distance (like Fig. 10)")
    ax.axhline(0, color="k", lw=0.5)
    fig.tight_layout()
    path = out / f"velocity-{experiment}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _plot_reactions(trial, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(4, 1, figsize=(7, 4), sharex=True)
    for ax, leg in zip(axes, ("LF", "RF", "LH", "RH")):
        points = [(t, dx) for t, name, _, dx in trial["reactions"] if name == leg]
        if points:
            t, dx = zip(*points)
            ax.step(t, dx, where="post")
        ax.set_ylabel(leg)
        ax.set_ylim(-0.12, 0.12)
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title("foothold correction dO_x (m) per leg (like Fig. 11 bottom)")
    fig.tight_layout()
    path = out / f"reactions-{trial['experiment']}-seed{trial['seed']}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _classifier_line():
    info = WEIGHTS_PATH.with_suffix(".json")
    if not info.exists():
        return "No classifier training report found next to the weights."
    data = json.loads(info.read_text())
    accuracies = ", ".join(f"{leg} {value:.3f}" for leg, value in data["holdout_accuracy"].items())
    line = (f"Held-out accuracy (a new instance of each of the {data['n_train_patterns']} training patterns x "
            f"{data['samples']} samples): mean {np.mean(list(data['holdout_accuracy'].values())):.3f} ({accuracies}); "
            f"paper: ~0.90.")
    if "new_pattern_accuracy" in data:
        line += (f" On {data['n_holdout_patterns']} new patterns (new sizes and places): mean "
                 f"{np.mean(list(data['new_pattern_accuracy'].values())):.3f}.")
    return line


def _sum(trials, key):
    return sum(t["collisions"].get(key, 0) for t in trials)


def write_report(log_dir, out):
    """Write ``out``/report.md and its PNGs from the logs of controller hyq under ``log_dir``; returns the path."""
    log_dir, out = pathlib.Path(log_dir), pathlib.Path(out)
    paths = logs_of(log_dir, lambda scenario: (scenario.get("controller") or {}).get("name") == "hyq",
                    "controller hyq", "run `legbot sweep scenarios/hyq/sweep.yaml` first", recursive=True)
    out.mkdir(parents=True, exist_ok=True)
    trials = [load_trial(path) for path in paths]
    lines = ["# HyQ reproduction: reactive trot with heightmap foothold classification", "",
             f"{len(trials)} runs from {log_dir}. Collisions: contacts with obstacles counted by "
             "legbot.analysis.collisions (frontal foot = a swinging foot on a face or edge).", ""]
    for experiment in sorted({t["experiment"] for t in trials}):
        group = [t for t in trials if t["experiment"] == experiment]
        lines += [f"## {experiment}", "", f"Paper: {PAPER.get(experiment, '-')}", "",
                  "| mode | trials | reached goal | stuck/fell | mean forward velocity (m/s) | lowest velocity (m/s) "
                  "| frontal foot | shin | body |", "|---|---|---|---|---|---|---|---|---|"]
        for vision in (True, False):
            runs = [t for t in group if t["vision"] == vision]
            if not runs:
                continue
            lowest = [t["min_velocity_mps"] for t in runs if t["min_velocity_mps"] is not None]
            lines.append(f"| {'vision' if vision else 'blind'} | {len(runs)} | "
                         f"{sum(t['status'] == 'goal' for t in runs)} | "
                         f"{sum(t['status'] in ('stuck', 'fall') for t in runs)} | "
                         f"{np.mean([t['mean_speed_mps'] or 0 for t in runs]):.3f} | "
                         f"{min(lowest) if lowest else float('nan'):.3f} | {_sum(runs, 'frontal_foot')} | "
                         f"{_sum(runs, 'shin')} | {_sum(runs, 'body')} |")
        lines += ["", "Per trial (seed: status, frontal/shin/body):", ""]
        for t in sorted(group, key=lambda t: (not t["vision"], t["seed"] or 0)):
            c = t["collisions"]
            lines.append(f"- {'vision' if t['vision'] else 'blind'} seed {t['seed']}: {t['status']}, "
                         f"{c.get('frontal_foot', 0)}/{c.get('shin', 0)}/{c.get('body', 0)}, "
                         f"lowest velocity {t['min_velocity_mps'] if t['min_velocity_mps'] is not None else float('nan'):.3f} m/s")
        lines += ["", f"![velocity]({_plot_profiles(group, experiment, out).name})", ""]
        shown = next((t for t in group if t["vision"] and any(c != "null" for _, _, c, _ in t["reactions"])), None)
        if shown is not None:
            moves = [f"{leg} {cls} at {t:.2f} s" for t, leg, cls, _ in shown["reactions"] if cls != "null"]
            lines += [f"Reactions of vision seed {shown['seed']} (non-null decisions): " + "; ".join(moves[:40]), "",
                      f"![reactions]({_plot_reactions(shown, out).name})", ""]
    lines += ["## Classifier", "", _classifier_line(), ""]
    path = out / "report.md"
    path.write_text("\n".join(lines))
    return path
