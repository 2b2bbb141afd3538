"""Robot cards: a URDF plus the leg map, neutral stance and analytic leg kinematics.

A card is a small YAML file in robots/ naming the URDF, the base link, the standing height
and, per leg, its three joints, foot link, tactile link and neutral foot position. Lengths,
hip poses and joint limits are read from the URDF, so the two cannot drift apart.

Frames: the base frame is the base link's frame, x forward, y left, z up; lengths in m,
angles in rad. Every leg has the same layout: a coxa joint yawing about z at the hip, then a
femur and a tibia joint pitching about the leg's y axis (positive femur lifts the femur,
positive tibia folds the knee down); in the zero pose the coxa and femur point radially out
and the tibia points straight down.
"""

import dataclasses
import functools
import math
import pathlib
import xml.etree.ElementTree as ET

import numpy as np

from legbot import config
from legbot.config import field
from legbot.errors import UserError
from legbot.registry import Registry
from legbot.yamlio import load_yaml

ROBOTS_DIR = pathlib.Path(__file__).resolve().parents[1] / "robots"

# The joint axes (in the joint frame) that the analytic IK assumes, per joint role.
AXES = {"coxa": (0.0, 0.0, 1.0), "femur": (0.0, -1.0, 0.0), "tibia": (0.0, 1.0, 0.0)}


class UnreachableError(ValueError):
    """A foot target that the leg cannot reach within its lengths and joint limits."""


@dataclasses.dataclass(frozen=True)
class JointLimit:
    """A revolute joint's limits from the URDF: angles (rad), effort (N m), speed (rad/s)."""

    lower: float
    upper: float
    effort: float
    velocity: float


@dataclasses.dataclass(frozen=True)
class LegCard:
    """One 3-DoF leg: joint names (coxa, femur, tibia), links and kinematics in the base frame.

    ``hip_xyz`` is the coxa joint origin (m), ``hip_yaw`` the coxa direction at zero coxa angle
    (rad from +x towards +y), ``lengths`` (coxa, femur, tibia) in m, the tibia measured to the
    foot link origin (the centre of the foot sphere). ``neutral_foot_xyz`` is that foot point in
    neutral stance (m). ``limits`` are the three joints' JointLimit.
    """

    name: str
    joints: tuple
    foot_link: str
    tactile_link: str | None
    hip_xyz: tuple
    hip_yaw: float
    lengths: tuple
    neutral_foot_xyz: tuple
    limits: tuple

    def fk(self, q):
        """Foot point (m, base frame) for joint angles ``q`` = (coxa, femur, tibia) in rad."""
        q_coxa, q_femur, q_tibia = q
        coxa, femur, tibia = self.lengths
        radial = coxa + femur * math.cos(q_femur) + tibia * math.sin(q_femur - q_tibia)
        height = femur * math.sin(q_femur) - tibia * math.cos(q_femur - q_tibia)
        yaw = self.hip_yaw + q_coxa
        return np.array(self.hip_xyz) + np.array([radial * math.cos(yaw), radial * math.sin(yaw), height])

    def ik(self, foot_xyz):
        """Joint angles (coxa, femur, tibia) in rad putting the foot point at ``foot_xyz``.

        ``foot_xyz`` is in the base frame (m). The knee-up solution is returned. Raises
        UnreachableError when the target is out of reach or needs a joint beyond its limits.
        """
        coxa, femur, tibia = self.lengths
        dx, dy, dz = np.asarray(foot_xyz, dtype=float) - np.array(self.hip_xyz)
        where = f"leg {self.name}: foot target ({dx + self.hip_xyz[0]:.3f}, {dy + self.hip_xyz[1]:.3f}, " \
                f"{dz + self.hip_xyz[2]:.3f}) m"
        horizontal = math.hypot(dx, dy)
        if horizontal < 1e-6:
            raise UnreachableError(f"{where} lies on the coxa axis")
        q_coxa = math.remainder(math.atan2(dy, dx) - self.hip_yaw, math.tau)
        radial = horizontal - coxa
        reach = math.hypot(radial, dz)
        if not abs(femur - tibia) - 1e-9 <= reach <= femur + tibia + 1e-9:
            raise UnreachableError(f"{where} is {reach:.3f} m from the femur joint; the leg reaches "
                                   f"{abs(femur - tibia):.3f}-{femur + tibia:.3f} m")
        knee = math.acos(np.clip((femur ** 2 + tibia ** 2 - reach ** 2) / (2 * femur * tibia), -1.0, 1.0))
        lift = math.acos(np.clip((femur ** 2 + reach ** 2 - tibia ** 2) / (2 * femur * reach), -1.0, 1.0))
        q = (q_coxa, math.atan2(dz, radial) + lift, math.pi / 2 - knee)
        for name, angle, limit in zip(self.joints, q, self.limits):
            if not limit.lower - 1e-9 <= angle <= limit.upper + 1e-9:
                raise UnreachableError(f"{where} needs {name} = {angle:.3f} rad, outside its limits "
                                       f"[{limit.lower}, {limit.upper}] rad")
        return q


@dataclasses.dataclass(frozen=True)
class RobotCard:
    """A loaded robot card. ``urdf_path`` and ``card_path`` are absolute.

    ``standing_height_m``: z of the base link origin in neutral stance on flat ground (m).
    ``mass_kg``: total mass summed over the URDF links. ``position_gain``/``velocity_gain``:
    PyBullet position-control gains for every joint. ``legs``: LegCards in the card's order.
    ``base_box_m``: full extents (x, y, z) in m of the base link's collision box, centred on the
    base link frame, or None when the base has no box collision shape.
    """

    name: str
    card_path: pathlib.Path
    urdf_path: pathlib.Path
    base_link: str
    legs: tuple
    standing_height_m: float
    mass_kg: float
    position_gain: float
    velocity_gain: float
    base_box_m: tuple | None = None

    @property
    def leg_names(self):
        """Leg names in the card's order."""
        return tuple(leg.name for leg in self.legs)

    def leg(self, name):
        """The LegCard called ``name``; KeyError naming the legs if there is none."""
        for leg in self.legs:
            if leg.name == name:
                return leg
        raise KeyError(f"robot {self.name!r} has no leg {name!r}; legs are {', '.join(self.leg_names)}")

    def neutral_joint_positions(self):
        """Joint name -> angle (rad) of the neutral stance (IK of every neutral foot point)."""
        angles = {}
        for leg in self.legs:
            angles.update(zip(leg.joints, leg.ik(leg.neutral_foot_xyz)))
        return angles

    def joint_limit(self, joint):
        """The JointLimit of a leg joint named ``joint``."""
        for leg in self.legs:
            if joint in leg.joints:
                return leg.limits[leg.joints.index(joint)]
        raise KeyError(f"robot {self.name!r} has no leg joint {joint!r}")

    def mount_offset(self, link):
        """Position (m, base frame) of a link fixed directly to the base link, e.g. a sensor
        mount; KeyError if ``link`` is not such a link."""
        urdf = _Urdf(self.urdf_path)
        for joint in urdf.joints.values():
            if (joint.get("type") == "fixed" and joint.find("child").get("link") == link
                    and joint.find("parent").get("link") == self.base_link):
                return urdf.origin(joint)[0]
        raise KeyError(f"robot {self.name!r} has no link {link!r} fixed to {self.base_link!r}")


@dataclasses.dataclass(frozen=True)
class LegSpec:
    """One leg entry of a card file."""

    name: str = field(doc="leg name, e.g. LF (left front)")
    coxa: str = field(doc="URDF joint yawing the leg about z at the hip")
    femur: str = field(doc="URDF joint pitching the femur (positive lifts)")
    tibia: str = field(doc="URDF joint pitching the tibia (positive folds the knee down)")
    foot_link: str = field(doc="URDF link at the tibia tip whose origin is the foot point")
    neutral_foot_xyz: tuple[float, float, float] = field(doc="foot point in neutral stance, base frame", unit="m")
    tactile_link: str | None = field(None, doc="URDF link of the leg's front tactile plate, if any")


@dataclasses.dataclass(frozen=True)
class CardSpec:
    """The fields of a robot card file."""

    name: str = field(doc="robot name; must equal the card file's stem")
    urdf: str = field(doc="URDF path, relative to the card file")
    standing_height_m: float = field(doc="z of the base link origin in neutral stance", unit="m", gt=0)
    legs: tuple[LegSpec, ...] = field(doc="the legs, in a fixed order")
    base_link: str = field("base", doc="URDF name of the base link")
    position_gain: float = field(0.3, doc="PyBullet position-control gain of every joint", gt=0)
    velocity_gain: float = field(1.0, doc="PyBullet velocity-control gain of every joint", min=0)


def _floats(text, default):
    return tuple(float(v) for v in text.split()) if text is not None else default


class _Urdf:
    """The parts of a URDF the card needs: joints, link masses and foot radii."""

    def __init__(self, path):
        try:
            root = ET.parse(path).getroot()
        except (OSError, ET.ParseError) as exc:
            raise UserError(f"{path}: cannot read the URDF: {exc}") from None
        self.path = path
        self.joints = {j.get("name"): j for j in root.iter("joint")}
        self.links = {link.get("name"): link for link in root.iter("link")}
        self.mass_kg = sum(float(m.get("value")) for m in root.iter("mass"))

    def origin(self, joint):
        element = joint.find("origin")
        if element is None:
            return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        return _floats(element.get("xyz"), (0.0,) * 3), _floats(element.get("rpy"), (0.0,) * 3)

    def sphere_radius(self, link):
        """Radius (m) of the link's collision sphere, or 0 when it has none."""
        sphere = self.links[link].find("collision/geometry/sphere")
        return float(sphere.get("radius")) if sphere is not None else 0.0

    def box_size(self, link):
        """Full extents (m) of the link's collision box when it sits on the link frame, else None."""
        collision = self.links[link].find("collision") if link in self.links else None
        box = collision.find("geometry/box") if collision is not None else None
        if box is None:
            return None
        origin = collision.find("origin")
        xyz = _floats(origin.get("xyz"), (0.0,) * 3) if origin is not None else (0.0,) * 3
        return _floats(box.get("size"), None) if _close(xyz, (0, 0, 0)) else None


def _close(a, b, tol=1e-6):
    return all(abs(x - y) <= tol for x, y in zip(a, b))


def _leg_card(spec, where, urdf, base_link, problems):
    """A LegCard from one leg entry, checking the URDF has the layout the IK assumes."""
    lengths, limits, hip = [], [], None
    parent = base_link
    for role in ("coxa", "femur", "tibia"):
        name = getattr(spec, role)
        joint = urdf.joints.get(name)
        if joint is None or joint.get("type") != "revolute":
            problems.append(f"{where}.{role}: expected a revolute joint of {urdf.path}, found {name!r}")
            return None
        xyz, rpy = urdf.origin(joint)
        axis_element = joint.find("axis")
        axis = _floats(axis_element.get("xyz") if axis_element is not None else None, (1.0, 0.0, 0.0))
        found_parent = joint.find("parent").get("link")
        straight = role == "coxa" or _close(xyz[1:], (0, 0)) and _close(rpy, (0, 0, 0))
        if found_parent != parent or not _close(axis, AXES[role]) or not straight:
            problems.append(f"{where}.{role}: joint {name!r} must be a child of {parent!r} with axis "
                            f"{AXES[role]}, offset along x only; found parent {found_parent!r}, axis {axis}, "
                            f"origin {xyz} rpy {rpy}")
            return None
        if role == "coxa":
            hip = (xyz, rpy[2])
        else:
            lengths.append(xyz[0])  # the coxa length is the femur joint's offset, and so on
        limit = joint.find("limit")
        limits.append(JointLimit(float(limit.get("lower")), float(limit.get("upper")),
                                 float(limit.get("effort")), float(limit.get("velocity"))))
        parent = joint.find("child").get("link")
    foot = [j for j in urdf.joints.values()
            if j.find("child").get("link") == spec.foot_link and j.find("parent").get("link") == parent]
    foot_xyz = urdf.origin(foot[0])[0] if foot else None
    if not foot or foot[0].get("type") != "fixed" or not _close(foot_xyz[:2], (0, 0)):
        problems.append(f"{where}.foot_link: expected a link fixed straight below {parent!r} in {urdf.path}, "
                        f"found {spec.foot_link!r}")
        return None
    if spec.tactile_link is not None and spec.tactile_link not in urdf.links:
        problems.append(f"{where}.tactile_link: expected a link of {urdf.path}, found {spec.tactile_link!r}")
        return None
    return LegCard(name=spec.name, joints=(spec.coxa, spec.femur, spec.tibia), foot_link=spec.foot_link,
                   tactile_link=spec.tactile_link, hip_xyz=hip[0], hip_yaw=hip[1],
                   lengths=(lengths[0], lengths[1], -foot_xyz[2]), neutral_foot_xyz=tuple(spec.neutral_foot_xyz),
                   limits=tuple(limits))


def _check_stance(card, urdf, problems):
    """Every neutral foot is reachable and rests on the ground at the standing height."""
    for i, leg in enumerate(card.legs):
        where = f"{card.card_path}: legs.{i}.neutral_foot_xyz"
        try:
            leg.ik(leg.neutral_foot_xyz)
        except UnreachableError as exc:
            problems.append(f"{where}: expected a reachable foot point; {exc}")
        ground = leg.neutral_foot_xyz[2] - urdf.sphere_radius(leg.foot_link) + card.standing_height_m
        if abs(ground) > 1e-3:
            problems.append(f"{where}: expected z = -(standing_height_m - foot radius) so the foot touches "
                            f"the ground; it is {ground:+.4f} m off")


def _load_card(path):
    """Load and check the card file at ``path``; UserError listing every problem."""
    data = load_yaml(path).data  # bounded against hostile YAML like scenario files
    found = config.Problems(locate=lambda _: str(path))
    spec = config.build(CardSpec, data, problems=found)
    if found.lines:
        raise UserError(found.lines)
    if spec.name != path.stem:
        raise UserError(f"{path}: name: expected the file's stem {path.stem!r}, found {spec.name!r}")
    urdf_path = (path.parent / spec.urdf).resolve()
    urdf = _Urdf(urdf_path)
    problems = []
    if spec.base_link not in urdf.links:
        problems.append(f"{path}: base_link: expected a link of {urdf_path}, found {spec.base_link!r}")
    names = [leg.name for leg in spec.legs]
    if not names or len(set(names)) != len(names):
        problems.append(f"{path}: legs: expected at least one leg and unique leg names, found {names}")
    legs = [_leg_card(leg, f"{path}: legs.{i}", urdf, spec.base_link, problems) for i, leg in enumerate(spec.legs)]
    if problems:
        raise UserError(problems)
    card = RobotCard(name=spec.name, card_path=path, urdf_path=urdf_path, base_link=spec.base_link,
                     legs=tuple(legs), standing_height_m=spec.standing_height_m, mass_kg=urdf.mass_kg,
                     position_gain=spec.position_gain, velocity_gain=spec.velocity_gain,
                     base_box_m=urdf.box_size(spec.base_link))
    _check_stance(card, urdf, problems)
    if problems:
        raise UserError(problems)
    return card


ROBOTS = Registry("robot")
for _card_file in sorted(ROBOTS_DIR.glob("*.yaml")):
    ROBOTS.register(_card_file.stem, _card_file)


@functools.lru_cache(maxsize=None)
def _cached(path):
    return _load_card(path)


def load_robot(name_or_path):
    """The RobotCard of a registered robot name or of a card .yaml path.

    Raises UserError for an unknown name, a missing file or a broken card, each problem one
    line naming the card file, the field and what was expected.
    """
    text = str(name_or_path)
    if text in ROBOTS:
        return _cached(ROBOTS.get(text))
    if text.endswith((".yaml", ".yml")):
        path = pathlib.Path(text).resolve()
        if not path.is_file():
            raise UserError(f"{path}: robot card file not found")
        return _cached(path)
    return _cached(ROBOTS.get(text))
