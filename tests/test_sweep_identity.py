"""A sweep's or benchmark's --out remembers which sweep it belongs to (sweep-identity.json): another
sweep, or this one after an edit, is refused with one line before it skips a log as done or
overwrites the summary; the same sweep resumes there as before."""

import json
import subprocess
import sys

import pytest

from legbot.errors import UserError
from legbot.sweep_identity import IDENTITY_FILE

from conftest import SCENARIOS

BASE = ("name: ok\nseed: 0\nduration_s: 0.3\nrobot: {name: hexapod}\ngoal: {position: [1.0, 0.0]}\n"
        "controller: {name: walk, rate_hz: 120, params: {gait: wave}}\n"
        "sensors:\n  - {name: pose, type: body_pose, rate_hz: 60}\n")


def legbot(*args):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *args], capture_output=True, text=True, timeout=300)
    return done.returncode, done.stdout, done.stderr


def refused(args):
    """Run the CLI; check exit 2 and one line that names --out and says how to go on."""
    code, _, err = legbot(*args)
    assert code == 2 and "Traceback" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) == 1, lines
    assert lines[0].startswith("error: --out ") and "choose another --out, or remove" in lines[0], lines[0]
    return lines[0]


@pytest.fixture
def swept(tmp_path):
    """(out directory of a finished one-run sweep, its sweep file, the out's files and their bytes)."""
    (tmp_path / "base.yaml").write_text(BASE)
    sweep = tmp_path / "a.yaml"
    sweep.write_text("base: base.yaml\nseeds: [0]\n")
    out = tmp_path / "out"
    code, _, err = legbot("sweep", str(sweep), "--out", str(out))
    assert code == 0, err
    return out, sweep, {p.name: p.read_bytes() for p in out.iterdir()}


def _unchanged(out, before):
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_the_same_sweep_resumes_in_its_own_out(swept):
    out, sweep, before = swept
    assert json.loads((out / IDENTITY_FILE).read_text())["sweep"] == str(sweep.resolve())
    log = out / "base-seed0.mcap"
    stamp = log.stat().st_mtime_ns
    code, _, err = legbot("sweep", str(sweep), "--out", str(out))
    assert code == 0, err
    assert log.stat().st_mtime_ns == stamp  # complete: skipped, as before


def test_another_sweep_is_refused_and_the_out_is_left_alone(swept, tmp_path):
    out, sweep, before = swept
    other = tmp_path / "b.yaml"
    other.write_text("base: base.yaml\nseeds: [0]\nset: {duration_s: 0.2}\n")  # the same log names
    line = refused(["sweep", str(other), "--out", str(out)])
    assert f"another sweep ({sweep.resolve()})" in line
    _unchanged(out, before)


def test_an_edited_sweep_or_base_scenario_counts_as_another(swept, tmp_path):
    out, sweep, before = swept
    (tmp_path / "base.yaml").write_text(BASE.replace("duration_s: 0.3", "duration_s: 0.25"))
    line = refused(["sweep", str(sweep), "--out", str(out)])
    assert "holds run base-seed0.mcap" in line and "complete, with another configuration" in line
    (tmp_path / "base.yaml").write_text(BASE)
    sweep.write_text("base: base.yaml\ngrid: {controller.params.gait: [wave]}\n")  # other log names
    line = refused(["sweep", str(sweep), "--out", str(out)])
    assert "which this sweep does not have" in line
    _unchanged(out, before)


def test_a_sweep_grown_by_seeds_resumes(swept):
    out, sweep, _ = swept
    log = out / "base-seed0.mcap"
    stamp = log.stat().st_mtime_ns
    sweep.write_text("base: base.yaml\nseeds: [0, 1]\n")
    code, _, err = legbot("sweep", str(sweep), "--out", str(out))
    assert code == 0, err
    assert log.stat().st_mtime_ns == stamp and (out / "base-seed1.mcap").is_file()
    assert len(json.loads((out / "summary.json").read_text())) == 2


def test_a_benchmark_into_a_sweeps_out_is_refused_before_pruning(swept):
    out, _, before = swept
    suite = SCENARIOS / "benchmark" / "suite-quick.yaml"
    refused(["benchmark", str(suite), "--out", str(out)])
    _unchanged(out, before)


def test_an_out_written_before_the_identity_file(swept, tmp_path):
    out, sweep, before = swept
    (out / IDENTITY_FILE).unlink()
    other = tmp_path / "b.yaml"
    other.write_text("base: base.yaml\ngrid: {duration_s: [0.2]}\n")
    line = refused(["sweep", str(other), "--out", str(out)])
    assert "holds run base-seed0.mcap of another sweep, which this sweep does not have (its summary.json" in line
    code, _, err = legbot("sweep", str(sweep), "--out", str(out))  # its own runs: taken as its own
    assert code == 0, err
    assert (out / IDENTITY_FILE).is_file()


@pytest.mark.parametrize("content", [b"", b"{\"runs\": {\"a.mcap\": 3}}", b"\xff\xfe", b"[" * 100000])
def test_a_broken_identity_file_is_one_line(swept, content):
    out, sweep, _ = swept
    (out / IDENTITY_FILE).write_bytes(content)
    line = refused(["sweep", str(sweep), "--out", str(out)])
    assert IDENTITY_FILE in line


def test_a_run_sweep_caller_is_refused_too(swept, tmp_path):
    from legbot.sweep import load_sweep, run_sweep

    out, _, before = swept
    other = tmp_path / "b.yaml"
    other.write_text("base: base.yaml\nseeds: [0]\nset: {duration_s: 0.2}\n")
    with pytest.raises(UserError, match="holds run base-seed0.mcap of another sweep"):
        run_sweep(load_sweep(other), out)
    _unchanged(out, before)
