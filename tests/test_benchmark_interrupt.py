"""Ctrl-C stops `legbot benchmark` as it stops a sweep: exit code 130, running runs end
`interrupted` with complete logs, and cells.json counts them as not run yet instead of
measuring them as failures."""

import json
import signal
import subprocess
import sys
import time

import yaml

from conftest import SCENARIOS


def test_a_stopped_benchmark_counts_stopped_runs_as_pending(tmp_path):
    suite = tmp_path / "suite.yaml"
    suite.write_text(yaml.safe_dump({
        "name": "stop", "methods": ["walk"], "robots": ["titan8"], "courses": ["flat"], "seeds": [1000, 1001],
        "courses_dir": str(SCENARIOS / "benchmark" / "courses"), "duration": {"min_s": 300, "max_s": 300}}))
    out = tmp_path / "out"
    process = subprocess.Popen([sys.executable, "-m", "legbot.cli", "benchmark", str(suite), "--out", str(out)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 120
    while len([p for p in out.glob("*.mcap") if p.stat().st_size > 50_000]) < 2:
        assert time.monotonic() < deadline and process.poll() is None, "the runs did not start"
        time.sleep(0.2)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=120)
    assert process.returncode == 130, err
    assert "Traceback" not in err
    cell, = json.loads((out / "cells.json").read_text())["cells"]
    assert (cell["pending"], cell["runs"], cell["failed"], cell["metrics"]) == (2, [], [], None)
