"""`legbot sweep`: grid x seeds in parallel, every run checked before the first, failures and
dead workers recorded, complete runs skipped and the rest redone on a re-run, and `legbot
analyze DIR` grouping by the swept parameters."""

import csv
import json
import os
import signal
import subprocess
import sys

import pytest

from legbot.errors import UserError
from legbot.sweep import load_sweep, plan_runs, run_sweep

from conftest import SCENARIOS

LIGHT = {"duration_s": 1.0, "termination.stuck": False, "sensors": [{"name": "pose", "type": "body_pose"}]}


def legbot(*args, timeout=120):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *args], capture_output=True, text=True,
                          timeout=timeout)
    return done.returncode, done.stdout, done.stderr


@pytest.fixture
def sweep_file(write_yaml):
    return write_yaml({
        "base": str(SCENARIOS / "demo.yaml"),
        "grid": {"controller.params.step_length_m": [0.05, 0.08]},
        "seeds": [0, 1],
        "set": LIGHT,
    }, "sweep.yaml")


def test_sweep_records_a_failed_run_exits_1_and_resumes(sweep_file, tmp_path):
    out = tmp_path / "out"
    blocked = out / "step_length_m=0.08-seed1.mcap"
    blocked.mkdir(parents=True)  # the run cannot write its log: it fails at run time
    code, stdout, err = legbot("sweep", str(sweep_file), "--out", str(out))
    assert code == 1, err
    assert "step_length_m=0.08-seed1.mcap: failed: " in err and "cannot write the log: Is a directory" in err
    assert "Traceback" not in err
    assert err.strip().splitlines()[-1].startswith("4 runs (1 failed)")
    with open(out / "summary.csv") as handle:
        table = list(csv.DictReader(handle))
    assert len(table) == 4 and {"controller.params.step_length_m", "seed", "final_error.dx_m"} <= set(table[0])
    assert [bool(row["error"]) for row in table] == [False, False, False, True]
    assert all(row["status"] == "timeout" for row in table[:3])
    assert len(json.loads((out / "summary.json").read_text())) == 4

    blocked.rmdir()
    first, second = sorted(out.glob("*seed0.mcap"))
    stamps = {p: p.stat().st_mtime_ns for p in (first, second)}
    second.write_bytes(second.read_bytes()[: second.stat().st_size // 2])  # as if killed mid-run
    rows = run_sweep(load_sweep(sweep_file), out, jobs=2)
    assert first.stat().st_mtime_ns == stamps[first]  # complete: skipped
    assert second.stat().st_mtime_ns != stamps[second]  # truncated: run again
    assert blocked.is_file()  # failed: run again
    assert [row["error"] for row in rows] == [""] * 4 and all(row["status"] == "timeout" for row in rows)


def test_analyze_groups_a_sweep_directory(sweep_file, tmp_path):
    out = tmp_path / "out"
    run_sweep(load_sweep(sweep_file), out, jobs=2)
    code, stdout, err = legbot("analyze", str(out), "--json")
    assert code == 0, err
    report = json.loads(stdout)
    assert len(report["runs"]) == 4
    first = report["groups"][0]
    assert first["group"] == {"controller.params.step_length_m": 0.05}
    assert first["metrics"]["path_length_m"]["n"] == 2


@pytest.mark.parametrize("grid,expected", [
    ({"controller.params.gati": ["wave"]}, "sweep.yaml:3: grid: controller.params.gati: unknown key 'gati' "
                                          "(did you mean 'gait'?)"),
    ({"controller.params.step_length_m": [0.05, 0.5]}, "sweep.yaml:3: grid: controller.params.step_length_m: "
                                                       "expected a value <= 0.1 m, found 0.5"),
    ({"distance": [{"name": "far", "set": {"goal.positon": [2, 0]}}]}, "sweep.yaml:3: grid: goal.positon: "
                                                                      "unknown key 'positon'"),
])
def test_every_run_is_checked_before_the_first(write_yaml, tmp_path, grid, expected):
    text = (f"base: {SCENARIOS / 'demo.yaml'}\ngrid:\n  {json.dumps(grid)[1:-1]}\nseeds: [0, 1, 2]\n"
            f"set: {json.dumps(LIGHT)}\n")
    path = write_yaml(text, "sweep.yaml")
    code, _, err = legbot("sweep", str(path), "--out", str(tmp_path / "out"))
    assert code == 2 and "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], lines
    assert not (tmp_path / "out").exists()  # nothing ran


def test_a_fixed_override_typo_points_at_the_set_line(write_yaml):
    path = write_yaml(f"base: {SCENARIOS / 'demo.yaml'}\nseeds: [0]\nset:\n  duraton_s: 3\n", "sweep.yaml")
    with pytest.raises(UserError) as caught:
        run_sweep(load_sweep(path), path.parent / "out")
    assert caught.value.problems == [f"{path}:4: set: duraton_s: unknown key 'duraton_s' (did you mean "
                                     f"'duration_s'?); " + caught.value.problems[0].split("; ", 1)[1]]


@pytest.mark.parametrize("text,expected", [
    ("base: x.yaml\nseed: [0]\n", "seed: unknown key 'seed' (did you mean 'seeds'?)"),
    ("base: x.yaml\ngird: {}\n", "did you mean 'grid'?"),
    ("base: absent.yaml\n", "base: file not found"),
    ("base: x.yaml\nseeds: [0, 0]\n", "seeds: a seed is listed twice"),
    ("base: x.yaml\nseeds: {count: 2, strat: 1}\n", "seeds: expected {count: N, start: S}"),
    ("base: x.yaml\ngrid: {a: [{name: [1], set: {}}]}\n", "grid: a: expected every value to be"),
    ("base: x.yaml\nseeds: {count: 1000000000000}\n", "seeds: expected a count of at most 100000"),
    ("base: x.yaml\ngrid: {" + ", ".join(f"a{i}: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]" for i in range(12)) + "}\n",
     "grid: 1000000000000 runs (grid points x seeds); expected at most 100000"),
])
def test_bad_sweep_file_is_a_one_line_error(write_yaml, text, expected):
    write_yaml(f"extends: {SCENARIOS / 'demo.yaml'}\n", "x.yaml")
    path = write_yaml(text, "bad.yaml")
    code, _, err = legbot("sweep", str(path))
    assert code == 2 and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and expected in err, err


def test_grid_values_that_give_the_same_or_too_long_log_names_are_refused(write_yaml, tmp_path):
    path = write_yaml({"base": str(SCENARIOS / "demo.yaml"), "grid": {"description": ["a b", "a_b"]}}, "s.yaml")
    with pytest.raises(UserError, match="same log name 'description=a_b-seed0.mcap'"):
        plan_runs(load_sweep(path), tmp_path)
    path = write_yaml({"base": str(SCENARIOS / "demo.yaml"), "grid": {"description": ["x" * 300]}}, "s.yaml")
    with pytest.raises(UserError, match="is longer than 255 bytes"):
        plan_runs(load_sweep(path), tmp_path)


def test_a_worker_that_dies_is_a_failed_run_and_the_sweep_goes_on(sweep_file, tmp_path, monkeypatch):
    import legbot.sweep

    real = legbot.sweep.execute

    def dies_on_seed_1(sweep, run, log_path):
        if run.seed == 1 and dict(run.point)["controller.params.step_length_m"] == 0.05:
            os.kill(os.getpid(), signal.SIGKILL)  # as the kernel's out-of-memory killer does
        return real(sweep, run, log_path)

    monkeypatch.setattr(legbot.sweep, "execute", dies_on_seed_1)  # the forked workers see it
    rows = run_sweep(load_sweep(sweep_file), tmp_path / "out", jobs=2)
    errors = [row["error"] for row in rows]
    assert errors[1] == "worker process died (killed by SIGKILL; out of memory?)"
    assert errors[0] == errors[2] == errors[3] == ""
    assert [row["status"] for row in rows if not row["error"]] == ["timeout"] * 3


def test_named_axis_sets_several_fields_and_labels_runs(write_yaml, tmp_path):
    path = write_yaml({"base": str(SCENARIOS / "demo.yaml"), "seeds": {"count": 2},
                       "grid": {"controller.params.gait": ["wave", "tripod"],
                                "distance": [{"name": "1m", "set": {"goal.position": [1, 0]}},
                                             {"name": "2m", "set": {"goal.position": [2, 0], "duration_s": 200}}]}},
                      "named.yaml")
    runs = plan_runs(load_sweep(path), tmp_path)
    assert len(runs) == 8
    last = runs[-1]
    assert dict(last.point) == {"controller.params.gait": "tripod", "distance": "2m"}
    assert dict(last.overrides) == {"controller.params.gait": "tripod", "goal.position": [2, 0], "duration_s": 200}
    assert last.log_path.name == "gait=tripod-distance=2m-seed1.mcap"


def test_a_broken_base_scenario_is_reported_once_not_per_run(write_yaml, tmp_path):
    write_yaml("name: b\nrobot: {name: hexapod}\ncontroller: {name: walk}\n", "base.yaml")  # no goal
    path = write_yaml({"base": "base.yaml", "grid": {"duration_s": [1, 2]}, "seeds": [0, 1]}, "sweep.yaml")
    with pytest.raises(UserError) as caught:
        run_sweep(load_sweep(path), tmp_path / "out")
    assert caught.value.problems == [f"{path}: base: {tmp_path / 'base.yaml'}:1: goal: required field missing; "
                                     f"expected mapping"]


def test_ray_backend_mistakes_are_one_line(sweep_file, tmp_path, monkeypatch):
    with pytest.raises(UserError, match=r"--address 127.0.0.1:1: no Ray head answers there"):
        run_sweep(load_sweep(sweep_file), tmp_path / "a", backend="ray", address="127.0.0.1:1")
    monkeypatch.setitem(sys.modules, "ray", None)  # as without the cluster extra
    with pytest.raises(UserError, match=r"Ray is not installed; expected `pip install 'legbot\[cluster\]'`"):
        run_sweep(load_sweep(sweep_file), tmp_path / "b", backend="ray")


@pytest.mark.parametrize("exitcode,expected", [
    (-9, "worker process died (killed by SIGKILL; out of memory?)"),
    (-11, "worker process died (killed by SIGSEGV)"),
    (-40, "worker process died (killed by signal 40)"),
    (3, "worker process died (exit code 3)"),
])
def test_how_a_dead_worker_is_described(exitcode, expected):
    from legbot.sweep_backends import died

    assert died(exitcode) == expected


def test_workers_keep_each_runs_analysis_beside_its_log(sweep_file, tmp_path, monkeypatch):
    out = tmp_path / "out"
    first_rows = run_sweep(load_sweep(sweep_file), out, jobs=2)
    kept = sorted(out.glob("*.analysis.json"))
    assert len(kept) == 4 and all(p.with_name(p.name.replace(".analysis.json", ".mcap")).is_file() for p in kept)

    def no_analysis(path):
        raise AssertionError(f"{path} analysed again")

    import legbot.analysis.analyze
    monkeypatch.setattr(legbot.analysis.analyze, "analyze", no_analysis)
    again = run_sweep(load_sweep(sweep_file), out, jobs=2)  # every run done: nothing re-read
    assert again == first_rows

    log = sorted(out.glob("*.mcap"))[0]
    log.write_bytes(log.read_bytes()[: log.stat().st_size // 2])  # another log under that name
    with pytest.raises(AssertionError, match="analysed again"):
        run_sweep(load_sweep(sweep_file), out, jobs=2)
