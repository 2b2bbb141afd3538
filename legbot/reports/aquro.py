"""The AQuRo reproduction report (`legbot report aquro LOG_DIR`): gait diagrams along the S_STIM
ramp and of the injured-leg runs, the sudden-obstacle timeline with node counts, the ladder-rung
errors, each beside the paper's claim, all from the logs alone."""

import pathlib

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

from legbot.analysis.analyze import analyze
from legbot.analysis.gait_plot import draw_gait_diagram
from legbot.recording.reader import open_log
from legbot.reports.inputs import logs_of

matplotlib.use("Agg")

PAPER = {
    "ramp": "S_STIM = time step / 1200 from 0: walk, amble, pace, (symmetrical walk), trot emerge (Fig. 12A)",
    "injured": "right forelimb injured at step 1380, left hindlimb at 1400: a new gait at lower speed, no fall "
               "(Fig. 12B, C)",
    "sudden": "block dropped by the intended foothold 0.1 s after the swing starts; node density rises around "
              "it; by 0.11 s the swing is redirected to a safe (green) area (Fig. 13B)",
    "ladder": "rungs detected and tracked in real time; graspable locations found (Fig. 14A; no error figure)",
}


def _gait_figure(analysis, path):
    fig, ax = plt.subplots(figsize=(12, 3))
    draw_gait_diagram(ax, analysis.legged["gaits"])
    ax.set_title(f"{analysis.scenario}: stance per leg (black), gait segments on top")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def _segments_table(gaits):
    rows = ["| gait | start (s) | end (s) | cycles | duty factor | lags LF / RF / RH vs LH |", "|---|---|---|---|---|---|"]
    for s in gaits["segments"]:
        lags = " / ".join("-" if s["phase_lags"].get(k) is None else f"{s['phase_lags'][k]:.2f}" for k in ("LF", "RF", "RH"))
        rows.append(f"| {s['gait']} | {s['start']:.1f} | {s['end']:.1f} | {s['n_cycles']} | {s['duty_factor']:.2f} | {lags} |")
    return "\n".join(rows)


def _timeline(log_path, appear_t):
    """Node counts of the map around a sudden obstacle's appearance, and the decisions then."""
    rows = ["| t (s) | nodes | unsafe | in foothold regions | in obstacle regions | event |", "|---|---|---|---|---|---|"]
    events = {}
    for topic, t, p in open_log(log_path).messages(["/controller/decisions"]):
        if p.get("kind") == "swing_redirect":
            events[round(t, 3)] = f"swing_redirect {p['leg']}"
    marked = False
    for _, t, p in open_log(log_path).messages(["/sensors/ddgng"]):
        if appear_t - 0.1 <= t <= appear_t + 0.25:
            regions = p["regions"]
            foothold = sum(v for k, v in regions.items() if k.startswith("foothold_"))
            mark = events.get(round(t, 3), "")
            if t >= appear_t and not marked:
                mark, marked = f"first update after the appearance ({appear_t:.3f} s) {mark}".strip(), True
            rows.append(f"| {t:.3f} | {p['n_nodes']} | {p['n_unsafe']} | {foothold} | {regions['obstacle']} | {mark} |")
    return "\n".join(rows)


def _speed(trajectory, t0, t1):
    """Mean speed (m/s) along the path between times t0 and t1 (s), or None."""
    inside = (trajectory.t >= t0) & (trajectory.t <= t1)
    if inside.sum() < 2:
        return None
    xy = trajectory.xy[inside]
    return float(np.linalg.norm(xy[-1] - xy[0]) / (trajectory.t[inside][-1] - trajectory.t[inside][0]))


def _cm_s(speed):
    return "n/a" if speed is None else f"{100 * speed:.1f} cm/s"


def _injury_text(log_path, analysis, window_s=10.0):
    """The injury decisions and the mean speed over ``window_s`` before and after each."""
    out = []
    for _, t, p in open_log(log_path).messages(["/controller/decisions"]):
        if p.get("kind") == "leg_injured":
            before, after = _speed(analysis.trajectory, t - window_s, t), _speed(analysis.trajectory, t, t + window_s)
            out.append(f"{p['leg']} injured at CPG step {p['cpg_step']} ({t:.2f} s, S_STIM {p['s_stim']:.2f}): mean "
                       f"speed {_cm_s(before)} in the {window_s:g} s before, {_cm_s(after)} in the {window_s:g} s after.")
    return " ".join(out)


def _cycle_text(gaits):
    """The shortest cycle and the lowest mean duty factor of a cycle (what an amble or a trot needs)."""
    full = [c for c in gaits["cycles"] if c["gait"] not in ("three-legged", "irregular")]
    if not full:
        return ""
    duty = min(float(np.mean(list(c["duty"].values()))) for c in full)
    period = min(c["end"] - c["start"] for c in full)
    return (f"Over its {len(full)} four-legged cycles: shortest {period:.2f} s, lowest mean duty factor {duty:.2f} "
            f"(an amble needs < 0.5; the cpg controller lifts a paw only while two healthy paws stand).")


def _run_section(name, analysis, out_dir, log_path, cycles=False):
    a = analysis
    png = f"{name}.png"
    _gait_figure(a, out_dir / png)
    notes = " ".join(t for t in (_injury_text(log_path, a), _cycle_text(a.legged["gaits"]) if cycles else "") if t)
    return (f"Scenario {a.scenario} (seed {a.seed}): {a.status}, {a.duration_s:.1f} s, path {a.path_length_m:.2f} m, "
            f"falls {a.falls}.{' ' + notes if notes else ''}\n\n{_segments_table(a.legged['gaits'])}\n\n"
            f"![{name}]({png})\n")


def write_report(log_dir, out_dir):
    """Write ``out_dir``/report.md (and PNGs) from the aquro logs in ``log_dir``; returns its path."""
    log_dir, out_dir = pathlib.Path(log_dir), pathlib.Path(out_dir)
    logs = {p.stem: p for p in logs_of(log_dir, lambda scenario: (scenario.get("robot") or {}).get("name") == "aquro",
                                       "robot aquro", "run `make reproduce-aquro` first")}
    out_dir.mkdir(parents=True, exist_ok=True)
    runs = {name: analyze(path) for name, path in logs.items()}
    lines = ["# AQuRo (CPG gaits, DD-GNG attention, affordances, ladder rungs), reproduced\n",
             f"Logs: `{log_dir}`. Everything below is computed from the logs (`legbot analyze`).\n"]
    lines.append(f"## Gaits along the S_STIM ramp\n\nPaper: {PAPER['ramp']}.\n")
    lines += [_run_section(n, runs[n], out_dir, logs[n], cycles=True) for n in runs
              if n.startswith("ramp") and runs[n].legged["gaits"]]
    lines.append(f"## Injured legs\n\nPaper: {PAPER['injured']}.\n")
    lines += [_run_section(n, runs[n], out_dir, logs[n]) for n in runs
              if n.startswith("injured") and runs[n].legged["gaits"]]
    lines.append(f"## Sudden obstacle\n\nPaper: {PAPER['sudden']}.\n")
    for name, a in runs.items():
        found = a.legged.get("swing_redirects")
        if not name.startswith("sudden") or not found or not found["appearances"]:
            continue
        appear = found["appearances"][0]["t"]
        after = [r for r in found["redirects"] if r["latency_s"] is not None]
        first = (f"first redirect {after[0]['leg']} {after[0]['latency_s']:.3f} s after the appearance, landing "
                 f"{'clear of' if after[0]['clear'] else 'ON'} the obstacle" if after else "no redirect after it")
        others = len(found["redirects"]) - len(after)
        lines.append(f"Scenario {a.scenario}: obstacle appears at {appear:.3f} s; {first}; redirects before any "
                     f"obstacle appeared (false alarms): {others}; robot-obstacle contact begins: {a.contact_events}.\n")
        lines.append(_timeline(logs[name], appear) + "\n")
    lines.append(f"## Ladder rungs\n\nPaper: {PAPER['ladder']}.\n")
    for name, a in runs.items():
        ladder = a.legged.get("ladder")
        if not ladder:
            continue
        rows = ["| true rung z (m) | error to its axis (m) | found in decisions |", "|---|---|---|"]
        for e in ladder["errors"]:
            error = "not found" if e["error_m"] is None else f"{e['error_m']:.4f}"
            rows.append(f"| {e['z_true']:.3f} | {error} | {100 * e['found_fraction']:.0f} % |")
        lines.append(f"Scenario {a.scenario}: {ladder['n_decisions']} ladder_rungs decisions.\n\n" + "\n".join(rows) + "\n")
    path = out_dir / "report.md"
    path.write_text("\n".join(lines))
    return path
