"""Per-run training sequences for the longitudinal-error predictor (pure numpy, no PyTorch).

Frames and symbols (all lengths in m, times in s):

* S: the start position, the first /robot/pose (world xy); h: its yaw (rad).
* Start-heading frame: origin S, x along (cos h, sin h), y to its left (-sin h, cos h), as in
  the goal-frame metrics of Fig. 15 (legbot.analysis.metrics).
* G: the goal position from /scene; D = |G - S|; u = (G - S) / D, the planned direction.
* tau: time since the first pose.
* Planned path: the straight line S -> G walked at the nominal speed v with the controller's
  start ramp (the stroke grows linearly from 0 over ramp_s = ramp_cycles * period_s):
  planned progress p(tau) = min(v tau^2 / (2 ramp_s), D) for tau < ramp_s, else
  min(v (tau - ramp_s / 2), D); planned position P(tau) = S + p(tau) u.
* v, ramp_s: from the controller params in the log's ``scenario_yaml`` metadata ("controller"
  source): for ``tactile``, v = its speed_mps or the paper's speed of the gait
  (legbot.methods.tactile.paper_gait) and ramp_s = 0 (it starts at the full stroke); for
  ``walk``, v = legbot.locomotion.walker.mean_speed(gait, period_s, step_length_m) and
  ramp_s = ramp_cycles x period_s. For any other controller v = D / T with T the run's
  duration and ramp_s = 0 ("run" source): that uses the run's own outcome, so prefer logs
  whose controller gives the speed.
* Longitudinal progress s(tau) = (X(tau) - S) . u, with X the robot's xy position;
  longitudinal error e(tau) = s(tau) - p(tau): positive = ahead of the plan. Once p = D it
  equals the Fig. 15 dx of a goal straight ahead of the start.

Samples: tau_k = k / rate_hz for k = 0, 1, ... while tau_k + horizon_s <= T (positions linearly
interpolated from /robot/pose). Features at tau_k (FEATURES, start-heading frame):
robot x, y at tau_k; planned x, y at tau_k; planned x, y at tau_k + horizon_s (the known
future path P of section 2.6). Target: e(tau_k + horizon_s), the longitudinal error horizon_s
ahead. ``current_error`` e(tau_k) is kept for the hold-last-error baseline.
"""

import dataclasses
import math
import pathlib

import numpy as np
import yaml

from legbot.errors import UserError
from legbot.reports.inputs import read_json

FEATURES = ("robot_x_m", "robot_y_m", "planned_x_m", "planned_y_m",
            "planned_future_x_m", "planned_future_y_m")


@dataclasses.dataclass(frozen=True)
class NominalSpeed:
    """The planned walking speed ``v_mps`` (m/s), start ramp ``ramp_s`` (s) and where they
    came from: "controller" (scenario params) or "run" (start-goal distance / run duration)."""

    v_mps: float
    ramp_s: float
    source: str


@dataclasses.dataclass(frozen=True)
class RunSequence:
    """One run's samples; K samples at ``rate_hz``.

    ``tau`` (K,) s since the first pose; ``features`` (K, len(FEATURES)) m in the start-heading
    frame; ``target`` (K,) m, e(tau + horizon_s); ``current_error`` (K,) m, e(tau).
    """

    log: str
    seed: int | None
    tau: np.ndarray
    features: np.ndarray
    target: np.ndarray
    current_error: np.ndarray
    rate_hz: float
    horizon_s: float
    distance_m: float
    speed: NominalSpeed


def planned_progress(tau, v_mps, distance_m, ramp_s=0.0):
    """Planned progress p (m) along S -> G at times ``tau`` (s since start); see the module
    docstring. Before tau = 0 the plan is at the start."""
    tau = np.maximum(np.asarray(tau, dtype=float), 0.0)
    if ramp_s > 0:
        walked = np.where(tau < ramp_s, v_mps * tau ** 2 / (2.0 * ramp_s), v_mps * (tau - ramp_s / 2.0))
    else:
        walked = v_mps * tau
    return np.minimum(walked, distance_m)


def _walk_speed(params):
    from legbot.locomotion.gaits import GAITS
    from legbot.locomotion.walker import mean_speed

    v = mean_speed(GAITS.get(params.gait), params.period_s, params.step_length_m)
    return NominalSpeed(float(v), float(params.ramp_cycles * params.period_s), "controller")


def _tactile_speed(params):
    from legbot.methods.tactile import paper_gait

    return NominalSpeed(float(paper_gait(params)[0]), 0.0, "controller")


# controller name -> NominalSpeed of its validated params
_NOMINAL_SPEED = {"walk": _walk_speed, "tactile": _tactile_speed}


def nominal_speed_from_scenario(scenario_yaml):
    """NominalSpeed from the controller params of a resolved scenario YAML text (see the
    module docstring), or None for another controller or params that do not validate."""
    from legbot import config
    from legbot.methods.base import CONTROLLERS
    import legbot.methods  # noqa: F401  (registers the controllers)

    try:
        data = yaml.safe_load(scenario_yaml or "")
    except yaml.YAMLError:
        return None
    controller = data.get("controller") if isinstance(data, dict) else None
    if not isinstance(controller, dict):
        return None
    name = controller.get("name")
    if name not in _NOMINAL_SPEED or name not in CONTROLLERS:
        return None
    try:
        params = config.build(CONTROLLERS.get(name).Params, controller.get("params"))
    except ValueError:
        return None
    return _NOMINAL_SPEED[name](params)


def _interp_xy(tau_query, tau, xy):
    return np.stack([np.interp(tau_query, tau, xy[:, 0]), np.interp(tau_query, tau, xy[:, 1])], axis=1)


def build_sequence(t, xy, start_yaw, goal_xy, speed, rate_hz=2.0, horizon_s=5.0, log="", seed=None):
    """The RunSequence of a trajectory: ``t`` (N,) s, ``xy`` (N, 2) m in world, the start yaw
    (rad) of the first pose, the goal ``goal_xy`` (m, world) and a NominalSpeed.

    Returns a sequence with K = 0 samples when the run is shorter than ``horizon_s``.
    """
    if rate_hz <= 0 or horizon_s < 0:
        raise ValueError(f"need rate_hz > 0 and horizon_s >= 0, got {rate_hz} and {horizon_s}")
    t = np.asarray(t, dtype=float)
    xy = np.asarray(xy, dtype=float)
    # keep the last pose of equal time stamps (the final pose repeats the last step's time)
    keep = np.append(np.diff(t) > 0, True)
    t, xy = t[keep], xy[keep]
    tau = t - t[0]
    start = xy[0]
    goal = np.asarray(goal_xy, dtype=float)
    distance = float(np.linalg.norm(goal - start))
    if distance == 0:
        raise ValueError("the goal is at the start; no planned path")
    u = (goal - start) / distance
    c, s = math.cos(start_yaw), math.sin(start_yaw)
    to_heading = np.array([[c, s], [-s, c]])  # world offset -> start-heading frame

    def error(times):
        progress = (_interp_xy(times, tau, xy) - start) @ u
        return progress - planned_progress(times, speed.v_mps, distance, speed.ramp_s)

    def planned(times):
        return (planned_progress(times, speed.v_mps, distance, speed.ramp_s)[:, None] * u) @ to_heading.T

    duration = float(tau[-1])
    count = int(math.floor((duration - horizon_s) * rate_hz + 1e-9)) + 1 if duration >= horizon_s else 0
    samples = np.arange(count) / rate_hz
    robot = (_interp_xy(samples, tau, xy) - start) @ to_heading.T
    features = np.concatenate([robot, planned(samples), planned(samples + horizon_s)], axis=1)
    return RunSequence(log=str(log), seed=seed, tau=samples, features=features.reshape(count, len(FEATURES)),
                       target=error(samples + horizon_s), current_error=error(samples), rate_hz=rate_hz,
                       horizon_s=horizon_s, distance_m=distance, speed=speed)


def sequence_from_log(log_path, rate_hz=2.0, horizon_s=5.0):
    """The RunSequence of one log (see the module docstring); UserError without a goal."""
    from legbot.analysis.analyze import analyze
    from legbot.recording import channels
    from legbot.recording.reader import open_log

    analysis = analyze(log_path)
    if analysis.goal is None:
        raise UserError(f"{log_path}: the log has no goal on /scene; no planned path to compare with")
    traj = analysis.trajectory
    goal = (analysis.goal["x_m"], analysis.goal["y_m"])
    info = open_log(log_path).metadata.get(channels.METADATA_NAME, {})
    speed = nominal_speed_from_scenario(info.get("scenario_yaml"))
    if speed is None:
        distance = math.dist(traj.xy[0], goal)
        if analysis.duration_s <= 0:
            raise UserError(f"{log_path}: the run has zero duration; no nominal speed")
        speed = NominalSpeed(distance / analysis.duration_s, 0.0, "run")
    try:
        return build_sequence(traj.t, traj.xy, float(traj.yaw[0]), goal, speed, rate_hz, horizon_s,
                              log=str(log_path), seed=analysis.seed)
    except ValueError as exc:
        raise UserError(f"{log_path}: {exc}") from None


def sweep_logs(sweep_dir):
    """The logs of a sweep directory: those listed in summary.json (a listed path that does not
    exist is looked up by file name inside ``sweep_dir``), else every *.mcap in it, sorted."""
    sweep_dir = pathlib.Path(sweep_dir)
    if not sweep_dir.is_dir():
        raise UserError(f"{sweep_dir}: not a directory")
    summary = sweep_dir / "summary.json"
    if summary.exists():
        rows = read_json(summary)
        if not isinstance(rows, list) or not all(isinstance(r, dict) and "log" in r for r in rows):
            raise UserError(f"{summary}: expected a list of rows with a 'log' key (legbot sweep's summary)")
        logs = []
        for row in rows:
            path = pathlib.Path(row["log"])
            logs.append(path if path.exists() else sweep_dir / path.name)
        return logs
    logs = sorted(sweep_dir.glob("*.mcap"))
    if not logs:
        raise UserError(f"{sweep_dir}: no summary.json and no .mcap logs")
    return logs


def load_sequences(source, rate_hz=2.0, horizon_s=5.0):
    """(sequences, skipped) from a sweep directory or a list of log paths.

    ``skipped``: (log, one-line reason) for logs that cannot be read, lack a goal or a seed, or
    are shorter than ``horizon_s``; each sequence has at least one sample and a seed.
    """
    logs = sweep_logs(source) if isinstance(source, (str, pathlib.Path)) else [pathlib.Path(p) for p in source]
    sequences, skipped = [], []
    for log in logs:
        if not log.exists():
            skipped.append((str(log), "log file not found"))
            continue
        try:
            sequence = sequence_from_log(log, rate_hz, horizon_s)
        except UserError as exc:
            skipped.append((str(log), "; ".join(exc.problems)))
            continue
        if sequence.seed is None:
            skipped.append((str(log), "no integer seed in the log metadata"))
        elif len(sequence.target) == 0:
            skipped.append((str(log), f"run shorter than the {horizon_s:g} s horizon"))
        else:
            sequences.append(sequence)
    return sequences, skipped


def split_by_seed(seeds, holdout_fraction=0.25):
    """(train_seeds, heldout_seeds), sorted tuples: the highest ceil(fraction x n) distinct
    seeds are held out, at least one, and at least one stays for training. Every run whose
    seed is held out is evaluated only; it never trains. UserError with fewer than two seeds."""
    distinct = sorted(set(int(s) for s in seeds))
    if not 0 < holdout_fraction < 1:
        raise UserError(f"holdout fraction must be in (0, 1), got {holdout_fraction}")
    if len(distinct) < 2:
        raise UserError(f"a seed split needs runs of at least two seeds, found {distinct}")
    n_out = min(max(1, math.ceil(holdout_fraction * len(distinct))), len(distinct) - 1)
    return tuple(distinct[:-n_out]), tuple(distinct[-n_out:])
