"""`keep_logs: representative`: a benchmark keeps per cell only the logs of the lowest seed that
succeeded and the lowest that did not; the other runs keep their analysis and metrics, count as
done on a re-run and still fill summary.csv and cells.json."""

import csv
import json
import subprocess
import sys

from legbot.benchmark.logs import load_metrics, metrics_path, prune
from legbot.sweep import RunSpec, run_is_done
from legbot.sweep_analysis import analysis_path, log_dropped, log_stamp


# the metrics of a run as store_metrics keeps them (the fields the cell table reads)
METRICS = {"falls": 0, "final_error_m": 0.1, "time_to_goal_s": None, "cost_of_transport": 1.0, "collisions": {},
           "step_time_s": 0.001}


def _finished_run(tmp_path, seed, success, status="goal"):
    """A RunSpec whose log (any bytes) has a kept analysis and kept metrics stamped to it."""
    log = tmp_path / f"cell-seed{seed}.mcap"
    log.write_bytes(b"log of seed %d" % seed)
    analysis_path(log).write_text(json.dumps({**log_stamp(log), "analysis": {"complete": True, "status": status}}))
    metrics_path(log).write_text(json.dumps({**log_stamp(log), "metrics": {**METRICS, "success": success}}))
    return RunSpec((("method", "walk"),), (), seed, log)


def test_prune_keeps_the_lowest_seed_of_each_outcome(tmp_path):
    outcomes = {5: True, 3: False, 4: True, 7: False, 6: True}
    runs = [_finished_run(tmp_path, seed, success) for seed, success in outcomes.items()]
    running = RunSpec((("method", "walk"),), (), 1, tmp_path / "cell-seed1.mcap")
    running.log_path.write_bytes(b"still being written")  # no analysis: not done, never dropped
    prune(runs + [running])
    kept = {run.seed for run in runs if run.log_path.is_file()}
    assert kept == {3, 4}  # lowest failure, lowest success: the majority's lowest is among them
    assert running.log_path.is_file()
    for run in runs:
        assert run_is_done(run.log_path)
        assert load_metrics(run.log_path) == {**METRICS, "success": outcomes[run.seed]}
        assert log_dropped(run.log_path) == (run.seed not in kept)


def test_prune_keeps_logs_it_cannot_judge(tmp_path):
    interrupted = _finished_run(tmp_path, 1, True, status="interrupted")
    unmeasured = _finished_run(tmp_path, 2, True)
    metrics_path(unmeasured.log_path).unlink()
    unmeasured.log_path.write_bytes(b"not an mcap")  # metrics cannot be measured from it
    lowest = _finished_run(tmp_path, 0, True)
    prune([interrupted, unmeasured, lowest])
    assert all(run.log_path.is_file() for run in (interrupted, unmeasured, lowest))


SUITE = """name: keep
methods: [walk]
robots: [titan8]
courses: [flat]
seeds: [21, 22, 23]
scale: relative
goal_scale: 0.34
duration: {factor: 1.5, min_s: 4, max_s: 6}
max_rate_hz: {camera: 2}
recording: {transforms_rate_hz: 10}
courses_dir: COURSES
keep_logs: representative
"""


def _log_seeds(out):
    return {int(p.stem.rsplit("seed", 1)[1]) for p in out.glob("*.mcap")}


def test_benchmark_keeps_one_log_per_outcome_and_resumes(tmp_path):
    from conftest import SCENARIOS

    suite = tmp_path / "suite.yaml"
    suite.write_text(SUITE.replace("COURSES", str(SCENARIOS / "benchmark" / "courses")))
    out = tmp_path / "out"
    command = [sys.executable, "-m", "legbot.cli", "benchmark", str(suite), "--jobs", "2", "--out", str(out)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    cell = json.loads((out / "cells.json").read_text())["cells"][0]
    assert [run["seed"] for run in cell["runs"]] == [21, 22, 23]
    outcomes = {run["seed"]: run["success"] for run in cell["runs"]}
    expected = {min(s for s, ok in outcomes.items() if ok == outcome) for outcome in set(outcomes.values())}
    assert _log_seeds(out) == expected
    assert (out / cell["representative_log"]).is_file()
    with open(out / "summary.csv") as handle:
        assert [row["seed"] for row in csv.DictReader(handle)] == ["21", "22", "23"]

    kept = {p.name: p.stat().st_mtime_ns for p in out.glob("*.json")}
    done = subprocess.run(command, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert _log_seeds(out) == expected
    for name, stamp in kept.items():  # nothing run or measured again
        if name.endswith((".analysis.json", ".metrics.json")):
            assert (out / name).stat().st_mtime_ns == stamp, name
