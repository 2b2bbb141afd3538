"""Every shipped sweep file passes the pre-check a `legbot sweep` runs before its first run (the
schema, check_runnable and one obstacle-field draw per distinct run configuration), so a
reproduction does not stop on its first line. The calibration sweeps over robot variants that
`make sensitivity-hexapod` and `make calibrate-hexapod` generate under sweeps/ are left out."""

import pytest

from legbot.sweep import check_runs, load_sweep, plan_runs

from conftest import SCENARIOS

SWEEP_FILES = sorted(p for p in SCENARIOS.rglob("sweep*.yaml") if "hexapod-variants" not in p.read_text())


def test_the_shipped_reproductions_are_among_them():
    names = {str(p.relative_to(SCENARIOS)) for p in SWEEP_FILES}
    assert {"hexapod/sweep.yaml", "centauro/sweep.yaml", "hyq/sweep.yaml", "hyq/sweep-vision-layouts.yaml"} <= names


@pytest.mark.parametrize("path", SWEEP_FILES, ids=lambda p: str(p.relative_to(SCENARIOS)))
def test_a_shipped_sweep_passes_its_pre_check(path, tmp_path):
    sweep = load_sweep(path)
    runs = plan_runs(sweep, tmp_path)
    check_runs(sweep, runs)
    assert runs and len({run.log_path for run in runs}) == len(runs)
