"""Leg and body collisions with obstacles, counted from a log's contacts (any legged robot).

Inputs, all from the log: /contacts begin/end events (robot link, obstacle index), the
obstacles' geometry from /scene, the foot link frames from /tf and each leg's swing flag from
/controller/state ("legs" -> leg -> "swing"), and the robot card named in the scenario (its
legs' link roles say which link is a foot, a shin/tibia, a thigh...).

Categories (hyq paper sec. VII): ``frontal_foot``, a foot touching an obstacle while its leg
swings with the foot centre outside the obstacle's footprint or below its top (on a
vertical face or its edge, not landing on it; a wheeled leg's wheel counts as its foot, placed at
the leg's contact point); ``shin``, a lower-leg link (role shin, tibia, tactile plate, or a wheeled
leg's shank, ankle or fork) touching an obstacle;
``body``, the base link; ``upper_leg``, hip or thigh links; ``foot_other``, every other foot
contact (support on an obstacle's top, a stance foot's edge contact) - not a collision.
Repeated begin/end chatter of one link on one obstacle within ``merge_s`` is one collision.
"""

import bisect
import dataclasses

import numpy as np

from legbot.analysis.frames import log_frame_positions
from legbot.errors import UserError
from legbot.recording import channels
from legbot.recording.reader import open_log

LOWER_LEG_ROLES = ("shin", "tibia", "tactile", "shank", "ankle", "fork")
FOOT_ROLES = ("foot", "wheel")  # a wheel is a wheeled leg's foot
UPPER_LEG_ROLES = ("hip", "thigh", "coxa", "femur")
CATEGORIES = ("frontal_foot", "shin", "body", "upper_leg", "foot_other")
FACE_MARGIN_M = 0.01  # a foot centre this far below the top is on a side face (m)


@dataclasses.dataclass(frozen=True)
class Collision:
    """One collision: time (s), robot link, its leg (None for the body), obstacle index, category."""

    t: float
    link: str
    leg: str | None
    obstacle: int
    category: str


def link_categories(card):
    """URDF link -> (leg name or None, role) from a RobotCard; the base link is the body."""
    roles = {card.base_link: (None, "body")}
    for leg in card.legs:
        for link, role in leg.link_roles.items():
            roles[link] = (leg.name, role)
    return roles


def _card_of(log):
    """The RobotCard the log's scenario names, or None when it names none that loads."""
    from legbot.robots import load_robot

    name = log.scenario().get("robot", {}).get("name")
    try:
        return load_robot(name) if name else None
    except UserError:
        return None


def on_top(obstacle, foot_xyz):
    """Whether a foot centre (m, world) lies over the obstacle's footprint and not below its top."""
    x, y, z = foot_xyz
    cx, cy, cz = obstacle["position"]
    sx, sy, sz = obstacle["size"]
    if z < cz + sz / 2.0 - FACE_MARGIN_M:
        return False
    c, s = np.cos(obstacle["yaw"]), np.sin(obstacle["yaw"])
    lx, ly = c * (x - cx) + s * (y - cy), -s * (x - cx) + c * (y - cy)
    if obstacle["type"] == "box":
        return abs(lx) <= sx / 2.0 and abs(ly) <= sy / 2.0
    return (lx / (sx / 2.0)) ** 2 + (ly / (sy / 2.0)) ** 2 <= 1.0


def count_collisions(log_path, obstacles, merge_s=0.25):
    """Collisions of the run in ``log_path`` against ``obstacles`` (the /scene dicts of
    legbot.analysis.analyze): {"counts": {category: n}, "per_leg": {leg: {category: n}},
    "events": [Collision as dict]}, or None when the log names no robot card to read."""
    log = open_log(log_path)
    card = _card_of(log)
    if card is None:
        return None
    roles = link_categories(card)
    foot_of = {leg.name: leg.foot_link for leg in card.legs}
    foot_z = {link: ([], []) for link in foot_of.values()}  # world positions through the frame tree
    foot_z.update({link: (list(times), [tuple(p) for p in xyz])
                   for link, (times, xyz) in log_frame_positions(log, sorted(foot_z)).items()})
    swing_t, swing = [], []
    contacts = []
    topics = (channels.CONTACTS.topic, channels.STATE.topic)
    for topic, t, payload in log.messages(topics):
        if topic == channels.CONTACTS.topic:
            contacts.append(payload)
        elif isinstance(payload.get("legs"), dict):
            swing_t.append(t)
            swing.append({leg: bool(s.get("swing")) for leg, s in payload["legs"].items() if isinstance(s, dict)})

    def latest(times, values, t):
        i = bisect.bisect_right(times, t) - 1
        return values[i] if i >= 0 else None

    last_end, events = {}, []
    for event in contacts:
        key = (event["link"], event["obstacle"])
        if event["event"] == "end":
            last_end[key] = event["t"]
            continue
        if event["t"] - last_end.get(key, -1e9) < merge_s:
            continue
        leg, role = roles.get(event["link"], (None, "body"))
        if role in FOOT_ROLES:
            foot = latest(*foot_z[foot_of[leg]], event["t"])
            swinging = (latest(swing_t, swing, event["t"]) or {}).get(leg, False)
            face = foot is not None and not on_top(obstacles[event["obstacle"]], foot)
            category = "frontal_foot" if swinging and face else "foot_other"
        elif role in LOWER_LEG_ROLES:
            category = "shin"
        elif role in UPPER_LEG_ROLES:
            category = "upper_leg"
        else:
            category = "body"
        events.append(Collision(event["t"], event["link"], leg, event["obstacle"], category))
    counts = {category: sum(e.category == category for e in events) for category in CATEGORIES}
    per_leg = {}
    for e in events:
        if e.leg is not None:
            per_leg.setdefault(e.leg, {c: 0 for c in CATEGORIES})[e.category] += 1
    return {"counts": counts, "per_leg": per_leg, "events": [dataclasses.asdict(e) for e in events]}
