"""Benchmark of the centauro pipeline: Open3D segmentation of one merged VLP-16 map (10 scans
from the robot standing 1.4 m before obstacle A, as the controller sees it when it plans; the
paper segments at 10 Hz: target <= 50 ms) and the primitive planner for obstacles A-D
(target <= 5 ms; DriveAround's A* is timed apart, the paper's ROS planner is not in its 1 ms).

Every plan starts cold (plan_crossing calls Geometry.forget): what it remembers of one plan,
the reach scans at a box's own wheel y included (C's 0.325 m), is worked out again in the next.
Only what depends on the robot alone is computed once beforehand, as the controller does at
start-up: Geometry.precompute scans the reach of both leg pairs at the stepping wheel y at every
stepping pelvis height (~1.6 ms CPU, not in the planning times).

Usage: python bench/bench_centauro.py [--repeat N]
"""

import argparse
import os
import pathlib
import statistics
import time

import numpy as np
import pybullet as p

from legbot.methods.centauro_plan import Geometry, PlannerParams, plan_crossing
from legbot.perception.cloud_map import CloudMap
from legbot.perception.segmentation import Box, segment
from legbot.perception.segmentation_params import SegmentationParams
from legbot.planning.occupancy import astar, build_grid
from legbot.robots import load_robot
from legbot.scenario import load_scenario
from legbot.sim.build import build_world
from legbot.sim.loop import _make_sensors

ROOT = pathlib.Path(__file__).resolve().parents[1]
BOXES = {"A": (0.20, 1.0, 0.15), "B": (0.40, 1.0, 0.15), "C": (1.50, 0.8, 0.15), "D": (0.15, 0.45, 0.19)}


def merged_map(scenario_path, body_x, n_scans=10):
    """World points of ``n_scans`` LiDAR scans with the robot standing at x = ``body_x``."""
    scenario = load_scenario(scenario_path)
    card = load_robot(scenario.robot.name)
    world = build_world(scenario, card)
    try:
        p.resetBasePositionAndOrientation(world.robot_id, [body_x, 0, card.standing_height_m], [0, 0, 0, 1],
                                          physicsClientId=world.client)
        lidar = next(s for s, _ in _make_sensors(scenario, world) if s.kind == "lidar")
        cloud = CloudMap(n_scans)
        for k in range(n_scans):
            cloud.add(lidar.read(0.1 * k))
        return cloud.points()
    finally:
        p.disconnect(world.client)


def timed(fn, repeat):
    """Median and max wall time (ms) of ``repeat`` calls of ``fn``, and their median and smallest
    CPU time (ms; on a shared machine the wall time also counts the other jobs, and the CPU time
    too grows with their load: the smallest is the steadiest)."""
    times, cpu = [], []
    for _ in range(repeat):
        started, started_cpu = time.perf_counter(), time.process_time()
        fn()
        times.append((time.perf_counter() - started) * 1e3)
        cpu.append((time.process_time() - started_cpu) * 1e3)
    return statistics.median(times), max(times), statistics.median(cpu), min(cpu)


def main():
    """Print one line per benchmark figure."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    points = merged_map(ROOT / "scenarios" / "centauro" / "A.yaml", body_x=0.6)
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores (wall times count the other jobs too)")
    params = SegmentationParams()
    median, worst, cpu, _ = timed(lambda: segment(points, (0.6, 0.0), 0.0, 0.0, params), args.repeat)
    print(f"segmentation          {median:.1f} ms median, {worst:.1f} ms max, {cpu:.1f} ms CPU  ({len(points):,} "
          f"merged points; target <= 50 ms)")
    geometry = Geometry(load_robot("centauro"))
    planner = PlannerParams()
    geometry.precompute(planner)  # as the controller does at start-up
    for name, (d, w, h) in BOXES.items():
        box = Box(d, w, h, (2.0, 0.0), 0.0, h, 200)
        median, worst, cpu, least = timed(lambda: plan_crossing(box, geometry, planner, (), lambda: True),
                                          args.repeat)
        print(f"planning {name}            {median:.2f} ms median, {worst:.2f} ms max, {cpu:.2f} ms CPU "
              f"({least:.2f} min)  (target <= 5 ms)")
    cells = np.array([(2.0 + dx, dy) for dx in np.arange(-0.075, 0.075, 0.03) for dy in np.arange(-0.225, 0.225, 0.03)])
    median, worst, _, _ = timed(lambda: astar(build_grid(cells, (-2.0, -2.0), (5.6, 2.0), 0.08, (0.55, 0.53)),
                                        (0.0, 0.0), (3.6, 0.0)), max(3, args.repeat // 4))
    print(f"A* detour (obstacle D) {median:.1f} ms median, {worst:.1f} ms max")


if __name__ == "__main__":
    main()
