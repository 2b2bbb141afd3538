"""Throughput of `make reproduce-hexapod` without running all 288 runs: time one run (seed 0,
one density and height) of each (gait, distance, method/blind) class of the sweep, plus the
analysis that the sweep's summary does for it, and extrapolate the sweep's wall time on an idle
2-core machine with --jobs 2.

A class's runs differ only in obstacle layout and seed, which change the simulated time little
(the walk is open loop: a fixed number of steps), so each sampled run stands for the
runs of its class (grid points x seeds). Times are process CPU seconds, so other work on a shared
machine inflates them only through contention; the 2-core figure is the 1-core sum halved
(two worker processes, one per core), which leaves out process start-up and imports.

Usage: python bench/bench_sweep.py [SWEEP.yaml] [--jobs 2]
"""

import argparse
import collections
import json
import pathlib
import tempfile
import time

from legbot.analysis.analyze import analyze
from legbot.scenario import load_scenario
from legbot.sim.loop import run_scenario
from legbot.sweep import load_sweep, plan_runs

ROOT = pathlib.Path(__file__).resolve().parents[1]
SAMPLED_KEYS = ("controller.params.gait", "distance", "controller.params.enabled")


def run_class(run):
    """The grid values that set a run's length (gait, distance, method or blind)."""
    point = dict(run.point)
    return tuple(str(point.get(key)) for key in SAMPLED_KEYS)


def time_run(sweep, run, out_dir):
    """(simulated s, CPU s of the run, CPU s of its analysis) of one sweep run."""
    fixed = [f"{key}={json.dumps(value)}" for key, value in sweep.fixed]
    scenario = load_scenario(sweep.base, fixed + list(run.set_args), seed=run.seed)
    started = time.process_time()
    result = run_scenario(scenario, pathlib.Path(out_dir) / run.log_path.name)
    ran = time.process_time()
    analyze(result.log_path)
    return result.sim_time_s, ran - started, time.process_time() - ran


def main():
    """Sample, time, extrapolate; one line per sampled class, then the estimate."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", nargs="?", default=str(ROOT / "scenarios" / "hexapod" / "sweep.yaml"))
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    sweep = load_sweep(args.sweep)
    with tempfile.TemporaryDirectory() as tmp:
        runs = plan_runs(sweep, tmp)
        members = collections.defaultdict(list)
        for run in runs:
            members[run_class(run)].append(run)
        total_cpu = total_sim = 0.0
        for key, group in members.items():
            sim, cpu, analysis = time_run(sweep, group[0], tmp)
            total_cpu += (cpu + analysis) * len(group)
            total_sim += sim * len(group)
            print(f"  {', '.join(key)}: {len(group)} runs like {group[0].log_path.name}: {sim:.1f} s "
                  f"simulated in {cpu:.1f} CPU s ({sim / cpu:.1f}x real time) + {analysis:.2f} s analysis",
                  flush=True)
    print(f"sweep {pathlib.Path(args.sweep).name}: {len(runs)} runs, {total_sim / 3600:.1f} h simulated, "
          f"{total_cpu / 60:.1f} CPU min; estimated wall time with --jobs {args.jobs} on an idle machine "
          f"{total_cpu / args.jobs / 60:.1f} min")


if __name__ == "__main__":
    main()
