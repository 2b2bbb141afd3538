"""CPU seconds per simulated second of one sweep run (with the analysis its worker writes), of
the blind bench case and of a bare physics step of the blind world, measured one after the
other in this process: figures that compare across commits on a shared machine when two
checkouts are run alternately (process CPU time, the chunk thread included).

Usage: python bench/cpu_per_sim_s.py [SWEEP.yaml] [--run INDEX]
(default: scenarios/hexapod/sweep.yaml, run 108: wave, high density, large obstacles, 1 m,
the tactile method, seed 0)
"""

import argparse
import pathlib
import tempfile
import time

import pybullet as p

from legbot.analysis.analyze import analyze
from legbot.robots import load_robot
from legbot.scenario import load_scenario
from legbot.sim.build import build_world
from legbot.sim.loop import run_scenario
from legbot.sweep import load_sweep, plan_runs

ROOT = pathlib.Path(__file__).resolve().parents[1]
BLIND = (ROOT / "scenarios" / "hexapod" / "wave-low-small-1m.yaml", ["controller.params.enabled=false"])


def cpu_of(call):
    """(result of call(), process CPU seconds it took)."""
    started = time.process_time()
    result = call()
    return result, time.process_time() - started


def main():
    """Print the three figures, one line each."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep", nargs="?", default=str(ROOT / "scenarios" / "hexapod" / "sweep.yaml"))
    parser.add_argument("--run", type=int, default=108, help="index of the run in the sweep's plan")
    args = parser.parse_args()
    sweep = load_sweep(args.sweep)
    with tempfile.TemporaryDirectory() as tmp:
        run = plan_runs(sweep, tmp)[args.run]
        result, cpu = cpu_of(lambda: run_scenario(sweep.scenario_of(run), pathlib.Path(tmp) / "run.mcap",
                                                  extra_metadata=sweep.metadata_of(run)))
        _, analysis = cpu_of(lambda: analyze(result.log_path))
        sim = result.sim_time_s
        print(f"sweep run {run.label}: {sim:.1f} s simulated, {result.status}; {cpu / sim:.4f} + analysis "
              f"{analysis / sim:.4f} = {(cpu + analysis) / sim:.4f} CPU-s per simulated s")
        blind = load_scenario(*BLIND)
        result, cpu = cpu_of(lambda: run_scenario(blind, pathlib.Path(tmp) / "blind.mcap"))
        print(f"blind bench {BLIND[0].name} {' '.join(BLIND[1])}: {cpu / result.sim_time_s:.4f} CPU-s per simulated s")
    world = build_world(blind, load_robot(blind.robot.name))
    steps = int(round(result.sim_time_s / blind.physics.timestep_s))
    _, bare = cpu_of(lambda: [p.stepSimulation(physicsClientId=world.client) for _ in range(steps)])
    p.disconnect(world.client)
    print(f"bare physics step of that world: {bare / result.sim_time_s:.4f} CPU-s per simulated s "
          f"({bare / steps * 1e6:.0f} us a step)")


if __name__ == "__main__":
    main()
