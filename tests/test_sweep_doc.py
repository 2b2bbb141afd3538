"""docs/sweep.md is generated from the sweep module and must not drift from it."""

from legbot import sweep, yamlio
from legbot.sweep_doc import sweep_reference

from conftest import ROOT


def test_sweep_reference_is_current():
    assert (ROOT / "docs" / "sweep.md").read_text() == sweep_reference(), \
        "docs/sweep.md is out of date: run `make docs`"


def test_reference_lists_every_sweep_key_and_the_yaml_limits():
    text = sweep_reference()
    for key in sweep.KNOWN_KEYS:
        assert f"| `{key}` |" in text
    assert f"{yamlio.MAX_NODES:,}" in text and f"| {yamlio.MAX_DEPTH} |" in text


def test_the_documented_example_is_a_valid_sweep(tmp_path):
    text = sweep_reference().split("```yaml\n", 1)[1].split("```", 1)[0]
    path = tmp_path / "example.yaml"
    path.write_text(text.replace("../scenarios/hexapod/base.yaml", str(ROOT / "scenarios" / "hexapod" / "base.yaml")))
    loaded = sweep.load_sweep(path)
    runs = sweep.plan_runs(loaded, tmp_path / "out")
    sweep.check_runs(loaded, runs)
    assert len(runs) == 24 and runs[0].log_path.name == "gait=wave-enabled=true-distance=1m-seed0.mcap"
