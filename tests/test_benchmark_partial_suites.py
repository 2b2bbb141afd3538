"""The suites under docs/results/benchmark/ that re-run part of the full benchmark apart (cpg on
AQuRo, centauro on CENTAURO) make, for each of their cells and seeds, the scenario the full suite
makes: their runs are the full suite's runs, up to the suite's name in the scenario's name and
description."""

import pathlib

import pytest

from legbot.benchmark.cells import cell_scenario
from legbot.benchmark.suite import load_suite

ROOT = pathlib.Path(__file__).resolve().parents[1]
FULL = ROOT / "scenarios" / "benchmark" / "suite.yaml"
PARTS = sorted(p for p in (ROOT / "docs" / "results" / "benchmark").glob("*/suite.yaml") if p.parent.name != "earlier")


def _without_names(data):
    return {k: v for k, v in data.items() if k not in ("name", "description")}


def test_there_are_partial_suites():
    assert {p.parent.name for p in PARTS} >= {"cpg-aquro", "centauro"}


@pytest.mark.parametrize("path", PARTS, ids=lambda p: p.parent.name)
def test_a_partial_suite_runs_the_full_suites_scenarios(path):
    part, full = load_suite(path), load_suite(FULL)
    assert set(part.seeds) <= set(full.seeds)
    full_cells = set(full.cells())
    for cell in part.cells():
        assert cell in full_cells, cell
        for seed in part.seeds:
            mine, theirs = cell_scenario(part, cell, seed), cell_scenario(full, cell, seed)
            assert isinstance(mine, dict), mine  # every cell of a partial suite runs
            assert _without_names(mine) == _without_names(theirs), (cell, seed)
