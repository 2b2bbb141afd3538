"""Benchmark of the hyq foothold pipeline: heightmap + classification for the four legs of one
control step, on a full-size terrain map (2 m x 3.5 m of 2 cm voxels with four bars), against
the issue's target of 1 ms; and a vision run's real-time factor (single bar, 0.25 m/s).

Usage: python bench/bench_hyq_footholds.py [--no-run]
"""

import argparse
import pathlib
import tempfile
import time

import numpy as np

from legbot.perception.foothold import FootholdClassifier
from legbot.perception.heightmap import MapIndex

ROOT = pathlib.Path(__file__).resolve().parents[1]


def terrain_map():
    """World points of a 2 m x 3.5 m voxel map: ground with four 10 cm bars ahead."""
    x, y = np.meshgrid(np.arange(-1.5, 2.0, 0.02), np.arange(-1.0, 1.0, 0.02), indexing="ij")
    z = np.zeros_like(x)
    for bar in (0.8, 1.15, 1.55, 2.0):
        z[np.abs(x - bar) < 0.025] = 0.10
    rng = np.random.default_rng(0)
    return np.column_stack([x.ravel(), y.ravel(), z.ravel() + rng.normal(0, 0.02, x.size)])


def bench_step(repeats=300):
    """Median ms for four heightmaps and four classifications, and for indexing the map
    (once per map update, at the camera's 10 Hz)."""
    points = terrain_map()
    classifier = FootholdClassifier.load()
    started = time.perf_counter()
    index = MapIndex(points)
    index_ms = 1000 * (time.perf_counter() - started)
    footholds = {"LF": (0.45, 0.32), "RF": (0.45, -0.32), "LH": (-0.30, 0.32), "RH": (-0.30, -0.32)}
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        for leg, xy in footholds.items():
            classifier.classify(leg, index.heightmap((0.0, 0.0, 0.6), 0.0, xy, default_z=-0.6) + 0.6)
        times.append(time.perf_counter() - started)
    return 1000 * float(np.median(times)), len(points), index_ms


def vision_run_rtf():
    """Real-time factor of scenarios/hyq/single-bar.yaml (vision on)."""
    from legbot.scenario import load_scenario
    from legbot.sim.loop import run_scenario

    with tempfile.TemporaryDirectory() as tmp:
        result = run_scenario(load_scenario(ROOT / "scenarios" / "hyq" / "single-bar.yaml"), pathlib.Path(tmp) / "run.mcap")
    return result.real_time_factor, result.sim_time_s


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-run", action="store_true", help="skip the vision run")
    args = parser.parse_args()
    ms, n, index_ms = bench_step()
    print(f"heightmap + classification, four legs, {n} map points: {ms:.3f} ms per control step (target <= 1 ms); "
          f"indexing the map once per update: {index_ms:.2f} ms")
    if not args.no_run:
        rtf, sim = vision_run_rtf()
        print(f"vision run (single bar, {sim:.1f} s simulated): real-time factor {rtf:.2f}")
