"""A list of named scenario mappings run like a sweep: the same backends (local processes or
Ray), the same resumption (complete logs skipped), failures in the error column and the same
summary.csv / summary.json (legbot.sweep.run_planned). `legbot benchmark` runs its cells so.

Each run carries its scenario mapping as JSON text in RunSpec.scenario; its grid point is the
name's parts (e.g. method, robot, course), which become the summary's first columns.
"""

import collections
import dataclasses
import json
import pathlib

from legbot.errors import UserError
from legbot.sweep import MAX_NAME_BYTES, RunSpec, _slug


@dataclasses.dataclass(frozen=True)
class NamedScenarios:
    """Where the scenario mappings come from: ``source``, a file whose folder relative paths in
    the mappings (e.g. a robot card .yaml) are resolved against. ``after_run``: None or a
    module-level function of a finished run's log path, called in its worker."""

    source: pathlib.Path
    after_run: object = None

    def scenario_of(self, run):
        """The Scenario of a run: its own mapping with its seed."""
        from legbot.scenario import build_scenario

        return build_scenario({**json.loads(run.scenario), "seed": run.seed}, source=str(self.source),
                              base_dir=self.source.parent)

    def configuration(self):
        """What every run shares, for legbot.sweep_identity: nothing, each run carries its scenario."""
        return {}

    def metadata_of(self, run):
        """The extra log metadata of a run: its name's parts and the source file."""
        return {"sweep_overrides": json.dumps(dict(run.point)), "sweep_file": str(self.source)}


def plan_named(entries, out_dir):
    """RunSpecs of ``entries``: (point, seed, mapping) with ``point`` a tuple of (part, value)
    pairs naming the run; its log is ``<part>=<value>-...-seed<N>.mcap`` in ``out_dir``."""
    runs = []
    for point, seed, mapping in entries:
        label = "-".join(f"{key}={_slug(value)}" for key, value in point)
        name = f"{label}-seed{seed}.mcap"
        if len(name.encode()) > MAX_NAME_BYTES:
            raise UserError(f"{name[:60]}...: the log name is longer than {MAX_NAME_BYTES} bytes; "
                            f"expected shorter names")
        runs.append(RunSpec(tuple(point), (), seed, pathlib.Path(out_dir) / name,
                            json.dumps(mapping, sort_keys=True)))
    counts = collections.Counter(run.log_path.name for run in runs)
    clash = next((name for name, n in counts.items() if n > 1), None)
    if clash:
        raise UserError(f"two runs get the same log name {clash!r}; expected names that differ in letters or digits")
    return runs


def check_named(source, runs):
    """Check every run's scenario against the schema before anything runs; a UserError with one
    line per problem, each starting with the run's name."""
    from legbot.scenario import build_scenario

    problems = []
    for run in runs:
        try:
            build_scenario({**json.loads(run.scenario), "seed": run.seed}, source=str(source.source),
                           base_dir=source.source.parent, generate=False)
        except UserError as exc:
            problems += [f"{run.label}: {problem}" for problem in exc.problems]
    if problems:
        raise UserError(problems)
