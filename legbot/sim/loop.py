"""The fixed-step loop of one run: sensors -> controller -> joint commands -> physics -> log."""

import dataclasses
import math
import pathlib
import signal
import threading
import time

import numpy as np
import pybullet as p

import legbot
from legbot.methods.base import CONTROLLERS, ControlContext
from legbot.preflight import check_runnable
from legbot.recording import channels
from legbot.recording.provenance import git_commit, library_versions
from legbot.recording.robot_model import robot_model
from legbot.recording.writer import Recorder
from legbot.robots import load_robot
from legbot.sensors.base import SENSORS, Mount
from legbot.sim import termination as ends
from legbot.sim.build import base_state, build_world, obstacle_pose
from legbot.sim.tf_tree import RobotFrames
from legbot.sim.wheels import WheelDrive


@dataclasses.dataclass
class RunResult:
    """What a finished run reports: the log written and how the run ended."""

    log_path: pathlib.Path
    status: str
    reason: str
    sim_time_s: float
    wall_time_s: float

    @property
    def real_time_factor(self):
        """Simulated seconds per wall-clock second."""
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.inf


def every_n_steps(rate_hz, timestep_s):
    """Physics steps between two samples of something running at ``rate_hz``."""
    return max(1, round(1.0 / (rate_hz * timestep_s)))


def _make_sensors(scenario, world):
    sensors = []
    for spec in scenario.sensors:
        mount = Mount(spec.link, tuple(spec.xyz), tuple(math.radians(a) for a in spec.rpy_deg))
        rng = np.random.default_rng([scenario.seed, spec.position])  # a disabled sensor before it changes nothing
        sensor = SENSORS.get(spec.type)(spec.name, spec.params, mount, world, rng)
        sensors.append((sensor, every_n_steps(spec.rate_hz, scenario.physics.timestep_s)))
    return sensors


def _make_controller(scenario, card):
    spec = scenario.controller
    return CONTROLLERS.get(spec.name)(spec.params, card, ControlContext.of(scenario))


def _metadata(scenario):
    return {
        "scenario_name": scenario.name,
        "scenario_file": scenario.source,
        "scenario_yaml": scenario.resolved_yaml,
        "seed": str(scenario.seed),
        "legbot_version": legbot.__version__,
        "git_commit": git_commit(),
        **{f"version_{name}": version for name, version in library_versions().items()},
    }


def _scene_obstacles(scenario, t=0.0):
    """The obstacles in place at time ``t`` (s), as /scene dicts."""
    return [{"type": o.type, "position": [o.position[0], o.position[1], o.center_z],
             "yaw": math.radians(o.yaw_deg), "size": list(o.size),
             "color": list(o.color)} for o in scenario.obstacles
            if o.appear_at_s is None or o.appear_at_s <= t]


class _SuddenObstacles:
    """Moves each sudden obstacle into place at its appear_at_s and re-records /scene then."""

    def __init__(self, scenario, world, recorder):
        self.scenario, self.world, self.recorder = scenario, world, recorder
        self.pending = sorted((o.appear_at_s, i) for i, o in enumerate(scenario.obstacles)
                              if o.appear_at_s is not None)

    def update(self, t):
        """Place every obstacle due by time ``t`` (s)."""
        due = [i for at, i in self.pending if at <= t]
        if not due:
            return
        self.pending = [(at, i) for at, i in self.pending if at > t]
        for i in due:
            position, orientation = obstacle_pose(self.scenario.obstacles[i])
            p.resetBasePositionAndOrientation(self.world.obstacle_ids[i], position, orientation,
                                              physicsClientId=self.world.client)
        self.recorder.scene(t, _scene_obstacles(self.scenario, t), self._goal())
        self.recorder.log(t, "info", f"sudden obstacle(s) {', '.join(map(str, due))} appeared")

    def _goal(self):
        return {"position": list(self.scenario.goal.position), "tolerance_m": self.scenario.goal.tolerance_m}


class _Actuators:
    """Applies joint position targets with the URDF's effort limits and the card's gains."""

    def __init__(self, world):
        self.world = world
        self.names = [n for n in world.joints if n not in world.card.wheel_joints]  # wheels: sim.wheels
        self.indices = [world.joints[n] for n in self.names]
        infos = [p.getJointInfo(world.robot_id, i, physicsClientId=world.client) for i in self.indices]
        self.forces = [info[10] for info in infos]
        self.targets = [p.getJointState(world.robot_id, i, physicsClientId=world.client)[0] for i in self.indices]
        self.position_gains = [world.card.position_gain] * len(self.indices)
        self.velocity_gains = [world.card.velocity_gain] * len(self.indices)

    def apply(self, joint_positions):
        """Set new targets for the named joints; the others keep their previous target."""
        for k, name in enumerate(self.names):
            if name in joint_positions:
                self.targets[k] = float(joint_positions[name])
        p.setJointMotorControlArray(self.world.robot_id, self.indices, p.POSITION_CONTROL,
                                    targetPositions=self.targets, forces=self.forces,
                                    positionGains=self.position_gains, velocityGains=self.velocity_gains,
                                    physicsClientId=self.world.client)


class _ContactTracker:
    """Robot-obstacle contact begin/end events, by robot link name and obstacle index."""

    def __init__(self, world):
        self.world = world
        self.link_names = {index: name for name, index in world.links.items()}
        self.obstacle_index = {body: i for i, body in enumerate(world.obstacle_ids)}
        self.touching = set()

    def events(self, t):
        """The contact events since the last call, as dicts for /contacts."""
        if not self.obstacle_index:  # no obstacles, no events: skip the contact query
            return []
        now = set()
        for point in self.world.robot_contacts():
            if point[2] in self.obstacle_index:
                now.add((self.link_names[point[3]], self.obstacle_index[point[2]]))
        events = [{"t": t, "event": "begin", "link": link, "obstacle": obstacle}
                  for link, obstacle in sorted(now - self.touching)]
        events += [{"t": t, "event": "end", "link": link, "obstacle": obstacle}
                   for link, obstacle in sorted(self.touching - now)]
        self.touching = now
        return events


def default_log_path(scenario, logs_dir="logs"):
    """logs/<scenario>-<seed>-<YYYYmmdd-HHMMSS>.mcap."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    return pathlib.Path(logs_dir) / f"{scenario.name}-{scenario.seed}-{stamp}.mcap"


def run_scenario(scenario, log_path=None, progress=None, extra_metadata=None, mirror=None):
    """Run ``scenario`` headless and record it; returns a RunResult.

    ``progress(t, duration_s, wall_s, position)`` is called about once per simulated second
    (``position``: the body's world position, m). Ctrl-C (or
    SIGTERM) ends the run with status ``interrupted`` and a complete log. ``extra_metadata``
    (str -> str) is added to the log's metadata (a sweep stores its overrides there).
    ``mirror`` gets every channel and message too (see Recorder; `legbot run --live`).
    """
    check_runnable(scenario)
    card = load_robot(scenario.robot.name)
    log_path = pathlib.Path(log_path) if log_path else default_log_path(scenario)
    log_path.parent.mkdir(parents=True, exist_ok=True)
    world = build_world(scenario, card)
    try:
        sensors = _make_sensors(scenario, world)
        controller = _make_controller(scenario, card)
        attachments = [(card.urdf_path.name, card.urdf_path.read_bytes(), "application/xml")]
        metadata = {**_metadata(scenario), **(extra_metadata or {})}
        recorder = Recorder(log_path, metadata, attachments, chunk_size=scenario.recording.chunk_size_bytes,
                            jpeg_quality=scenario.recording.jpeg_quality, mirror=mirror)
        started = time.perf_counter()
        with _StopRequests() as stop:  # held until the log is closed: a late second signal cannot cut it
            try:
                status, reason, t = _step_loop(scenario, world, sensors, controller, recorder, progress, started,
                                               stop)
            finally:
                recorder.close()
    finally:
        p.disconnect(world.client)
    return RunResult(log_path, status, reason, t, time.perf_counter() - started)


class _StopRequests:
    """SIGINT/SIGTERM set a flag that the loop checks once per step, so a signal never lands
    in the middle of writing a chunk; the previous handlers come back on exit."""

    def __init__(self):
        self.requested = False
        self._previous = {}

    def _request(self, signum, frame):
        self.requested = True

    def __enter__(self):
        if threading.current_thread() is not threading.main_thread():
            return self  # signal handlers can only be set from the main thread
        for signum in (signal.SIGINT, signal.SIGTERM):
            self._previous[signum] = signal.signal(signum, self._request)
        return self

    def __exit__(self, *exc):
        for signum, handler in self._previous.items():
            signal.signal(signum, handler)


def _step_loop(scenario, world, sensors, controller, recorder, progress, started, stop):
    dt = scenario.physics.timestep_s
    control_every = every_n_steps(scenario.controller.rate_hz, dt)
    pose_every = every_n_steps(scenario.recording.pose_rate_hz, dt)
    tf_every = every_n_steps(scenario.recording.transforms_rate_hz, dt)
    progress_every = every_n_steps(1.0, dt)
    n_steps = int(round(scenario.duration_s / dt))
    actuators = _Actuators(world)
    wheels = WheelDrive(world)
    contacts = _ContactTracker(world)
    stuck = ends.StuckDetector(scenario.termination.stuck_window_s, scenario.termination.stuck_min_progress_m)
    term = scenario.termination
    standing = world.card.standing_height_m
    timing = scenario.recording.timing
    latest = {}
    recorder.scene(0.0, _scene_obstacles(scenario), {"position": list(scenario.goal.position),
                                                     "tolerance_m": scenario.goal.tolerance_m})
    frames = RobotFrames(world, scenario.sensors)
    recorder.static_transforms(0.0, frames.static())
    recorder.robot_model(0.0, robot_model(world.card.urdf_path)[0])
    sudden = _SuddenObstacles(scenario, world, recorder)
    recorder.json(channels.RUN_STATUS.topic, 0.0, {"status": "running", "reason": ""})
    recorder.log(0.0, "info", f"run {scenario.name} seed {scenario.seed} started")
    status, reason, t = "timeout", f"time limit {scenario.duration_s:g} s reached", 0.0
    try:
        for step in range(n_steps + 1):
            t = step * dt
            world.step = step  # the contact points are shared within one step
            if stop.requested:
                status, reason = "interrupted", "interrupted by a signal (Ctrl-C or SIGTERM)"
                break
            if sudden.pending:
                sudden.update(t)
            for sensor, every in sensors:
                if step % every == 0:
                    reading = sensor.read(t)
                    latest[sensor.name] = reading
                    recorder.reading(reading)
            control = step % control_every == 0
            if control or step % pose_every == 0:  # the base pose only where it is used
                position, orientation, (roll, pitch, _) = base_state(world)
            if step % pose_every == 0:
                recorder.pose(t, tuple(position), tuple(orientation))
            if step % tf_every == 0:
                recorder.transforms(t, frames.moving(t))
            if control:
                if timing:  # wall time: only when asked, so default logs stay deterministic
                    began = time.perf_counter()
                    command = controller.step(t, latest)
                    recorder.json(channels.TIMING.topic, t, {"t": t, "step_s": time.perf_counter() - began})
                else:
                    command = controller.step(t, latest)
                actuators.apply(command.joint_positions)
                wheels.apply(command.wheel_velocities)
                recorder.json(channels.COMMANDS.topic, t, {"joints": command.joint_positions,
                                                          **({"wheels": command.wheel_velocities}
                                                             if command.wheel_velocities else {})})
                for decision in command.decisions:
                    recorder.json(channels.DECISIONS.topic, t, {"t": t, **decision})
                if command.state:
                    recorder.json(channels.STATE.topic, t, command.state)
                for derived in command.perception:
                    recorder.reading(derived)
                for estimate in command.estimates:
                    recorder.json(channels.ESTIMATES.topic, t, estimate)
                for event in contacts.events(t):
                    recorder.json(channels.CONTACTS.topic, t, event)
                ending = _ending(term, scenario.goal, command, position, roll, pitch, standing, stuck, t)
                if ending:
                    status, reason = ending
                    break
            if progress and step % progress_every == 0:
                progress(t, scenario.duration_s, time.perf_counter() - started, position)
            if step < n_steps:
                p.stepSimulation(physicsClientId=world.client)
    except Exception as exc:
        status, reason = "error", f"{exc.__class__.__name__}: {exc}"
        raise
    finally:
        world.step = None  # a fresh query: the loop may have stopped anywhere in a step
        position, orientation, (roll, pitch, yaw) = base_state(world)
        recorder.pose(t, tuple(position), tuple(orientation))
        recorder.log(t, "warning" if status in ("fall", "stuck", "interrupted") else "info",
                     f"run ended: {status} ({reason})")
        recorder.json(channels.RUN_STATUS.topic, t, {"status": status, "reason": reason, "t": t,
                                               "final_position": list(position), "final_yaw": yaw})
    return status, reason, t


def _ending(term, goal, command, position, roll, pitch, standing, stuck, t):
    """(status, reason) when the run should end at this control step, else None."""
    if term.fall:
        why = ends.fell(term, roll, pitch, position[2], standing)
        if why:
            return "fall", why
    inside = ends.inside_goal(goal, position[0], position[1])
    if command.finished:
        if inside and term.goal_reached:
            return "goal", "stopped inside the goal tolerance"
        return "finished", "the controller completed its plan" + ("" if inside else " outside the goal tolerance")
    if term.stuck:
        why = stuck.update(t, position[0], position[1])
        if why:
            return "stuck", why
    return None
