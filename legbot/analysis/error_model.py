"""The tactile hexapod paper's analytical positional-error model (sec. 2.5 and 2.7, eqs 8-14).

Each leg-obstacle interaction costs the robot a lost distance dL on one side. The lost
distances add up to the longitudinal error dx (eq 8); each one turns the robot by alpha_k
about the blocked leg (eqs 12-14), the turns add up to dalpha (eq 11), and the remaining
distance R walked at that heading gives the transverse error dy (eqs 9-10).

How dL is estimated from a log (the paper measures it on the robot, "how much robot is pushing
leg backward", and notes the leg can hit the obstacle "at any time during the leg transfer
phase"): a foot advances over the ground only while its leg swings, by the body's advance per
step (the stride, 1 / steps-per-metre) per swing. While any link of the leg (plate, tibia,
foot, ...) touches an obstacle during the swing, that advance is taken as lost:
dL = stride x (swing time spent in contact with the obstacle) / (swing duration). A leg hit at
swing progress s and stepping over at its next lift-off loses (1 - s) x stride; a leg that stays
blocked for k more swings loses k more strides. Contacts of the body (base) are ignored.

Signs, in the goal frame of Fig. 15 (legbot.analysis.metrics): dx < 0 is a shortfall, so the
predicted dx_m is minus the lost distance of eq 8. A blocked left leg holds the left side back
while the right side walks on, so the robot turns left: counter-clockwise, +alpha (Fig. 9,
and Fig. 15 pairs +dalpha with +dy); a right leg gives -alpha. eq 9 then gives dy > 0 for
dalpha > 0.

The pure functions take SI lengths and degrees; ``predict_error`` reads only the log.
"""

import dataclasses
import math

import numpy as np

from legbot.analysis.frames import FrameTree
from legbot.errors import UserError
from legbot.locomotion.gaits import GAITS
from legbot.recording import channels
from legbot.recording.reader import open_log

LEFT_LEGS = ("LF", "LM", "LH")
RIGHT_LEGS = ("RF", "RM", "RH")


def lost_distance(swing_contact_s, swing_s, stride_m):
    """dL (m): the stride ``stride_m`` scaled by the swing time in contact over one swing (s / s)."""
    if swing_s <= 0:
        raise ValueError(f"the swing duration must be positive, got {swing_s} s")
    return stride_m * swing_contact_s / swing_s


def longitudinal_error(lost_m):
    """eq 8: dx = sum over obstacles j and legs k of dL_jk (m), for an iterable of dL (m)."""
    return float(sum(lost_m))


def beta_deg(lost_m, width_m):
    """eq 12: beta = arccos(dL / 2a) (deg) for lost distance dL and robot width a (m)."""
    ratio = lost_m / (2.0 * width_m)
    if not 0.0 <= ratio <= 1.0:
        raise ValueError(f"dL / 2a must lie in [0, 1], got {lost_m} m / 2 x {width_m} m")
    return math.degrees(math.acos(ratio))


def alpha_deg(lost_m, width_m):
    """eqs 13-14: alpha_k = alpha_1 + alpha_2 = 2 (90 - beta) = 180 - 2 beta (deg), unsigned."""
    alpha_1 = 90.0 - beta_deg(lost_m, width_m)  # eq 13
    return 2.0 * alpha_1  # eq 14


def heading_error(signed_alphas_deg):
    """eq 11: dalpha = sum over obstacles j and legs k of alpha_k (deg), each signed by side."""
    return float(sum(signed_alphas_deg))


def remaining_distance(distance_m, steps_made, advance_per_step_m):
    """eq 10: R = d - S l_i (m): distance d minus the S steps made times the advance per step."""
    return distance_m - steps_made * advance_per_step_m


def transverse_error(remaining_m, dx_lost_m, dalpha_deg):
    """eq 9: dy = (R - dx) sin(dalpha) / sin(90 deg - dalpha) (m), dx the lost distance (m).

    The side R - dx of triangle ABC is a length: when the lost distance exceeds the remaining
    distance it is taken as 0 (no lever arm left), rather than flipping the sign of dy.
    """
    a = math.radians(dalpha_deg)
    return max(0.0, remaining_m - dx_lost_m) * math.sin(a) / math.sin(math.pi / 2 - a)


def side_sign(leg):
    """+1 for a left leg (a left obstruction turns the robot counter-clockwise), -1 for a right one."""
    if leg in LEFT_LEGS or leg.startswith("L"):
        return 1.0
    if leg in RIGHT_LEGS or leg.startswith("R"):
        return -1.0
    raise ValueError(f"leg {leg!r} is on neither side (names start with L or R)")


@dataclasses.dataclass(frozen=True)
class Interaction:
    """One leg's contact with one obstacle: ``leg``, ``obstacle`` index, ``lost_m`` dL (m),
    ``swing_contact_s`` swing time in contact (s), ``end_t`` last contact time (s)."""

    leg: str
    obstacle: int
    lost_m: float
    swing_contact_s: float
    end_t: float


@dataclasses.dataclass(frozen=True)
class ErrorPrediction:
    """The model's prediction: dx_m, dy_m (m, Fig. 15 goal frame), dalpha_deg (deg, CCW +),
    lost_m = sum dL (eq 8, m), remaining_m R (eq 10, m), width_m a (m), the interactions."""

    dx_m: float
    dy_m: float
    dalpha_deg: float
    lost_m: float
    remaining_m: float
    width_m: float
    interactions: tuple

    def to_json(self):
        """A JSON-ready dict."""
        return {"dx_m": self.dx_m, "dy_m": self.dy_m, "dalpha_deg": self.dalpha_deg, "lost_m": self.lost_m,
                "remaining_m": self.remaining_m, "width_m": self.width_m,
                "interactions": [dataclasses.asdict(i) for i in self.interactions]}


def predict(interactions, width_m, distance_m, steps_made, advance_per_step_m):
    """ErrorPrediction from Interaction's, robot width a (m), distance d (m), the steps S made
    when the last interaction ended and the advance per step (m); eqs 8-14."""
    lost = [i.lost_m for i in interactions]
    dx_lost = longitudinal_error(lost)  # eq 8
    # a single dL beyond 2a cannot close triangle EFD (eq 12): cap it at 2a (a 180 deg turn)
    dalpha = heading_error(side_sign(i.leg) * alpha_deg(min(i.lost_m, 2.0 * width_m), width_m)
                           for i in interactions)  # eq 11
    remaining = remaining_distance(distance_m, steps_made, advance_per_step_m)  # eq 10
    dy = transverse_error(remaining, dx_lost, dalpha) if interactions else 0.0  # eq 9
    return ErrorPrediction(dx_m=-dx_lost, dy_m=dy, dalpha_deg=dalpha, lost_m=dx_lost, remaining_m=remaining,
                           width_m=width_m, interactions=tuple(interactions))


def interactions_from_events(states, contacts, stride_m, swing_s):
    """Interaction's from control states and contact events, both time-ordered.

    ``states``: (t s, {leg: in swing bool}) per control step; ``contacts``: dicts {t, event
    begin|end, link, obstacle}, a link belonging to leg L when named L_<part>. Each control
    interval [t_k, t_k+1) counts as swing contact for (leg, obstacle) when the leg swings at
    t_k and touches the obstacle (events up to t_k applied).
    """
    legs = set()
    for _, swing in states[:1]:
        legs = set(swing)
    touching = {}  # (leg, obstacle) -> number of that leg's links touching it
    overlap, end_t = {}, {}
    events = list(contacts)
    k = 0
    for n, (t, swing) in enumerate(states):
        while k < len(events) and events[k]["t"] <= t:
            event = events[k]
            k += 1
            leg = event["link"].split("_", 1)[0]
            if leg not in legs:
                continue
            key = (leg, int(event["obstacle"]))
            count = touching.get(key, 0) + (1 if event["event"] == "begin" else -1)
            touching[key] = max(0, count)
            overlap.setdefault(key, 0.0)
            end_t[key] = event["t"]
        if n + 1 < len(states):
            dt = states[n + 1][0] - t
            for key, count in touching.items():
                if count and swing.get(key[0]):
                    overlap[key] += dt
    return [Interaction(leg, obstacle, lost_distance(overlap[(leg, obstacle)], swing_s, stride_m),
                        overlap[(leg, obstacle)], end_t[(leg, obstacle)])
            for leg, obstacle in sorted(overlap)]


def _stance_width(reader):
    """Robot width a (m): the lateral spread of the foot links at the first /tf, base frame."""
    tree = FrameTree()
    for topic, _, message in reader.messages([channels.TF_STATIC.topic, channels.TF.topic]):
        tree.add(message)
        if topic != channels.TF.topic:
            continue
        feet = [name for name in tree.parent if name.endswith("_foot") and tree.root(name) == "world"]
        if len(feet) < 2:
            break
        base = next((tf.child_frame_id for tf in message.transforms
                     if tf.parent_frame_id == "world" and not tf.child_frame_id.endswith("_foot")), None)
        to_base = np.linalg.inv(tree.matrix_in_root(base)) if base else np.eye(4)
        ys = [(to_base @ tree.matrix_in_root(name))[1, 3] for name in feet]
        return float(max(ys) - min(ys))
    raise UserError(f"{reader.path}: no foot links in the first /tf message; cannot tell the robot width")


def predict_error(log_path):
    """Predicted {dx_m, dy_m, dalpha_deg, ...} of the run in ``log_path`` (eqs 8-14), from the log only.

    Reads the tactile controller's gait_start decision (stride, swing duration, start time,
    period), /controller/state (which legs swing), /contacts, /scene (goal) and the first
    /robot/pose (start); the width a from the first /tf. Lengths in m, angles in deg, in the
    Fig. 15 goal frame (see the module docstring).
    """
    reader = open_log(log_path)
    start = None
    for topic, t, message in reader.messages(["/controller/decisions"]):
        if message.get("kind") == "gait_start":
            start = message
            break
    if start is None or "l_i_m" not in start:
        raise UserError(f"{log_path}: no gait_start decision of the tactile controller; the error model needs "
                        "its stride and swing duration")
    gait = GAITS.get(start["gait"])
    stride_m = start.get("advance_per_step_m", start["l_i_m"] / gait.duty_factor)
    swing_s = start.get("swing_s", gait.swing_fraction * start["period_s"])
    states, contacts, goal, start_xy = [], [], None, None
    for topic, t, message in reader.messages(["/controller/state", "/contacts", "/scene", "/robot/pose"]):
        if topic == "/controller/state":
            states.append((t, {leg: bool(s["swing"]) for leg, s in message["legs"].items()}))
        elif topic == "/contacts":
            contacts.append(message)
        elif topic == "/scene" and goal is None:
            goal = _goal_xy(message)
        elif topic == "/robot/pose" and start_xy is None:
            start_xy = (message.pose.position.x, message.pose.position.y)
    if goal is None or start_xy is None:
        raise UserError(f"{log_path}: the log has no goal in /scene or no /robot/pose")
    contacts.sort(key=lambda event: event["t"])
    interactions = interactions_from_events(states, contacts, stride_m, swing_s)
    interactions = [i for i in interactions if i.lost_m > 0]
    last = max((i.end_t for i in interactions), default=start["t"])
    steps_made = (last - start["t"]) / start["period_s"]
    prediction = predict(interactions, _stance_width(reader), math.dist(start_xy, goal), steps_made,
                         stride_m)
    return prediction.to_json()


def _goal_xy(scene):
    """Goal (x, y) in m from a decoded foxglove.SceneUpdate (the entity with id "goal"), or None."""
    for entity in scene.entities:
        if entity.id == "goal":
            for disc in entity.cylinders:
                return (disc.pose.position.x, disc.pose.position.y)
    return None
