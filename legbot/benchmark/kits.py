"""Sensor kits: which sensors a robot carries and where, kept with the robot.

A kit file robots/kits/<robot>.yaml holds ``robot`` (the card name) and ``sensors`` (entries of
the scenario ``sensors`` shape, see docs/scenario.md). A benchmark cell's scenario is the robot,
its kit, a course and a method; the kit is never copied into the cell files. Every kit carries
joint_state (torques for the cost of transport) and body_pose; the rest is the robot's own
perception as its paper's scenarios configure it.
"""

import pathlib

from legbot.errors import UserError
from legbot.robots import ROBOTS_DIR
from legbot.yamlio import load_yaml

KITS_DIR = ROBOTS_DIR / "kits"
REQUIRED_TYPES = ("joint_state", "body_pose")


def kit_path(robot):
    """The kit file of robot card ``robot``."""
    return KITS_DIR / f"{pathlib.Path(str(robot)).stem}.yaml"


def load_kit(robot):
    """The sensor entries (list of dicts) of robot ``robot``'s kit; UserError on a bad kit file."""
    path = kit_path(robot)
    if not path.is_file():
        raise UserError(f"{path}: sensor kit of robot {robot!r} not found")
    data = load_yaml(path, "sensor kit fields").data
    if not isinstance(data, dict) or set(data) - {"robot", "sensors", "description"}:
        raise UserError(f"{path}: expected a mapping with robot, sensors (and description)")
    if data.get("robot") != path.stem:
        raise UserError(f"{path}: robot: expected {path.stem!r}, found {data.get('robot')!r}")
    sensors = data.get("sensors")
    if not isinstance(sensors, list) or not all(isinstance(s, dict) for s in sensors):
        raise UserError(f"{path}: sensors: expected a list of sensor mappings")
    missing = [t for t in REQUIRED_TYPES if t not in {s.get("type") for s in sensors}]
    if missing:
        raise UserError(f"{path}: sensors: expected sensors of type {', '.join(missing)} in every kit")
    return [dict(s) for s in sensors]
