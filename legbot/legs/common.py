"""What every leg kind shares: joint limits, the unreachable-target error and URDF reading."""

import dataclasses
import math
import re
import numpy as np

from legbot.errors import UserError
from legbot.legs.urdf_file import read_urdf


class UnreachableError(ValueError):
    """A foot target that the leg cannot reach within its lengths and joint limits."""


@dataclasses.dataclass(frozen=True)
class JointLimit:
    """A revolute joint's limits from the URDF: angles (rad), effort (N m), speed (rad/s)."""

    lower: float
    upper: float
    effort: float
    velocity: float

    def contains(self, angle, tol=1e-9):
        """Whether ``angle`` (rad) lies within the limits."""
        return self.lower - tol <= angle <= self.upper + tol


def reaches(leg, feet_xyz):
    """Per foot point of ``feet_xyz`` (K, 3) m, base frame: whether ``leg`` reaches it; in one
    call for a leg kind with an array form (``leg.reaches``), else one ``leg.ik`` each."""
    if hasattr(leg, "reaches"):
        return leg.reaches(feet_xyz)
    ok = []
    for foot in feet_xyz:
        try:
            leg.ik(foot)
            ok.append(True)
        except UnreachableError:
            ok.append(False)
    return np.array(ok, dtype=bool)


#: A number as URDF parsers (PyBullet's among them) read it: plain decimal or scientific notation.
#: Python's float() also takes "0_6", "١" or "infinity", which PyBullet would read as something else.
PLAIN_NUMBER = re.compile(r"[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?")

#: The largest magnitude of any URDF number legbot accepts (m, rad, kg, kg m^2, N m, rad/s): beyond a
#: thousand kilometres, tonnes or radians it is a typo.
MAX_MAGNITUDE = 1e6

#: How far (a fraction of the trace) a diagonal inertia may break the triangle inequality, such as
#: ixx + iyy >= izz: a flat plate sits on the bound and its printed values are rounded.
INERTIA_TOLERANCE = 1e-3

JOINTS_THAT_MOVE = ("revolute", "continuous", "prismatic")

#: The joint types PyBullet loads as written (it turns a "floating" joint into a fixed one).
JOINT_TYPES = (*JOINTS_THAT_MOVE, "fixed", "planar")

#: The most links a URDF may have: PyBullet reads no joint state of a body of 128 joints or more
#: ("getJointState failed" at the first step), and every link but the root hangs from one joint.
MAX_LINKS = 128


def plain_float(text):
    """The number a URDF attribute's (stripped) text spells in plain notation, else NaN."""
    return float(text) if PLAIN_NUMBER.fullmatch(text.strip()) else math.nan


def floats(text, default):
    """The numbers of a URDF attribute such as ``xyz="0 0.1 0"``, or ``default`` when absent."""
    if text is None:
        return default
    return tuple(plain_float(v) for v in text.split(" ") if v)  # as PyBullet: spaces only, not any whitespace


def close(a, b, tol=1e-6):
    """Whether two number sequences agree element-wise within ``tol``."""
    return all(abs(x - y) <= tol for x, y in zip(a, b))


#: The geometry shapes PyBullet reads from a URDF.
SHAPES = ("box", "sphere", "cylinder", "capsule", "mesh", "plane")

#: The one-number dimensions of each URDF geometry shape (a box has its three-number size).
SHAPE_DIMENSIONS = {"sphere": ("radius",), "cylinder": ("radius", "length"), "capsule": ("radius", "length")}


INERTIA_TERMS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")  # the six numbers of a URDF <inertia>


class Urdf:
    """The parts of a URDF a robot card needs: joints, links, masses, foot radii, boxes.

    ``root``: the name of the root link (PyBullet's base)."""

    def __init__(self, path):
        root = read_urdf(path)
        self.path = path
        self.joints = self._by_name(root, "joint")
        self.links = self._by_name(root, "link")
        self._check_tree()
        for owner in [*self.links.values(), *self.joints.values()]:
            self._check_geometry(owner)
        self.mass_kg = sum(self.number(mass, "value", link) for link in self.links.values()
                           for mass in link.iter("mass"))

    def _by_name(self, root, tag):
        """Name -> element of the robot's ``tag`` elements (not a <transmission>'s <joint>);
        UserError when two share a name (legbot would read only the last of them)."""
        elements = {}
        for element in root.findall(tag):
            name = element.get("name")
            if not name:
                raise UserError(f"{self.path}: <{tag}> number {len(elements) + 1}: expected a name, found none")
            if name in elements:
                raise UserError(f"{self.path}: {tag} {name!r} <{tag} name>: expected each {tag} name once, "
                                f"found {name!r} twice")
            elements[name] = element
        return elements

    def _check_tree(self):
        """UserError unless the joints join the links into one tree, as PyBullet needs (it crashes
        on a second root link and refuses a joint naming no link of the file): each joint of a type
        PyBullet loads as written, with a parent and a child link of the file, each link the child
        of one joint at most, and every link reached from the one root."""
        if not 0 < len(self.links) <= MAX_LINKS:
            raise UserError(f"{self.path}: expected 1 to {MAX_LINKS:,} <link> elements, found {len(self.links):,}")
        parent_of, children = {}, {}
        for name, joint in self.joints.items():
            if joint.get("type") not in JOINT_TYPES:
                raise UserError(f"{self._where(joint, joint, 'type')}: expected one of {', '.join(JOINT_TYPES)}, "
                                f"found {joint.get('type')!r}")
            parent, child = self.parent(joint), self.child(joint)
            for role, link in (("parent", parent), ("child", child)):
                if link not in self.links:
                    raise UserError(f"{self._where(joint, joint.find(role), 'link')}: expected a link of the file, "
                                    f"found {link!r}")
            if child in parent_of:
                raise UserError(f"{self._where(joint, joint.find('child'), 'link')}: expected a link that is the "
                                f"child of no other joint, found {child!r}, the child of {parent_of[child][0]!r}")
            parent_of[child] = (name, parent)
            children.setdefault(parent, []).append(child)
        roots = [link for link in self.links if link not in parent_of]
        self.root = roots[0] if roots else None
        reached = list(roots[:1])
        for link in reached:
            reached.extend(children.get(link, ()))
        if len(roots) != 1 or len(reached) != len(self.links):
            loose = roots[1:] or [link for link in self.links if link not in reached]
            raise UserError(f"{self.path}: expected one root link with every other link below it, found "
                            f"{'no root' if not roots else repr(roots[0])}; not below it: {', '.join(loose[:5])}"
                            f"{' ...' if len(loose) > 5 else ''}")

    def _check_geometry(self, owner):
        """UserError naming the file, the element and the attribute when an origin or a shape of
        link or joint ``owner`` lacks a number PyBullet needs (it would refuse the whole file
        with no detail, or read garbage as 0)."""
        for origin in owner.iter("origin"):
            self.origin(owner, origin)
        for inertial in owner.iter("inertial"):
            mass = inertial.find("mass")
            if mass is None:
                raise UserError(f"{self._where(owner, inertial)}: expected a <mass> element, found none")
            self._positive(mass, "value", owner, "a mass >= 0", zero_ok=True)
            if inertial.find("inertia") is None:
                raise UserError(f"{self._where(owner, inertial)}: expected an <inertia> element, found none")
            for inertia in inertial.iter("inertia"):
                self._check_inertia(inertia, owner)
        for dynamics in owner.iter("dynamics"):
            if dynamics.get("damping") is None and dynamics.get("friction") is None:
                raise UserError(f"{self._where(owner, dynamics)}: expected a damping or friction attribute "
                                f"(PyBullet refuses the file without), found neither")
            for attribute in ("damping", "friction"):
                if dynamics.get(attribute) is not None:
                    self._positive(dynamics, attribute, owner, f"a {attribute} >= 0", zero_ok=True)
        if owner.tag == "joint":
            self._check_joint(owner)
        for part in (*owner.findall("visual"), *owner.findall("collision")):
            geometry = part.find("geometry")
            shapes = list(geometry) if geometry is not None else []
            if len(shapes) != 1 or shapes[0].tag not in SHAPES:
                found = ", ".join(f"<{shape.tag}>" for shape in shapes) or "none"
                raise UserError(f"{self._where(owner, part)}: expected a <geometry> of one {', '.join(SHAPES)}, "
                                f"found {found}")
        for shape in owner.findall("*/geometry/*"):
            if shape.tag == "mesh" and not shape.get("filename"):
                raise UserError(f"{self._where(owner, shape, 'filename')}: expected a file name, found none")
            if shape.tag == "mesh" and 0 in self.vector(shape, "scale", owner, (1.0,) * 3):
                raise UserError(f"{self._where(owner, shape, 'scale')}: expected 3 non-zero scale factors, "
                                f"found {shape.get('scale')!r}")
            if shape.tag == "box" and min(self.vector(shape, "size", owner)) <= 0:
                raise UserError(f"{self._where(owner, shape, 'size')}: expected 3 sizes > 0, "
                                f"found {shape.get('size')!r}")
            for attribute in SHAPE_DIMENSIONS.get(shape.tag, ()):
                self._positive(shape, attribute, owner, f"a {attribute} > 0")

    def _check_inertia(self, inertia, owner):
        """UserError unless the diagonal of ``inertia`` is >= 0 and each term at most the sum of
        the other two (within INERTIA_TOLERANCE): what any rigid body's inertia is."""
        for attribute in INERTIA_TERMS:
            self.number(inertia, attribute, owner)
        diagonal = {attribute: self._positive(inertia, attribute, owner, f"{attribute} >= 0", zero_ok=True)
                    for attribute in ("ixx", "iyy", "izz")}
        trace = sum(diagonal.values())
        for attribute, value in diagonal.items():
            others = " + ".join(name for name in diagonal if name != attribute)
            if value > trace - value + INERTIA_TOLERANCE * trace:
                raise UserError(f"{self._where(owner, inertia, attribute)}: expected at most {others} "
                                f"({trace - value:g}), as for any rigid body, found {inertia.get(attribute)!r}")

    def _check_joint(self, joint):
        """UserError when a revolute or prismatic joint has no <limit> (PyBullet refuses the file),
        its limit is unsound, or a joint that moves has an axis of zeros (PyBullet normalises it to NaN)."""
        if joint.get("type") in ("revolute", "prismatic"):
            self._check_limit(joint, self._required(joint, "limit"))
        elif joint.find("limit") is not None:
            self._check_limit(joint, joint.find("limit"))
        if joint.get("type") in JOINTS_THAT_MOVE and not any(self.axis(joint)):
            raise UserError(f"{self._where(joint, joint.find('axis'), 'xyz')}: expected a non-zero axis, "
                            f"found {joint.find('axis').get('xyz')!r}")

    def _check_limit(self, joint, limit):
        """UserError when a joint's <limit> has an effort < 0, a velocity <= 0 on a joint that
        moves, or (revolute, prismatic) lower > upper; absent attributes are the card's business."""
        if limit.get("effort") is not None:
            self._positive(limit, "effort", joint, "an effort >= 0", zero_ok=True)
        if limit.get("velocity") is not None and joint.get("type") in JOINTS_THAT_MOVE:
            self._positive(limit, "velocity", joint, "a velocity > 0")
        if joint.get("type") in ("revolute", "prismatic"):
            lower = self.number(limit, "lower", joint) if limit.get("lower") is not None else 0.0
            if limit.get("upper") is not None and lower > self.number(limit, "upper", joint):
                raise UserError(f"{self._where(joint, limit, 'lower')}: expected lower <= upper "
                                f"({limit.get('upper')}), found {limit.get('lower')!r}")

    def _positive(self, element, attribute, owner, expected, zero_ok=False):
        """The number in ``attribute``, which must be > 0 (>= 0 with ``zero_ok``; ``expected`` says so)."""
        value = self.number(element, attribute, owner)
        if value < 0 or (value == 0 and not zero_ok):
            raise UserError(f"{self._where(owner, element, attribute)}: expected {expected}, "
                            f"found {element.get(attribute)!r}")
        return value

    def _where(self, owner, element, attribute=None):
        """How a problem line names ``element`` (an attribute of it) of link or joint ``owner``."""
        tag = f"<{element.tag} {attribute}>" if attribute else f"<{element.tag}>"
        return f"{self.path}: {owner.tag} {owner.get('name')!r} {tag}"

    def number(self, element, attribute, owner):
        """The finite number, in plain notation and of magnitude at most MAX_MAGNITUDE, in
        ``element``'s ``attribute`` (``owner``: its link or joint); UserError naming the file,
        the element and the attribute otherwise."""
        text = element.get(attribute)
        value = plain_float(text) if text is not None else math.nan
        if not math.isfinite(value):
            raise UserError(f"{self._where(owner, element, attribute)}: expected a finite number, found {text!r}")
        if abs(value) > MAX_MAGNITUDE:
            raise UserError(f"{self._where(owner, element, attribute)}: expected a magnitude at most "
                            f"{MAX_MAGNITUDE:,.0f}, found {text!r}")
        return value

    def vector(self, element, attribute, owner, default=None):
        """The three finite numbers of an attribute such as ``xyz="0 0.1 0"`` of ``element``
        (None: absent), or ``default`` when it is absent and ``default`` is given; UserError
        naming the file, the element and the attribute otherwise."""
        text = element.get(attribute) if element is not None else None
        if text is None and default is not None:
            return default
        try:
            values = floats(text, ())
        except ValueError:
            values = ()
        if len(values) != 3 or not all(math.isfinite(v) for v in values):
            raise UserError(f"{self._where(owner, element, attribute)}: expected 3 finite numbers, found {text!r}")
        if max(abs(v) for v in values) > MAX_MAGNITUDE:
            raise UserError(f"{self._where(owner, element, attribute)}: expected magnitudes at most "
                            f"{MAX_MAGNITUDE:,.0f}, found {text!r}")
        return values

    def _required(self, joint, tag):
        """The ``tag`` child element of ``joint``; UserError naming the file and the joint if absent."""
        element = joint.find(tag)
        if element is None:
            raise UserError(f"{self.path}: joint {joint.get('name')!r}: expected a <{tag}> element, found none")
        return element

    def origin(self, joint, element=None):
        """(xyz, rpy) of a joint element's origin (or of the origin ``element`` of link or joint ``joint``)."""
        element = joint.find("origin") if element is None else element
        return self.vector(element, "xyz", joint, (0.0,) * 3), self.vector(element, "rpy", joint, (0.0,) * 3)

    def axis(self, joint):
        """A joint element's axis (URDF default: x)."""
        return self.vector(joint.find("axis"), "xyz", joint, (1.0, 0.0, 0.0))

    def _link_of(self, joint, tag):
        element = self._required(joint, tag)
        if element.get("link") is None:
            raise UserError(f"{self._where(joint, element, 'link')}: expected a link name, found none")
        return element.get("link")

    def parent(self, joint):
        """Name of a joint element's parent link."""
        return self._link_of(joint, "parent")

    def child(self, joint):
        """Name of a joint element's child link."""
        return self._link_of(joint, "child")

    def limit(self, joint):
        """The JointLimit of a revolute joint element."""
        limit = self._required(joint, "limit")
        return JointLimit(*(self.number(limit, name, joint) for name in ("lower", "upper", "effort", "velocity")))

    def fixed_child_joint(self, parent, child):
        """The fixed joint element from link ``parent`` to link ``child``, or None."""
        for joint in self.joints.values():
            if joint.get("type") == "fixed" and self.parent(joint) == parent and self.child(joint) == child:
                return joint
        return None

    def sphere_radius(self, link):
        """Radius (m) of the link's collision sphere, or 0 when it has none."""
        sphere = self.links[link].find("collision/geometry/sphere")
        return self.number(sphere, "radius", self.links[link]) if sphere is not None else 0.0

    def box_size(self, link):
        """Full extents (m) of the link's collision box when it sits on the link frame, else None."""
        collision = self.links[link].find("collision") if link in self.links else None
        box = collision.find("geometry/box") if collision is not None else None
        if box is None:
            return None
        xyz = self.vector(collision.find("origin"), "xyz", self.links[link], (0.0,) * 3)
        return self.vector(box, "size", self.links[link]) if close(xyz, (0, 0, 0)) else None


def chain(spec, roles, where, urdf, base_link, problems):
    """The revolute joints named by ``spec``'s ``roles`` fields as a parent-to-child chain.

    Returns the joint elements in role order, or None after recording a problem when a joint
    is missing, not revolute, or not the child of the previous joint's link (the first one's
    parent is ``base_link``).
    """
    joints, parent = [], base_link
    for role in roles:
        name = getattr(spec, role)
        joint = urdf.joints.get(name)
        if joint is None or joint.get("type") != "revolute":
            problems.append(f"{where}.{role}: expected a revolute joint of {urdf.path}, found {name!r}")
            return None
        if urdf.parent(joint) != parent:
            problems.append(f"{where}.{role}: joint {name!r} must be a child of {parent!r}, "
                            f"found parent {urdf.parent(joint)!r}")
            return None
        joints.append(joint)
        parent = urdf.child(joint)
    return joints


def foot_offset(spec, where, urdf, last_link, problems):
    """The xyz offset of the foot link fixed to ``last_link``, or None after recording a problem."""
    joint = urdf.fixed_child_joint(last_link, spec.foot_link)
    if joint is None:
        problems.append(f"{where}.foot_link: expected a link fixed to {last_link!r} in {urdf.path}, "
                        f"found {spec.foot_link!r}")
        return None
    return urdf.origin(joint)[0]


def foot_below(spec, where, urdf, last_link, problems):
    """The xyz offset of the foot link fixed straight below ``last_link`` (along its z), or
    None after recording a problem."""
    foot_xyz = foot_offset(spec, where, urdf, last_link, problems)
    if foot_xyz is not None and not close(foot_xyz[:2], (0, 0)):
        problems.append(f"{where}.foot_link: expected a link fixed straight below {last_link!r} in "
                        f"{urdf.path}, found {spec.foot_link!r} at {foot_xyz}")
        return None
    return foot_xyz


def check_tactile(spec, where, urdf, joints, problems):
    """Record a problem unless the card's tactile link, if it names one, is fixed to a link of the
    leg (the child of one of its joint elements ``joints``) and is not its foot; True when fine.
    The plate of another leg or the body would report this leg's touches wrongly."""
    if spec.tactile_link is None:
        return True
    links = [urdf.child(joint) for joint in joints]
    if spec.tactile_link == spec.foot_link or not any(urdf.fixed_child_joint(link, spec.tactile_link) is not None
                                                      for link in links):
        problems.append(f"{where}.tactile_link: expected a link fixed to one of the leg's links ({', '.join(links)}) "
                        f"in {urdf.path}, other than its foot, found {spec.tactile_link!r}")
        return False
    return True


def check_limits(leg, q, where):
    """Raise UnreachableError when any angle of ``q`` is outside its joint's limits."""
    for name, angle, limit in zip(leg.joints, q, leg.limits):
        if not limit.contains(angle):
            raise UnreachableError(f"{where} needs {name} = {angle:.3f} rad, outside its limits "
                                   f"[{limit.lower}, {limit.upper}] rad")


def link_roles(joints, roles, urdf, spec):
    """URDF link name -> role: each joint's child link gets the joint's role, plus foot and plate."""
    named = {urdf.child(joint): role for joint, role in zip(joints, roles)}
    named[spec.foot_link] = "foot"
    if spec.tactile_link is not None:
        named[spec.tactile_link] = "tactile"
    return named
