"""`analyze(log_path) -> Analysis`: a run's metrics from its MCAP log alone.

Where each input comes from: the trajectory from /robot/pose; the start (position and heading)
from its first message; goal, goal tolerance and obstacles from /scene, i.e. the geometry the
simulator built, in SI units; the final status from /run/status; contact events from
/contacts (and collisions from them, legbot.analysis.collisions); decisions from
/controller/decisions; the trunk velocity against distance from the trajectory; scenario name and seed from the "legbot"
metadata record.
"""

import dataclasses
import json
import math

import numpy as np

from legbot.analysis import metrics
from legbot.analysis.collisions import count_collisions
from legbot.analysis.velocity_profile import velocity_profile
from legbot.errors import UserError
from legbot.recording import channels
from legbot.recording.reader import open_log


@dataclasses.dataclass(frozen=True)
class Trajectory:
    """Body poses over time: ``t`` (N,) s, ``xy`` (N, 2) m in world, ``yaw`` and ``tilt`` (N,)
    rad (yaw counter-clockwise about z; tilt = angle of the body z axis from world z)."""

    t: np.ndarray
    xy: np.ndarray
    yaw: np.ndarray
    tilt: np.ndarray


@dataclasses.dataclass(frozen=True)
class Analysis:
    """The metrics of one run; ``to_json`` gives the --json object.

    ``start``: {x_m, y_m, yaw_deg} of the first pose. ``goal``: {x_m, y_m, tolerance_m} or
    None. ``obstacles``: dicts {type, position [x, y, z] m, yaw rad, size [sx, sy, sz] m}.
    ``final_error``: metrics.GoalError (Fig. 15 signs) or None without a goal. ``falls``:
    tilt episodes past 60 deg, at least one when the run ended with status "fall".
    ``overrides``: the swept --set values of a `legbot sweep` run (empty otherwise).
    """

    log: str
    scenario: str
    seed: int | None
    status: str
    reason: str
    complete: bool
    duration_s: float
    path_length_m: float
    mean_speed_mps: float | None
    final_error: metrics.GoalError | None
    relative_error: float | None
    falls: int
    contact_events: int
    n_decisions: int
    start: dict
    goal: dict | None
    obstacles: list
    trajectory: Trajectory
    warnings: list
    overrides: dict = dataclasses.field(default_factory=dict)
    collisions: dict | None = None
    velocity_profile: dict | None = None

    def to_json(self):
        """A JSON-ready dict with the keys of `legbot analyze --json`."""
        error = None
        if self.final_error is not None:
            error = {**dataclasses.asdict(self.final_error), "quadrant": self.final_error.quadrant}
        return {
            "log": self.log,
            "scenario": self.scenario,
            "seed": self.seed,
            "status": self.status,
            "reason": self.reason,
            "complete": self.complete,
            "duration_s": self.duration_s,
            "path_length_m": self.path_length_m,
            "mean_speed_mps": self.mean_speed_mps,
            "final_error": error,
            "relative_error": self.relative_error,
            "falls": self.falls,
            "contact_events": self.contact_events,
            "n_decisions": self.n_decisions,
            "start": self.start,
            "goal": self.goal,
            "warnings": self.warnings,
            "overrides": self.overrides,
            "collisions": self.collisions,
            "velocity_profile": self.velocity_profile,
        }


def _obstacles_and_goal(scene):
    """Obstacle dicts and the goal dict from a decoded foxglove.SceneUpdate."""
    obstacles, goal = [], None
    for entity in scene.entities:
        if entity.id == "goal":
            disc = entity.cylinders[0]
            goal = {"x_m": disc.pose.position.x, "y_m": disc.pose.position.y,
                    "tolerance_m": disc.size.x / 2.0}
            continue
        for kind, primitives in (("box", entity.cubes), ("ellipsoid", entity.spheres),
                                 ("cylinder", entity.cylinders)):
            for primitive in primitives:
                p, q, s = primitive.pose.position, primitive.pose.orientation, primitive.size
                yaw = float(metrics.yaw_from_quaternions([[q.x, q.y, q.z, q.w]])[0])
                obstacles.append({"type": kind, "position": [p.x, p.y, p.z], "yaw": yaw,
                                  "size": [s.x, s.y, s.z]})
    return obstacles, goal


def _seed(text):
    try:
        return int(text)
    except (TypeError, ValueError):
        return None


def analyze(log_path):
    """Analyse the run recorded at ``log_path``; UserError if it has no /robot/pose."""
    log = open_log(log_path)
    times, positions, quaternions = [], [], []
    obstacles, goal, final = [], None, None
    contact_events = n_decisions = 0
    topics = (channels.POSE.topic, channels.SCENE.topic, channels.RUN_STATUS.topic,
              channels.CONTACTS.topic, channels.DECISIONS.topic)
    for topic, t, payload in log.messages(topics):
        if topic == channels.POSE.topic:
            p, q = payload.pose.position, payload.pose.orientation
            times.append(t)
            positions.append((p.x, p.y))
            quaternions.append((q.x, q.y, q.z, q.w))
        elif topic == channels.SCENE.topic:
            obstacles, goal = _obstacles_and_goal(payload)
        elif topic == channels.RUN_STATUS.topic:
            final = payload
        elif topic == channels.CONTACTS.topic:
            contact_events += payload.get("event") == "begin"
        else:
            n_decisions += 1
    if not times:
        raise UserError(f"{log_path}: the log has no {channels.POSE.topic} messages; "
                        f"nothing to analyse")
    trajectory = Trajectory(t=np.array(times), xy=np.array(positions),
                            yaw=metrics.yaw_from_quaternions(quaternions),
                            tilt=metrics.tilt_from_quaternions(quaternions))
    if final is None or final.get("status") == "running":
        status, reason = "incomplete", "the log has no final run status"
    else:
        status, reason = final["status"], final.get("reason", "")
    duration = float(trajectory.t[-1] - trajectory.t[0])
    length = metrics.path_length(trajectory.xy)
    start_xy, start_yaw = trajectory.xy[0], float(trajectory.yaw[0])
    error = relative = None
    if goal is not None:
        goal_xy = (goal["x_m"], goal["y_m"])
        error = metrics.goal_error(trajectory.xy[-1], float(trajectory.yaw[-1]), goal_xy, start_yaw)
        relative = metrics.relative_error(error.distance_m, start_xy, goal_xy)
    falls = metrics.count_falls(trajectory.tilt)
    if status == "fall":
        falls = max(falls, 1)
    info = log.metadata.get(channels.METADATA_NAME, {})
    return Analysis(
        log=str(log_path), scenario=info.get("scenario_name", "unknown"),
        seed=_seed(info.get("seed")), status=status, reason=reason, complete=log.complete,
        duration_s=duration, path_length_m=length,
        mean_speed_mps=metrics.mean_speed(length, duration), final_error=error,
        relative_error=relative, falls=falls, contact_events=int(contact_events),
        n_decisions=n_decisions,
        start={"x_m": float(start_xy[0]), "y_m": float(start_xy[1]),
               "yaw_deg": math.degrees(start_yaw)},
        goal=goal, obstacles=obstacles, trajectory=trajectory, warnings=list(log.warnings),
        overrides=json.loads(info.get("sweep_overrides", "{}")),
        collisions=count_collisions(log_path, obstacles),
        velocity_profile=velocity_profile(trajectory.t, trajectory.xy, start_yaw))


def _number(value, fmt, unit=""):
    return "n/a" if value is None else f"{value:{fmt}}{unit}"


def format_table(analysis):
    """A human-readable report of an Analysis, one metric per line."""
    a = analysis
    rows = [
        ("log", a.log),
        ("scenario", f"{a.scenario} (seed {a.seed})"),
        ("status", f"{a.status}: {a.reason}" if a.reason else a.status),
        ("complete", "yes" if a.complete else "no (log truncated)"),
        ("duration", f"{a.duration_s:.2f} s"),
        ("path length", f"{a.path_length_m:.3f} m"),
        ("mean speed", _number(a.mean_speed_mps, ".3f", " m/s")),
    ]
    if a.final_error is None:
        rows.append(("final error", "n/a (no goal in the log)"))
    else:
        e = a.final_error
        rows.append(("final error", f"dx {e.dx_m:+.3f} m, dy {e.dy_m:+.3f} m, "
                                    f"dyaw {e.dyaw_deg:+.1f} deg, |e| {e.distance_m:.3f} m "
                                    f"(quadrant {e.quadrant})"))
    rows += [
        ("relative error", _number(None if a.relative_error is None else 100 * a.relative_error,
                                   ".1f", " %")),
        ("falls", str(a.falls)),
        ("contact events", str(a.contact_events)),
        ("decisions", str(a.n_decisions)),
    ]
    width = max(len(name) for name, _ in rows)
    return "\n".join(f"{name:<{width}}  {value}" for name, value in rows)
