"""A sweep's pre-check, before its first run: every distinct run configuration is loaded
(the scenario schema), run through legbot.preflight.check_runnable (robot card, URDF, sensor
links, controller) and has its obstacle field drawn once, and each problem is one line pointing
at the sweep file's line (``set:``, ``grid:``, ``base:`` or the run) that causes it."""

import collections
import itertools
import json

from legbot.errors import UserError


def _origins(sweep, run):
    """(dotted key, sweep 'file:line', section) of each override of a run: fixed, then grid."""
    for key, _ in sweep.fixed:
        yield key, sweep.lines[("set", key)], "set"
    for (axis, _), (key, _) in itertools.product(sweep.grid, run.overrides):
        if _axis_sets(sweep, axis, key):
            yield key, sweep.lines[("grid", axis)], "grid"


def _override_origin(sweep, run, problem):
    """(sweep 'file:line', section, length of the '--set key: ' prefix) of the override that a
    problem line is about, or None."""
    for key, where, section in _origins(sweep, run):
        if problem.startswith(f"--set {key}:"):
            return where, section, len(f"--set {key}: ")
    return None


def _field_origin(sweep, run, dotted):
    """(sweep 'file:line', section) of the override that sets field ``dotted`` or a mapping or
    list holding it, or None."""
    return next(((where, section) for key, where, section in _origins(sweep, run)
                 if dotted == key or dotted.startswith(f"{key}.")), None)


def _axis_sets(sweep, axis, key):
    """True when grid axis ``axis`` sets field ``key``."""
    values = dict(sweep.grid)[axis]
    return axis == key or any(isinstance(v, dict) and key in v["set"] for v in values)


def _distinct(runs):
    """The first run of each distinct set of overrides: seeds only change random draws."""
    first = {}
    for run in runs:
        first.setdefault(json.dumps(run.overrides), run)
    return list(first.values())


def check_runs(sweep, runs):
    """Check every distinct run configuration (base + fixed + grid overrides) before anything
    runs: against the schema, then for what `legbot run` would refuse (``_runnable_problems``);
    a UserError with one line per distinct problem, pointing at the sweep file."""
    from legbot.scenario import load_scenario

    problems, loaded = [], []
    for run in _distinct(runs):
        try:
            loaded.append((run, load_scenario(sweep.base, sweep.fixed_args + run.set_args, seed=run.seed,
                                              generate=False)))
        except UserError as exc:
            problems += [_schema_line(sweep, run, problem) for problem in exc.problems]
    if not problems:
        problems = _runnable_lines(sweep, [(run, _runnable_problems(sweep, run, scenario))
                                           for run, scenario in loaded])
    if problems:
        raise UserError(list(dict.fromkeys(problems)))


def _schema_line(sweep, run, problem):
    """The sweep's line for a schema problem of a run's scenario."""
    origin = _override_origin(sweep, run, problem)
    if origin is None and problem.startswith("--set"):  # overrides that clash together
        return f"{sweep.source}: run {run.label}: {problem}"
    if origin is None:  # the base scenario's own problem, the same for every run
        return f"{sweep.source}: base: {problem}"
    where, section, cut = origin
    return f"{where}: {section}: {problem[cut:]}"


def _runnable_problems(sweep, run, scenario):
    """Problem lines of what would stop a run whose ``scenario`` passed the schema: what
    legbot.preflight.check_runnable finds (robot card, URDF, sensor links, controller) and what
    drawing its obstacle field finds, drawn with one placement attempt so that the check stays
    fast and bounded. A crash here is the run's crash, reported the way a failed run is."""
    from legbot.preflight import check_runnable
    from legbot.scenario import load_scenario

    problems = _problems_of(lambda: check_runnable(scenario), "the run would fail: ")
    if scenario.obstacle_field is not None:
        drawn_once = sweep.fixed_args + run.set_args + ["obstacle_field.attempts=1"]
        problems += _problems_of(lambda: load_scenario(sweep.base, drawn_once, seed=run.seed),
                                 f"{sweep.base}: obstacle_field: cannot draw the field: ")
    return problems


def _problems_of(check, crashed):
    """The problem lines of calling ``check``: its UserError's, or ``crashed`` followed by the
    error for any other exception (what the run would end with)."""
    try:
        check()
    except UserError as exc:
        return exc.problems
    except Exception as exc:  # noqa: BLE001  (the run would fail the same way, after the sweep began)
        return [f"{crashed}{exc.__class__.__name__}: {exc}"]
    return []


def _runnable_lines(sweep, found):
    """The sweep's lines for ``found``, (run, its _runnable_problems) pairs: a problem about a field
    an override sets is put at that override, one that every run has at the base, any other at
    its run."""
    counts = collections.Counter(problem for _, problems in found for problem in set(problems))
    prefix = f"{sweep.base}: "
    lines = []
    for run, problems in found:
        for problem in problems:
            if problem.startswith("--set"):
                lines.append(_schema_line(sweep, run, problem))
                continue
            rest = problem.removeprefix(prefix)
            origin = rest != problem and _field_origin(sweep, run, rest.split(": ", 1)[0])
            if origin:
                lines.append(f"{origin[0]}: {origin[1]}: {rest}")
            elif counts[problem] == len(found):
                lines.append(f"{sweep.source}: base: {problem}")
            else:
                lines.append(f"{sweep.source}: run {run.label}: {problem}")
    return lines
