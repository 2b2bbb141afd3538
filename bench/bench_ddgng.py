"""Benchmark of AQuRo's perception: one DD-GNG map update (the cpg controller's 40 mini-batch
iterations, affordances included) over a merged quad-ToF cloud at the paper's 224 x 171 pixels
per sensor, and the real-time factor of the 56 x 43 ToF walking scenario with the map at 30 Hz;
each in wall and CPU time (this process, all threads) with the load average, as a shared
machine's wall times swing with the load.

Usage: python bench/bench_ddgng.py [--updates N] [--sim-s S]
"""

import argparse
import os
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
    times, cpu = [], []
    for _ in range(args.updates):
        started, started_cpu = time.perf_counter(), time.process_time()
        tmap.update(cloud, {"LF": np.array([0.3, 0.12, 0.0])})
        times.append(time.perf_counter() - started)
        cpu.append(time.process_time() - started_cpu)
    print(f"merged quad-ToF cloud  {len(cloud):,} points (4 x 224 x 171 rays, cropped ahead)")
    print(f"DD-GNG update          {1000 * np.median(times):.1f} ms median, {1000 * np.max(times):.1f} ms max "
          f"wall, {1000 * np.median(cpu):.1f} ms median CPU ({tmap.params.iterations} iterations, "
          f"{len(tmap.gng.nodes)} nodes, affordances included; load average {os.getloadavg()[0]:.1f})")
    scenario = load_scenario(ROOT / "scenarios" / "aquro" / "tof-base.yaml", [f"duration_s={args.sim_s}"])
    with tempfile.TemporaryDirectory() as tmp:
        started_cpu = time.process_time()
        result = run_scenario(scenario, pathlib.Path(tmp) / "bench.mcap")
        cpu_s = time.process_time() - started_cpu
    print(f"ToF run real-time      {result.real_time_factor:.2f}x wall, {result.sim_time_s / cpu_s:.2f}x CPU "
          f"({result.sim_time_s:.1f} s simulated in {result.wall_time_s:.1f} s wall, {cpu_s:.1f} s CPU; "
          f"4 x 56 x 43 ToF and map at 30 Hz, log on; load average {os.getloadavg()[0]:.1f})")


if __name__ == "__main__":
    main()
