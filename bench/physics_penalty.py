"""Why a physics step costs more inside legbot's loop than bare: the same run's physics timed
three ways, CPU time per p.stepSimulation call.

1. "in the loop": legbot's run, every stepSimulation timed; the joint targets it sends
   (every setJointMotorControlArray call, with the step it came at) are recorded.
2. "replay": a fresh world gets exactly those calls at the same steps and is stepped with
   nothing else between the steps (no sensors, controller, log): the same trajectory (checked:
   the final base pose must be equal bit for bit), so the physics does the same work; what
   differs from (1) is the Python work between the steps (caches, branch predictors).
   "replay + queries" adds the loop's PyBullet queries (contacts each step, link states) to
   show whether they are what costs.
   "floor" is "replay + queries" that also writes the run's own log messages (their bytes,
   read back from its MCAP) at their steps through legbot's chunk writer: what the loop would
   cost with the same queries and the same log but no Python logic at all (no sensor maths,
   controller, IK or message encoding). bare / floor is the highest ratio bench_demo.py could
   print for this run whatever the Python side did.
3. "bare": the world as bench_demo.py steps it (no targets sent: the robot stands), whose
   cost differs from (2) by what walking, swinging legs and obstacle contacts cost the solver.
4. The other side of the penalty: one call of the loop (the joint targets of a control step,
   and orjson of that command) timed back to back and right after a physics step.

Usage: python bench/physics_penalty.py [SCENARIO] [--set k=v ...] [--repeat N]
(default: the blind tactile condition, as bench_demo.py's first case)
"""

import argparse
import pathlib
import statistics
import tempfile
import time

import orjson
import pybullet as p
from mcap.reader import make_reader

from legbot.recording.chunks import ChunkWriter

from legbot.robots import load_robot
from legbot.scenario import load_scenario
from legbot.sim import loop
from legbot.sim.build import build_world

ROOT = pathlib.Path(__file__).resolve().parents[1]


class _RecordingPybullet:
    """The pybullet module as loop.py sees it, timing stepSimulation and recording motor calls."""

    def __init__(self):
        self.step_cpu = []
        self.calls = []  # (step index, args, kwargs) of setJointMotorControlArray

    def stepSimulation(self, **kwargs):
        started = time.process_time()
        p.stepSimulation(**kwargs)
        self.step_cpu.append(time.process_time() - started)

    def setJointMotorControlArray(self, *args, **kwargs):
        self.calls.append((len(self.step_cpu), args, {k: (list(v) if isinstance(v, list) else v)
                                                       for k, v in kwargs.items()}))
        p.setJointMotorControlArray(*args, **kwargs)

    def __getattr__(self, name):
        return getattr(p, name)


def in_loop(scenario, log_path):
    """(per-step CPU seconds, recorded motor calls, final base pose) of one legbot run logged
    to ``log_path``."""
    recording, poses = _RecordingPybullet(), []
    base_state = loop.base_state
    loop.p, loop.base_state = recording, lambda world: poses.append(base_state(world)) or poses[-1]
    try:
        loop.run_scenario(scenario, log_path)
    finally:
        loop.p, loop.base_state = p, base_state
    return recording.step_cpu, recording.calls, (tuple(poses[-1][0]), poses[-1][1])


def log_by_step(log_path, timestep_s):
    """(channels [(topic, encoding)], {physics step: [(channel index, log ns, data)]}) of a log."""
    topics, by_step = {}, {}
    with open(log_path, "rb") as stream:
        for _, channel, message in make_reader(stream).iter_messages(log_time_order=False):
            index = topics.setdefault((channel.topic, channel.message_encoding), len(topics))
            step = round(message.log_time / 1e9 / timestep_s)
            by_step.setdefault(step, []).append((index, message.log_time, message.data))
    return list(topics), by_step


def replay(scenario, calls, n_steps, queries=False, log=None, out_path=None):
    """(per-step CPU seconds, final base pose) of a fresh world given ``calls`` at their steps;
    with ``log`` (from log_by_step) its messages are written to ``out_path`` at their steps."""
    world = build_world(scenario, load_robot(scenario.robot.name))
    client, robot = world.client, world.robot_id
    by_step = {}
    for step, args, kwargs in calls:
        by_step.setdefault(step, []).append((args, {**kwargs, "physicsClientId": client}))
    indices = sorted(i for i in world.links.values() if i >= 0)
    cpu = []
    if log is not None:
        stream = open(out_path, "wb")
        writer = ChunkWriter(stream, chunk_size=scenario.recording.chunk_size_bytes)
        writer.start()
        ids = [writer.register_channel(topic, encoding, 0) for topic, encoding in log[0]]
    for step in range(n_steps):
        if log is not None:
            for index, ns, data in log[1].get(step, ()):
                writer.add_message(ids[index], ns, data, ns)
        for args, kwargs in by_step.get(step, ()):
            p.setJointMotorControlArray(robot, *args[1:], **kwargs)
        if queries:
            p.getContactPoints(bodyA=robot, physicsClientId=client)
            if step % 2 == 0:
                p.getBasePositionAndOrientation(robot, physicsClientId=client)
                p.getBaseVelocity(robot, physicsClientId=client)
            if step % 8 == 0:
                p.getLinkStates(robot, indices, computeForwardKinematics=True, physicsClientId=client)
        started = time.process_time()
        p.stepSimulation(physicsClientId=client)
        cpu.append(time.process_time() - started)
    pose = p.getBasePositionAndOrientation(robot, physicsClientId=client)
    if log is not None:
        writer.finish()
        stream.close()
    p.disconnect(client)
    return cpu, pose


def bare(scenario, n_steps):
    """Per-step CPU seconds of the world stepped with no targets (bench_demo.py's bare run)."""
    world = build_world(scenario, load_robot(scenario.robot.name))
    cpu = []
    for _ in range(n_steps):
        started = time.process_time()
        p.stepSimulation(physicsClientId=world.client)
        cpu.append(time.process_time() - started)
    p.disconnect(world.client)
    return cpu


def cold_call_cost(scenario, n=2000):
    """{call: (us back to back, us right after a physics step)} for two calls of the loop."""
    world = build_world(scenario, load_robot(scenario.robot.name))
    actuators = loop._Actuators(world)
    command = {name: 0.1 for name in actuators.names}
    calls = {"joint targets (_Actuators.apply)": lambda: actuators.apply(command),
             "orjson.dumps of the command": lambda: orjson.dumps({"joints": command})}
    costs = {}
    for name, call in calls.items():
        times = []
        for after_step in (False, True):
            total = 0.0
            for _ in range(n):
                if after_step:
                    p.stepSimulation(physicsClientId=world.client)
                started = time.process_time()
                call()
                total += time.process_time() - started
            times.append(1e6 * total / n)
        costs[name] = tuple(times)
    p.disconnect(world.client)
    return costs


def main():
    """Time every way ``--repeat`` times and print us per step (median over repeats)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?",
                        default=str(ROOT / "scenarios" / "hexapod" / "wave-low-small-1m.yaml"))
    parser.add_argument("--set", dest="overrides", action="append", default=None)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    overrides = args.overrides if args.overrides is not None else (
        ["controller.params.enabled=false"] if args.scenario.endswith("wave-low-small-1m.yaml") else [])
    scenario = load_scenario(args.scenario, overrides)
    totals = {"in the loop": [], "replay": [], "replay + queries": [], "bare": [],
              "whole run, CPU per step": [], "floor, CPU per step": []}
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as tmp:
            log_path = pathlib.Path(tmp) / "run.mcap"
            started = time.process_time()
            step_cpu, calls, reference_pose = in_loop(scenario, log_path)
            whole = time.process_time() - started
            log = log_by_step(log_path, scenario.physics.timestep_s)
            n = len(step_cpu)
            totals["whole run, CPU per step"].append(whole / n)
            for name, queries, messages in (("replay", False, None), ("replay + queries", True, None),
                                            ("floor, CPU per step", True, log)):
                started = time.process_time()
                cpu, pose = replay(scenario, calls, n, queries, messages, pathlib.Path(tmp) / "floor.mcap")
                totals[name].append((time.process_time() - started) / n if messages else sum(cpu) / n)
                if (tuple(pose[0]), tuple(pose[1])) != reference_pose:
                    print(f"  warning: {name} ended at a different pose than the run: {pose} vs {reference_pose}")
        totals["in the loop"].append(sum(step_cpu) / n)
        totals["bare"].append(sum(bare(scenario, n)) / n)
    base = statistics.median(totals["bare"])
    print(f"{scenario.name} {' '.join(overrides)}: {n} physics steps, CPU us per step "
          f"(median of {args.repeat}; x = over bare)")
    for name, values in totals.items():
        median = statistics.median(values)
        print(f"  {1e6 * median:7.1f} us  {median / base:5.2f}x  {name}  "
              f"({', '.join(f'{1e6 * v:.1f}' for v in values)})")
    print(f"  highest ratio bench_demo.py could print (bare / floor): "
          f"{base / statistics.median(totals['floor, CPU per step']):.2f}")
    for name, (warm, cold) in cold_call_cost(scenario).items():
        print(f"  {name}: {warm:.1f} us back to back, {cold:.1f} us right after a physics step")


if __name__ == "__main__":
    main()
