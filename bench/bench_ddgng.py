"""Benchmark of AQuRo's perception: one DD-GNG map update (the cpg controller's 40 mini-batch
iterations, affordances included) over a merged quad-ToF cloud at the paper's 224 x 171 pixels
per sensor, and the real-time factor of the 56 x 43 ToF walking scenario with the map at 30 Hz.

Usage: python bench/bench_ddgng.py [--updates N] [--sim-s S]
"""

import argparse
import pathlib
import tempfile
import time

import numpy as np

from legbot.robots import load_robot
from legbot.scenario import load_scenario
from legbot.sim.build import build_world
from legbot.sim.loop import _make_sensors, run_scenario
from legbot.perception.tof_map import TopologicalMap, crop, merge_tof

ROOT = pathlib.Path(__file__).resolve().parents[1]


def full_resolution_cloud():
    """Merged world cloud of the four ToF sensors at 224 x 171, robot standing before a block."""
    import pybullet as p
    overrides = [f"sensors.{i}.width=224" for i in range(3, 7)] + [f"sensors.{i}.height=171" for i in range(3, 7)]
    overrides.append("obstacles=[{type: box, position: [0.4, 0.05], size: [0.05, 0.05, 0.03]}]")
    scenario = load_scenario(ROOT / "scenarios" / "aquro" / "tof-base.yaml", overrides)
    world = build_world(scenario, load_robot("aquro"))
    readings = {s.name: s.read(0.0) for s, _ in _make_sensors(scenario, world) if s.kind == "tof"}
    p.disconnect(world.client)
    return crop(merge_tof(readings), (0.0, 0.0), 0.0)


def main():
    """Run the benchmark and print one line per figure."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--updates", type=int, default=30)
    parser.add_argument("--sim-s", type=float, default=4.0)
    args = parser.parse_args()
    cloud = full_resolution_cloud()
    tmap = TopologicalMap(seed=0)
    for _ in range(60):  # grow the map to its size first, as in a run
        tmap.update(cloud, {"LF": np.array([0.3, 0.12, 0.0])})
    times = []
    for _ in range(args.updates):
        started = time.perf_counter()
        tmap.update(cloud, {"LF": np.array([0.3, 0.12, 0.0])})
        times.append(time.perf_counter() - started)
    print(f"merged quad-ToF cloud  {len(cloud):,} points (4 x 224 x 171 rays, cropped ahead)")
    print(f"DD-GNG update          {1000 * np.median(times):.1f} ms median, {1000 * np.max(times):.1f} ms max "
          f"({tmap.params.iterations} iterations, {len(tmap.gng.nodes)} nodes, affordances included)")
    scenario = load_scenario(ROOT / "scenarios" / "aquro" / "tof-base.yaml", [f"duration_s={args.sim_s}"])
    with tempfile.TemporaryDirectory() as tmp:
        result = run_scenario(scenario, pathlib.Path(tmp) / "bench.mcap")
    print(f"ToF run real-time      {result.real_time_factor:.2f}x  ({result.sim_time_s:.1f} s simulated in "
          f"{result.wall_time_s:.1f} s; 4 x 56 x 43 ToF and map at 30 Hz, log on)")


if __name__ == "__main__":
    main()
