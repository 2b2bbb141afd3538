"""`legbot sweep --backend ray` on a local Ray instance of 2 CPUs: the same summary as local
processes, byte for byte, with resumption and failure recording working the same way."""

import pytest
import yaml

from legbot.sweep import load_sweep, run_sweep

from conftest import SCENARIOS

pytest.importorskip("ray")  # the cluster extra; `make test` installs it


def test_ray_backend_gives_the_same_summary_as_processes(tmp_path):
    sweep_file = tmp_path / "sweep.yaml"
    sweep_file.write_text(yaml.safe_dump({
        "base": str(SCENARIOS / "demo.yaml"),
        "grid": {"controller.params.gait": ["wave", "tripod"]},
        "seeds": [0, 1],
        "set": {"duration_s": 1.5, "termination.stuck": False, "sensors": [{"name": "pose", "type": "body_pose"}]},
    }))
    sweep = load_sweep(sweep_file)
    out = tmp_path / "out"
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
    assert "IsADirectoryError" in rows[2]["error"]
    for name, data in expected.items():
        assert (out / name).read_bytes() == data, f"{name} differs between the backends"
