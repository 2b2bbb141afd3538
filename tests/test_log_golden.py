"""The step loop and recorder changes keep every run bit for bit: short reference runs must
reproduce the digests in tests/data/golden_logs.json.

Those digests were produced with the code of commit d436765 (before the step-loop speed-up of
issue 10) by `PYTHONPATH=. python tests/golden_logs.py --write`; see tests/golden_logs.py for
what a digest covers.
"""

import json

import pytest

from golden_logs import GOLDEN, RUNS, run_digest


@pytest.mark.parametrize("name", sorted(RUNS))
def test_run_reproduces_its_golden_log(name, tmp_path):
    expected = json.loads(GOLDEN.read_text())[name]
    actual = run_digest(name, tmp_path)
    assert actual["status"] == expected["status"]
    assert actual["messages"] == expected["messages"]
    assert actual["schemas"] == expected["schemas"]
    assert actual["attachments"] == expected["attachments"]
    changed = sorted(topic for topic in expected["topics"] | actual["topics"]
                     if expected["topics"].get(topic) != actual["topics"].get(topic))
    assert changed == [], f"these topics no longer match the golden log: {changed}"
