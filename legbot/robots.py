"""Robot cards: a URDF plus the leg map, neutral stance and analytic leg kinematics.

A card is a small YAML file in robots/ naming the URDF, the base link, the standing height
and, per leg, its kind, its joints, foot link, tactile link and neutral foot position. Lengths,
hip poses and joint limits are read from the URDF, so the two cannot drift apart.

Frames: the base frame is the base link's frame, x forward, y left, z up; lengths in m,
angles in rad. A leg's kind (legbot.legs) fixes its joint layout and kinematics: the default
``coxa_femur_tibia`` (hexapod, titan8), ``sagittal`` (hip abduction, hip and knee flexion) or
``wheeled`` (centauro: hip yaw, hip/knee/ankle pitch, steering and a driven wheel).
"""

import dataclasses
import functools
import pathlib
import re


from legbot import config
from legbot.config import field
from legbot.errors import UserError
from legbot.legs import LEG_KINDS, UnreachableError
from legbot.legs.common import Urdf
from legbot.registry import Registry
from legbot.yamlio import load_yaml

__all__ = ["ROBOTS", "ROBOTS_DIR", "RobotCard", "UnreachableError", "load_robot"]

ROBOTS_DIR = pathlib.Path(__file__).resolve().parents[1] / "robots"
#: A leg's name: it names channels (hyq's /sensors/heightmap_<leg>), so the sensor names' rule.
LEG_NAME_PATTERN = re.compile(r"[A-Za-z0-9_][A-Za-z0-9_-]{0,63}")

@dataclasses.dataclass(frozen=True)
class RobotCard:
    """A loaded robot card. ``urdf_path`` and ``card_path`` are absolute.

    ``standing_height_m``: z of the base link origin in neutral stance on flat ground (m).
    ``mass_kg``: total mass summed over the URDF links. ``position_gain``/``velocity_gain``:
    PyBullet position-control gains for every joint. ``legs``: LegCards in the card's order.
    ``base_box_m``: full extents (x, y, z) in m of the base link's collision box, centred on the
    base link frame, or None when the base has no box collision shape. Each leg offers the
    interface of legbot.legs whatever its kind.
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

    @property
    def wheel_joints(self):
        """Names of the velocity-controlled wheel joints (legs of the ``wheeled`` kind), in leg order."""
        return tuple(leg.wheel_joint for leg in self.legs if getattr(leg, "wheel_joint", None))

    def joint_limit(self, joint):
        """The JointLimit of a leg joint named ``joint``."""
        for leg in self.legs:
            if joint in leg.joints:
                return leg.limits[leg.joints.index(joint)]
        raise KeyError(f"robot {self.name!r} has no leg joint {joint!r}")

    def mount_offset(self, link):
        """Position (m, base frame) of a link fixed directly to the base link, e.g. a sensor
        mount; KeyError if ``link`` is not such a link."""
        urdf = Urdf(self.urdf_path)
        joint = urdf.fixed_child_joint(self.base_link, link)
        if joint is not None:
            return urdf.origin(joint)[0]
        raise KeyError(f"robot {self.name!r} has no link {link!r} fixed to {self.base_link!r}")


@dataclasses.dataclass(frozen=True)
class LegSpec:
    """One leg entry of a card file; the joint fields it needs depend on its kind."""

    name: str = field(doc="leg name, e.g. LF (left front)")
    foot_link: str = field(doc="URDF link at the leg's end whose origin is the foot point")
    neutral_foot_xyz: tuple[float, float, float] = field(doc="foot point in neutral stance, base frame", unit="m")
    kind: str = field("coxa_femur_tibia", doc="joint layout (legbot.legs)", choices=tuple(LEG_KINDS))
    tactile_link: str | None = field(None, doc="URDF link of the leg's front tactile plate, if any")
    coxa: str | None = field(None, doc="coxa_femur_tibia: joint yawing the leg about z at the hip")
    femur: str | None = field(None, doc="coxa_femur_tibia: joint pitching the femur (positive lifts)")
    tibia: str | None = field(None, doc="coxa_femur_tibia: joint pitching the tibia (positive folds the knee down)")
    haa: str | None = field(None, doc="sagittal: hip abduction/adduction joint, about x")
    hfe: str | None = field(None, doc="sagittal: hip flexion/extension joint, about y")
    kfe: str | None = field(None, doc="sagittal: knee flexion/extension joint, about y")
    hip_yaw: str | None = field(None, doc="wheeled: hip yaw joint, about z")
    hip_pitch: str | None = field(None, doc="wheeled: hip pitch joint, about y")
    knee_pitch: str | None = field(None, doc="wheeled: knee pitch joint, about y")
    ankle_pitch: str | None = field(None, doc="wheeled: ankle pitch joint, about y")
    ankle_yaw: str | None = field(None, doc="wheeled: ankle yaw (steering) joint, about z")
    wheel: str | None = field(None, doc="wheeled: continuous wheel joint, about y (velocity-controlled)")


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


def _leg(spec, where, urdf, base_link, problems):
    """The leg of ``spec``'s kind, after checking it names exactly its kind's joints."""
    kind = LEG_KINDS[spec.kind]
    before = len(problems)
    for other in LEG_KINDS.values():
        for role in other.ROLES:
            named = getattr(spec, role) is not None
            if role in kind.ROLES and not named:
                problems.append(f"{where}.{role}: expected a joint name for a {spec.kind} leg, found none")
            elif role not in kind.ROLES and named:
                problems.append(f"{where}.{role}: not a joint of a {spec.kind} leg (its joints are "
                                f"{', '.join(kind.ROLES)})")
    if len(problems) > before:
        return None
    return kind.build(spec, where, urdf, base_link, problems)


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


def _resolved(path, where):
    """``path`` made absolute with its symlinks resolved; UserError (``where``: file and field) for
    a symlink loop or a name the system cannot take (a NUL byte)."""
    try:
        return pathlib.Path(path).resolve()
    except (OSError, RuntimeError, ValueError) as exc:  # RuntimeError: a symlink loop (Python 3.11)
        raise UserError(f"{where}: expected a file name, found {str(path)!r} ({exc})") from None


def _check_base(spec, path, urdf):
    """UserError unless the card's base link is the URDF's root link (PyBullet's base, whose pose
    the sensors report) and that link is not of mass 0 (PyBullet fixes such a base in the world)."""
    if spec.base_link != urdf.root:
        raise UserError(f"{path}: base_link: expected the root link of {urdf.path}, {urdf.root!r}, "
                        f"found {spec.base_link!r}")
    mass = urdf.links[urdf.root].find("inertial/mass")
    if mass is not None and urdf.number(mass, "value", urdf.links[urdf.root]) == 0:
        raise UserError(f"{path}: base_link: expected a link with a mass > 0 in {urdf.path} (PyBullet fixes a "
                        f"base of mass 0 in the world), found {spec.base_link!r} of mass 0")


def _shared(spec, path):
    """One line per leg that names a joint or link an earlier leg named (the two would command
    one joint, or read one foot or plate): its first such field."""
    problems, first = [], {}
    for i, leg in enumerate(spec.legs):
        fields = [(role, "joint") for role in LEG_KINDS[leg.kind].ROLES] + [("foot_link", "link"),
                                                                             ("tactile_link", "link")]
        named = [(name, kind, getattr(leg, name)) for name, kind in fields if getattr(leg, name) is not None]
        for name, kind, value in named:
            earlier = first.get((kind, value))
            if earlier is not None:
                problems.append(f"{path}: legs.{i}.{name}: expected a {kind} no other leg names, found "
                                f"{value!r}, which {earlier} names")
                break
        for name, kind, value in named:
            first.setdefault((kind, value), f"legs.{i}.{name}")
    return problems


def _load_card(path):
    """Load and check the card file at ``path``; UserError listing every problem."""
    data = load_yaml(path, "robot card fields").data  # bounded against hostile YAML like scenario files
    found = config.Problems(locate=lambda _: str(path))
    spec = config.build(CardSpec, data, problems=found)
    if found.lines:
        raise UserError(found.lines)
    if spec.name != path.stem:
        raise UserError(f"{path}: name: expected the file's stem {path.stem!r}, found {spec.name!r}")
    if not spec.urdf:
        raise UserError(f"{path}: urdf: expected a URDF file name, found ''")
    urdf = Urdf(_resolved(path.parent / spec.urdf, f"{path}: urdf"))
    urdf_path = urdf.path
    _check_base(spec, path, urdf)
    problems = [f"{path}: legs.{i}.name: expected letters, digits, '_' or '-' (at most 64; it names channels, "
                f"such as hyq's per-leg heightmaps), found {leg.name[:60]!r}"
                for i, leg in enumerate(spec.legs) if not LEG_NAME_PATTERN.fullmatch(leg.name)]
    names = [leg.name for leg in spec.legs]
    if not names or len(set(names)) != len(names):
        problems.append(f"{path}: legs: expected at least one leg and unique leg names, found {names}")
    legs = [_leg(leg, f"{path}: legs.{i}", urdf, spec.base_link, problems) for i, leg in enumerate(spec.legs)]
    problems += _shared(spec, path) if not problems else []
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
        path = _resolved(text, "robot.name")
        if not path.is_file():
            raise UserError(f"{path}: robot card file not found")
        return _cached(path)
    return _cached(ROBOTS.get(text))
