"""Collision accounting from a log's contacts: frontal foot, shin and body collisions, told
apart by the robot card's link roles, the foot's place and its leg's swing flag."""

from legbot.analysis.analyze import analyze
from legbot.recording import channels
from legbot.recording.writer import Recorder

BAR = {"type": "box", "position": [1.0, 0.0, 0.05], "yaw": 0.0, "size": [0.1, 2.0, 0.1]}


def _log(path, events, robot="hyq", legs=("LF", "RF", "LH", "RH"), swing_leg="LF"):
    """A ``robot`` log with one bar; ``events``: (t, link, foot xyz or None, ``swing_leg`` swinging),
    or (t, link, foot xyz, swinging, foot frame) where the foot's frame is not the touching link."""
    meta = {"scenario_name": "bar", "seed": "0", "scenario_yaml": f"name: bar\nrobot: {{name: {robot}}}\n",
            "legbot_version": "0.1.0", "git_commit": "abc"}
    with Recorder(path, meta, []) as rec:
        rec.scene(0.0, [BAR], {"position": [3.0, 0.0], "tolerance_m": 0.5})
        rec.pose(0.0, (0.0, 0.0, 0.6), (0, 0, 0, 1))
        for t, link, foot, swinging, *frame in events:
            state = {leg: {"swing": swinging if leg == swing_leg else False} for leg in legs}
            rec.json(channels.STATE.topic, t - 0.01, {"legs": state})
            if foot is not None:
                rec.transforms(t - 0.01, [("world", frame[0] if frame else link, foot, (0, 0, 0, 1))])
            rec.json(channels.CONTACTS.topic, t, {"t": t, "event": "begin", "link": link, "obstacle": 0})
            rec.json(channels.CONTACTS.topic, t + 0.05, {"t": t + 0.05, "event": "end", "link": link, "obstacle": 0})
        rec.pose(5.0, (2.0, 0.0, 0.6), (0, 0, 0, 1))


def test_contacts_are_sorted_into_the_papers_collision_kinds(tmp_path):
    path = tmp_path / "run.mcap"
    _log(path, [
        (1.0, "LF_foot", (0.94, 0.3, 0.06), True),   # swinging foot against the bar's front face
        (1.1, "LF_foot", (0.94, 0.3, 0.06), True),   # the same hit chattering: not a new collision
        (2.0, "LF_foot", (1.0, 0.3, 0.12), True),    # landing on top: support, not a collision
        (3.0, "LF_foot", (0.93, 0.3, 0.02), False),  # a stance foot at the face: not frontal
        (3.5, "RH_shin", None, False),
        (4.0, "base", None, False),
    ])
    collisions = analyze(path).collisions
    assert collisions["counts"] == {"frontal_foot": 1, "shin": 1, "body": 1, "upper_leg": 0, "foot_other": 2}
    assert collisions["per_leg"]["RH"]["shin"] == 1
    assert [e["category"] for e in collisions["events"]][:2] == ["frontal_foot", "foot_other"]


def test_a_wheeled_legs_wheel_is_its_foot_and_its_shank_a_lower_leg(tmp_path):
    path = tmp_path / "run.mcap"
    _log(path, [
        (1.0, "FL_wheel", (0.93, 0.35, 0.06), True, "FL_contact"),  # a lifted wheel against the front face
        (2.0, "FL_wheel", (1.0, 0.35, 0.1), True, "FL_contact"),    # set down on top: support
        (3.0, "FL_shank", None, False),
        (4.0, "pelvis", None, False),
    ], robot="centauro", legs=("FL", "FR", "HL", "HR"), swing_leg="FL")
    collisions = analyze(path).collisions
    assert collisions["counts"] == {"frontal_foot": 1, "shin": 1, "body": 1, "upper_leg": 0, "foot_other": 1}
