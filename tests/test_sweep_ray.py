"""`legbot sweep --backend ray` on a local Ray instance of 2 CPUs: the same summary as local
processes, byte for byte, with resumption and failure recording working the same way, and a
Ray worker that dies recorded as a failed run."""

import json
import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest
import yaml

from legbot.sweep import load_sweep, run_sweep

from conftest import SCENARIOS

ray = pytest.importorskip("ray")  # the cluster extra; `make test` installs it


@pytest.fixture(scope="module")
def cluster():
    """One local Ray instance of 2 CPUs for the module; its address, for `--address`."""
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False, object_store_memory=200 * 1024 * 1024)
    yield ray.get_runtime_context().gcs_address
    ray.shutdown()


def test_ray_backend_gives_the_same_summary_as_processes(tmp_path, cluster, monkeypatch):
    monkeypatch.chdir(tmp_path)  # a relative --out, as a user types it; Ray workers have another cwd
    sweep_file = tmp_path / "sweep.yaml"
    sweep_file.write_text(yaml.safe_dump({
        "base": str(SCENARIOS / "demo.yaml"),
        "grid": {"controller.params.gait": ["wave", "tripod"]},
        "seeds": [0, 1],
        "set": {"duration_s": 1.5, "termination.stuck": False, "sensors": [{"name": "pose", "type": "body_pose"}]},
    }))
    sweep = load_sweep(sweep_file)
    out = pathlib.Path("out")
    blocked = out / "gait=tripod-seed0.mcap"
    blocked.mkdir(parents=True)  # this run fails at run time under both backends
    run_sweep(sweep, out, jobs=2, backend="processes")
    expected = {name: (out / name).read_bytes() for name in ("summary.csv", "summary.json")}

    kept, truncated, removed = out / "gait=wave-seed0.mcap", out / "gait=wave-seed1.mcap", out / "gait=tripod-seed1.mcap"
    kept_stamp = kept.stat().st_mtime_ns
    truncated.write_bytes(truncated.read_bytes()[:5000])
    removed.unlink()
    for name in expected:
        (out / name).unlink()
    rows = run_sweep(sweep, out, jobs=2, backend="ray")

    assert kept.stat().st_mtime_ns == kept_stamp  # complete: skipped, as with processes
    assert [row["status"] for row in rows if not row["error"]] == ["timeout"] * 3
    assert "cannot write the log: Is a directory" in rows[2]["error"]
    for name, data in expected.items():
        assert (out / name).read_bytes() == data, f"{name} differs between the backends"


def _ray_task_pids():
    """Process ids of Ray workers busy with a legbot run (their title is 'ray::_task')."""
    pids = []
    for proc in pathlib.Path("/proc").iterdir():
        try:
            if proc.name.isdigit() and (proc / "cmdline").read_bytes().startswith(b"ray::_task"):
                pids.append(int(proc.name))
        except OSError:
            continue
    return pids


def test_a_ray_worker_that_dies_is_a_failed_run_and_the_sweep_goes_on(tmp_path, cluster):
    sweep_file = tmp_path / "sweep.yaml"
    sweep_file.write_text(yaml.safe_dump({
        "base": str(SCENARIOS / "demo.yaml"), "seeds": [0, 1],
        "set": {"duration_s": 20.0, "termination.stuck": False, "sensors": [{"name": "pose", "type": "body_pose"}]},
    }))
    out = tmp_path / "out"
    sweep = subprocess.Popen([sys.executable, "-m", "legbot.cli", "sweep", str(sweep_file), "--backend", "ray",
                              "--address", cluster, "--out", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 90
    while len(_ray_task_pids()) < 2 or len(list(out.glob("*.mcap"))) < 2:
        assert time.monotonic() < deadline and sweep.poll() is None, "the Ray tasks did not start"
        time.sleep(0.2)
    os.kill(min(_ray_task_pids()), signal.SIGKILL)  # as the out-of-memory killer would
    _, err = sweep.communicate(timeout=120)
    assert sweep.returncode == 1, err
    rows = json.loads((out / "summary.json").read_text())
    assert sorted(bool(row["error"]) for row in rows) == [False, True]
    assert "WorkerCrashedError" in next(row["error"] for row in rows if row["error"])
    assert next(row["status"] for row in rows if not row["error"]) == "timeout"
