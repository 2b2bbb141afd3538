"""`legbot benchmark` end to end on the quick suite (one seed per cell) through the CLI, then
`legbot report benchmark`: every cell of the matrix holds a number or a one-line reason, and a
second run resumes (complete logs are kept)."""

import json
import re
import subprocess
import sys

from conftest import SCENARIOS


def legbot(*args):
    done = subprocess.run([sys.executable, "-m", "legbot.cli", *args], capture_output=True, text=True, timeout=600)
    return done.returncode, done.stdout, done.stderr


def test_quick_suite_end_to_end(tmp_path):
    out, report = tmp_path / "bench", tmp_path / "report"
    suite = SCENARIOS / "benchmark" / "suite-quick.yaml"
    code, stdout, err = legbot("benchmark", str(suite), "--jobs", "2", "--out", str(out))
    assert code == 0, err
    table = json.loads((out / "cells.json").read_text())
    assert len(table["cells"]) == len(table["methods"]) * len(table["robots"]) * len(table["courses"])
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("*.mcap")}
    assert len(stamps) == sum(len(c.get("runs", [])) for c in table["cells"]) > 0

    code, stdout, err = legbot("report", "benchmark", str(out), "--out", str(report))
    assert code == 0, err
    text = (report / "report.md").read_text()
    reasons = {c["reason"].replace("|", "/") for c in table["cells"] if c["reason"]}
    for course in table["courses"]:
        section = text.split(f"### {course}\n\n")[1].split("\n\n")[0]
        rows = [line for line in section.splitlines() if line.startswith("| ") and not line.startswith("| method")]
        assert len(rows) == len(table["methods"])
        for row in rows:
            entries = [e.strip() for e in row.strip("|").split("|")][1:]
            assert len(entries) == len(table["robots"])
            for entry in entries:
                assert re.match(r"\[\d\.\d\d[ \]]", entry) or entry in reasons, entry
    assert "beats `walk`" in text

    code, _, err = legbot("benchmark", str(suite), "--jobs", "2", "--out", str(out))
    assert code == 0, err
    assert {p: p.stat().st_mtime_ns for p in out.glob("*.mcap")} == stamps  # all complete: none run again
