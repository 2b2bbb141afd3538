"""Where one run's time goes: CPU milliseconds per simulated second spent in the physics step,
each sensor type's read, the controller (with the robot's IK inside it shown apart), each
Recorder method, the loop's own calls (joint targets, /tf, base pose, contact events,
termination) and the rest of the loop, measured by wrapping those calls with a CPU-time
counter. A read of that clock costs ~1.7 us on this machine, so the counter's own cost,
measured first on an empty call, is taken out of every account (it is printed).

Usage: python bench/where_time_goes.py [SCENARIO] [--set k=v ...]
(default: the blind tactile condition, scenarios/hexapod/wave-low-small-1m.yaml with
controller.params.enabled=false)
"""

import argparse
import collections
import functools
import pathlib
import tempfile
import time

import pybullet as p

from legbot.methods.base import CONTROLLERS
from legbot.recording.writer import Recorder
from legbot import robots
from legbot.scenario import load_scenario
from legbot.sensors.base import SENSORS
from legbot.sim import loop

ROOT = pathlib.Path(__file__).resolve().parents[1]
RECORDER_METHODS = ("reading", "pose", "transforms", "json", "close")
# the loop's own calls, each in its account: (owner, attribute, account name)
LOOP_PARTS = ((loop._Actuators, "apply", "loop: joint targets (setJointMotorControlArray)"),
              (loop.RobotFrames, "moving", "loop: /tf transforms from link states"),
              (loop, "base_state", "loop: base pose for termination and /robot/pose"),
              (loop._ContactTracker, "events", "loop: contact events"),
              (loop._SuddenObstacles, "update", "loop: sudden obstacles"),
              (loop, "_ending", "loop: termination checks"))


class Accounts:
    """CPU seconds per account, with time inside a nested account taken out of the outer one."""

    def __init__(self):
        self.seconds = collections.Counter()
        self.calls = collections.Counter()
        self._stack = []

    def wrap(self, name, fn):
        """``fn`` with its CPU time charged to ``name``."""
        @functools.wraps(fn)
        def timed(*args, **kwargs):
            started = time.process_time()
            self._stack.append(0.0)
            try:
                return fn(*args, **kwargs)
            finally:
                inner = self._stack.pop()
                spent = time.process_time() - started
                self.seconds[name] += spent - inner
                self.calls[name] += 1
                if self._stack:
                    self._stack[-1] += spent
        return timed


def timer_cost(n=20000):
    """(inside, whole): seconds a wrapped empty call adds to its own account, and in all."""
    probe = Accounts()
    empty = probe.wrap("empty", lambda: None)
    started = time.process_time()
    for _ in range(n):
        empty()
    return probe.seconds["empty"] / n, (time.process_time() - started) / n


def instrument(accounts, scenario):
    """Wrap the physics step, the scenario's sensor and controller classes, IK, the Recorder
    and the loop's own calls (LOOP_PARTS)."""
    loop.p = _PybulletWithTimedStep(accounts)
    for kind in {s.type for s in scenario.sensors}:
        cls = SENSORS.get(kind)
        cls.read = accounts.wrap(f"sensor {kind}", cls.read)
    controller = CONTROLLERS.get(scenario.controller.name)
    controller.step = accounts.wrap(f"controller {scenario.controller.name} (without IK)", controller.step)
    for kind in {type(leg) for leg in robots.load_robot(scenario.robot.name).legs}:  # each leg kind's IK
        kind.ik = accounts.wrap(f"IK ({kind.__module__})", kind.ik)
    for name in RECORDER_METHODS:
        setattr(Recorder, name, accounts.wrap(f"recorder.{name}", getattr(Recorder, name)))
    for owner, name, label in LOOP_PARTS:
        setattr(owner, name, accounts.wrap(label, getattr(owner, name)))


class _PybulletWithTimedStep:
    """The pybullet module as loop.py sees it, with stepSimulation charged to "physics"."""

    def __init__(self, accounts):
        self._step = accounts.wrap("physics (stepSimulation)", p.stepSimulation)

    def __getattr__(self, name):
        return self._step if name == "stepSimulation" else getattr(p, name)


def main():
    """Run once instrumented and print one line per account, largest first."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?",
                        default=str(ROOT / "scenarios" / "hexapod" / "wave-low-small-1m.yaml"))
    parser.add_argument("--set", dest="overrides", action="append", default=None)
    args = parser.parse_args()
    overrides = args.overrides if args.overrides is not None else (
        ["controller.params.enabled=false"] if args.scenario.endswith("wave-low-small-1m.yaml") else [])
    scenario = load_scenario(args.scenario, overrides)
    inside, whole = timer_cost()
    accounts = Accounts()
    instrument(accounts, scenario)
    with tempfile.TemporaryDirectory() as tmp:
        started = time.process_time()
        result = loop.run_scenario(scenario, pathlib.Path(tmp) / "run.mcap")
        total = time.process_time() - started
    calls = sum(accounts.calls.values())
    rest = total - sum(accounts.seconds.values()) - calls * (whole - inside)
    for name, n in accounts.calls.items():
        accounts.seconds[name] -= n * inside
    total -= calls * whole
    accounts.seconds["rest of the loop (and world building)"] = rest
    per_s = 1000.0 / result.sim_time_s
    print(f"{scenario.name} {' '.join(overrides)}: {result.status}, {result.sim_time_s:.1f} s simulated, "
          f"{total:.2f} CPU s ({result.sim_time_s / total:.1f}x real time) after taking out "
          f"{calls:,} x {1e6 * whole:.1f} us of timer cost")
    for name, seconds in accounts.seconds.most_common():
        calls = accounts.calls.get(name)
        each = f", {1e6 * seconds / calls:.1f} us per call" if calls else ""
        print(f"  {100 * seconds / total:5.1f}%  {seconds * per_s:7.1f} ms per sim s  {name}{each}")


if __name__ == "__main__":
    main()
