"""`legbot benchmark SUITE.yaml`: every (method, robot, course) cell of a suite over its seeds,
run through the sweep machinery (legbot.sweep_named / legbot.sweep.run_planned): local
processes or Ray tasks, complete logs skipped on a re-run, failures in the summary's error
column, Ctrl-C like a sweep. A cell whose method cannot run on its robot gets its one-line
reason (legbot.benchmark.cells.cell_scenario) and no run.

Writes into the output directory: one log per run (``method=..-robot=..-course=..-seed<N>.mcap``;
with the suite's ``keep_logs: representative`` at most two per cell, see legbot.benchmark.logs)
and its analysis and metrics, the sweep's summary.csv / summary.json, and cells.json: the suite's methods, robots, courses
and seeds, and per cell its reason or its runs' metrics and their aggregate
(legbot.analysis.benchmark_metrics), which `legbot report benchmark` turns into the matrix.
"""

import json
import pathlib

from legbot.benchmark.logs import keep_metrics, load_metrics, metrics_path, prune
from legbot.errors import UserError
from legbot.sweep import SweepInterrupted, check_out_files, run_planned
from legbot.sweep_identity import IDENTITY_FILE, check_claim
from legbot.sweep_named import NamedScenarios, check_named, plan_named

CELLS_FILE = "cells.json"
UNFINISHED = ("interrupted", "incomplete", "running")  # statuses of a run a re-run does again


def _point(cell):
    return (("method", cell.method), ("robot", cell.robot), ("course", cell.course))


def _by_cell(runs):
    by_cell = {}
    for run in runs:
        by_cell.setdefault(run.point, []).append(run)
    return by_cell


def plan_benchmark(suite, out_dir):
    """(RunSpecs of every runnable cell x seed, {Cell: reason} of the cells that cannot run)."""
    from legbot.benchmark.cells import cell_scenario

    entries, reasons = [], {}
    for cell in suite.cells():
        for seed in suite.seeds:
            made = cell_scenario(suite, cell, seed)
            if isinstance(made, str):
                reasons[cell] = made
                break
            entries.append((_point(cell), seed, made))
    return plan_named(entries, out_dir), reasons


def cell_table(suite, runs, reasons, rows):
    """The cells.json content: per cell its reason, or its runs' metrics and their aggregate.
    ``rows``: the summary rows (error column and status); a failed run is listed with its
    error only, a stopped or not yet started one is counted as pending."""
    from legbot.analysis.benchmark_metrics import cell_metrics, representative
    from legbot.sweep_analysis import has_result

    summary = {row["log"]: row for row in rows}
    by_cell = _by_cell(runs)
    cells = []
    for cell in suite.cells():
        entry = {"method": cell.method, "robot": cell.robot, "course": cell.course, "reason": reasons.get(cell)}
        if entry["reason"] is None:
            measured, failed, pending = [], [], 0
            for run in by_cell.get(_point(cell), []):
                row = summary.get(str(run.log_path))
                if row is None or (not row["error"] and row.get("status") in UNFINISHED):
                    pending += 1  # not run yet, or stopped: a re-run does it
                    continue
                error = row["error"]
                if error or not has_result(run.log_path):
                    failed.append({"seed": run.seed, "log": run.log_path.name, "error": error})
                    continue
                try:
                    measured.append({"seed": run.seed, "log": run.log_path.name, **load_metrics(run.log_path)})
                except UserError as exc:
                    failed.append({"seed": run.seed, "log": run.log_path.name, "error": "; ".join(exc.problems)})
            best = representative(measured)
            entry.update(runs=measured, failed=failed, pending=pending, metrics=cell_metrics(measured),
                         representative_log=best["log"] if best else None)
        cells.append(entry)
    from legbot.benchmark.methods import METHODS

    return {"suite": str(suite.path), "name": suite.name, "methods": list(suite.methods),
            "robots": list(suite.robots), "courses": list(suite.courses), "seeds": list(suite.seeds),
            "baseline": suite.baseline, "paper_courses": {m: list(suite.paper_courses(m)) for m in suite.methods},
            "descriptions": {m: METHODS.get(m).description for m in suite.methods}, "cells": cells}


def run_benchmark(suite, out_dir, jobs=1, progress=None, backend="processes", address=None):
    """Run the suite's cells not done yet into ``out_dir`` and write cells.json; returns
    (summary rows, cells.json content). Raises SweepInterrupted after writing both when
    SIGINT/SIGTERM stopped it."""
    out_dir = pathlib.Path(out_dir)
    runs, reasons = plan_benchmark(suite, out_dir)
    source = NamedScenarios(suite.path.resolve(), after_run=keep_metrics)
    check_named(source, runs)
    check_out_files(out_dir, [CELLS_FILE, IDENTITY_FILE] + [metrics_path(run.log_path).name for run in runs], runs)
    check_claim(out_dir, source, runs)  # before pruning: another benchmark's logs are not ours to delete
    by_cell = _by_cell(runs)
    on_finished = None
    if suite.keep_logs == "representative":
        for cell_runs in by_cell.values():  # runs of an earlier, interrupted benchmark
            prune(cell_runs)
        on_finished = lambda run, error: prune(by_cell[run.point])  # noqa: E731
    try:
        rows = run_planned(source, runs, out_dir, jobs, progress, backend, address, on_finished)
    except SweepInterrupted as stopped:
        _write(out_dir, cell_table(suite, runs, reasons, stopped.rows))
        raise
    table = cell_table(suite, runs, reasons, rows)
    _write(out_dir, table)
    return rows, table


def _write(out_dir, table):
    (out_dir / CELLS_FILE).write_text(json.dumps(table, indent=1))
