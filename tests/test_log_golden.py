"""The step loop and recorder changes keep every run bit for bit: short reference runs must
reproduce the digests in tests/data/golden_logs.json.

The digests are kept per machine kind (numpy's SIMD level and OpenBLAS kernel decide the last
bit of a float); a machine kind without digests is skipped, saying so. See tests/golden_logs.py
for what a digest covers and how the digests are made.
"""

import json

import pytest

from golden_logs import GOLDEN, RUNS, machine_kind, run_digest


@pytest.mark.parametrize("name", sorted(RUNS))
def test_run_reproduces_its_golden_log(name, tmp_path):
    kinds = json.loads(GOLDEN.read_text())
    if machine_kind() not in kinds:
        pytest.skip(f"no golden digests for machine kind {machine_kind()} (have: {', '.join(sorted(kinds))}); "
                    "see tests/golden_logs.py to add them")
    expected = kinds[machine_kind()][name]
    actual = run_digest(name, tmp_path)
    assert actual["status"] == expected["status"]
    assert actual["messages"] == expected["messages"]
    assert actual["schemas"] == expected["schemas"]
    assert actual["attachments"] == expected["attachments"]
    changed = sorted(topic for topic in expected["topics"] | actual["topics"]
                     if expected["topics"].get(topic) != actual["topics"].get(topic))
    assert changed == [], f"these topics no longer match the golden log: {changed}"
