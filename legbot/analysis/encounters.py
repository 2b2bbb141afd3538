"""Where a hexapod run loses distance: a per-obstacle-encounter breakdown, from the log alone.

The tactile hexapod paper (sec. 2.5, 4) says the distance is lost where "the robot's legs get
stuck behind the obstacles and the robot pushes itself backward"; its final sensor could also get
stuck "on top of the obstacle" (Fig. 4). This module splits a run's shortfall into those causes.

The open-loop plan advances the body by ``advance_per_step_m`` per gait cycle from the
tactile controller's gait_start for ``n_steps`` cycles: a nominal progress rate along the start
heading. Over each /robot/pose interval the deficit is nominal minus actual progress along the
start heading. It is split in two:

* ``heading``: nominal x (1 - cos(yaw - start yaw)), the part lost by walking at a turned
  heading (the body yaw an encounter left behind);
* the rest, charged to the contact going on in that interval, by priority:
  ``body`` (the base touches an obstacle) > ``foot_on_top`` (a foot touching an obstacle with its
  centre above ON_TOP_FRACTION of the obstacle's height: landed on it, slides off) >
  ``leg_blocked`` (plate, tibia, femur, coxa, or a foot low on the face: the leg is held
  against the obstacle's face) > ``free`` (no contact: flat-ground slip, the stop).

An encounter is every contact of the robot with one obstacle; its lost distance is the deficit
of the intervals in which it is in contact (shared equally when several obstacles are), and its
yaw change likewise. Deficits are in m (positive = behind the plan), yaws in deg (CCW +).
"""

import dataclasses
import math

import numpy as np

from legbot.analysis import metrics
from legbot.analysis.analyze import _obstacles_and_goal
from legbot.analysis.frames import frame_positions
from legbot.errors import UserError
from legbot.recording import channels
from legbot.recording.reader import open_log

ON_TOP_FRACTION = 0.5  # a foot centre above half the obstacle height is on it, not against its face
CATEGORIES = ("body", "foot_on_top", "leg_blocked", "free", "heading")


@dataclasses.dataclass(frozen=True)
class Contact:
    """One contact interval of robot ``link`` with ``obstacle`` (index), [t0, t1] s, classified."""

    link: str
    obstacle: int
    t0: float
    t1: float
    category: str


def contact_intervals(events, t_end):
    """(link, obstacle, t0, t1) of begin/end events (time-ordered); an open contact ends at t_end."""
    open_at, intervals = {}, []
    for event in events:
        key = (event["link"], int(event["obstacle"]))
        if event["event"] == "begin":
            open_at.setdefault(key, event["t"])
        elif key in open_at:
            intervals.append((*key, open_at.pop(key), event["t"]))
    intervals += [(*key, t0, t_end) for key, t0 in open_at.items()]
    return sorted(intervals, key=lambda i: (i[2], i[0], i[1]))


def classify(link, foot_top_z, obstacle_height):
    """Category of a contact of ``link``; ``foot_top_z`` the foot centre's highest z (m) during it."""
    if link == "base":
        return "body"
    if link.endswith("_foot") and foot_top_z is not None and foot_top_z > ON_TOP_FRACTION * obstacle_height:
        return "foot_on_top"
    return "leg_blocked"


def interval_deficits(t, progress, yaw_rel, rate, walk_window):
    """(heading part, rest) of the deficit (m) of each interval [t_k, t_k+1) of the pose samples.

    ``progress``: position along the start heading (m); ``yaw_rel``: yaw minus start yaw (rad);
    ``rate``: nominal progress rate (m/s) inside ``walk_window`` = (t_start, t_stop) s, 0 outside.
    """
    t = np.asarray(t, dtype=float)
    lo, hi = walk_window
    walked = np.clip(t[1:], lo, hi) - np.clip(t[:-1], lo, hi)
    nominal = rate * walked
    actual = np.diff(np.asarray(progress, dtype=float))
    heading = nominal * (1.0 - np.cos(np.asarray(yaw_rel, dtype=float)[:-1]))
    return heading, nominal - actual - heading


def breakdown(t, progress, yaw_rel, rate, walk_window, contacts):
    """The breakdown dict of a run from pose samples and classified Contact's (see the module doc)."""
    t = np.asarray(t, dtype=float)
    heading, rest = interval_deficits(t, progress, yaw_rel, rate, walk_window)
    dyaw = np.degrees(np.diff(np.unwrap(np.asarray(yaw_rel, dtype=float))))
    starts, ends = t[:-1], t[1:]
    rank = {c: n for n, c in enumerate(CATEGORIES)}
    category = np.full(len(rest), "free", dtype=object)
    obstacles_on = [set() for _ in rest]
    for contact in contacts:
        on = (starts <= contact.t1) & (ends >= contact.t0)
        for k in np.flatnonzero(on):
            obstacles_on[k].add(contact.obstacle)
            if rank[contact.category] < rank[category[k]]:
                category[k] = contact.category
    totals = {c: 0.0 for c in CATEGORIES}
    totals["heading"] = float(heading.sum())
    for c in CATEGORIES[:-1]:
        totals[c] = float(rest[category == c].sum())
    encounters = {}
    for k, present in enumerate(obstacles_on):
        for obstacle in present:
            share = 1.0 / len(present)
            entry = encounters.setdefault(obstacle, {"obstacle": obstacle, "lost_m": 0.0, "dyaw_deg": 0.0,
                                                     "by_category_m": {}})
            entry["lost_m"] += share * float(rest[k] + heading[k])
            entry["dyaw_deg"] += share * float(dyaw[k])
            by = entry["by_category_m"]
            by[category[k]] = by.get(category[k], 0.0) + share * float(rest[k])
    for contact in contacts:
        entry = encounters[contact.obstacle]
        entry.setdefault("links", set()).add(contact.link)
        entry["t0"] = min(entry.get("t0", contact.t0), contact.t0)
        entry["t1"] = max(entry.get("t1", contact.t1), contact.t1)
    listed = []
    for entry in sorted(encounters.values(), key=lambda e: e["t0"]):
        entry["links"] = sorted(entry["links"])
        entry["main"] = max(entry["by_category_m"], key=entry["by_category_m"].get)
        listed.append(entry)
    return {"deficit_m": float(heading.sum() + rest.sum()), "by_category_m": totals, "encounters": listed}


def _foot_heights(reader):
    """{foot link: (times s, world z m)} through the /tf_static + /tf frame tree."""
    messages = list(reader.messages([channels.TF_STATIC.topic, channels.TF.topic]))
    feet = sorted({tf.child_frame_id for _, _, message in messages for tf in message.transforms
                   if tf.child_frame_id.endswith("_foot")})
    return {link: (times, xyz[:, 2]) for link, (times, xyz) in frame_positions(messages, feet).items()}


def _top_z(heights, link, t0, t1):
    """Highest z (m) of ``link`` in [t0, t1], the nearest sample when none falls inside; None if no data."""
    if link not in heights:
        return None
    times, zs = heights[link]
    inside = (times >= t0) & (times <= t1)
    if inside.any():
        return float(zs[inside].max())
    return float(zs[np.argmin(np.abs(times - t0))])


def encounter_breakdown(log_path):
    """The breakdown dict of the tactile-controller run in ``log_path``, from the log only."""
    reader = open_log(log_path)
    start = stop = None
    times, xy, quats, events, obstacles = [], [], [], [], []
    topics = [channels.POSE.topic, channels.DECISIONS.topic, channels.CONTACTS.topic, channels.SCENE.topic]
    for topic, t, message in reader.messages(topics):
        if topic == channels.POSE.topic:
            times.append(t)
            xy.append((message.pose.position.x, message.pose.position.y))
            q = message.pose.orientation
            quats.append((q.x, q.y, q.z, q.w))
        elif topic == channels.DECISIONS.topic and message.get("kind") == "gait_start":
            start = message
        elif topic == channels.DECISIONS.topic and message.get("kind") == "gait_stop":
            stop = message["t"]
        elif topic == channels.CONTACTS.topic:
            events.append(message)
        elif topic == channels.SCENE.topic and not obstacles:
            obstacles, _ = _obstacles_and_goal(message)
    if start is None or "advance_per_step_m" not in start or len(times) < 2:
        raise UserError(f"{log_path}: no tactile gait_start decision or no /robot/pose; cannot break the "
                        "error down")
    t = np.array(times)
    yaw = metrics.yaw_from_quaternions(quats)
    heading = np.array([math.cos(yaw[0]), math.sin(yaw[0])])
    progress = (np.array(xy) - xy[0]) @ heading
    rate = start["advance_per_step_m"] / start["period_s"]
    planned_stop = start["t"] + start["n_steps"] * start["period_s"]
    window = (start["t"], stop if stop is not None else planned_stop)
    heights = _foot_heights(reader)
    events.sort(key=lambda e: e["t"])
    contacts = [Contact(link, obstacle, t0, t1,
                        classify(link, _top_z(heights, link, t0, t1), obstacles[obstacle]["size"][2]))
                for link, obstacle, t0, t1 in contact_intervals(events, float(t[-1]))]
    result = breakdown(t, progress, yaw - yaw[0], rate, window, contacts)
    result["planned_m"] = rate * (window[1] - window[0])
    result["progress_m"] = float(progress[-1])
    return result
