"""`legbot sweep`: one base scenario, a grid of --set overrides and a list of seeds, run in
parallel (local processes, or Ray tasks with ``backend="ray"``), with a summary of every run's
analysis. The file format is documented in docs/sweep.md (`legbot schema sweep`), generated
from ``SWEEP_KEYS`` below.

Every run is checked against the scenario schema, and for what `legbot run` would refuse
(legbot.preflight; legbot.sweep_check), before the first one starts; runs whose logs are
complete are skipped on a re-run, while interrupted, failed and truncated ones run again.
"""

import collections
import csv
import dataclasses
import itertools
import json
import math
import os
import pathlib
import re

from legbot.cli_paths import check_writable_dir
from legbot.config import unknown_key_message
from legbot.errors import UserError
from legbot.sweep_check import check_runs
from legbot.yamlio import file_problem, load_yaml

# key, what it holds, its default, what it means: the sweep file reference (docs/sweep.md)
SWEEP_KEYS = (
    ("base", "string", "required", "the base scenario file, relative to the sweep file"),
    ("grid", "mapping of axis: [value, ...]", "{}",
     "every combination of these axes is run. An axis is a dotted scenario path (`controller.params.gait: "
     "[wave, tripod]`, set like `--set`) or a *named axis*: any name whose values are each `{name: label, "
     "set: {dotted.path: value, ...}}`, so one grid value sets several fields"),
    ("seeds", "list of integers >= 0, or {count: N, start: S}", "[0]",
     "each grid point is run once per seed; `{count: 3}` is `[0, 1, 2]` (the only place to set `seed`: grid and "
     "set may not)"),
    ("set", "mapping of dotted.path: value", "{}", "fixed overrides applied to every run, before the grid's"),
)
KNOWN_KEYS = tuple(key for key, *_ in SWEEP_KEYS)
MAX_RUNS = 100_000  # grid points x seeds; the hexapod reproduction has 288
MAX_NAME_BYTES = 255  # a log file name, the limit of common file systems


class SweepInterrupted(Exception):
    """The sweep was stopped by SIGINT/SIGTERM; ``rows`` is the summary written for what exists."""

    def __init__(self, rows):
        super().__init__("sweep interrupted")
        self.rows = rows


@dataclasses.dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: its grid point (axis -> value or named-axis name), the --set
    overrides that point stands for (dotted path -> value), its seed and log path.
    ``scenario``: the JSON text of the run's own scenario mapping when it comes from a list of
    named scenarios (legbot.sweep_named), else empty."""

    point: tuple
    overrides: tuple
    seed: int
    log_path: pathlib.Path
    scenario: str = ""

    @property
    def set_args(self):
        """The overrides as --set strings."""
        return [set_arg(key, value) for key, value in self.overrides]

    @property
    def label(self):
        """The log file name without its extension."""
        return self.log_path.stem


_ASTRAL = re.compile("([\U00010000-\U0010ffff])")  # one character beyond U+FFFF


def set_arg(key, value):
    """The --set string that gives field ``key`` exactly ``value`` (a plain YAML value)."""
    return f"{key}={_yaml_text(value)}"


def _yaml_text(value):
    """``value`` as flow YAML that reads back as the same value: JSON text, except that a float
    is written the YAML 1.1 way (JSON's 1e-05 reads as a string there; 1.0e-05 is a float) and
    a character beyond U+FFFF as \\U and its eight hex digits (JSON's surrogate pair is invalid YAML)."""
    if isinstance(value, float):
        return _yaml_float(value)
    if isinstance(value, str):
        parts = _ASTRAL.split(value)
        return '"' + "".join(f"\\U{ord(part):08x}" if i % 2 else json.dumps(part)[1:-1]
                             for i, part in enumerate(parts)) + '"'
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_yaml_text(key)}: {_yaml_text(item)}" for key, item in value.items()) + "}"
    if isinstance(value, list):
        return "[" + ", ".join(_yaml_text(v) for v in value) + "]"
    return json.dumps(value)


def _yaml_float(value):
    """A float as YAML 1.1 text that reads back exactly: repr with a '.' before any exponent."""
    if math.isnan(value):
        return ".nan"
    if math.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    text = repr(value)
    return text if "." in text or "e" not in text else text.replace("e", ".0e", 1)


def _expand(axis, value):
    """(grid-point value, overrides) of one axis value: a named axis value sets several fields."""
    if isinstance(value, dict):
        return value["name"], tuple(value["set"].items())
    return value, ((axis, value),)


@dataclasses.dataclass(frozen=True)
class Sweep:
    """A loaded sweep file; ``lines`` maps ("grid", axis) / ("set", key) to 'file:line'."""

    source: pathlib.Path
    base: pathlib.Path
    grid: tuple
    seeds: tuple
    fixed: tuple
    lines: dict = dataclasses.field(default_factory=dict, compare=False)

    @property
    def fixed_args(self):
        """The fixed overrides as --set strings."""
        return [set_arg(key, value) for key, value in self.fixed]

    def scenario_of(self, run):
        """The Scenario of one of its runs: base + fixed + the run's overrides, with its seed."""
        from legbot.scenario import load_scenario

        return load_scenario(self.base, self.fixed_args + run.set_args, seed=run.seed)

    def metadata_of(self, run):
        """The extra log metadata of one of its runs: the swept values and the sweep file."""
        return {"sweep_overrides": json.dumps(dict(run.point)), "sweep_file": str(self.source)}

    def configuration(self):
        """What every run shares, as plain data, for legbot.sweep_identity: the base scenario
        with its extends chain merged, and the fixed overrides."""
        from legbot.scenario import scenario_data

        return {"base": scenario_data(self.base), "set": [list(pair) for pair in self.fixed]}

    after_run = None  # nothing to do after a run beyond its analysis (see legbot.sweep_named)


def _not_plain(value):
    """The type name of the first value inside ``value`` that is not a number, string, boolean,
    null, list or mapping (a YAML date or !!binary: what a --set string cannot carry), or None."""
    if isinstance(value, dict):
        value = list(value.values())
    if isinstance(value, list):
        return next(filter(None, map(_not_plain, value)), None)
    return None if isinstance(value, (str, int, float, type(None))) else type(value).__name__


def _slug(value):
    text = json.dumps(value) if not isinstance(value, str) else value
    return "".join(c if c.isalnum() or c in ".-" else "_" for c in text)


def _set_keys(key, values=None):
    """The dotted paths ``key`` sets: itself, or for a named grid axis (``values``) those of its values' sets."""
    named = [k for v in values or () if isinstance(v, dict) for k in v["set"]]
    return named if named else [key]


def load_sweep(path):
    """Read and check a sweep file; a UserError naming the field for each mistake."""
    path = pathlib.Path(path)
    sourced = load_yaml(path, "sweep fields")
    data = sourced.data

    def fail(key, message):
        raise UserError(f"{sourced.locate((key,)) or path}: {key}: {message}")

    for key in data:
        if key not in KNOWN_KEYS:
            fail(key, unknown_key_message(key, list(KNOWN_KEYS)))
    if not isinstance(data.get("base"), str):
        fail("base", "expected the path of the base scenario file")
    base = path.parent / data["base"]
    problem = file_problem(base)  # a symlink loop or an over-long name too: one line, not an OSError
    if problem is not None:
        fail("base", f"{problem}: {base}")
    grid = data.get("grid") or {}
    if not isinstance(grid, dict) or not all(isinstance(v, list) and v for v in grid.values()):
        fail("grid", "expected a mapping of dotted.path: [value, value, ...]")
    for axis, values in grid.items():
        linked = [isinstance(v, dict) for v in values]
        if any(linked) and not all(isinstance(v, dict) and set(v) == {"name", "set"} and isinstance(v["set"], dict)
                                   and isinstance(v["name"], (str, int, float)) for v in values):
            fail("grid", f"{axis}: expected every value to be {{name: ..., set: {{dotted.path: value}}}}")
    seeds = data.get("seeds", [0])
    if isinstance(seeds, dict):
        if set(seeds) - {"count", "start"} or not isinstance(seeds.get("count"), int) or seeds["count"] < 1 \
                or not isinstance(seeds.get("start", 0), int) or seeds.get("start", 0) < 0:
            fail("seeds", "expected {count: N, start: S} with N >= 1 and S >= 0")
        if seeds["count"] > MAX_RUNS:
            fail("seeds", f"expected a count of at most {MAX_RUNS}, found {seeds['count']}")
        seeds = list(range(seeds.get("start", 0), seeds.get("start", 0) + seeds["count"]))
    if not isinstance(seeds, list) or not seeds or not all(
            isinstance(s, int) and not isinstance(s, bool) and 0 <= s < 2**63 for s in seeds):
        fail("seeds", "expected a list of non-negative integers or {count: N, start: S}")
    if len(set(seeds)) != len(seeds):
        fail("seeds", "a seed is listed twice")
    n_runs = len(seeds) * math.prod(len(values) for values in grid.values())
    if n_runs > MAX_RUNS:
        fail("grid", f"{n_runs} runs (grid points x seeds); expected at most {MAX_RUNS}")
    fixed = data.get("set") or {}
    if not isinstance(fixed, dict):
        fail("set", "expected a mapping of dotted.path: value")
    lines = {(section, key): sourced.locate((section, key)) or str(path)
             for section in ("grid", "set") for key in (data.get(section) or {})}
    for (section, key), where in lines.items():
        if "seed" in _set_keys(key, data[section][key] if section == "grid" else None):
            raise UserError(f"{where}: {section}: {key}: sets seed, which every run takes from `seeds` instead; "
                            f"expected the seeds in seeds: [...]")
        odd = _not_plain(data[section][key])
        if odd:
            raise UserError(f"{where}: {section}: {key}: expected numbers, strings, booleans, null, lists and "
                            f"mappings, found a YAML {odd} value (quote it to mean text)")
    return Sweep(path, base, tuple((k, tuple(v)) for k, v in grid.items()), tuple(seeds), tuple(fixed.items()),
                 lines)


def plan_runs(sweep, out_dir):
    """Every RunSpec of the sweep, in a fixed order (grid combinations, then seeds)."""
    keys = [key for key, _ in sweep.grid]
    runs = []
    for combo in itertools.product(*[values for _, values in sweep.grid]):
        expanded = [_expand(key, value) for key, value in zip(keys, combo)]
        point = tuple((key, shown) for key, (shown, _) in zip(keys, expanded))
        overrides = tuple(pair for _, sets in expanded for pair in sets)
        label = "-".join(f"{key.split('.')[-1]}={_slug(value)}" for key, value in point) or "base"
        for seed in sweep.seeds:
            runs.append(RunSpec(point, overrides, seed, pathlib.Path(out_dir) / f"{label}-seed{seed}.mcap"))
    counts = collections.Counter(run.log_path.name for run in runs)
    clash = next((name for name, n in counts.items() if n > 1), None)
    if clash:
        raise UserError(f"{sweep.source}: grid: two grid points get the same log name {clash!r}; "
                        f"expected values that differ in letters or digits")
    longest = max(counts, key=len, default="")
    if len(longest.encode()) > MAX_NAME_BYTES:
        raise UserError(f"{sweep.source}: grid: the log name {longest[:60]}... is longer than {MAX_NAME_BYTES} "
                        f"bytes; expected shorter values or named axes with short names")
    return runs


def run_is_done(path):
    """True when ``path`` is a complete log whose run ended on its own (not interrupted, not an
    error): such a run is skipped when the sweep is run again."""
    from legbot.sweep_analysis import has_result, load_analysis

    if not has_result(path):
        return False
    try:
        result = load_analysis(path)
    except UserError:
        return False
    return result["complete"] and result["status"] not in ("incomplete", "running", "interrupted", "error")


class _Events:
    """What the backends report, passed on to the progress display and the error table."""

    def __init__(self, progress, on_finished=None):
        self.progress = progress
        self.on_finished = on_finished
        self.errors = {}

    def started(self, run):
        """A run began."""
        if self.progress:
            self.progress.started(run)

    def finished(self, run, error):
        """A run ended; ``error`` is its failure text or None."""
        if error:
            self.errors[run.log_path] = error
        if self.on_finished:
            self.on_finished(run, error)
        if self.progress:
            self.progress.finished(run, error)

    def tick(self):
        """Called a few times a second while runs go on."""
        if self.progress:
            self.progress.tick()


def run_sweep(sweep, out_dir, jobs=1, progress=None, backend="processes", address=None):
    """Run every run of ``sweep`` that is not done yet into ``out_dir``.

    ``backend``: "processes" (``jobs`` local processes) or "ray" (Ray tasks; a local instance
    of ``jobs`` CPUs, or the cluster at ``address``). ``progress``: None or an object with
    ``start(total, done)``, ``started(run)``, ``finished(run, error)``, ``tick()`` and
    ``close()``. Returns the summary rows (see ``summary_rows``); raises SweepInterrupted
    after writing the summary when SIGINT or SIGTERM stopped it.
    """
    out_dir = pathlib.Path(out_dir)
    runs = plan_runs(sweep, out_dir)
    check_runs(sweep, runs)
    shipped = dataclasses.replace(sweep, base=sweep.base.resolve())  # the same for every worker, anywhere
    return run_planned(shipped, runs, out_dir, jobs, progress, backend, address)


def run_planned(source, runs, out_dir, jobs=1, progress=None, backend="processes", address=None,
                on_finished=None):
    """Run every RunSpec of ``runs`` whose log is not done yet, as ``run_sweep`` does, and write
    the summary. ``source`` (a Sweep or legbot.sweep_named.NamedScenarios, with paths a worker
    anywhere can open) gives each run's scenario and metadata (``scenario_of``,
    ``metadata_of``); the runs were checked before. ``on_finished(run, error)`` is called in
    this process after each run."""
    from legbot.sweep_backends import StopRequests, run_local
    from legbot.sweep_identity import IDENTITY_FILE, claim

    check_writable_dir(out_dir, f"--out {out_dir}")  # one line before the first run, not a traceback after all
    check_out_files(out_dir, ["summary.json", "summary.csv", IDENTITY_FILE], runs)
    claim(out_dir, source, runs)  # before a log is skipped as done or the summary overwritten
    todo = [run for run in runs if not run_is_done(run.log_path)]
    events = _Events(progress, on_finished)
    if progress:
        progress.start(len(runs), len(runs) - len(todo))
    with StopRequests() as stop:
        try:
            if backend == "ray":
                from legbot.sweep_ray import run_ray

                run_ray(source, todo, jobs, address, stop, events)
            else:
                run_local(source, todo, jobs, stop, events)
        finally:
            if progress:
                progress.close()
        rows = summary_rows(runs, events.errors)  # a Ctrl-C now is counted, not lost mid-write
        write_summary(rows, out_dir)
    if stop.requested:
        raise SweepInterrupted(rows)
    return rows


def run_files(run):
    """The names of the files a sweep writes and reads back for ``run`` in its output directory."""
    from legbot.sweep_analysis import analysis_path

    return [run.log_path.name, analysis_path(run.log_path).name]


def check_out_files(out_dir, names, runs=()):
    """A UserError when one of the files ``names`` in ``out_dir`` exists but is not a regular
    file, or one of the files of ``runs`` (``run_files``) is neither a regular file nor a
    directory: a FIFO would block the sweep for ever, /dev/zero behind a symlink would be read
    without end, a directory for the summary would fail after every run. (A directory in place
    of a run's log fails that run alone, as any log that cannot be written.)"""
    for name, directory_ok in [(name, False) for name in names] + [(name, True) for run in runs
                                                                    for name in run_files(run)]:
        problem = file_problem(out_dir / name)
        if problem is None or problem == "file not found" or (directory_ok and os.path.isdir(out_dir / name)):
            continue
        raise UserError(f"--out {out_dir}: {name}: {problem} (legbot writes this file; move it away or choose "
                        f"another --out)")


def execute(sweep, run, log_path):
    """Run one entry of a Sweep or NamedScenarios in this process (a worker) into ``log_path``
    (the run's log path made absolute, so that every backend records the same), analyse it and
    call the source's ``after_run(log_path)`` if it sets one; returns the error text or None."""
    from legbot.sim.loop import run_scenario
    from legbot.sweep_analysis import analyse_after_run

    try:
        run_scenario(sweep.scenario_of(run), log_path, extra_metadata=sweep.metadata_of(run))
        analyse_after_run(log_path)  # here, in parallel, not in the sweep process afterwards
        if sweep.after_run:
            sweep.after_run(log_path)
        return None
    except UserError as exc:
        return "; ".join(exc.problems)
    except Exception as exc:  # a crashed run is recorded, not fatal to the sweep
        return f"{exc.__class__.__name__}: {exc}"


def _flatten(prefix, value, into):
    if isinstance(value, dict):
        for key, inner in value.items():
            _flatten(f"{prefix}{key}.", inner, into)
    else:
        into[prefix[:-1]] = value


def summary_rows(runs, errors):
    """One row per run that has a log or an error: its grid point, seed, log, error and the
    flattened `analyze --json` result (as JSON values: kept beside the log by the worker, see
    legbot.sweep_analysis). Runs that never started (a stopped sweep) have none."""
    from legbot.sweep_analysis import has_result, load_analysis

    rows = []
    for run in runs:
        done = has_result(run.log_path)
        if run.log_path not in errors and not done:
            continue
        row = {key: value for key, value in run.point}
        row.update(seed=run.seed, log=str(run.log_path), error=errors.get(run.log_path, ""))
        if done:
            try:
                _flatten("", load_analysis(run.log_path), row)
            except UserError as exc:
                row["error"] = row["error"] or "; ".join(exc.problems)
            row["log"] = str(run.log_path)  # the path as this sweep names it, not the worker's
        rows.append(row)
    return rows


def write_summary(rows, out_dir):
    """Write summary.json and summary.csv (columns: union of every row's keys) into out_dir."""
    out_dir = pathlib.Path(out_dir)
    columns = list(dict.fromkeys(key for row in rows for key in row))
    try:
        (out_dir / "summary.json").write_text(json.dumps(rows, indent=1, default=str))
        with open(out_dir / "summary.csv", "w", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=columns)
            writer.writeheader()
            for row in rows:
                writer.writerow({k: (json.dumps(v) if isinstance(v, (list, dict)) else v) for k, v in row.items()})
    except OSError as exc:  # a read-only summary, or a directory in its place: the logs stay
        raise UserError(f"{exc.filename}: cannot write the sweep's summary ({exc.strerror or exc}); the run "
                        f"logs are in {out_dir}") from None
