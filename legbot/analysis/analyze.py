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

from legbot.analysis import decisions as timeline
from legbot.analysis import metrics
from legbot.analysis.plans import plans as plan_decisions
from legbot.analysis.estimation import summarise as summarise_estimates
from legbot.analysis.legged import legged_metrics
from legbot.analysis.collisions import count_collisions
from legbot.analysis.velocity_profile import velocity_profile
from legbot.errors import UserError, one_line
from legbot.recording import channels
from legbot.recording.reader import open_log, shared_readers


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
    ``legged``: {"gaits": footfall gait segments and cycles (legbot.analysis.gaits),
    "swing_redirects": sudden-obstacle redirects and latencies (legbot.analysis.redirects)}.
    """

    log: str
    scenario: str
    seed: int | None
    status: str
    reason: str
    complete: bool
    duration_s: float
    path_length_m: float
    path_length_raw_m: float
    path_length_basis: str
    mean_speed_mps: float | None
    final_error: metrics.GoalError | None
    relative_error: float | None
    falls: int
    contact_events: int
    n_decisions: int
    decisions: list
    estimation: dict | None
    start: dict
    goal: dict | None
    obstacles: list
    trajectory: Trajectory
    warnings: list
    overrides: dict = dataclasses.field(default_factory=dict)
    legged: dict = dataclasses.field(default_factory=dict)
    plans: list | None = None  # a primitive planner's plan decisions (legbot.analysis.plans)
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
            "path_length_raw_m": self.path_length_raw_m,
            "path_length_basis": self.path_length_basis,
            "mean_speed_mps": self.mean_speed_mps,
            "final_error": error,
            "relative_error": self.relative_error,
            "falls": self.falls,
            "contact_events": self.contact_events,
            "n_decisions": self.n_decisions,
            "decisions": timeline.timeline_json(self.decisions),
            "estimation": self.estimation,
            "start": self.start,
            "goal": self.goal,
            "warnings": self.warnings,
            "overrides": self.overrides,
            "collisions": self.collisions,
            "velocity_profile": self.velocity_profile,
            **self.legged,
            **({"plans": self.plans} if self.plans else {}),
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
                c = primitive.color
                obstacles.append({"type": kind, "position": [p.x, p.y, p.z], "yaw": yaw,
                                  "size": [s.x, s.y, s.z], "color": [c.r, c.g, c.b, c.a]})
    return obstacles, goal


def _seed(text):
    try:
        return int(text)
    except (TypeError, ValueError):
        return None


def _decision_time(decision, t, log_path):
    """The time (s) of a /controller/decisions message: its own "t", else the log time ``t``;
    UserError naming the log when its "t" is not a finite number."""
    value = decision.get("t", t)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise UserError(f"{log_path}: {channels.DECISIONS.topic}: t: expected a finite number of seconds, "
                        f"found {str(value)[:40]!r}")
    return value


def _overrides(info, log_path):
    """The swept --set values of the log's "legbot" metadata ``info`` ({} when it has none);
    UserError naming the log when they are not the JSON mapping a sweep writes."""
    try:
        overrides = json.loads(info.get("sweep_overrides", "{}"))
    except (ValueError, RecursionError):  # JSONDecodeError is a ValueError; so is an integer of 5000 digits
        overrides = None
    if not isinstance(overrides, dict):
        raise UserError(f"{log_path}: metadata sweep_overrides: expected a JSON mapping of --set values as "
                        f"legbot sweep writes it")
    return overrides


def _why_no_poses(log_path, log):
    """The one-line reason a log without /robot/pose messages cannot be analysed."""
    if not log.complete:
        return (f"{log_path}: the log breaks off before its first complete {channels.POSE.topic} chunk "
                f"(was the run killed at the start?); nothing to analyse")
    if channels.METADATA_NAME not in log.metadata:
        return (f"{log_path}: not a legbot log (no {channels.METADATA_NAME!r} metadata record and no "
                f"{channels.POSE.topic} messages); expected a log written by `legbot run`")
    return f"{log_path}: the log has no {channels.POSE.topic} messages; nothing to analyse"


def analyze(log_path):
    """Analyse the run recorded at ``log_path``; UserError if it has no /robot/pose or its
    messages are not what legbot writes (a log of another tool that uses the same topics)."""
    try:
        with shared_readers():  # one pass over the file for all the analyses below
            return _analyze(log_path)
    except (AttributeError, TypeError, KeyError, IndexError) as exc:
        raise UserError(f"{log_path}: a message does not have the content legbot writes "
                        f"({type(exc).__name__}: {exc}); expected a log written by `legbot run`") from None


def _analyze(log_path):
    log = open_log(log_path)
    times, positions, quaternions = [], [], []
    obstacles, goal, final = [], None, None
    contact_events = 0
    decisions, estimates, cycle_t, cycles = [], [], [], []
    topics = (channels.POSE.topic, channels.SCENE.topic, channels.RUN_STATUS.topic,
              channels.CONTACTS.topic, channels.DECISIONS.topic, channels.STATE.topic,
              channels.ESTIMATES.topic)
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
        elif topic == channels.STATE.topic:
            if isinstance(payload, dict) and isinstance(payload.get("cycle"), (int, float)):
                cycle_t.append(t)
                cycles.append(payload["cycle"])
        elif topic == channels.ESTIMATES.topic:
            estimates.append((t, payload.get("source", ""), payload))
        else:
            decisions.append((_decision_time(payload, t, log_path), payload))
    if not times:
        raise UserError(_why_no_poses(log_path, log))
    trajectory = Trajectory(t=np.array(times), xy=np.array(positions),
                            yaw=metrics.yaw_from_quaternions(quaternions),
                            tilt=metrics.tilt_from_quaternions(quaternions))
    if final is None or final.get("status") == "running":
        status, reason = "incomplete", "the log has no final run status"
    elif final.get("status") not in channels.RUN_STATUSES:
        raise UserError(f"{log_path}: /run/status: status: expected one of {', '.join(channels.RUN_STATUSES)}, "
                        f"found {final.get('status')!r}")
    else:
        status, reason = final["status"], final.get("reason", "")
    duration = float(trajectory.t[-1] - trajectory.t[0])
    raw_length = metrics.path_length(trajectory.xy)
    averaged = metrics.cycle_mean_path(trajectory.t, trajectory.xy, cycle_t, cycles)
    length = metrics.path_length(averaged) if cycles else raw_length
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
        duration_s=duration, path_length_m=length, path_length_raw_m=raw_length,
        path_length_basis="gait_cycle_mean" if cycles else "raw",
        mean_speed_mps=metrics.mean_speed(length, duration), final_error=error,
        relative_error=relative, falls=falls, contact_events=int(contact_events),
        n_decisions=len(decisions), decisions=decisions,
        estimation=summarise_estimates(estimates, obstacles),
        start={"x_m": float(start_xy[0]), "y_m": float(start_xy[1]),
               "yaw_deg": math.degrees(start_yaw)},
        goal=goal, obstacles=obstacles, trajectory=trajectory, warnings=list(log.warnings),
        overrides=_overrides(info, log_path), legged=legged_metrics(log),
        plans=plan_decisions(log),
        collisions=count_collisions(log_path, obstacles),
        velocity_profile=velocity_profile(trajectory.t, trajectory.xy, start_yaw))


def _number(value, fmt, unit=""):
    return "n/a" if value is None else f"{value:{fmt}}{unit}"


def format_table(analysis):
    """A human-readable report of an Analysis, one metric per line."""
    a = analysis
    sequence = timeline.sequence(timeline.collapse(a.decisions))
    rows = [
        ("log", a.log),
        ("scenario", f"{a.scenario} (seed {a.seed})"),
        ("status", f"{a.status}: {a.reason}" if a.reason else a.status),
        ("complete", "yes" if a.complete else "no (log truncated)"),
        ("duration", f"{a.duration_s:.2f} s"),
        ("path length", f"{a.path_length_m:.3f} m" + (
            f" (gait-cycle means; raw {a.path_length_raw_m:.3f} m)" if a.path_length_basis != "raw" else "")),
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
        ("decisions", f"{a.n_decisions}: {sequence}" if sequence else str(a.n_decisions)),
    ]
    for key, q in ((a.estimation or {}).get("quantities") or {}).items():
        at = "" if q["worst_at_distance_m"] is None else f" at {q['worst_at_distance_m']:.2f} m"
        rows.append((f"estimation {key}", f"mean error {q['mean_error_m']:+.3f} m, mean |error| "
                                          f"{q['mean_abs_error_m']:.3f} m, worst {q['worst_error_m']:+.3f} m{at} "
                                          f"(t {q['worst_t_s']:.1f} s; {q['n']} estimates)"))
    width = max(len(name) for name, _ in rows)
    lines = [f"{name:<{width}}  {one_line(value)}" for name, value in rows]  # a log path with a newline, say
    if a.decisions:
        lines += ["", "decision timeline (t, kind, action/primitive, reason):",
                  *timeline.format_timeline(timeline.collapse(a.decisions))]
    return "\n".join(lines)
