"""A list of named scenario mappings (what `legbot benchmark` runs) goes through the sweep's
machinery: the same summary columns, failures in the error column, complete logs skipped on a
re-run, and every mapping checked before the first run."""

import pytest
import yaml

from legbot.errors import UserError
from legbot.sweep import run_planned
from legbot.sweep_named import NamedScenarios, check_named, plan_named

from conftest import SCENARIOS


def _mapping(**changes):
    data = yaml.safe_load((SCENARIOS / "demo.yaml").read_text())
    data.update(duration_s=1.0, sensors=[{"name": "pose", "type": "body_pose"}], termination={"stuck": False})
    data.update(changes)
    return data


def test_named_scenarios_run_resume_and_record_failures(tmp_path):
    source = NamedScenarios(SCENARIOS / "demo.yaml")
    entries = [((("method", "walk"), ("course", "flat")), 5, _mapping()),
               ((("method", "walk"), ("course", "far")), 5, _mapping(goal={"position": [2.0, 0.0]}))]
    out = tmp_path / "out"
    runs = plan_named(entries, out)
    assert [run.log_path.name for run in runs] == ["method=walk-course=flat-seed5.mcap",
                                                   "method=walk-course=far-seed5.mcap"]
    check_named(source, runs)
    runs[1].log_path.mkdir(parents=True)  # this run cannot write its log
    rows = run_planned(source, runs, out, jobs=2)
    assert [(row["method"], row["course"], row["seed"]) for row in rows] == [("walk", "flat", 5), ("walk", "far", 5)]
    assert rows[0]["error"] == "" and rows[0]["status"] == "timeout"
    assert "cannot write the log: Is a directory" in rows[1]["error"]
    assert (out / "summary.csv").is_file()

    runs[1].log_path.rmdir()
    stamp = runs[0].log_path.stat().st_mtime_ns
    rows = run_planned(source, runs, out, jobs=2)
    assert runs[0].log_path.stat().st_mtime_ns == stamp  # complete: skipped
    assert [row["error"] for row in rows] == ["", ""] and rows[1]["goal.x_m"] == pytest.approx(2.0)


def test_a_bad_mapping_is_refused_before_any_run_naming_it(tmp_path):
    runs = plan_named([((("cell", "a"),), 0, _mapping(duration_s=-1))], tmp_path)
    with pytest.raises(UserError) as caught:
        check_named(NamedScenarios(SCENARIOS / "demo.yaml"), runs)
    assert caught.value.problems == ["cell=a-seed0: duration_s: expected a value > 0 s, found -1.0"]
    with pytest.raises(UserError, match="same log name"):
        plan_named([((("cell", "a"),), 0, {}), ((("cell", "a"),), 0, {})], tmp_path)


def test_named_scenarios_run_as_ray_tasks(tmp_path):
    pytest.importorskip("ray")  # the cluster extra
    source = NamedScenarios(SCENARIOS / "demo.yaml")
    runs = plan_named([((("cell", "a"),), 3, _mapping())], tmp_path / "out")
    rows = run_planned(source, runs, tmp_path / "out", jobs=1, backend="ray")
    assert [(row["cell"], row["seed"], row["error"], row["status"]) for row in rows] == [("a", 3, "", "timeout")]
