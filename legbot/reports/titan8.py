"""The titan8 paper's report (sec. 6, experiments 6.1-6.5) from a directory of titan8 run logs:
the action sequences and unit cycles beside the paper's, the runs' outcome and obstacle contacts
by gait phase, and one PNG of the four foot-tip z traces per run (like Fig. 11)."""

import pathlib

from legbot.analysis import paper_values as paper
from legbot.analysis.titan8 import LEG_NUMBERS, LEGS, analyze_titan8, sequence_pattern
from legbot.errors import UserError
from legbot.reports.inputs import logs_of

_NUMBER_OF_LEG = {leg: number for number, leg in LEG_NUMBERS.items()}


def load_runs(log_dir):
    """Analyse every .mcap of controller titan8 in ``log_dir``: (experiment -> [Titan8Analysis]
    sorted by log name, [Titan8Analysis of other scenarios], [(log path, error line)] of unreadable
    logs); a UserError naming the directory when it holds no titan8 log, or with the error lines
    when no log is readable."""
    log_dir = pathlib.Path(log_dir)
    if not log_dir.is_dir():
        raise UserError(f"{log_dir}: no such directory of logs")
    paths = logs_of(log_dir, lambda scenario: (scenario.get("controller") or {}).get("name") == "titan8",
                    "controller titan8", "run the titan8 scenarios first")
    runs, others, failed = {}, [], []
    for path in paths:
        try:
            result = analyze_titan8(path)
        except UserError as exc:
            failed.append((path, " ".join(exc.problems)))
            continue
        if result.experiment in paper.TITAN8_EXPERIMENTS:
            runs.setdefault(result.experiment, []).append(result)
        else:
            others.append(result)
    if failed and not runs and not others:  # nothing to report on: the error, as the other reports give it
        raise UserError([reason for _, reason in failed])
    return runs, others, failed


def cycles_text(numbers, total=None):
    """"5 + 6 + 4 = 15"; ``total`` replaces the sum when given (e.g. the executor's counter)."""
    numbers = list(numbers)
    if not numbers:
        return f"0 = {total or 0}"
    total = sum(numbers) if total is None else total
    return f"{' + '.join(str(n) for n in numbers)} = {total}"


def contacts_text(contacts):
    """A table cell for some ContactClasses: "0", or "3 (2 on top): LH_foot 2, LH_tibia 1"."""
    if not contacts:
        return "0"
    links = {}
    for contact in contacts:
        links[contact.link] = links.get(contact.link, 0) + 1
    on_top = sum(1 for c in contacts if c.on_top)
    top = f" ({on_top} on top)" if on_top else ""
    return f"{len(contacts)}{top}: " + ", ".join(f"{link} {n}" for link, n in sorted(links.items()))


def _yes(flag):
    return "yes" if flag else "no"


def summary_table(runs):
    """One row per paper experiment and run: paper's sequence and cycles, ours, the match."""
    lines = ["| experiment | paper: sequence | paper: cycles | ours: sequence | ours: executed cycles "
             "| ours: planned cycles | total, ours - paper | pattern match | exact match | final status "
             "| falls | swing-phase contacts | support-phase contacts | body contacts |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for exp, (name, sequence, total) in paper.TITAN8_EXPERIMENTS.items():
        paper_cycles = cycles_text(paper.TITAN8_CYCLES[exp], total)
        head = f"| {exp} {name} | {sequence} | {paper_cycles} "
        if exp not in runs:
            lines.append(head + "| not run |" + " - |" * 10)
            continue
        for run in runs[exp]:
            planned = ("-" if run.planned_cycles is None else
                       cycles_text([g.planned_cycles for g in run.groups]))
            pattern_ok = bool(run.sequence) and run.pattern == sequence_pattern(sequence)
            lines.append(
                head + f"| {run.sequence or '(no actions)'} "
                f"| {cycles_text([g.executed_cycles for g in run.groups], run.executed_cycles)} "
                f"| {planned} | {run.executed_cycles - total:+d} | {_yes(pattern_ok)} "
                f"| {_yes(run.sequence == sequence)} | {run.run.status} | {run.run.falls} "
                f"| {contacts_text(run.contacts_in('swing'))} | {contacts_text(run.contacts_in('support'))} "
                f"| {contacts_text(run.contacts_in('body'))} |")
    return "\n".join(lines)


def contact_table(runs):
    """Per run: the paper's contact remark beside our leg-tip contacts by phase."""
    lines = ["| experiment | paper | ours: tip contacts in swing | ours: tip contacts in support "
             "| ours: other leg links touching |", "|---|---|---|---|---|"]
    for exp, (name, _, _) in paper.TITAN8_EXPERIMENTS.items():
        remark = paper.TITAN8_CONTACT_REMARKS[exp] or "not reported"
        for run in runs.get(exp, []):
            tips = [c for c in run.contacts if c.tip]
            others = [c for c in run.contacts if c.leg is not None and not c.tip]
            lines.append(f"| {exp} {name} | {remark} | {contacts_text([c for c in tips if c.phase == 'swing'])} "
                         f"| {contacts_text([c for c in tips if c.phase == 'support'])} | {contacts_text(others)} |")
    return "\n".join(lines)


def actions_table(run):
    """The run's avoidance actions (all but A1) with what the controller measured and why."""
    lines = ["| action | decided at (s) | planned cycles | executed cycles | L (m) | W (m) | H (m) | Zo (m) "
             "| surfaces | reason |", "|---|---|---|---|---|---|---|---|---|---|"]
    chosen = [a for a in run.actions if a.action != "A1"]
    if not chosen:
        return "No avoidance action (only A1)."
    for a in chosen:
        d = a.decision
        lines.append(f"| {a.action} | {a.decided_s:.2f} | {_dash(a.planned_cycles)} | {a.executed_cycles} "
                     f"| {_metres(d.get('distance_m'))} | {_metres(d.get('width_m'))} | {_metres(d.get('height_m'))} "
                     f"| {_metres(d.get('depth_m'))} | {_dash(d.get('n_surfaces'))} | {d.get('reason') or '-'} |")
    return "\n".join(lines)


def other_runs_table(others):
    """One row per titan8 run of a scenario that is not one of the paper's five: its sequence
    and cycles, without a paper column."""
    lines = ["| log | scenario (seed) | sequence | executed cycles | planned cycles | final status | falls "
             "| swing-phase contacts | support-phase contacts | body contacts |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for run in others:
        planned = "-" if run.planned_cycles is None else cycles_text([g.planned_cycles for g in run.groups])
        lines.append(f"| `{pathlib.Path(run.log).name}` | {run.run.scenario} ({run.run.seed}) "
                     f"| {run.sequence or '(no actions)'} "
                     f"| {cycles_text([g.executed_cycles for g in run.groups], run.executed_cycles)} | {planned} "
                     f"| {run.run.status} | {run.run.falls} | {contacts_text(run.contacts_in('swing'))} "
                     f"| {contacts_text(run.contacts_in('support'))} | {contacts_text(run.contacts_in('body'))} |")
    return "\n".join(lines)


_QUANTITY_NAMES = {"width_m": "W (width)", "height_m": "H (height)", "depth_m": "Zo (depth)",
                   "distance_m": "L (distance)"}


def estimation_table(labelled_runs):
    """Per run, per camera quantity (W, H, Zo, L): mean and worst error against the true box in
    /scene, and the true distance at the worst one (legbot.analysis.estimation)."""
    lines = ["| run | quantity | estimates | mean error (m) | mean abs error (m) | worst error (m) "
             "| worst at distance (m) |", "|---|---|---|---|---|---|---|"]
    for label, run in labelled_runs:
        estimation = run.run.estimation
        if not estimation or not estimation["quantities"]:
            lines.append(f"| {label} | - | 0 | - | - | - | - |")
            continue
        for key, q in estimation["quantities"].items():
            lines.append(f"| {label} | {_QUANTITY_NAMES.get(key, key)} | {q['n']} | {q['mean_error_m']:+.3f} "
                         f"| {q['mean_abs_error_m']:.3f} | {q['worst_error_m']:+.3f} "
                         f"| {_metres(q['worst_at_distance_m'])} |")
    return "\n".join(lines)


def _dash(value):
    return "-" if value is None else str(value)


def _metres(value):
    return "-" if value is None else f"{value:.3f}"


def plot_foot_heights(run, path):
    """Like Fig. 11: z (mm, world) of each foot tip over time (s), one panel per leg, the start
    of each action group as a labelled vertical line, the obstacles' top heights dashed, and
    contacts of that leg's links marked (x: in swing, o: in support)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(LEGS), 1, figsize=(11, 8), sharex=True)
    highlight = paper.TITAN8_TRACE_LEG.get(run.experiment)
    for ax, leg in zip(axes, LEGS):
        trace = run.feet.get(leg)
        if trace is not None and len(trace.t):
            ax.plot(trace.t, trace.z * 1000, color="tab:orange" if leg == highlight else "tab:blue", lw=1.2)
        for top in sorted(set(run.obstacle_tops_m)):
            ax.axhline(top * 1000, color="tab:brown", ls="--", lw=0.8)
        for group in run.groups:
            ax.axvline(group.start_s, color="grey", lw=0.7)
        for phase, marker, colour in (("swing", "x", "tab:red"), ("support", "o", "tab:green")):
            hits = [c for c in run.contacts if c.leg == leg and c.phase == phase and c.link_z_m is not None]
            if hits:
                ax.plot([c.t for c in hits], [c.link_z_m * 1000 for c in hits], marker, color=colour,
                        ms=6, mfc="none", label=f"contact in {phase}")
        ax.set_ylabel(f"leg {_NUMBER_OF_LEG[leg]} ({leg})\nz (mm)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=8)
    for group in run.groups:
        axes[0].annotate(group.label, (group.start_s, 1.0), xycoords=("data", "axes fraction"),
                         xytext=(2, 2), textcoords="offset points", fontsize=8, va="bottom")
    axes[-1].set_xlabel("time (s)")
    name = paper.TITAN8_EXPERIMENTS.get(run.experiment, ("", "", 0))[0]
    shown = f"; orange: leg {_NUMBER_OF_LEG[highlight]}, the paper's trace" if highlight else ""
    fig.suptitle(f"{run.experiment} {name}: foot-tip heights, {run.sequence or 'no actions'}{shown}", y=0.995)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _png_name(run, several):
    stem = pathlib.Path(run.log).stem
    return f"titan8-{run.experiment}-{stem}.png" if several else f"titan8-{run.experiment}.png"


def _run_section(run, title, png, paper_line):
    a = run.run
    path = (f"{a.path_length_m:.2f} m (through gait-cycle means; {a.path_length_raw_m:.2f} m with the sway)"
            if a.path_length_basis == "gait_cycle_mean" else f"{a.path_length_m:.2f} m")
    return f"""### {title}: `{pathlib.Path(run.log).name}`

Scenario {a.scenario} (seed {a.seed}); {a.status}{': ' + a.reason if a.reason else ''}; {a.duration_s:.1f} s,
path {path}{'' if run.finished else '; the controller did not log "finished"'}.
{paper_line}Ours: {run.sequence or '(no actions)'}, \
{cycles_text([g.executed_cycles for g in run.groups], run.executed_cycles)} cycles executed.

{actions_table(run)}

![{title} foot-tip heights]({png})
"""


def write_report(log_dir, out_dir):
    """Write report.md and one foot-height PNG per titan8 run of ``log_dir`` into ``out_dir``;
    returns report.md's path. Experiments without a log are listed as "not run"; titan8 runs of
    other scenarios get their own table and sections without a paper column."""
    out_dir = pathlib.Path(out_dir)
    runs, others, failed = load_runs(log_dir)
    titan8_others = [r for r in others if r.actions or r.finished]
    not_titan8 = [r for r in others if not (r.actions or r.finished)]
    out_dir.mkdir(parents=True, exist_ok=True)
    sections, labelled = [], []
    for exp, (name, sequence, total) in paper.TITAN8_EXPERIMENTS.items():
        for run in runs.get(exp, []):
            png = _png_name(run, len(runs[exp]) > 1)
            plot_foot_heights(run, out_dir / png)
            paper_line = f"Paper: {sequence}, {cycles_text(paper.TITAN8_CYCLES[exp], total)} cycles.\n"
            sections.append(_run_section(run, f"{exp} {name}", png, paper_line))
            labelled.append((f"{exp} `{pathlib.Path(run.log).stem}`", run))
    other_sections = []
    for run in titan8_others:
        png = f"titan8-{pathlib.Path(run.log).stem}.png"
        plot_foot_heights(run, out_dir / png)
        other_sections.append(_run_section(run, run.run.scenario, png, ""))
        labelled.append((f"`{pathlib.Path(run.log).stem}`", run))
    lines = [f"""# TITAN-VIII behaviour selection (vision + ultrasonic), reproduced

Logs: `{log_dir}`: {sum(len(v) for v in runs.values())} titan8 experiment runs.
Cycles are unit cycles (every leg moved once, leg order 4, 2, 3, 1); "executed" counts the cycles
the crawl executor started, "planned" the cycles the controller planned when it chose each action.
The pattern match compares the order of actions with the A1 counts ignored (they depend on
where the robot starts); the exact match compares the whole sequence. Contacts are contact
begins of a robot link with an obstacle, classified by the phase of the link's leg at that moment;
"on top" means the link frame (for a foot, its sphere centre) was above the obstacle's top face.

## Action sequences and unit cycles (sec. 6)

{summary_table(runs)}

## Leg contacts with the obstacle

{contact_table(runs)}

## Obstacle sizes measured by the camera (sec. 3, eqs 1-14)

Every camera frame in which the controller found an obstacle, scored from the log alone against
the true box in /scene (`legbot analyze --json` key `estimation`): W across the view, H the
top's height, Zo the depth along the view, L the distance to the front face; error = measured -
true. W is not measured when the bar fills the view from side to side (it spans the path).

{estimation_table(labelled)}

## Runs
"""]
    lines += sections or ["No titan8 experiment runs in this directory.\n"]
    if titan8_others:
        lines.append("## Other titan8 runs (scenarios that are not one of the paper's five)\n")
        lines += [other_runs_table(titan8_others), ""] + other_sections
    if not_titan8:
        lines.append("## Other logs (no titan8 actions)\n")
        lines += [f"- `{pathlib.Path(r.log).name}`: scenario {r.run.scenario}" for r in not_titan8]
        lines.append("")
    if failed:
        lines.append("## Logs that could not be analysed\n")
        lines += [f"- `{path.name}`: {reason}" for path, reason in failed]
        lines.append("")
    path = out_dir / "report.md"
    path.write_text("\n".join(lines))
    return path
