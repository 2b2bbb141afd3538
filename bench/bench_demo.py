"""Benchmark of the step loop: legbot's real-time factor with its sensors and the log on
against the same world stepped bare in PyBullet for the same simulated time, side by side.

Each case runs ``--repeat`` times as a pair (legbot run, then the bare world); the ratio of a
pair is legbot's step rate over the bare one (1.0: the loop costs nothing beyond the physics),
and the median over the pairs is printed, one line per case with the scenario it measured,
so numbers can be compared across commits. "cpu ratio" is the same with process CPU time,
steadier on a shared machine (it counts legbot's world building too, so it is a little low).

Usage: python bench/bench_demo.py [SCENARIO [--set k=v ...]] [--repeat N]
Without SCENARIO: the blind tactile condition (scenarios/hexapod/wave-low-small-1m.yaml with
controller.params.enabled=false) and the demo with all eight sensors (scenarios/demo.yaml).
"""

import argparse
import pathlib
import statistics
import tempfile
import time

import pybullet as p

from legbot.robots import load_robot
from legbot.scenario import load_scenario
from legbot.sim.build import build_world
from legbot.sim.loop import run_scenario

ROOT = pathlib.Path(__file__).resolve().parents[1]
DEFAULT_CASES = (
    ("scenarios/hexapod/wave-low-small-1m.yaml", ("controller.params.enabled=false",)),
    ("scenarios/demo.yaml", ()),
)


def bare_step_time(scenario, sim_time_s):
    """(wall s, CPU s) to step the scenario's world (no sensors, controller or log) for
    sim_time_s."""
    world = build_world(scenario, load_robot(scenario.robot.name))
    steps = int(round(sim_time_s / scenario.physics.timestep_s))
    wall, cpu = time.perf_counter(), time.process_time()
    for _ in range(steps):
        p.stepSimulation(physicsClientId=world.client)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    p.disconnect(world.client)
    return wall, cpu


def measure_pair(scenario):
    """One legbot run and one bare run of ``scenario``: a dict of the pair's figures."""
    with tempfile.TemporaryDirectory() as tmp:
        log = pathlib.Path(tmp) / "bench.mcap"
        cpu = time.process_time()
        result = run_scenario(scenario, log)
        cpu = time.process_time() - cpu
        size = log.stat().st_size
    bare_wall, bare_cpu = bare_step_time(scenario, result.sim_time_s)
    return {"status": result.status, "sim_s": result.sim_time_s, "wall_s": result.wall_time_s,
            "bare_wall_s": bare_wall, "ratio": bare_wall / result.wall_time_s,
            "cpu_ratio": bare_cpu / cpu, "bytes": size}


def label(source, overrides):
    """How a case is named in the output: its scenario file and overrides."""
    path = pathlib.Path(source).resolve()
    name = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
    return " ".join([str(name)] + [f"--set {o}" for o in overrides])


def run_case(source, overrides, repeat):
    """Measure one case ``repeat`` times, print its pairs, and return its summary line."""
    scenario = load_scenario(source, list(overrides))
    name = label(source, overrides)
    pairs = []
    for i in range(repeat):
        pair = measure_pair(scenario)
        pairs.append(pair)
        print(f"  {name} run {i + 1}/{repeat}: {pair['status']}, {pair['sim_s']:.1f} s simulated; "
              f"legbot {pair['sim_s'] / pair['wall_s']:.1f}x real time ({pair['wall_s']:.2f} s), "
              f"bare {pair['sim_s'] / pair['bare_wall_s']:.1f}x ({pair['bare_wall_s']:.2f} s); "
              f"ratio {pair['ratio']:.3f}, cpu ratio {pair['cpu_ratio']:.3f}", flush=True)
    ratios = [pair["ratio"] for pair in pairs]
    cpu = statistics.median(pair["cpu_ratio"] for pair in pairs)
    per_s = statistics.median(pair["bytes"] / pair["sim_s"] for pair in pairs)
    return (f"ratio legbot/bare {statistics.median(ratios):.3f} (range {min(ratios):.3f}-"
            f"{max(ratios):.3f}, cpu ratio {cpu:.3f}, {len(scenario.sensors)} sensors, log on, "
            f"{per_s:,.0f} MCAP bytes per sim s, median of {repeat})  {name}")


def main():
    """Run every case and print one ratio line per case at the end."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", help="scenario file (default: the two standard cases)")
    parser.add_argument("--set", dest="overrides", action="append", default=[])
    parser.add_argument("--repeat", type=int, default=3, help="pairs per case (default 3)")
    args = parser.parse_args()
    cases = [(args.scenario, tuple(args.overrides))] if args.scenario else [
        (str(ROOT / source), overrides) for source, overrides in DEFAULT_CASES]
    lines = [run_case(source, overrides, args.repeat) for source, overrides in cases]
    print("\n".join(lines))


if __name__ == "__main__":
    main()
