"""The benchmark's results matrix from a `legbot benchmark` directory (its cells.json).

One Markdown table per course (methods x robots): each cell its success rate over the seeds with
the mean time to goal and cost of transport, linked to one representative log, or the one-line
reason the method cannot run there; a per-cell detail table (final error, collisions, falls,
controller time per step); an overall ranking of the methods; heat maps (PNG) of success rate
and cost of transport; and per paper method whether it beats the blind `walk` baseline's
success rate on a course of its paper's obstacle kinds, and where it does not.
"""

import itertools
import json
import math
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from legbot.analysis.benchmark_metrics import COLLISION_KINDS  # noqa: E402
from legbot.benchmark.methods import BASELINE  # noqa: E402
from legbot.benchmark.runner import CELLS_FILE  # noqa: E402
from legbot.errors import UserError  # noqa: E402
from legbot.reports.inputs import NUMBER, OPTIONAL_NUMBER, check_fields, check_strings, read_json, read_wall_seconds  # noqa: E402


#: What the report reads of cells.json (legbot.benchmark.runner.cell_table): the table, each
#: cell, and a runnable cell's aggregate metrics (legbot.analysis.benchmark_metrics.cell_metrics).
TABLE_FIELDS = {"name": str, "suite": str, "methods": list, "robots": list, "courses": list, "seeds": list,
                "baseline": str, "paper_courses": dict, "descriptions": dict, "cells": list}
CELL_FIELDS = {"method": str, "robot": str, "course": str, "reason": (str, type(None))}
#: Of a runnable cell, each when present (an older cells.json lacks some).
RUNNABLE_FIELDS = {"runs": (list, type(None)), "failed": (list, type(None)), "pending": (int, type(None)),
                   "metrics": (dict, type(None)), "representative_log": (str, type(None))}
METRIC_FIELDS = {"n": int, "success_rate": NUMBER, "time_to_goal_s": OPTIONAL_NUMBER,
                 "cost_of_transport": OPTIONAL_NUMBER, "final_error_m": OPTIONAL_NUMBER, "falls": NUMBER,
                 "collisions": (dict, type(None)), "step_time_s": OPTIONAL_NUMBER}


def load_table(source):
    """cells.json at ``source``; UserError naming the file and the entry when it does not have
    the shape legbot benchmark writes (methods, robots and courses each a non-empty list of
    distinct names, the baseline one of the methods or the catalogue's, every method x robot x
    course cell included)."""
    table = check_fields(source, "", read_json(source), TABLE_FIELDS)
    for key in ("methods", "robots", "courses"):
        names = check_strings(source, key, table[key])
        if not names:
            raise UserError(f"{source}: {key}: expected a non-empty list, as a suite has, found []")
        if len(set(names)) != len(names):
            raise UserError(f"{source}: {key}: expected each name once, found {json.dumps(names)[:80]}")
    if table["baseline"] not in (*table["methods"], BASELINE):
        raise UserError(f"{source}: baseline: expected {BASELINE!r} or one of the methods "
                        f"({', '.join(table['methods'])[:80]}), found {json.dumps(table['baseline'])[:40]}")
    for method, courses in table["paper_courses"].items():
        check_strings(source, f"paper_courses.{method}", courses)
    for i, cell in enumerate(table["cells"]):
        check_fields(source, f"cells.{i}", cell, CELL_FIELDS)
        if cell["reason"] is None:
            check_fields(source, f"cells.{i}", cell, RUNNABLE_FIELDS, required=False)
            for j, failed in enumerate(cell.get("failed") or []):
                check_fields(source, f"cells.{i}.failed.{j}", failed, {"error": (str, type(None))})
            for j, run in enumerate(cell.get("runs") or []):
                check_fields(source, f"cells.{i}.runs.{j}", run, {})
            _check_log_name(source, f"cells.{i}.representative_log", cell.get("representative_log"))
            if cell.get("metrics") is not None:
                metrics = check_fields(source, f"cells.{i}.metrics", cell["metrics"], METRIC_FIELDS)
                check_fields(source, f"cells.{i}.metrics.collisions", metrics["collisions"] or {},
                             dict.fromkeys(COLLISION_KINDS, OPTIONAL_NUMBER), required=False)
                _check_rate(source, f"cells.{i}.metrics", metrics)
    cells = _cell_map(table)
    if len(cells) != len(table["cells"]):
        keys = [(c["method"], c["robot"], c["course"]) for c in table["cells"]]
        twice = next(key for key in keys if keys.count(key) > 1)
        raise UserError(f"{source}: cells: expected one cell per method, robot and course, found {twice} twice")
    for key in itertools.product(table["methods"], table["robots"], table["courses"]):
        if key not in cells:
            raise UserError(f"{source}: cells: expected a cell for method, robot and course {key}, found none")
    return table


def _check_rate(source, where, metrics):
    """UserError unless ``metrics`` (entry ``where`` of ``source``) counts n >= 0 runs with a
    success rate from 0 to 1 (NaN is neither): the tables, ranking and heat maps divide by them."""
    if metrics["n"] < 0 or not 0 <= metrics["success_rate"] <= 1:
        raise UserError(f"{source}: {where}: expected n >= 0 and a success_rate from 0 to 1, found n "
                        f"{metrics['n']} and success_rate {metrics['success_rate']}")


def _check_log_name(source, where, name):
    """UserError unless ``name`` (entry ``where`` of ``source``) is None or the name of a log in
    the benchmark directory (the report links it; a path could point anywhere)."""
    if name is not None and (not name or os.path.basename(name) != name or name in (".", "..")):
        raise UserError(f"{source}: {where}: expected the name of a log in the directory, found "
                        f"{json.dumps(name)[:80]}")


def _cell_map(table):
    return {(c["method"], c["robot"], c["course"]): c for c in table["cells"]}


def _text(cell):
    """What a cell of a course table shows: the reason, the failure, or success rate (a failed run
    counting as no success), time, CoT."""
    if cell["reason"]:
        return cell["reason"].replace("|", "/").replace("\n", " ")
    metrics = cell.get("metrics")
    if metrics is None:
        failed = cell.get("failed") or []
        return f"failed: {(failed[0]['error'] or 'no result')[:120].replace('|', '/')}" if failed else "not run yet"
    extra = []
    if metrics["time_to_goal_s"] is not None:
        extra.append(f"{metrics['time_to_goal_s']:.0f} s")
    if metrics["cost_of_transport"] is not None:
        extra.append(f"CoT {metrics['cost_of_transport']:.2f}")
    if cell.get("failed"):
        extra.append(f"{len(cell['failed'])} failed")
    if cell.get("pending"):
        extra.append(f"{cell['pending']} not run yet")
    return f"{cell_success_rate(cell):.2f}" + (f" ({', '.join(extra)})" if extra else "")


def _link(text, cell, log_dir, out):
    if not cell.get("representative_log"):
        return text
    target = os.path.relpath(log_dir / cell["representative_log"], out)
    return f"[{text}]({target})"


def _number(value, fmt):
    return "-" if value is None else f"{value:{fmt}}"


def course_tables(table, log_dir, out):
    """Markdown lines: one methods x robots table per course."""
    cells, lines = _cell_map(table), []
    for course in table["courses"]:
        lines += [f"### {course}", "", "| method | " + " | ".join(table["robots"]) + " |",
                  "|---|" + "---|" * len(table["robots"])]
        for method in table["methods"]:
            row = [_link(_text(cells[(method, robot, course)]), cells[(method, robot, course)], log_dir, out)
                   for robot in table["robots"]]
            lines.append(f"| {method} | " + " | ".join(row) + " |")
        lines.append("")
    return lines


def detail_table(table):
    """Markdown lines: every runnable cell's metrics in one table (runs: measured and failed;
    success: a failed run counting as no success; the other columns over the measured runs)."""
    lines = ["| method | robot | course | runs | success | ended | time to goal (s) | final error (m) | frontal foot | "
             "leg | body | falls | CoT | controller ms/step |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for cell in table["cells"]:
        m = cell.get("metrics")
        if m is None:
            continue
        c = m["collisions"] or {}
        step = None if m["step_time_s"] is None else 1000 * m["step_time_s"]
        ended = ", ".join(sorted({str(r.get("status")) for r in cell.get("runs") or []}))
        runs = m["n"] + len(cell.get("failed") or [])
        lines.append(f"| {cell['method']} | {cell['robot']} | {cell['course']} | {runs} | {cell_success_rate(cell):.2f} | "
                     f"{ended} | "
                     f"{_number(m['time_to_goal_s'], '.1f')} | {_number(m['final_error_m'], '.3f')} | "
                     f"{_number(c.get('frontal_foot'), '.1f')} | {_number(c.get('leg'), '.1f')} | "
                     f"{_number(c.get('body'), '.1f')} | {m['falls']} | {_number(m['cost_of_transport'], '.2f')} | "
                     f"{_number(step, '.2f')} |")
    return lines


def cell_success_rate(cell):
    """A cell's success rate with its failed runs (the method's error, or a crash) counted as no
    success; None when none of its runs is done."""
    metrics, failed = cell.get("metrics"), len(cell.get("failed") or [])
    measured = metrics["n"] if metrics else 0
    if measured + failed == 0:
        return None
    return (metrics["success_rate"] * measured if metrics else 0.0) / (measured + failed)


def ranking(table):
    """[(method, mean success rate over the cells it ran, cells run, all cells, mean CoT)], best
    first (success rate, then lower cost of transport); a failed run counts as no success."""
    ranked = []
    for method in table["methods"]:
        cells = [c for c in table["cells"] if c["method"] == method]
        rates = [rate for rate in map(cell_success_rate, cells) if rate is not None]
        cots = [c["metrics"]["cost_of_transport"] for c in cells
                if c.get("metrics") and c["metrics"]["cost_of_transport"] is not None]
        ranked.append((method, float(np.mean(rates)) if rates else None, len(rates), len(cells),
                       float(np.mean(cots)) if cots else None))
    return sorted(ranked, key=lambda r: (-(r[1] if r[1] is not None else -1), r[4] if r[4] is not None else math.inf))


#: How a run that is not a success ended, in words (the run status of legbot.sim.loop).
ENDINGS = {"goal": "reached the goal", "timeout": "ran out of time", "stuck": "got stuck (no progress)",
           "fall": "fell", "finished": "stopped outside the goal", "error": "failed", "interrupted": "was stopped"}


def ending(cell):
    """How a measured cell's runs ended, in words: their statuses (a failed run as "failed") and
    the mean final error of the measured ones."""
    statuses = {}
    for run in cell.get("runs") or []:
        statuses[run.get("status")] = statuses.get(run.get("status"), 0) + 1
    if cell.get("failed"):
        statuses["error"] = statuses.get("error", 0) + len(cell["failed"])
    total = sum(statuses.values())
    words = [ENDINGS.get(s, str(s)) + (f" ({n} of {total})" if total > 1 else "") for s, n in statuses.items()]
    error = (cell.get("metrics") or {}).get("final_error_m")
    return ", ".join(words) + ("" if error is None else f", {error:.2f} m from the goal")


def baseline_lines(table):
    """Per paper method: does it beat `walk`'s success rate on at least one course of its
    paper's obstacle kinds (same robot, same course)? Plain sentences, with where it does not."""
    cells, papers, baseline = _cell_map(table), table["paper_courses"], table["baseline"]
    if baseline not in table["methods"]:
        return [f"The suite does not run the `{baseline}` baseline; no comparison."]
    lines = []
    for method in table["methods"]:
        if method == baseline:
            continue
        courses = [c for c in papers.get(method, ()) if c in table["courses"]]
        if not courses:
            lines.append(f"- **{method}**: no course of this suite is of its paper's obstacle kinds; not compared.")
            continue
        wins, misses = [], []
        for course in courses:
            for robot in table["robots"]:
                mine, base = cells[(method, robot, course)], cells[(baseline, robot, course)]
                where = f"{course} on {robot}"
                if mine["reason"]:
                    misses.append(f"{where}: cannot run ({mine['reason']})")
                elif not mine.get("metrics"):
                    misses.append(f"{where}: {_text(mine)}")
                elif base["reason"]:
                    misses.append(f"{where}: {baseline} cannot run there ({base['reason']})")
                elif not base.get("metrics"):
                    misses.append(f"{where}: {baseline} {_text(base)}")
                elif (ours := cell_success_rate(mine)) > (theirs := cell_success_rate(base)):
                    wins.append(f"{where} ({ours:.2f} vs {theirs:.2f})")
                else:
                    misses.append(f"{where}: {ours:.2f} vs {theirs:.2f} ({method} {ending(mine)}; "
                                  f"{baseline} {ending(base)})")
        verdict = "**yes**, on " + "; ".join(wins) if wins else "**no**"
        lines.append(f"- **{method}** beats `{baseline}` on a course of its paper's obstacles ({', '.join(courses)}): "
                     f"{verdict}." + (f" Not on: {'; '.join(misses)}." if misses else ""))
    return lines


def heat_label(value, left, fmt):
    """A heat-map cell's text: the value (NaN: "n/a", the method cannot run there) and how many
    of its runs are ``left`` to do."""
    text = "n/a" if np.isnan(value) else f"{value:{fmt}}"
    if left:
        text = f"{left} left" if np.isnan(value) else f"{text} ({left} left)"
    return text


def heat_map(table, key, title, path, fmt):
    """A PNG of one metric: rows (method, robot), columns courses; a cell that cannot run is grey
    ("n/a"), one whose runs are not all done says how many are left; the success rate counts a
    failed run as no success."""
    rows = [(m, r) for m in table["methods"] for r in table["robots"]]
    cells = _cell_map(table)
    values = np.full((len(rows), len(table["courses"])), np.nan)
    left = np.zeros(values.shape, int)
    for i, (method, robot) in enumerate(rows):
        for j, course in enumerate(table["courses"]):
            cell = cells[(method, robot, course)]
            left[i, j] = cell.get("pending") or 0
            value = cell_success_rate(cell) if key == "success_rate" else (cell.get("metrics") or {}).get(key)
            if value is not None:
                values[i, j] = value
    fig, ax = plt.subplots(figsize=(1.2 * len(table["courses"]) + 3, 0.35 * len(rows) + 1.5))
    cmap = plt.get_cmap("viridis" if key == "success_rate" else "magma_r").with_extremes(bad="lightgrey")
    image = ax.imshow(np.ma.masked_invalid(values), cmap=cmap, aspect="auto",
                      **({"vmin": 0.0, "vmax": 1.0} if key == "success_rate" else {}))
    for (i, j), value in np.ndenumerate(values):
        ax.text(j, i, heat_label(value, left[i, j], fmt), ha="center", va="center", fontsize=7,
                bbox={"facecolor": "white", "alpha": 0.6, "linewidth": 0, "pad": 1})
    ax.set_xticks(range(len(table["courses"])), table["courses"], rotation=30, ha="right")
    ax.set_yticks(range(len(rows)), [f"{m} / {r}" for m, r in rows])
    ax.set_title(title)
    fig.colorbar(image, ax=ax)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def write_report(bench_dir, out):
    """Write ``out``/report.md and its heat maps from ``bench_dir``/cells.json; returns the path."""
    bench_dir, out = pathlib.Path(bench_dir), pathlib.Path(out)
    source = bench_dir / CELLS_FILE
    if not os.path.lexists(source):  # a directory or FIFO there is named by load_table
        raise UserError(f"{bench_dir}: no {CELLS_FILE}; run `legbot benchmark SUITE.yaml --out {bench_dir}` first")
    table = load_table(source)
    out.mkdir(parents=True, exist_ok=True)
    runs = sum(len(c.get("runs") or []) for c in table["cells"])
    failed = sum(len(c.get("failed") or []) for c in table["cells"])
    reasons = sum(1 for c in table["cells"] if c["reason"])
    pending = sum(c.get("pending") or 0 for c in table["cells"])
    wall = read_wall_seconds(bench_dir)
    wall_text = f"{wall} s wall time" if wall is not None else "wall time not recorded"
    lines = [f"# Benchmark: {table['name']}", "",
             f"Suite `{table['suite']}`: {len(table['methods'])} methods x {len(table['robots'])} robots x "
             f"{len(table['courses'])} courses = {len(table['cells'])} cells ({reasons} cannot run), seeds "
             f"{table['seeds']}; {runs} runs measured, {failed} failed"
             + (f", {pending} not run yet (a stopped benchmark: run it again to finish)" if pending else "")
             + f"; {wall_text}.", "",
             "Each cell: success rate over the seeds (goal reached, no fall), then the mean time to goal of the "
             "successful runs and the mean cost of transport (sum |tau omega| dt / (m g d), d the net "
             "displacement), linked to a representative log; or why the method cannot run on that robot. "
             "Every number comes from the logs alone (legbot.analysis.benchmark_metrics).", "",
             "## Does each paper method beat the blind baseline?", "",
             f"Same robot, same course: a paper method's success rate against `{table['baseline']}`'s, on the "
             "courses of its paper's obstacle kinds.", "", *baseline_lines(table), "",
             "## Methods", "", *[f"- `{m}`: {table['descriptions'].get(m, '')}" for m in table["methods"]], "",
             "## Overall ranking", "", "Mean over the cells each method ran, which differ between methods "
             "(see `cells run`), a failed run counting as no success; ties go to the lower cost of transport.", "",
             "| rank | method | mean success rate | cells run | mean CoT |",
             "|---|---|---|---|---|"]
    for i, (method, rate, run_cells, all_cells, cot) in enumerate(ranking(table), 1):
        lines.append(f"| {i} | {method} | {_number(rate, '.2f')} | {run_cells} of {all_cells} | {_number(cot, '.2f')} |")
    success = heat_map(table, "success_rate", "success rate", out / "success_rate.png", ".2f")
    cot = heat_map(table, "cost_of_transport", "cost of transport", out / "cost_of_transport.png", ".2f")
    lines += ["", f"![success rate]({success.name})", "", f"![cost of transport]({cot.name})", "",
              "## Matrix per course", "", *course_tables(table, bench_dir, out),
              "## Every cell", "", *detail_table(table), ""]
    path = out / "report.md"
    path.write_text("\n".join(lines))
    return path
